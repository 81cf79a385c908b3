"""The leg-swing cost at a fixed step length (docs/swing-cost.md): the same for every gait of
(V, D), so a map with it has the labels, costs and answers of the paper's map, bit for bit, and a
`cost_swing` column equal to c (V/D)^k / V; a gait file records c, k, C_swing and the objective
C_w + C_swing, which the reader rechecks; `collisional` adds it to the optimum.

Usage: swing_cost_test.py GAITOPT WORKDIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys

C, K = 0.05, 3.0


def run(gaitopt, *args):
    return subprocess.run([gaitopt] + list(args), capture_output=True, text=True)


def run_map(gaitopt, out, extra):
    shutil.rmtree(out, ignore_errors=True)
    p = run(gaitopt, "map", "--speeds", "0.4,1.0,1.6", "--step-lengths", "0.5,1.2", "--knots", "8,16,32",
            "--refine", "0", "--starts", "2", "--curve-steps", "", "--no-figures", "--out", out, *extra)
    if p.returncode != 0:
        sys.exit(f"FAIL: map {extra}: exit {p.returncode}: {p.stderr[-2000:]}")
    with open(os.path.join(out, "map.csv")) as f:
        return list(csv.DictReader(f))


def main(gaitopt, work):
    failures = []
    plain = run_map(gaitopt, os.path.join(work, "plain"), [])
    swing = run_map(gaitopt, os.path.join(work, "swing"), ["--swing-cost", f"{C},{K}"])
    for a, b in zip(plain, swing):
        v, d = float(a["speed"]), float(a["step"])
        for key in a:
            if key not in ("seconds", "cost_swing") and a[key] != b[key]:
                failures.append(f"({v}, {d}): {key} {a[key]} without the swing cost, {b[key]} with it")
        expected = C * (v / d) ** K / v
        if float(a["cost_swing"]) != 0 or abs(float(b["cost_swing"]) / expected - 1) > 1e-9:  # 10 digits
            failures.append(f"({v}, {d}): cost_swing {a['cost_swing']}, {b['cost_swing']}; expected 0, {expected}")

    path = os.path.join(work, "gait.json")
    p = run(gaitopt, "optimize", "--speed", "0.7", "--step", "1.0", "--knots", "8,16", "--refine", "0",
            "--work-weights", "4,0.8333333333333334", "--swing-cost", f"{C},{K}", "-q", "-o", path)
    if p.returncode != 0:
        failures.append(f"optimize: exit {p.returncode}: {p.stderr[-1000:]}")
    else:
        with open(path) as f:
            gait = json.load(f)
        expected = C * 0.7 ** (K - 1)
        if gait["problem"]["swing_cost"] != [C, K] or abs(gait["cost_swing"] / expected - 1) > 1e-12:
            failures.append(f"gait file: swing {gait['problem']['swing_cost']}, C_swing {gait['cost_swing']}")
        if abs(gait["objective"] - gait["cost_weighted"] - gait["cost_swing"]) > 1e-15:
            failures.append(f"gait file: objective {gait['objective']} is not C_w + C_swing")
        gait["objective"] += 1e-3  # the reader recomputes it
        with open(path, "w") as f:
            json.dump(gait, f)
        p = run(gaitopt, "simulate", path)
        if p.returncode != 2 or "objective" not in p.stderr:
            failures.append(f"simulate of a file with a wrong objective: exit {p.returncode}, {p.stderr.strip()}")

    p = run(gaitopt, "collisional", "--speed", "0.7", "--step", "1.0", "--swing-cost", f"{C},{K}")
    report = json.loads(p.stdout)
    swing = report["swing_cost"]
    if abs(swing["optimal_cost_with_swing"] - report["optimal_cost"] - C * 0.7 ** (K - 1)) > 1e-15:
        failures.append(f"collisional: {swing}")
    # The free step at V = 1.5: impulsive running's D* = (8 k c V^(k+1))^(1/(k+1)), to the search's 1e-6.
    p = run(gaitopt, "collisional", "--speed", "1.5", "--free-step", "--swing-cost", f"{C},{K}")
    chosen = json.loads(p.stdout)["impulsive_running"]["step"] if p.returncode == 0 else None
    closed = (8 * K * C * 1.5 ** (K + 1)) ** (1 / (K + 1))
    if chosen is None or abs(chosen - closed) > 1e-6:
        failures.append(f"collisional --free-step: impulsive running's D* {chosen}, closed form {closed}")
    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print(f"swing cost: {len(plain)} map cells the same with c, k = {C}, {K}; gait file and collisional agree")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
