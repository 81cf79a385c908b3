#!/usr/bin/python3
"""The figures keep the layout rules of scripts/figure_layout.py, and the plot draws the gait's numbers.

Usage: check_figures.py --scripts DIR --map MAPDIR --gait GAIT.json [--gait ...] --slopes SLOPESDIR --choose CHOOSEDIR
    --tendon-map TENDONMAPDIR
Draws Fig. 3 and Fig. 4 from a `gaitopt map` directory and from a 24 x 24 map labelled from its
analytic boundaries (the default map's grid), Fig. 2 and the `gaitopt plot` figure from the gait
files, and checks: no legend covers data and every text lies inside the figure (check_layout); a
stance shorter than 5 % of the step is shown on an axis of its own and the flight to the step's end
D/V on another; the plotted leg power is F L' with L' = (x xdot + y ydot)/L from the file's knot
states (an independent code path, tolerance 1e-9 of the peak power); Fig. 2's columns are lettered
a, b, c ... from the left and the plot's are not; where a force spike exceeds 4 times the mid-stance
force the force axis shows the mid-stance force (it fills at least a fifth of the axis) and a note
on the axis states the spike's peak; no text on the data lies on a line and no text cites the
documentation (check_layout). It first shows that check_layout finds a legend on data, a label
outside the figure, a label on a line and a citation of the docs, and that place_clear avoids a
line. Exit status 1 on any failure.
"""
import argparse
import copy
import json
import math
import os
import re
import sys
import tempfile

import matplotlib
import matplotlib.text

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

failures = []


def expect(condition, message):
    if not condition:
        failures.append(message)
        print("FAIL:", message)


def expect_layout(name, fig):
    problems = LAYOUT.check_layout(fig)
    for p in problems:
        expect(False, f"{name}: {p}")
    if not problems:
        print(f"ok: {name}: no legend on data, every text inside the figure, no label on a line, no docs cited")
    plt.close(fig)


def self_test():
    """check_layout must see the faults it is there to catch."""
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
    ax.pcolormesh([0, 1, 2], [0, 1, 2], [[0, 1], [1, 0]])
    ax.plot([0, 2], [0, 2], label="a line")
    ax.legend(loc="upper right")
    expect(any("covers QuadMesh" in p for p in LAYOUT.check_layout(fig)), "self-test: a legend on mesh cells is missed")
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
    ax.plot([0, 1], [0, 1], label="a line")
    ax.legend(loc="upper right")
    expect(any("covers Line2D" in p for p in LAYOUT.check_layout(fig)), "self-test: a legend on a line is missed")
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
    ax.plot([0.0, 0.5, 1.0], [0.0, 0.5, 1.0], "o", label="markers")
    ax.legend(loc="center")
    expect(any("covers Line2D 'markers'" in p for p in LAYOUT.check_layout(fig)),
           "self-test: a legend on markers is missed")
    ax.annotate("a note that runs past the edge", (0.5, 0.5), xytext=(0.9, 0.5), textcoords="axes fraction")
    expect(any("leaves its axes" in p for p in LAYOUT.check_layout(fig)),
           "self-test: an annotation past its axes is missed")
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
    ax.plot([0, 1], [0, 1], "o", label="markers")
    ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
    ax.text(1.2, 0.5, "label past the right edge", transform=ax.transAxes)
    problems = LAYOUT.check_layout(fig)
    expect(any("not inside the figure" in p for p in problems), "self-test: a label outside the figure is missed")
    expect(not any("covers" in p for p in problems), f"self-test: a legend beside the axes is flagged: {problems}")
    plt.close(fig)
    # Rule 7: a label on a line is found, one beside it is not; place_clear takes the clear place.
    fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
    ax.plot([0, 1], [0.5, 0.5], label="a boundary")
    ax.set_xlim(0, 1)
    ax.set_ylim(0, 1)
    ax.text(0.5, 0.5, "region label", transform=ax.transAxes, ha="center", va="center")
    expect(any("lies on the line 'a boundary'" in p for p in LAYOUT.check_layout(fig)),
           "self-test: a label on a line is missed")
    ax.texts[0].remove()
    ax.text(0.5, 0.8, "region label", transform=ax.transAxes, ha="center", va="center")
    problems = LAYOUT.check_layout(fig)
    expect(not any("lies on" in p for p in problems), f"self-test: a label beside a line is flagged: {problems}")
    ax.texts[0].remove()
    note = LAYOUT.place_clear(ax, "a note", [dict(xytext=(0.5, 0.5)), dict(xytext=(0.5, 0.2))], xy=(0.5, 0.5),
                              textcoords="axes fraction", ha="center", va="center")
    expect(tuple(note.xyann) == (0.5, 0.2), f"self-test: place_clear put its note on the line, at {note.xyann}")
    expect(len(ax.texts) == 1, f"self-test: place_clear left {len(ax.texts)} texts")
    plt.close(fig)
    # Rule 8: a legend citing a section of the documentation.
    for cited in ("lower bound (S2b, S2d)", "least C_w (S21)", "see docs/collisional.md", "table T11"):
        fig, ax = plt.subplots(figsize=(4, 3), layout="constrained")
        ax.plot([0, 1], [0, 1], label=cited)
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))
        expect(any("cites the documentation" in p for p in LAYOUT.check_layout(fig)),
               f"self-test: a legend '{cited}' citing the docs is missed")
        plt.close(fig)


