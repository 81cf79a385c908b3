#!/usr/bin/python3
"""Fig. 5 of gaitopt (no counterpart in the paper): the least-work gait's costs against the slope G.

Reads DIR/slopes.csv, DIR/slopes_analytic.csv and DIR/slopes.json, written by `gaitopt slopes`, and
writes DIR/fig5_slope.png: one column per (V, D); on top C = W+/D, below the weighted cost
C_w = (B1 W+ + B2 |W-|)/D. Each panel draws the optimiser's C_inf (markers, coloured by the gait
found), the analytic walking, impulsive-running and pendular-running costs on the slope and their
least, the lower bound of the identity W+ + W- = D sin G (docs/collisional.md, S2b and S2d), the
walk's passive slope G_p and, on the weighted panel, the least analytic C_w (S21) and the grade at
which Minetti et al. (J. Appl. Physiol. 2002) measured the least metabolic cost: -10 % for walking,
-20 % for running (chosen by the gait that is optimal at (V, D) on level ground).
Units: m = g = l_max = 1. The layout rules are figure_layout.py's; build_fig5 returns the Figure
so that a test can check them.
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
# The grades of the least metabolic cost per distance that Minetti et al. (J. Appl. Physiol. 2002,
# 93:1039) measured, of walking and of running.
MINETTI_WALKING_GRADE = -0.10
MINETTI_RUNNING_GRADE = -0.20


def number(text):
    return float(text) if text not in ("", None) else None


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def read_slopes(directory):
    """The three files of a `gaitopt slopes` directory."""
    rows = read_csv(os.path.join(directory, "slopes.csv"))
    analytic = read_csv(os.path.join(directory, "slopes_analytic.csv"))
    with open(os.path.join(directory, "slopes.json")) as f:
        summary = json.load(f)
    return rows, analytic, summary


def _same_point(row, point):
    return math.isclose(float(row["speed"]), point["speed"]) and math.isclose(float(row["step"]), point["step"])


def _curve(rows, key):
    """(G, value) of the analytic rows where `key` has a value, split where it has none."""
    segments, current = [], ([], [])
    for r in rows:
        v = number(r[key])
        if v is None:
            if current[0]:
                segments.append(current)
            current = ([], [])
            continue
        current[0].append(float(r["slope"]))
        current[1].append(v)
    if current[0]:
        segments.append(current)
    return segments


def _panel(ax, rows, analytic, point, weighted, weights):
    suffix = "_weighted" if weighted else ""
    styles = [("walking_cost", "walking", "--"), ("impulsive_running_cost", "impulsive_running", ":"),
              ("pendular_running_cost", "pendular_running", "-.")]
    for key, gait, style in styles:
        for k, (g, c) in enumerate(_curve(analytic, key + suffix)):
            ax.plot(g, c, style, color=COLOURS[gait], lw=1.2,
                    label=f"analytic {NAMES[gait]}" if k == 0 else None)
    g = [float(r["slope"]) for r in analytic]
    ax.plot(g, [float(r["analytic_cost" + suffix]) for r in analytic], "-", color="black", lw=0.8,
            label="least analytic cost")
    ax.plot(g, [float(r["lower_bound" + suffix]) for r in analytic], "-", color="#999999", lw=3, alpha=0.4,
            label="lower bound from W⁺ + W⁻ = D sin G")
    seen = set()
    for r in rows:
        value = number(r["answer_weighted" if weighted else "answer"])
        if value is None:
            continue
        gait = r["gait"] or "other"
        ax.plot(float(r["slope"]), value, "o", ms=5, mfc=COLOURS[gait], mec="black", mew=0.5,
                label=f"optimised C∞: {NAMES[gait]}" if gait not in seen else None)
        seen.add(gait)
    failed = [float(r["slope"]) for r in rows if r["status"] != "converged"]
    if failed:
        ax.plot(failed, [0.0] * len(failed), "x", color="black", label="not converged")
    if point.get("passive_slope") is not None:
        ax.axvline(point["passive_slope"], color=COLOURS["walking"], lw=0.8, ls=(0, (1, 2)),
                   label="walk's passive slope G_p")
    if weighted:
        least = point["analytic_least_weighted"]
        ax.plot(least["slope"], least["cost_weighted"], "*", ms=11, mfc="gold", mec="black", mew=0.6,
                label="least analytic C_w over the slopes")
        walking = point["level_optimal_gait"] == "walking"
        grade = MINETTI_WALKING_GRADE if walking else MINETTI_RUNNING_GRADE
        ax.axvline(math.atan(grade), color="#2a9d4b", lw=0.8, ls="--",
                   label=f"least human cost of {'walking' if walking else 'running'}, {100 * grade:.0f} % "
                         "(Minetti 2002)")
    ax.set_xlabel("slope G [rad] (grade = tan G)")
    b1, b2 = weights
    ax.set_ylabel(f"C_w = ({b1:g} W⁺ + {b2:.4g} |W⁻|)/D [m g]" if weighted else "C = W⁺/D [m g]")
    ax.grid(True, lw=0.3, alpha=0.5)


def build_fig5(rows, analytic, summary):
    points = summary["points"]
    weights = summary["work_weights"]
    fig, axes = plt.subplots(2, len(points), figsize=(5.2 * len(points) + 3.2, 8.0), layout="constrained",
                             squeeze=False)
    for j, point in enumerate(points):
        prow = [r for r in rows if _same_point(r, point)]
        arow = [r for r in analytic if _same_point(r, point)]
        for i, weighted in enumerate((False, True)):
            ax = axes[i][j]
            _panel(ax, prow, arow, point, weighted, weights)
            what = "weighted cost" if weighted else "positive work per distance"
            ax.set_title(f"{'ab'[i]}{j + 1}  V = {point['speed']:g}, D = {point['step']:g}: {what}", fontsize=10)
    # One legend per row, beside the last column (rule 2: never on the data).
    for i in range(2):
        handles, labels = {}, []
        for ax in axes[i]:
            for h, label in zip(*ax.get_legend_handles_labels()):
                if label not in handles:
                    handles[label] = h
                    labels.append(label)
        axes[i][-1].legend([handles[label] for label in labels], labels, loc="upper left",
                           bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.suptitle("Least-work gaits against slope (gaitopt slopes; units m = g = l_max = 1)")
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description="Draw fig5_slope.png from a `gaitopt slopes` directory.")
    parser.add_argument("directory", help="output directory of gaitopt slopes")
    args = parser.parse_args(argv)
    rows, analytic, summary = read_slopes(args.directory)
    save(build_fig5(rows, analytic, summary), os.path.join(args.directory, "fig5_slope.png"), DPI)
    return 0


if __name__ == "__main__":
    sys.exit(main())
