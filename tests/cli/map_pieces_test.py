"""A default `gaitopt map` is right cell by cell, not by its chains (docs/gait-map.md, "How the sweep
runs"): cut into pieces of 2 speeds, so that every other cell is solved with no neighbour to
start from, it gives the labels of whole chains, and each walking and pendular cell's answer within
1e-4 (relative) of the analytic optimum and within its own estimated error of it. The speeds are
far apart, so that a neighbour is a poor guess, and cross the places where a cell's own starts are
tried hardest: the slow corner and long steps near the pendular/impulsive boundary.

Usage: map_pieces_test.py GAITOPT WORKDIR
"""
import csv
import os
import shutil
import subprocess
import sys

SPEEDS = "0.12,0.5,0.95,1.02,1.1,1.6"
STEPS = "0.8,1.5"


def run_map(gaitopt, out, extra):
    shutil.rmtree(out, ignore_errors=True)  # a map left there would be resumed, not solved
    subprocess.run([gaitopt, "map", "--speeds", SPEEDS, "--step-lengths", STEPS, "--curve-steps", "",
                    "--no-figures", "--out", out] + extra, check=True, capture_output=True, text=True)
    with open(os.path.join(out, "map.csv")) as f:
        return {(row["step"], row["speed"]): row for row in csv.DictReader(f)}


def main(gaitopt, work):
    whole = run_map(gaitopt, os.path.join(work, "whole"), [])
    pieces = run_map(gaitopt, os.path.join(work, "pieces"), ["--piece-length", "2"])
    failures = []
    for key, a in whole.items():
        b = pieces[key]
        line = (f"D = {key[0]}, V = {key[1]}: whole {a['gait']} {a['answer']}, pieces {b['gait']} "
                f"{b['answer']} ± {b['answer_error']}, analytic {b['analytic_label']} {b['analytic_cost']}")
        print(line)
        if a["status"] != "converged" or b["status"] != "converged":
            failures.append(line + ": not converged")
            continue
        if a["gait"] != b["gait"]:
            failures.append(line + ": the labels differ")
        if b["gait"] != b["analytic_label"]:
            failures.append(line + ": not the analytic optimum's gait")
        if b["analytic_label"] not in ("walking", "pendular_running"):
            continue
        truth = float(b["analytic_cost"])
        for name, row in (("whole", a), ("pieces", b)):
            answer, bar = float(row["answer"]), float(row["answer_error"] or "nan")
            if abs(answer / truth - 1) > 1e-4:
                failures.append(f"{line}: {name}' answer is more than 1e-4 from the analytic optimum")
            if not abs(answer - truth) <= bar + 1e-9 * truth:
                failures.append(f"{line}: {name}' error is outside its estimated error")
    for f in failures:
        print("FAIL", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
