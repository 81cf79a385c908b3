"""gaitopt choose (docs/swing-cost.md, "The chosen gait"): at a walking, pendular and impulsive speed
the chosen D* and objective agree with the analytic free step (D* to 1e-2, the objective to 1e-3
relative) and so does the gait; each gait change lies between the speeds around it, with the
analytic change between them too, and collisional --free-step changing its gait there; the walking exponent fitted to the optimised D* agrees with the
analytic one to 0.02; every row's gait file is written and reads back with its D; the figure is
drawn.

Usage: choose_test.py GAITOPT WORKDIR
"""
import csv
import json
import os
import shutil
import subprocess
import sys


def main(gaitopt, work):
    out = os.path.join(work, "choose")
    shutil.rmtree(out, ignore_errors=True)
    p = subprocess.run([gaitopt, "choose", "--speeds", "0.3,0.45,0.6,0.9,1.5", "--swing-cost", "0.01",
                        "--out", out], capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: choose: exit {p.returncode}: {p.stderr[-2000:]}")
    failures = []
    with open(os.path.join(out, "choose.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "choose.json")) as f:
        summary = json.load(f)
    expected = ["walking", "walking", "walking", "pendular_running", "impulsive_running"]
    for row, gait in zip(rows, expected):
        v = row["speed"]
        if row["status"] != "converged" or row["gait"] != gait or row["analytic_gait"] != gait:
            failures.append(f"V = {v}: {row['status']} {row['gait']} (analytic {row['analytic_gait']}), expected {gait}")
            continue
        if abs(float(row["step_error"])) > 1e-2:
            failures.append(f"V = {v}: D* {row['step']} against the analytic {row['analytic_step']} (1e-2)")
        if abs(float(row["objective_relative_error"])) > 1e-3:
            failures.append(f"V = {v}: objective {row['answer_objective']} against {row['analytic_objective']} (1e-3)")
        p = subprocess.run([gaitopt, "simulate", os.path.join(out, row["gait_file"])], capture_output=True, text=True)
        if p.returncode != 0:
            failures.append(f"V = {v}: simulate {row['gait_file']}: exit {p.returncode}: {p.stderr[-300:]}")
        with open(os.path.join(out, row["gait_file"])) as f:
            # choose.csv holds 15 significant digits.
            if abs(json.load(f)["step"] / float(row["step"]) - 1) > 1e-14:
                failures.append(f"V = {v}: the gait file's D is not choose.csv's")
    changes = [(t["from"], t["to"]) for t in summary["transitions"]["optimised"]]
    if changes != [("walking", "pendular_running"), ("pendular_running", "impulsive_running")]:
        failures.append(f"the gait changes {changes}")
    for t in summary["transitions"]["optimised"]:
        if not t["analytic_within"]:
            failures.append(f"{t['from']} -> {t['to']}: the analytic change {t['analytic_speed']} is not between "
                            f"V = {t['speed_below']} and {t['speed_above']}")
    # Each analytic change is where `collisional --free-step` changes its optimum: the gait before it
    # 1e-3 below, the one after 1e-3 above.
    for t in summary["transitions"]["analytic"]:
        for offset, gait in ((-1e-3, t["from"]), (1e-3, t["to"])):
            p = subprocess.run([gaitopt, "collisional", "--speed", repr(t["speed"] + offset), "--free-step",
                                "--swing-cost", "0.01"], capture_output=True, text=True)
            if p.returncode != 0 or json.loads(p.stdout)["optimum"]["gait"] != gait:
                failures.append(f"the analytic change {t['from']} -> {t['to']} at V = {t['speed']}: at "
                                f"{offset:+g} collisional chooses {p.stdout[-200:]!r}, expected {gait}")
    walk = summary["walking_exponent"]
    if walk["optimised"] is None or walk["analytic"] is None or walk["optimised"]["points"] != 3 or \
            abs(walk["optimised"]["exponent"] - walk["analytic"]["exponent"]) > 0.02:
        failures.append(f"the walking exponent {walk}")
    if not os.path.getsize(os.path.join(out, "fig6_choose.png")) > 10000:
        failures.append("fig6_choose.png is missing or empty")
    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print(f"choose: 5 speeds against the analytic free step; changes {changes}; walking exponent "
          f"{walk['optimised']['exponent']:.3f} (analytic {walk['analytic']['exponent']:.3f})")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
