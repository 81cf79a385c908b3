#!/usr/bin/python3
"""Fig. 7 of gaitopt (no counterpart in the paper): the muscle's cost against speed at one step
length for several series-tendon stiffnesses (docs/tendon.md).

Reads the map.csv and summary.json of `gaitopt map` directories, one per stiffness (a map without
--tendon-stiffness is the rigid leg, k = inf), takes their cells at step length D (default 1.0),
and draws each map's answer (C_inf where it extrapolated, else C) against V with markers coloured
by the gait found, joined per k; the rigid leg's optimal collisional gait (the analytic column of
map.csv) as a line. Units: m = g = l_max = 1. The layout rules are figure_layout.py's; build_fig7
returns the Figure so that a test can check them.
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

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_layout import COLOURS, NAMES, save  # noqa: E402

DPI = 100
STYLES = ["-", "--", "-.", ":"]


def number(text):
    try:
        value = float(text)
    except (TypeError, ValueError):
        return None
    return value if math.isfinite(value) else None


def read_map(directory, step):
    """(k or None, rows at D = step sorted by V) of one map directory."""
    with open(os.path.join(directory, "summary.json"), encoding="utf-8") as f:
        k = json.load(f).get("provenance", {}).get("options", {}).get("tendon_stiffness")
    with open(os.path.join(directory, "map.csv"), newline="") as f:
        rows = [r for r in csv.DictReader(f) if abs(float(r["step"]) - step) < 1e-9]
    if not rows:
        raise ValueError(f"{directory}: no cell at D = {step:g} in map.csv")
    return (None if k is None else float(k)), sorted(rows, key=lambda r: float(r["speed"]))


def answer(row):
    """The cell's answer (docs/optimizing.md, "The answer and its error"), None where it did not converge."""
    return number(row.get("answer")) if row["status"] == "converged" else None


def build_fig7(maps, step):
    """maps: [(k or None, rows)], the rigid leg's (None) drawn as k = inf. Returns the Figure."""
    fig, ax = plt.subplots(figsize=(8.4, 4.6), layout="constrained")
    ordered = sorted(maps, key=lambda m: math.inf if m[0] is None else m[0])
    for i, (k, rows) in enumerate(ordered):
        v = [float(r["speed"]) for r in rows]
        c = [answer(r) for r in rows]
        name = "rigid leg (k = ∞)" if k is None else f"k = {k:g}"
        ax.plot(v, c, color="black", lw=1.0, ls=STYLES[i % len(STYLES)], label=name)
        for r, x, y in zip(rows, v, c):
            if y is not None:
                ax.plot(x, y, "o", ms=5, mfc=COLOURS.get(r["gait"], "#b0b0b0"), mec="black", mew=0.6,
                        label="optimised: " + NAMES.get(r["gait"], r["gait"]))
    rigid_rows = ordered[-1][1]
    ax.plot([float(r["speed"]) for r in rigid_rows], [number(r["analytic_cost"]) for r in rigid_rows],
            color="#6a3d9a", lw=1.2, alpha=0.7, label="rigid leg: optimal collisional gait (analytic)")
    handles = {}
    for h, label in zip(*ax.get_legend_handles_labels()):
        handles.setdefault(label, h)
    ax.legend(handles.values(), handles.keys(), fontsize=8, loc="upper left", bbox_to_anchor=(1.02, 1.0),
              borderaxespad=0.0)
    ax.axhline(0, color="grey", lw=0.6)
    ax.set_xlabel(r"dimensionless speed $V = v/\sqrt{g\,l_{max}}$")
    ax.set_ylabel(r"muscle's cost of transport $C = W_m^+/(mgd)$")
    ax.set_title(f"Fig. 7: the muscle's cost against V at D = {step:g}, series tendon of stiffness k", fontsize=9)
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description="Draw Fig. 7, the muscle's cost against V at one D for "
                                     "several tendon stiffnesses, from `gaitopt map` directories.")
    parser.add_argument("maps", nargs="+", metavar="MAPDIR", help="output directories of gaitopt map")
    parser.add_argument("--step", type=float, default=1.0, help="the step length D of the curves (default 1.0)")
    parser.add_argument("-o", "--output", required=True, help="the PNG to write")
    args = parser.parse_args(argv)
    try:
        maps = [read_map(d, args.step) for d in args.maps]
    except (OSError, ValueError, KeyError) as e:
        parser.exit(2, f"fig7_tendon.py: error: {e}\n")
    save(build_fig7(maps, args.step), args.output, DPI)
    return 0


if __name__ == "__main__":
    sys.exit(main())
