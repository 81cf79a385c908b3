#!/usr/bin/python3
"""The answer's real error against its estimated error over a `gaitopt map` (docs/optimizing.md,
"The answer and its error").

Reads DIR/map.csv and draws, for every converged cell whose gait is the analytic optimum's, the
answer's error |answer - C_opt| against the error it states (answer_error), both relative to C_opt,
on logarithmic axes. A cell below the diagonal is one whose stated error covers its real one.
Impulsive running is drawn too: its excess is the stance bound's (docs/collisional.md). Writes
DIR/fig_answer_error.png, or --out. Units: m = g = l_max = 1.
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from figure_layout import COLOURS, NAMES, save  # noqa: E402

DPI = 150
FLOOR = 1e-10  # errors below this are drawn at it: the solvers' tolerance, not a measurement


def points(rows):
    """(gait, real error, stated error), relative, of the cells labelled as the analytic optimum."""
    out = []
    for r in rows:
        if r["status"] != "converged" or r["gait"] != r["analytic_label"] or r["answer_error"] == "":
            continue
        truth = float(r["analytic_cost"])
        real = abs(float(r["answer"]) - truth) / truth
        out.append((r["gait"], max(real, FLOOR), max(float(r["answer_error"]) / truth, FLOOR)))
    return out


def build(rows):
    """The figure; its title counts the cells whose stated error covers the real one."""
    data = points(rows)
    fig, ax = plt.subplots(figsize=(6.4, 5.4), layout="constrained")
    for gait in ("walking", "pendular_running", "impulsive_running"):
        mine = [p for p in data if p[0] == gait]
        if mine:
            ax.loglog([p[2] for p in mine], [p[1] for p in mine], "o", ms=4, mfc=COLOURS[gait], mec="black",
                      mew=0.4, label=f"{NAMES[gait]} ({len(mine)} cells)")
    ax.plot([FLOOR, 1], [FLOOR, 1], color="black", lw=1, label="real error = stated error")
    ax.axhline(1e-4, color="grey", lw=0.8, ls="--", label="1e-4")
    low = min([p[1] for p in data] + [p[2] for p in data] + [1e-9])
    ax.set_xlim(low / 2, 1e-2)
    ax.set_ylim(low / 2, 1e-2)
    ax.set_xlabel("stated error (answer_error / C_opt)")
    ax.set_ylabel("real error |answer - C_opt| / C_opt")
    covered = sum(p[1] <= p[2] for p in data)
    ax.set_title(f"The answer's error over the map: stated error covers the real one on {covered} of "
                 f"{len(data)} cells", fontsize=9)
    ax.legend(fontsize=8, loc="upper left")
    return fig


def main(argv=None):
    parser = argparse.ArgumentParser(description="Draw the answer's real error against its stated error "
                                     "from the map.csv that 'gaitopt map --out DIR' writes.")
    parser.add_argument("directory", metavar="DIR", help="output directory of 'gaitopt map'")
    parser.add_argument("--out", metavar="PNG", help="the figure (default: DIR/fig_answer_error.png)")
    args = parser.parse_args(argv)
    try:
        with open(os.path.join(args.directory, "map.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        fig = build(rows)
    except OSError as e:
        parser.exit(2, f"answer_error_figure.py: error: {e.filename}: {e.strerror}\n")
    except (KeyError, ValueError) as e:
        parser.exit(2, f"answer_error_figure.py: error: {args.directory}: not the map.csv of 'gaitopt map' "
                    f"({e!r})\n")
    save(fig, args.out or os.path.join(args.directory, "fig_answer_error.png"), DPI)


if __name__ == "__main__":
    main()
