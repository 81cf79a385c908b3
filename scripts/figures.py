#!/usr/bin/python3
"""The paper's Fig. 3 (gait map) and Fig. 4 (cost against speed) from the CSV files of `gaitopt map`.

Reads DIR/{map,boundaries,fig4_curves,fig4_points}.csv and writes DIR/fig3_map.png and
DIR/fig4_costs.png (or into --out). Units: m = g = l_max = 1. The layout rules (no legend on the
data, every label inside the figure) are in figure_layout.py; build_fig3 and build_fig4 return the
Figure so that a test can check them.
"""
import argparse
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Ellipse, Patch  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_layout import COLOURS, NAMES, place_clear, save  # noqa: E402

GAITS = ["walking", "pendular_running", "impulsive_running", "other", "", "spring_mass_running", "grounded_running"]
DPI = 150
# The human walk-run transition the paper marks on Fig. 3: V ~ 0.65, D ~ 0.95 (Srinivasan & Ruina 2006).
HUMAN_TRANSITION = (0.65, 0.95)


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_map(directory):
    """The CSV tables of one `gaitopt map` directory, by name (map, boundaries, fig4_curves, fig4_points)."""
    return {name: read(os.path.join(directory, name + ".csv"))
            for name in ("map", "boundaries", "fig4_curves", "fig4_points")}


def number(text):
    return float(text) if text != "" else None


def edges(values):
    """Cell edges around sorted cell centres: midpoints, and half a spacing beyond the ends."""
    if len(values) == 1:
        return [values[0] - 0.05, values[0] + 0.05]
    mids = [(a + b) / 2 for a, b in zip(values, values[1:])]
    return [2 * values[0] - mids[0]] + mids + [2 * values[-1] - mids[-1]]


def build_fig3(cells, bounds, slope=0.0, tendon=None):
    """Fig. 3: the optimiser's gait labels over (V, D) with the analytic boundaries; returns the Figure."""
    speeds = sorted({float(c["speed"]) for c in cells})
    steps = sorted({float(c["step"]) for c in cells})
    index = {(float(c["speed"]), float(c["step"])): GAITS.index(c["gait"]) for c in cells}
    grid = [[index[(v, d)] for v in speeds] for d in steps]

    fig, ax = plt.subplots(figsize=(9.5, 5.5), layout="constrained")
    ax.pcolormesh(edges(speeds), edges(steps), grid, cmap=ListedColormap([COLOURS[g] for g in GAITS]),
                  vmin=-0.5, vmax=len(GAITS) - 0.5, shading="flat", alpha=0.85)
    for key, style, label in [("walk_to_pendular", "k-", "walking / pendular running (analytic)"),
                              ("pendular_to_impulsive", "k-.", "pendular / impulsive running (analytic)"),
                              ("walk_feasibility", "k--", "compression-only walking feasible below")]:
        pts = [(number(b[key]), float(b["step"])) for b in bounds if b[key] != ""]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, lw=1.6, label=label)
    # On a slope, hatch the cells whose analytic optimum is the lower bound max(0, sin G) (S2b):
    # many gaits reach it there (S19), so the label drawn is one of them, not a prediction.
    e_v, e_d = edges(speeds), edges(steps)
    bound = [[0] * len(speeds) for _ in steps]
    for c in cells:
        if c.get("analytic_at_lower_bound") == "true":
            bound[steps.index(float(c["step"]))][speeds.index(float(c["speed"]))] = 1
    if any(any(row) for row in bound):
        ax.contourf([0.5 * (a + b) for a, b in zip(e_v, e_v[1:])], [0.5 * (a + b) for a, b in zip(e_d, e_d[1:])],
                    bound, levels=[0.5, 1.5], colors="none", hatches=["//"])
        handles_bound = [Patch(facecolor="none", edgecolor="black", hatch="//",
                               label="optimum at the bound: label open")]
    else:
        handles_bound = []
    ax.set_xlim(edges(speeds)[0], edges(speeds)[-1])
    ax.set_ylim(edges(steps)[0], edges(steps)[-1])

    present = sorted({g for row in grid for g in row})
    handles = [Patch(color=COLOURS[GAITS[g]], label=NAMES[GAITS[g]] + " (optimised)") for g in present]
    ax.legend(handles=handles + handles_bound + ax.get_legend_handles_labels()[0], fontsize=8, loc="upper left",
              bbox_to_anchor=(1.02, 1.0), borderaxespad=0.0)
    ax.set_xlabel(r"dimensionless speed $V = v/\sqrt{g\,l_{max}}$")
    ax.set_ylabel(r"dimensionless step length $D = d/l_{max}$")
    ax.set_title("Fig. 3: optimal gaits (colours: direct optimisation; lines: collisional analysis)"
                 + slope_text(slope) + tendon_text(tendon), fontsize=9)
    # The human transition, where the map shows it: its label anchored in axes fractions on the
    # side away from the mark and running away from it, at the first place where it lies inside
    # the axes and on no boundary curve (rules 3 and 7), the arrow pointing at the mark.
    v, d = HUMAN_TRANSITION
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    if slope == 0 and x0 < v < x1 and y0 < d < y1:  # measured on level ground
        ax.add_patch(Ellipse((v, d), 0.12, 0.16, fill=False, ec="black", lw=1.4, label="_human transition"))
        fx, fy = (v - x0) / (x1 - x0), (d - y0) / (y1 - y0)
        candidates = []
        for dy in ([-0.22, 0.22, -0.34, 0.34, -0.12, 0.12] if fy > 0.4 else [0.22, -0.22, 0.34, -0.34, 0.12, -0.12]):
            for dx in ([0.28, -0.28, 0.16, -0.16, 0.4, -0.4] if fx < 0.55 else [-0.28, 0.28, -0.16, 0.16, -0.4, 0.4]):
                x, y = fx + dx, fy + dy
                if 0.05 <= x <= 0.95 and 0.1 <= y <= 0.9:
                    candidates.append(dict(xytext=(x, y), ha="left" if dx > 0 else "right"))
        place_clear(ax, "human walk-run\ntransition", candidates, xy=(v, d), xycoords="data",
                    textcoords="axes fraction", va="center", fontsize=9,
                    bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.75),
                    arrowprops=dict(arrowstyle="->", lw=0.8))
    return fig


