#!/usr/bin/python3
"""Fig. 6 of gaitopt (no counterpart in the paper): the gait a biped would choose at each speed.

Reads DIR/choose.csv, DIR/choose_analytic.csv and DIR/choose.json, written by `gaitopt choose`, and
writes DIR/fig6_choose.png. Top: the chosen step length D*(V), the optimiser's (markers coloured by
the gait found) over the analytic free step of each collisional gait (lines, the chosen one bold),
the power law fitted to the chosen walk, and the human preferred step length, which grows as V^0.42
(Grieve 1968), drawn through a typical adult's step (0.7 m at 1.25 m/s with a leg of 0.9 m).
Bottom: the objective C_w + C_swing the optimiser reached (its extrapolation) over the analytic.
Both panels mark the speeds where the chosen gait changes (optimised: the middle of the speeds
around it; analytic: bisected) and the speed V = sqrt(0.5) of the human walk-run transition
(Froude number 0.5). Units: m = g = l_max = 1. The layout rules are figure_layout.py's; build_fig6
returns the Figure so that a test can check them.
"""
import argparse
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from fig5_slope import number, read_csv  # noqa: E402
from figure_layout import COLOURS, NAMES, save  # noqa: E402

DPI = 100
# A typical adult: a step of 0.7 m at 1.25 m/s with a leg of 0.9 m, g = 9.81 m/s^2.
HUMAN_LEG = 0.9
HUMAN_SPEED = 1.25 / math.sqrt(9.81 * HUMAN_LEG)
HUMAN_STEP = 0.7 / HUMAN_LEG


def read_choose(directory):
    """The three files of a `gaitopt choose` directory."""
    rows = read_csv(os.path.join(directory, "choose.csv"))
    analytic = read_csv(os.path.join(directory, "choose_analytic.csv"))
    with open(os.path.join(directory, "choose.json")) as f:
        summary = json.load(f)
    return rows, analytic, summary


def _analytic_curves(ax, analytic, key):
    styles = {"walking": "--", "pendular_running": "-.", "impulsive_running": ":"}
    for gait, style in styles.items():
        points = [(float(r["speed"]), float(r[key]), r["optimal"] == "true") for r in analytic if r["gait"] == gait]
        if not points:
            continue
        ax.plot([p[0] for p in points], [p[1] for p in points], style, color=COLOURS[gait], lw=1.0,
                label=f"analytic {NAMES[gait]}")
        # The chosen one bold, in runs of neighbouring speeds where it is the analytic choice.
        run = []
        for p in points + [(None, None, False)]:
            if p[2]:
                run.append(p)
                continue
            if len(run) > 1:
                ax.plot([q[0] for q in run], [q[1] for q in run], "-", color=COLOURS[gait], lw=2.6, alpha=0.5)
            run = []


def _optimised(ax, rows, key):
    seen = set()
    for r in rows:
        value = number(r[key])
        if value is None:
            continue
        gait = r["gait"] or "other"
        ax.plot(float(r["speed"]), value, "o", ms=5, mfc=COLOURS[gait], mec="black", mew=0.5,
                label=f"optimised: {NAMES[gait]}" if gait not in seen else None)
        seen.add(gait)
    failed = [float(r["speed"]) for r in rows if r["status"] != "converged"]
    if failed:
        ax.plot(failed, [0.0] * len(failed), "x", color="black", label="not converged")


def _transitions(ax, summary):
    for k, t in enumerate(summary["transitions"]["optimised"]):
        ax.axvline(t["speed"], color="black", lw=0.8, label="optimised gait change" if k == 0 else None)
    for k, t in enumerate(summary["transitions"]["analytic"]):
        ax.axvline(t["speed"], color="black", lw=0.8, ls=(0, (2, 2)), label="analytic gait change" if k == 0 else None)
    ax.axvline(summary["human_transition_speed"], color="#2a9d4b", lw=1.0, ls="--",
               label="human walk-run change (Froude number 0.5)")


def build_fig6(rows, analytic, summary):
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(9.5, 8.0), layout="constrained", sharex=True)
    _analytic_curves(top, analytic, "step")
    _optimised(top, rows, "step")
    speeds = [float(r["speed"]) for r in rows]
    lo, hi = min(speeds), max(speeds)
    walk = summary["walking_exponent"]
    if walk["optimised"]:
        a, beta = walk["optimised"]["coefficient"], walk["optimised"]["exponent"]
        v0, v1 = walk["speeds"]
        vs = [v0 + (v1 - v0) * i / 40 for i in range(41)]
        top.plot(vs, [a * v ** beta for v in vs], "-", color="black", lw=0.8,
                 label=f"fit to the chosen walk: D* ~ V^{beta:.2f}")
    human = [lo + (hi - lo) * i / 60 for i in range(61)]
    top.plot(human, [HUMAN_STEP * (v / HUMAN_SPEED) ** walk["human"] for v in human], "-", color="#2a9d4b",
             lw=1.2, alpha=0.8, label=f"human preferred step ~ V^{walk['human']:.2f} (Grieve 1968)")
    _transitions(top, summary)
    top.set_ylabel("chosen step length D* [l_max]")
    c, k = summary["swing_cost"]
    top.set_title(f"a  the step length a biped would choose (swing cost c = {c:g}, k = {k:g})", fontsize=10)
    _analytic_curves(bottom, analytic, "objective")
    _optimised(bottom, rows, "answer_objective")
    _transitions(bottom, summary)
    # The analytic impulsive run's cost grows without bound at slow speeds: the axis keeps to the chosen gaits'.
    reached = [number(r["answer_objective"]) for r in rows if number(r["answer_objective"]) is not None]
    chosen = [float(r["objective"]) for r in analytic if r["optimal"] == "true"]
    if reached or chosen:
        bottom.set_ylim(0, 1.5 * max(reached + chosen))
    bottom.set_xlabel("speed V [sqrt(g l_max)]")
    bottom.set_ylabel("objective C_w + C_swing [m g]")
    bottom.set_title("b  its cost per distance, the leg's work and the leg swing", fontsize=10)
    for ax in (top, bottom):
        ax.grid(True, lw=0.3, alpha=0.5)
        ax.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0), fontsize=8)
    fig.suptitle("The chosen gait against speed (gaitopt choose; units m = g = l_max = 1)")
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description="Draw fig6_choose.png from a `gaitopt choose` directory.")
    parser.add_argument("directory", help="output directory of gaitopt choose")
    args = parser.parse_args(argv)
    rows, analytic, summary = read_choose(args.directory)
    save(build_fig6(rows, analytic, summary), os.path.join(args.directory, "fig6_choose.png"), DPI)
    return 0


if __name__ == "__main__":
    sys.exit(main())
