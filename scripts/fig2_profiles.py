#!/usr/bin/python3
"""The paper's Fig. 2 (its panels b-d), and `gaitopt plot`: leg force, leg length (and leg power) over one step.

One column per gait file of gaitopt; each file's `grid_solutions` holds the best solve of every grid
N (docs/gait-file.md). Fig. 2 shows the coarsest and the finest grid (--grids ends), its columns
lettered a, b, c ... from the left, each naming the panel of the paper's Fig. 2 that shows the same
gait; `gaitopt plot` shows every grid and the leg power F L' (--grids all --power), unlettered.
Where the impulses at touchdown and push-off exceed CLIP_ABOVE times the mid-stance force, the force
axis is cut at CLIP_TOP times it and a note states the spikes' peaks. Units: m = g = l_max = 1. The
layout rules (no legend on the data, every label inside the figure and off the lines, stance and
flight on a time axis) are in figure_layout.py; build_profiles returns the Figure so that a test
can check them.
"""
import argparse
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_layout import place_clear, save  # noqa: E402

# The gaits' names, and the panel of the paper's Fig. 2 that shows each (its panel a is the model).
GAIT_NAMES = {"walking": "inverted-pendulum walk", "impulsive_running": "impulsive run",
              "pendular_running": "pendular run"}
PAPER_PANELS = {"walking": "2b", "impulsive_running": "2c", "pendular_running": "2d"}
# A stance shorter than this fraction of the step gets a zoomed axis of its own beside the whole step
# (the impulsive run: 1e-3 of ~0.33).
ZOOM_BELOW = 0.05
# The force axis is cut at CLIP_TOP times the mid-stance force (the largest force at the knots of
# the middle half of the stance) where a spike exceeds CLIP_ABOVE times it (the impulses of the
# collisional gaits: tens to hundreds of body weights against ~1), so that the mid-stance force is
# readable; a note on the axis states the spikes' peaks.
CLIP_ABOVE = 4.0
CLIP_TOP = 2.2
COARSE_STYLES = ["--", "-.", ":"]
DPI = 100


def leg_speeds(gait, grid):
    """L' at the knots of one grid solution, or None where the file does not hold it.

    Files before `leg_speed` was stored per grid still hold it for the finest grid's knots."""
    if "leg_speed" in grid:
        return grid["leg_speed"]
    knots = gait["knots"]
    if grid["knots"] == gait["problem"]["knots"] and len(knots["t"]) == len(grid["t"]):
        return knots["leg_speed"]
    return None


def shown_grids(gait, which):
    grids = gait["grid_solutions"]
    if which == "ends" and len(grids) > 2:
        return [grids[0], grids[-1]]
    return grids


def midstance_force(grids):
    """The largest leg force at the knots of the middle half of the stance of any of `grids`."""
    values = [f for g in grids for t, f in zip(g["t"], g["F"])
              if 0.25 * g["stance_time"] <= t <= 0.75 * g["stance_time"]]
    return max(values) if values else max(f for g in grids for f in g["F"])


def force_spikes(grids):
    """The peak force of the first half of the stance (touchdown) and of the second (push-off)
    over `grids`: [(F, t, N) at touchdown, (F, t, N) at push-off]."""
    spikes = []
    for first in (True, False):
        best = None
        for g in grids:
            for t, f in zip(g["t"], g["F"]):
                if (t <= 0.5 * g["stance_time"]) == first and (best is None or f > best[0]):
                    best = (f, t, g["knots"])
        spikes.append(best)
    return spikes


def force_limits(grids):
    """(bottom, top, notes) of a force axis: top cut at CLIP_TOP times the mid-stance force where a
    spike exceeds CLIP_ABOVE times it, and the note stating the spikes above the top in two
    wordings (lines, then one line for a low axis); else the whole range and no note."""
    mid = midstance_force(grids)
    bottom = min(0.0, min(f for g in grids for f in g["F"]))
    peak = max(f for g in grids for f in g["F"])
    if mid <= 0 or peak <= CLIP_ABOVE * mid:
        return bottom, 1.05 * peak, None
    top = CLIP_TOP * mid
    spikes = [(f, n, where) for (f, t, n), where in zip(force_spikes(grids), ("touchdown", "push-off")) if f > top]
    grid_numbers = sorted({n for _, n, _ in spikes})
    lines = ["spikes off scale,", f"peak F (N = {', '.join(map(str, grid_numbers))}):"]
    lines += [f"{format_force(f)} at {where}" + (f" (N = {n})" if len(grid_numbers) > 1 else "")
              for f, n, where in spikes]
    # The same in one line, for a low axis.
    short = "off scale: peak F " + ", ".join(format_force(f) for f, _, _ in spikes) + \
        f" (N = {', '.join(map(str, grid_numbers))})"
    return bottom, top, ["\n".join(lines), short]