def build_fig4(curves, points, slope=0.0, tendon=None):
    """Fig. 4: analytic cost curves and optimised costs against V, one panel per D; returns the
    Figure, or None when the map has no curve steps."""
    steps = sorted({float(c["step"]) for c in curves})
    if not steps:
        return None
    fig, axes = plt.subplots(1, len(steps), figsize=(4.6 * len(steps) + 3.2, 4.5), squeeze=False,
                             layout="constrained")
    for ax, d in zip(axes[0], steps):
        rows = [c for c in curves if float(c["step"]) == d]
        v = [float(c["speed"]) for c in rows]
        walk = [float(c["walking"]) if c["walking_feasible"] == "true" else None for c in rows]
        walk_pulling = [float(c["walking"]) if c["walking_feasible"] != "true" else None for c in rows]
        ax.plot(v, walk, color=COLOURS["walking"], lw=2, label="inverted-pendulum walking")
        ax.plot(v, walk_pulling, color=COLOURS["walking"], lw=1, ls=":", label="walking, leg would pull")
        ax.plot(v, [float(c["impulsive_running"]) for c in rows], color=COLOURS["impulsive_running"], lw=2,
                label="impulsive running")
        flat = [float(c["flat_walking"]) for c in rows]
        if any(math.isfinite(f) for f in flat):  # not derived on a slope (NaN there)
            ax.plot(v, flat, color="#3c9a4a", lw=2, label="flat (level) walking")
        ax.plot(v, [float(c["pendular_running"]) for c in rows], color="#6a3d9a", lw=1.2, ls="--",
                label="optimal collisional gait")
        for g in ["walking", "pendular_running", "impulsive_running", "other", "spring_mass_running",
                  "grounded_running"]:
            pts = [p for p in points if float(p["step"]) == d and p["gait"] == g]
            # The answer (docs/optimizing.md, "The answer and its error"); files of before it: the fits.
            cost = [number(p.get("answer", "")) or number(p["cost_extrapolated_quadratic"])
                    or number(p["cost_extrapolated"]) or number(p["cost"]) for p in pts]
            if pts:
                ax.plot([float(p["speed"]) for p in pts], cost, "o", ms=5, mfc=COLOURS[g], mec="black", mew=0.6,
                        label="optimised: " + NAMES[g])
        top = max(float(c["pendular_running"]) for c in rows)
        ax.set_ylim(0, 1.6 * top)
        ax.set_xlim(min(v), max(v))
        ax.set_xlabel(r"dimensionless speed $V = v/\sqrt{g\,l_{max}}$")
        ax.set_ylabel(r"cost of transport $C = W/(mgd)$")
        ax.set_title(f"D = {d:g}", fontsize=10)
    # One legend for all panels (the same lines in each; markers of any panel), right of the last.
    handles = {}
    for ax in axes[0]:
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    axes[0][-1].legend(handles.values(), handles.keys(), fontsize=8, loc="upper left", bbox_to_anchor=(1.03, 1.0),
                       borderaxespad=0.0)
    fig.suptitle("Fig. 4: cost against speed (lines: analytic; markers: direct optimisation, the answer)"
                 + slope_text(slope) + tendon_text(tendon), fontsize=9)
    return fig