def synthetic_map(tables, n=24):
    """The default map's 24 x 24 grid (V in 0.1..2, D in 0.1..1.9), each cell labelled by the
    analytic boundaries of boundaries.csv: the layout of the full-size Fig. 3 without its solves."""
    bounds = tables["boundaries"]

    def boundary(key, d):
        pts = [(float(b["step"]), float(b[key])) for b in bounds if b[key] != ""]
        steps = [p[0] for p in pts]
        if not pts or d < steps[0] or d > steps[-1]:
            return None
        return float(np.interp(d, steps, [p[1] for p in pts]))

    cells = []
    for i in range(n):
        for j in range(n):
            v, d = 0.1 + 1.9 * i / (n - 1), 0.1 + 1.8 * j / (n - 1)
            walk, impulsive = boundary("walk_to_pendular", d), boundary("pendular_to_impulsive", d)
            gait = ("walking" if walk is not None and v < walk else
                    "impulsive_running" if impulsive is None or v > impulsive else "pendular_running")
            cells.append({"speed": str(v), "step": str(d), "gait": gait})
    return cells


def check_time_axes(name, fig, gait, index=0):
    """The stance fills at least half the width of one time axis of gait `index`, and one of its
    time axes reaches the end of the step D/V, so that the flight shows."""
    period = gait["step"] / gait["speed"]
    stance = gait["grid_solutions"][-1]["stance_time"]
    time_axes = [ax for ax in fig.axes if ax.get_label().startswith(f"gait {index},") and "time" in ax.get_xlabel()]
    expect(time_axes, f"{name}: no axis labelled with time")
    reach = max(ax.get_xlim()[1] for ax in time_axes)
    expect(reach >= period * (1 - 1e-9),
           f"{name}: the time axes end at {reach:g}, before the step's end D/V = {period:g}")
    zoom = max(stance / (ax.get_xlim()[1] - ax.get_xlim()[0]) for ax in time_axes)
    expect(zoom >= 0.5, f"{name}: the stance {stance:g} fills at most {zoom:.3g} of a time axis' width")
    print(f"checked: {name}: time axes reach {reach:g} (D/V = {period:g}); the stance fills {zoom:.2f} of one")


HEADER_LETTER = re.compile(r"^([a-z])   ")


def column_headers(fig):
    """The headers (legend titles) over the top row's axes of a profiles figure, left to right."""
    top = [ax for ax in fig.axes if re.fullmatch(r"gait \d+, row 0, part \d+", ax.get_label())]
    top.sort(key=lambda ax: ax.get_position().x0)
    return [ax.get_legend().get_title().get_text() if ax.get_legend() else "" for ax in top]


def check_letters(name, fig, lettered):
    """With `lettered`, every column's header starts with its letter, a, b, c ... from the left;
    without, no header has a letter and no text names the paper's Fig. 2."""
    headers = column_headers(fig)
    letters = [m.group(1) if m else None for m in map(HEADER_LETTER.match, headers)]
    if lettered:
        expected = [chr(ord("a") + i) for i in range(len(headers))]
        expect(letters == expected, f"{name}: the columns are lettered {letters}, not {expected}: {headers}")
    else:
        expect(not any(letters), f"{name}: lettered columns {letters}: {headers}")
        texts = [t.get_text() for t in fig.findobj(matplotlib.text.Text) if "Fig. 2" in t.get_text()]
        expect(not texts, f"{name}: names the paper's Fig. 2: {texts}")
    print(f"checked: {name}: column headers lettered {letters}")