def format_force(f):
    """A force in body weights: three digits, no exponent."""
    return f"{f:.0f}" if abs(f) >= 100 else f"{f:.3g}"


def build_profiles(gaits, grids="ends", power=False, size=None, letters=None):
    """Force, leg length (and leg power with `power`) against time over one step, one column per
    gait (a list of parsed gait files), the grids `ends` (coarsest and finest) or `all`; `size` is
    (width, height) in inches. With `letters` (default: without `power`, i.e. the paper's Fig. 2
    rather than `gaitopt plot`) the columns are lettered a, b, c ... from the left and name the
    panel of the paper's Fig. 2 that shows the same gait. Returns the Figure."""
    if letters is None:
        letters = not power
    rows = 3 if power else 2
    zoomed = [g["grid_solutions"][-1]["stance_time"] < ZOOM_BELOW * g["step"] / g["speed"] for g in gaits]
    # A zoomed gait's two parts share about the width of one ordinary column.
    ratios = [r for z in zoomed for r in ([0.7, 0.7] if z else [1.0])]
    columns = len(ratios)
    if size is None:
        size = (4.3 * len(gaits) + 1.0 * sum(zoomed), 2.4 * rows + 1.8)
    fig = plt.figure(figsize=size, layout="constrained")
    spec = fig.add_gridspec(rows, columns, width_ratios=ratios)
    column = 0
    notes = []  # (axes, note) of the cut force axes, placed once the figure is laid out
    for index, (gait, zoom) in enumerate(zip(gaits, zoomed)):
        period = gait["step"] / gait["speed"]
        shown = shown_grids(gait, grids)
        stance = shown[-1]["stance_time"]
        # Each part: (x range, x label); a zoomed gait has the stance, then the whole step.
        parts = [((0.0, period), r"time $\tau = t/\sqrt{l_{max}/g}$ (one step)")]
        if zoom:
            longest = max(g["stance_time"] for g in shown)
            parts = [((0.0, 1.25 * longest), r"time $\tau = t/\sqrt{l_{max}/g}$: the stance"),
                     ((0.0, period), r"time $\tau$: the whole step")]
        axes = [[fig.add_subplot(spec[r, column + p], label=f"gait {index}, row {r}, part {p}")
                 for p in range(len(parts))] for r in range(rows)]
        first_column = column
        column += len(parts)
        # The finest grid solid, the coarser ones dashed, dash-dotted, dotted, finest first.
        styles = [COARSE_STYLES[i % len(COARSE_STYLES)] for i in range(len(shown) - 1)][::-1] + ["-"]
        for i, (g, style) in enumerate(zip(shown, styles)):
            colour = f"C{i}"
            # The force and the power are zero in flight: close the profiles over the whole step.
            t = g["t"] + [g["stance_time"], period]
            force = g["F"] + [0.0, 0.0]
            speed = leg_speeds(gait, g)
            label = f"N = {g['knots']}, C = {g['cost']:.5f}" + ("" if speed is not None or not power else
                                                                 " (no L' stored)")
            for p in range(len(parts)):
                axes[0][p].plot(t, force, style, color=colour, lw=1.4, label=label)
                axes[1][p].plot(g["t"], g["leg_length"], style, color=colour, lw=1.4)
                if power and speed is not None:
                    axes[2][p].plot(t, [f * v for f, v in zip(g["F"], speed)] + [0.0, 0.0], style, color=colour,
                                    lw=1.4)
        bottom, top, note = force_limits(shown)
        for r in range(rows):
            for p, ((x0, x1), xlabel) in enumerate(parts):
                ax = axes[r][p]
                ax.set_xlim(x0, x1)
                ax.axvspan(stance, period, color="0.9", zorder=0, label="_flight")
                ax.ticklabel_format(style="plain", useOffset=False)
                ax.xaxis.set_major_locator(MaxNLocator(4 if zoom else 6))
                if r == 0:
                    ax.set_ylim(bottom, top)
                if r == rows - 1:
                    ax.set_xlabel(xlabel)
                if r == 0 and p == len(parts) - 1 and period - stance > 0.02 * period:
                    ax.text(0.5 * (stance + period), 0.5, "flight", transform=ax.get_xaxis_transform(),
                            ha="center", va="center", fontsize=8, color="0.4")
        if note is not None:  # placed over the middle of the stance, between the spikes
            notes.append((axes[0][0], note, 0.5 * stance / parts[0][0][1]))
        axes[0][0].set_ylabel(r"leg force $F/(m g)$")
        axes[1][0].set_ylabel(r"leg length $L = l/l_{max}$ (stance)")
        if power:
            axes[2][0].set_ylabel(r"leg power $F L'$ $[m g \sqrt{g\,l_{max}}]$")
        # The column's header above it, outside the axes: the grids' key titled by the gait (and
        # with `letters` the column's letter and the paper's panel); a zoomed gait's second part
        # has a header of its own.
        name = gait["gait"]
        described = GAIT_NAMES.get(name, name)
        headers = [described + (": the stance" if zoom else "")] + (["the whole step"] if zoom else [])
        if letters:
            headers = [f"{PANEL_LETTERS[first_column + p]}   {h}" for p, h in enumerate(headers)]
        headers[0] += f"\nV = {gait['speed']:g}, D = {gait['step']:g}"
        if letters and name in PAPER_PANELS:
            headers[0] += f"\n(as the paper's Fig. {PAPER_PANELS[name]})"
        for p, header in enumerate(headers):
            handles = dict(handles=[]) if p else {}
            legend = axes[0][p].legend(**handles, title=header, loc="lower left", bbox_to_anchor=(0.0, 1.02),
                                       borderaxespad=0.0, fontsize=8, title_fontsize=9,
                                       ncol=2 if len(shown) > 2 else 1, frameon=False)
            legend._legend_box.align = "left"  # the header and the key flush left over the axes
    # In two lines, so that it fits the smallest plot (640 x 480 pixels).
    fig.suptitle("optimal force, leg length" + (" and leg power" if power else "") +
                 " over one step\n(the forces sharpen towards impulses as N grows)", fontsize=10)
    for ax, note, middle in notes:
        candidates = [dict(xytext=(x, y)) for x in (middle, 0.5) for y in (0.86, 0.78, 0.7, 0.3, 0.2, 0.9)]
        place_clear(ax, note, candidates, xy=(0.5, 0.5),
                    xycoords="axes fraction", textcoords="axes fraction", ha="center", va="center", fontsize=7.5,
                    color="0.25")
    return fig


