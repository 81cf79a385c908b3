#!/usr/bin/python3
"""The paper's Fig. 3 (gait map) and Fig. 4 (cost against speed) from the CSV files of `gaitopt map`.

Usage: figures.py DIR   reads DIR/{map,boundaries,fig4_curves,fig4_points}.csv and writes
DIR/fig3_map.png and DIR/fig4_costs.png. Units: m = g = l_max = 1.
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.colors import ListedColormap  # noqa: E402
from matplotlib.patches import Ellipse, Patch  # noqa: E402

GAITS = ["walking", "pendular_running", "impulsive_running", "other", ""]
NAMES = {"walking": "inverted-pendulum walking", "pendular_running": "pendular running",
         "impulsive_running": "impulsive running", "other": "other", "": "not converged"}
COLOURS = {"walking": "#4a7fc1", "pendular_running": "#9b6fc4", "impulsive_running": "#d9534f",
           "other": "#b0b0b0", "": "#ffffff"}


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def number(text):
    return float(text) if text != "" else None


def save(fig, path):
    tmp = path + ".tmp.png"
    fig.savefig(tmp, dpi=150, bbox_inches="tight")
    os.replace(tmp, path)
    plt.close(fig)


def fig3(out):
    cells = read(os.path.join(out, "map.csv"))
    speeds = sorted({float(c["speed"]) for c in cells})
    steps = sorted({float(c["step"]) for c in cells})
    index = {(float(c["speed"]), float(c["step"])): GAITS.index(c["gait"]) for c in cells}
    grid = [[index[(v, d)] for v in speeds] for d in steps]

    def edges(values):
        if len(values) == 1:
            return [values[0] - 0.05, values[0] + 0.05]
        mids = [(a + b) / 2 for a, b in zip(values, values[1:])]
        return [2 * values[0] - mids[0]] + mids + [2 * values[-1] - mids[-1]]

    fig, ax = plt.subplots(figsize=(7, 5.5))
    ax.pcolormesh(edges(speeds), edges(steps), grid, cmap=ListedColormap([COLOURS[g] for g in GAITS]),
                  vmin=-0.5, vmax=len(GAITS) - 0.5, shading="flat", alpha=0.85)
    bounds = read(os.path.join(out, "boundaries.csv"))
    for key, style, label in [("walk_to_pendular", "k-", "walking / pendular running (analytic)"),
                              ("pendular_to_impulsive", "k-.", "pendular / impulsive running (analytic)"),
                              ("walk_feasibility", "k--", "compression-only walking feasible below")]:
        pts = [(number(b[key]), float(b["step"])) for b in bounds if b[key] != ""]
        if pts:
            ax.plot([p[0] for p in pts], [p[1] for p in pts], style, lw=1.6, label=label)
    ax.add_patch(Ellipse((0.65, 0.95), 0.12, 0.16, fill=False, ec="black", lw=1.4))
    ax.annotate("human walk-run\ntransition", (0.65, 0.95), xytext=(1.2, 0.55), fontsize=9,
                arrowprops=dict(arrowstyle="->", lw=0.8))
    present = sorted({g for row in grid for g in row})
    handles = [Patch(color=COLOURS[GAITS[g]], label=NAMES[GAITS[g]] + " (optimised)") for g in present]
    ax.legend(handles=handles + ax.get_legend_handles_labels()[0], fontsize=8, loc="upper right")
    ax.set_xlim(edges(speeds)[0], edges(speeds)[-1])
    ax.set_ylim(edges(steps)[0], edges(steps)[-1])
    ax.set_xlabel(r"dimensionless speed $V = v/\sqrt{g\,l_{max}}$")
    ax.set_ylabel(r"dimensionless step length $D = d/l_{max}$")
    ax.set_title("Fig. 3: optimal gaits (colours: direct optimisation; lines: collisional analysis)", fontsize=9)
    save(fig, os.path.join(out, "fig3_map.png"))


def fig4(out):
    curves = read(os.path.join(out, "fig4_curves.csv"))
    points = read(os.path.join(out, "fig4_points.csv"))
    steps = sorted({float(c["step"]) for c in curves})
    if not steps:
        return
    fig, axes = plt.subplots(1, len(steps), figsize=(5.5 * len(steps), 4.5), squeeze=False)
    for ax, d in zip(axes[0], steps):
        rows = [c for c in curves if float(c["step"]) == d]
        v = [float(c["speed"]) for c in rows]
        walk = [float(c["walking"]) if c["walking_feasible"] == "true" else None for c in rows]
        walk_pulling = [float(c["walking"]) if c["walking_feasible"] != "true" else None for c in rows]
        ax.plot(v, walk, color=COLOURS["walking"], lw=2, label="inverted-pendulum walking")
        ax.plot(v, walk_pulling, color=COLOURS["walking"], lw=1, ls=":", label="walking, leg would pull")
        ax.plot(v, [float(c["impulsive_running"]) for c in rows], color=COLOURS["impulsive_running"], lw=2,
                label="impulsive running")
        ax.plot(v, [float(c["flat_walking"]) for c in rows], color="#3c9a4a", lw=2, label="flat (level) walking")
        ax.plot(v, [float(c["pendular_running"]) for c in rows], color="#6a3d9a", lw=1.2, ls="--",
                label="optimal collisional gait")
        for g in ["walking", "pendular_running", "impulsive_running", "other"]:
            pts = [p for p in points if float(p["step"]) == d and p["gait"] == g]
            cost = [number(p["cost_extrapolated_quadratic"]) or number(p["cost_extrapolated"]) or number(p["cost"])
                    for p in pts]
            if pts:
                ax.plot([float(p["speed"]) for p in pts], cost, "o", ms=5, mfc=COLOURS[g], mec="black", mew=0.6,
                        label="optimised: " + NAMES[g])
        top = max(float(c["pendular_running"]) for c in rows)
        ax.set_ylim(0, 1.6 * top)
        ax.set_xlim(min(v), max(v))
        ax.set_xlabel(r"dimensionless speed $V$")
        ax.set_ylabel(r"cost of transport $C = W/(mgd)$")
        ax.set_title(f"D = {d:g}", fontsize=10)
        ax.legend(fontsize=7, loc="upper left")
    fig.suptitle("Fig. 4: cost against speed (lines: analytic; markers: direct optimisation, extrapolated)",
                 fontsize=9)
    save(fig, os.path.join(out, "fig4_costs.png"))


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: figures.py DIR")
    fig3(sys.argv[1])
    fig4(sys.argv[1])


if __name__ == "__main__":
    main()