def check_force_axes(name, fig, gait, grids, index=0):
    """The force axes of gait `index`, against the shown `grids`' forces read from the file: where a
    spike exceeds 4 times the mid-stance force (the largest force in the middle half of a stance),
    the axis ends between 1.2 and 5 times the mid-stance force and a note on the axis states the
    peak force (within 0.5 %); else the axis reaches the peak."""
    mid = max([f for g in grids for t, f in zip(g["t"], g["F"])
               if 0.25 * g["stance_time"] <= t <= 0.75 * g["stance_time"]] or [0.0])
    peak = max(f for g in grids for f in g["F"])
    force_axes = [ax for ax in fig.axes if ax.get_label().startswith(f"gait {index}, row 0,")]
    expect(force_axes, f"{name}: no force axes")
    for ax in force_axes:
        bottom, top = ax.get_ylim()
        expect(bottom <= 0.0, f"{name}: the force axis starts at {bottom:g}, above zero")
        if mid > 0 and peak > 4 * mid:
            expect(1.2 * mid <= top <= 5 * mid,
                   f"{name}: force axis ends at {top:g}; the mid-stance force {mid:g} does not fill a fifth of it")
    if mid > 0 and peak > 4 * mid:
        numbers = [float(x) for ax in force_axes for t in ax.texts
                   for x in re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?![\w.])", t.get_text())]
        expect(any(abs(x - peak) <= 5e-3 * peak for x in numbers),
               f"{name}: no note on the force axes states the peak force {peak:.4g} (numbers {numbers})")
        print(f"checked: {name}: force axis cut at {force_axes[0].get_ylim()[1]:.3g} "
              f"(mid-stance {mid:.3g}); the peak {peak:.4g} is stated")
    else:
        expect(all(ax.get_ylim()[1] >= peak for ax in force_axes), f"{name}: the force axis cuts the peak {peak:g}")
        print(f"checked: {name}: force axis reaches the peak {peak:.4g} (mid-stance {mid:.3g})")