PANEL_LETTERS = "abcdefghijklmnopqrstuvwxyz"


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Plot the leg force, leg length (and with --power the leg power F L') over one step of "
        "gait files written by 'gaitopt optimize -o', one column per file: the paper's Fig. 2 (its b-d) from "
        "the walk, the impulsive run and the pendular run (columns lettered a, b, c ...). Units: m = g = l_max = 1.")
    parser.add_argument("output", metavar="OUT.png", help="image to write (PNG, SVG or PDF by its extension)")
    parser.add_argument("gaits", metavar="GAIT.json", nargs="+", help="gait files, one column each")
    parser.add_argument("--grids", choices=["ends", "all"], default="ends",
                        help="grids of each file's grid_solutions shown: the coarsest and finest (ends, "
                        "default) or all")
    parser.add_argument("--power", action="store_true", help="add a row with the leg power F L'")
    parser.add_argument("--letters", choices=["auto", "yes", "no"], default="auto",
                        help="letter the columns a, b, c ... and name the paper's matching Fig. 2 panel (auto, "
                        "default: yes without --power, i.e. for Fig. 2 and not for gaitopt plot's single gait)")
    parser.add_argument("--width", type=int, metavar="PX", help="image width in pixels (at 100 dpi)")
    parser.add_argument("--height", type=int, metavar="PX", help="image height in pixels (at 100 dpi)")
    args = parser.parse_args(argv)
    if (args.width is None) != (args.height is None):
        parser.error("--width and --height go together")
    if args.width is not None and not (100 <= args.width <= 10000 and 100 <= args.height <= 10000):
        parser.error(f"--width {args.width} --height {args.height}: each must lie in 100..10000 pixels")
    gaits = []
    for path in args.gaits:
        try:
            with open(path) as f:
                gait = json.load(f)
            if not gait["grid_solutions"]:
                parser.exit(2, f"fig2_profiles.py: error: {path}: no converged grid in 'grid_solutions'\n")
            gaits.append(gait)
        except OSError as e:
            parser.exit(2, f"fig2_profiles.py: error: {path}: {e.strerror}\n")
        except (ValueError, KeyError, TypeError) as e:
            parser.exit(2, f"fig2_profiles.py: error: {path}: not a gaitopt gait file ({e!r})\n")
    size = (args.width / DPI, args.height / DPI) if args.width is not None else None
    letters = None if args.letters == "auto" else args.letters == "yes"
    save(build_profiles(gaits, args.grids, args.power, size, letters), args.output, DPI)


if __name__ == "__main__":
    main()