def slope_text(slope):
    """The title's note of a map on a slope (gaitopt map --slope G), empty on level ground."""
    return "" if slope == 0 else f", on a slope G = {slope:g} rad ({'uphill' if slope > 0 else 'downhill'})"


def tendon_text(stiffness):
    """The title's note of a map with a series tendon (gaitopt map --tendon-stiffness k): its lines
    are the rigid leg's collisional gaits, not the muscle's optimum (docs/tendon.md)."""
    return "" if stiffness is None else f"\nwith a series tendon k = {stiffness:g}; the lines are the rigid leg's"


def map_tendon(directory):
    """k of the map in DIR from its summary.json; None for the rigid leg (or a map from before)."""
    try:
        with open(os.path.join(directory, "summary.json"), encoding="utf-8") as f:
            k = json.load(f).get("provenance", {}).get("options", {}).get("tendon_stiffness")
            return None if k is None else float(k)
    except (OSError, ValueError):
        return None


def map_slope(directory):
    """G of the map in DIR from its summary.json (0: level ground, or a map from before slopes)."""
    try:
        with open(os.path.join(directory, "summary.json"), encoding="utf-8") as f:
            return float(json.load(f).get("provenance", {}).get("options", {}).get("slope", 0.0))
    except (OSError, ValueError):
        return 0.0


def main(argv=None):
    parser = argparse.ArgumentParser(
        description="Draw the paper's Fig. 3 (gait map) and Fig. 4 (cost against speed) from the CSV files "
        "that 'gaitopt map --out DIR' writes (map.csv, boundaries.csv, fig4_curves.csv, fig4_points.csv). "
        "Units: m = g = l_max = 1.")
    parser.add_argument("directory", metavar="DIR", help="output directory of 'gaitopt map'")
    parser.add_argument("--out", metavar="OUTDIR",
                        help="write fig3_map.png and fig4_costs.png here (default: DIR)")
    args = parser.parse_args(argv)
    out = args.out or args.directory
    if not os.path.isdir(out):
        parser.exit(2, f"figures.py: error: {out}: output directory does not exist\n")
    try:
        tables = read_map(args.directory)
        slope = map_slope(args.directory)
        tendon = map_tendon(args.directory)
        fig3 = build_fig3(tables["map"], tables["boundaries"], slope, tendon)
        fig4 = build_fig4(tables["fig4_curves"], tables["fig4_points"], slope, tendon)
    except OSError as e:
        parser.exit(2, f"figures.py: error: {e.filename}: {e.strerror}\n")
    except (KeyError, ValueError) as e:
        parser.exit(2, f"figures.py: error: {args.directory}: not the CSV files of 'gaitopt map' ({e!r})\n")
    save(fig3, os.path.join(out, "fig3_map.png"), DPI)
    if fig4 is not None:
        save(fig4, os.path.join(out, "fig4_costs.png"), DPI)


if __name__ == "__main__":
    main()