def check_power(name, fig, gait):
    """The plotted leg power of the finest grid, at its knots, against F (x xdot + y ydot)/L."""
    k = gait["knots"]
    finest = gait["grid_solutions"][-1]
    expected = [f * (x * xd + y * yd) / math.hypot(x, y)
                for f, x, y, xd, yd in zip(k["F"], k["x"], k["y"], k["xdot"], k["ydot"])]
    power_axes = [ax for ax in fig.axes if "power" in ax.get_ylabel()]
    expect(power_axes, f"{name}: no leg-power axis")
    scale = max(abs(p) for p in expected)
    for ax in power_axes:
        lines = [ln for ln in ax.get_lines() if len(ln.get_xdata()) == len(finest["t"]) + 2]
        expect(lines, f"{name}: no power line of the finest grid (N = {finest['knots']})")
        if lines:
            drawn = lines[-1].get_ydata()[:len(expected)]
            error = max(abs(a - b) for a, b in zip(drawn, expected))
            expect(error <= 1e-9 * scale, f"{name}: leg power differs from F L' by {error:.3g} (peak {scale:.3g})")
            expect(list(lines[-1].get_ydata()[-2:]) == [0.0, 0.0], f"{name}: leg power not zero in flight")
    print(f"checked: {name}: leg power F L' checked on {len(power_axes)} axes against the knot states")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scripts", required=True, help="the scripts/ directory")
    parser.add_argument("--map", required=True, help="output directory of 'gaitopt map'")
    parser.add_argument("--gait", action="append", required=True, help="gait file (repeat)")
    parser.add_argument("--slopes", required=True, help="output directory of 'gaitopt slopes' (two points)")
    parser.add_argument("--choose", required=True, help="output directory of 'gaitopt choose'")
    parser.add_argument("--tendon-map", required=True, help="output directory of 'gaitopt map --tendon-stiffness'")
    args = parser.parse_args()
    sys.path.insert(0, args.scripts)
    global LAYOUT
    import answer_error_figure
    import fig2_profiles
    import figure_layout as LAYOUT
    import fig5_slope
    import fig6_choose
    import fig7_tendon
    import figures

    self_test()
    rows, analytic, summary = fig5_slope.read_slopes(args.slopes)
    fig = fig5_slope.build_fig5(rows, analytic, summary)
    # Every optimised C_inf is drawn where slopes.csv puts it: two panels per row of the file.
    drawn = sorted((round(x, 12), round(y, 12)) for ax in fig.axes for line in ax.get_lines()
                   if line.get_marker() == "o" for x, y in zip(line.get_xdata(), line.get_ydata()))
    expected = sorted((round(float(r["slope"]), 12), round(float(r[key]), 12)) for r in rows
                      for key in ("answer", "answer_weighted") if r[key])
    expect(drawn == expected, f"Fig. 5: the optimised points drawn {drawn} are not slopes.csv's {expected}")
    expect_layout("Fig. 5 (two points)", fig)
    one = dict(summary, points=summary["points"][:1])
    expect_layout("Fig. 5 (one point)", fig5_slope.build_fig5(rows, analytic, one))
    rows, analytic, summary = fig6_choose.read_choose(args.choose)
    fig = fig6_choose.build_fig6(rows, analytic, summary)
    # Every optimised D* and objective is drawn where choose.csv puts it.
    drawn = sorted((round(x, 12), round(y, 12)) for ax in fig.axes for line in ax.get_lines()
                   if line.get_marker() == "o" for x, y in zip(line.get_xdata(), line.get_ydata()))
    expected = sorted((round(float(r["speed"]), 12), round(float(r[key]), 12)) for r in rows
                      for key in ("step", "answer_objective") if r[key])
    expect(drawn == expected, f"Fig. 6: the optimised points drawn {drawn} are not choose.csv's {expected}")
    expect_layout("Fig. 6", fig)
    # Fig. 7 from the rigid map and the tendon map at D = 1: each map's answers drawn where map.csv
    # puts them, and Fig. 3 and 4 of the tendon map, whose titles name it.
    maps = [fig7_tendon.read_map(d, 1.0) for d in (args.map, args.tendon_map)]
    fig = fig7_tendon.build_fig7(maps, 1.0)
    drawn = sorted((round(x, 12), round(y, 12)) for ax in fig.axes for line in ax.get_lines()
                   if line.get_marker() == "o" for x, y in zip(line.get_xdata(), line.get_ydata()))
    expected = sorted((round(float(r["speed"]), 12), round(float(r["answer"]), 12)) for _, rows in maps
                      for r in rows if r["status"] == "converged" and r["answer"])
    expect(drawn == expected, f"Fig. 7: the optimised points drawn {drawn} are not map.csv's {expected}")
    expect(maps[1][0] == 10 and maps[0][0] is None, f"Fig. 7: stiffnesses {maps[0][0]}, {maps[1][0]}")
    expect_layout("Fig. 7", fig)
    tendon = figures.read_map(args.tendon_map)
    k = figures.map_tendon(args.tendon_map)
    fig = figures.build_fig3(tendon["map"], tendon["boundaries"], 0.0, k)
    expect("series tendon k = 10" in fig.axes[0].get_title(), "Fig. 3 of a tendon map: its title names no tendon")
    expect_layout("Fig. 3 (tendon map)", fig)
    expect_layout("Fig. 4 (tendon map)", figures.build_fig4(tendon["fig4_curves"], tendon["fig4_points"], 0.0, k))
    tables = figures.read_map(args.map)
    expect_layout("Fig. 3 (tiny map)", figures.build_fig3(tables["map"], tables["boundaries"]))
    expect_layout("Fig. 3 (24 x 24 map)", figures.build_fig3(synthetic_map(tables), tables["boundaries"]))
    # A small map, V in {0.5, 1}: the human transition's label once ran off the figure's right edge.
    speeds = sorted({float(c["speed"]) for c in tables["map"]})
    small = [dict(c, speed=str(0.5 + 0.5 * (float(c["speed"]) - speeds[0]) / (speeds[-1] - speeds[0])))
             for c in tables["map"]]
    expect_layout("Fig. 3 (V in 0.5, 1)", figures.build_fig3(small, tables["boundaries"]))
    expect_layout("Fig. 4", figures.build_fig4(tables["fig4_curves"], tables["fig4_points"]))
    one_panel = [c for c in tables["fig4_curves"] if c["step"] == tables["fig4_curves"][0]["step"]]
    expect_layout("Fig. 4 (one panel)", figures.build_fig4(one_panel, tables["fig4_points"]))

    # The answer's error figure: each labelled-as-analytic cell with a stated error at (stated, real),
    # relative to C_opt, an exact answer at the floor; a cell of another label or no error left out.
    cells = [dict(status="converged", gait="walking", analytic_label="walking", analytic_cost="0.1",
                  answer="0.10001", answer_error="2e-6"),
             dict(status="converged", gait="impulsive_running", analytic_label="impulsive_running",
                  analytic_cost="0.05", answer="0.05", answer_error="5e-8"),
             dict(status="converged", gait="pendular_running", analytic_label="pendular_running",
                  analytic_cost="0.2", answer="0.2", answer_error=""),
             dict(status="converged", gait="walking", analytic_label="pendular_running", analytic_cost="0.2",
                  answer="0.21", answer_error="1e-3")]
    fig = answer_error_figure.build(cells)
    drawn = sorted((round(x, 15), round(y, 15)) for ax in fig.axes for line in ax.get_lines()
                   if line.get_marker() == "o" for x, y in zip(line.get_xdata(), line.get_ydata()))
    expected = sorted([(round(2e-6 / 0.1, 15), round(1e-5 / 0.1, 15)), (round(1e-6, 15), 1e-10)])
    expect(drawn == expected, f"answer error figure: drew {drawn}, expected {expected}")
    expect("covers the real one on 1 of 2 cells" in fig.axes[0].get_title(),
           f"answer error figure: title {fig.axes[0].get_title()!r}")
    expect_layout("answer error figure", fig)
    expect_layout("answer error figure (tiny map)", answer_error_figure.build(tables["map"]))

    gaits = []
    for path in args.gait:
        with open(path) as f:
            gaits.append(json.load(f))
    fig = fig2_profiles.build_profiles(gaits)
    for index, (path, gait) in enumerate(zip(args.gait, gaits)):
        check_time_axes(f"Fig. 2, {os.path.basename(path)}", fig, gait, index)
        check_force_axes(f"Fig. 2, {os.path.basename(path)}", fig, gait, fig2_profiles.shown_grids(gait, "ends"),
                         index)
    check_letters("Fig. 2", fig, lettered=True)
    expect_layout("Fig. 2", fig)
    # The command line's Fig. 2 letters its columns too, unless told not to; gaitopt plot's options
    # (--grids all --power) draw no letters.
    for option, lettered in (([], True), (["--letters", "no"], False), (["--grids", "all", "--power"], False)):
        with tempfile.TemporaryDirectory() as work:
            shown = []
            real = fig2_profiles.save
            fig2_profiles.save = lambda f, path, dpi: shown.append(f)
            try:
                fig2_profiles.main(option + [os.path.join(work, "fig2.png")] + args.gait)
            finally:
                fig2_profiles.save = real
            check_letters(f"fig2_profiles.py {' '.join(option) or '(default)'}", shown[0], lettered)
            plt.close(shown[0])
    for path, gait in zip(args.gait, gaits):
        name = f"plot {os.path.basename(path)}"
        fig = fig2_profiles.build_profiles([gait], grids="all", power=True, size=(10, 9))
        check_time_axes(name, fig, gait)
        check_power(name, fig, gait)
        check_letters(name, fig, lettered=False)
        check_force_axes(name, fig, gait, gait["grid_solutions"])
        expect_layout(name, fig)
        # gaitopt plot --width 640 --height 480 (the title once ran off both sides).
        expect_layout(name + " at 640 x 480", fig2_profiles.build_profiles([gait], grids="all", power=True,
                                                                            size=(6.4, 4.8)))
        # A file from before leg_speed was stored per grid: the finest grid's power still shows.
        old = copy.deepcopy(gait)
        for g in old["grid_solutions"]:
            g.pop("leg_speed", None)
        fig = fig2_profiles.build_profiles([old], grids="all", power=True, size=(10, 9))
        check_power(name + " (no leg_speed per grid)", fig, old)
        plt.close(fig)
    if failures:
        print(f"{len(failures)} failure(s)")
        sys.exit(1)


if __name__ == "__main__":
    main()
