#!/usr/bin/python3
"""The paper's Fig. 2 b-d: leg force and leg length against time over one step, at two grid sizes.

Usage: fig2_profiles.py OUT.png WALK.json IMPULSIVE.json PENDULAR.json   (gait files of gaitopt;
each holds `grid_solutions`, the best solve of every grid N). Units: m = g = l_max = 1.
"""
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

TITLES = {"walking": "b  inverted-pendulum walk", "impulsive_running": "c  impulsive run",
          "pendular_running": "d  pendular run"}


def main():
    if len(sys.argv) != 5:
        sys.exit("usage: fig2_profiles.py OUT.png WALK.json IMPULSIVE.json PENDULAR.json")
    out = sys.argv[1]
    fig, axes = plt.subplots(2, 3, figsize=(13, 6), sharex="col")
    for col, path in enumerate(sys.argv[2:]):
        with open(path) as f:
            gait = json.load(f)
        grids = gait["grid_solutions"]
        shown = [grids[0], grids[-1]] if len(grids) > 1 else grids
        period = gait["step"] / gait["speed"]
        for g, style in zip(shown, ["--", "-"]):
            t = g["t"]
            # The force is zero in flight: close the profile over the whole step.
            axes[0, col].plot(t + [g["stance_time"], period], g["F"] + [0.0, 0.0], style, lw=1.4,
                              label=f"N = {g['knots']}, C = {g['cost']:.4f}")
            axes[1, col].plot(t, g["leg_length"], style, lw=1.4, label=f"N = {g['knots']}")
        label = gait["gait"]
        axes[0, col].set_title(f"{TITLES.get(label, label)} (V = {gait['speed']:g}, D = {gait['step']:g})", fontsize=10)
        axes[0, col].legend(fontsize=8)
        axes[1, col].set_xlabel(r"dimensionless time $\tau$ (stance from 0, then flight)")
        axes[1, col].set_xlim(0, period)
        axes[1, col].ticklabel_format(useOffset=False)
        if label == "impulsive_running":
            # The stance is epsilon = 1e-3 of a step of D/V: show the stance and a little flight.
            stance = shown[-1]["stance_time"]
            axes[1, col].set_xlim(0, 2 * stance)
            axes[1, col].xaxis.set_major_locator(MaxNLocator(4))
            axes[0, col].text(1.05 * stance, 0.5 * max(shown[-1]["F"]),
                              f"stance {stance:g} of a step of {period:.3g}:\nan impulse, then flight", fontsize=8)
    axes[0, 0].set_ylabel(r"leg force $F/mg$")
    axes[1, 0].set_ylabel(r"leg length $L = l/l_{max}$ (stance)")
    fig.suptitle("Fig. 2: optimal force and leg-length profiles at two grid sizes (the forces sharpen towards impulses as N grows)",
                 fontsize=10)
    fig.tight_layout()
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=130)
    os.replace(tmp, out)


if __name__ == "__main__":
    main()
