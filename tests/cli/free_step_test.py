"""optimize --free-step (docs/swing-cost.md, "The free step"): D found by the solve, on both
solvers, against the analytic free step at a speed in each gait region (D* to 1e-2, the
objective's answer to 1e-3 relative, the same gait); at each D of a grid the free step is no dearer
than the fixed step plus its swing cost; a swing cost too small for a step puts D on its lower bound
and says so; near the pendular/impulsive boundary the fixed step's optimum at the analytic D* gives
the free step the gait its seeded starts miss; the gait file's D is what every reader takes (the
reader's rechecks, the MuJoCo replay, the plot).

Usage: free_step_test.py GAITOPT WORKDIR
"""
import json
import os
import subprocess
import sys

C = 0.01
SPEEDS = {0.3: "walking", 0.9: "pendular_running", 1.5: "impulsive_running"}


def run(gaitopt, *args):
    return subprocess.run([gaitopt] + [str(a) for a in args], capture_output=True, text=True)


def optimize(gaitopt, path, *args):
    p = run(gaitopt, "optimize", *args, "-q", "-o", path)
    if p.returncode != 0:
        sys.exit(f"FAIL: optimize {args}: exit {p.returncode}: {p.stderr[-2000:]}")
    with open(path) as f:
        return json.load(f), p.stderr


def check_against_analytic(gaitopt, work, failures):
    for v, gait in SPEEDS.items():
        for solver in ("slsqp", "ipopt"):
            j, _ = optimize(gaitopt, os.path.join(work, f"free_{v}_{solver}.json"), "--speed", v, "--free-step",
                            "--swing-cost", C, "--solver", solver)
            free, analytic = j["free_step"], j["free_step"]["analytic"]
            where = f"V = {v}, {solver}"
            if j["gait"] != gait or analytic["gait"] != gait:
                failures.append(f"{where}: gait {j['gait']}, analytic {analytic['gait']}, expected {gait}")
            if abs(j["step"] - analytic["step"]) > 1e-2 or j["step"] != free["step"]:
                failures.append(f"{where}: D = {j['step']} against the analytic {analytic['step']} (1e-2)")
            error = abs(free["answer"]["objective"] / analytic["objective"] - 1)
            if error > 1e-3:
                failures.append(f"{where}: objective {free['answer']['objective']} against the analytic "
                                f"{analytic['objective']}: {error:.1e} relative (1e-3)")
            if abs(j["answer"]["cost"] / analytic["cost"] - 1) > 1e-3:
                failures.append(f"{where}: C answer {j['answer']['cost']} against {analytic['cost']} (1e-3)")
            if abs(j["answer"]["objective"] - free["answer"]["objective"]) > 0:
                failures.append(f"{where}: answer.objective is not the free step's")
            if j["problem"]["free_step"] != [0.05, 1.9]:
                failures.append(f"{where}: problem.free_step {j['problem'].get('free_step')}")


def check_near_a_gait_boundary(gaitopt, work, failures):
    # At V = 1.0256, c = 0.05 the pendular run's objective lies 0.85 % below the impulsive run's,
    # and every seeded start ends in the impulsive run: the fixed step's optimum at the analytic D*,
    # continued into the free step, finds the pendular run.
    j, _ = optimize(gaitopt, os.path.join(work, "boundary.json"), "--speed", 1.0256410256410258, "--free-step",
                    "--swing-cost", 0.05)
    analytic = j["free_step"]["analytic"]
    error = abs(j["free_step"]["answer"]["objective"] / analytic["objective"] - 1)
    if j["gait"] != "pendular_running" or error > 1e-3 or abs(j["step"] - analytic["step"]) > 1e-2:
        failures.append(f"V = 1.0256, c = 0.05: {j['gait']} at D = {j['step']}, objective "
                        f"{j['free_step']['answer']['objective']} ({error:.1e} from the analytic pendular run)")
    if not any(s["start"] == "fixed_step" for s in j["solves"]):
        failures.append("V = 1.0256, c = 0.05: no solve started from the fixed step")


def check_weighted(gaitopt, work, failures):
    # With Margaria's weights the objective is (B1 + B2) C - B2 sin G + C_swing: on level ground the
    # analytic free step of c / (B1 + B2), scaled. Each grid's C_w is at its own D.
    j, _ = optimize(gaitopt, os.path.join(work, "weighted.json"), "--speed", 0.9, "--free-step", "--swing-cost", C,
                    "--work-weights", "4,0.8333333333333334")
    analytic = j["free_step"]["analytic"]
    error = abs(j["free_step"]["answer"]["objective"] / analytic["objective"] - 1)
    if error > 1e-3 or abs(j["step"] - analytic["step"]) > 1e-2 or j["gait"] != analytic["gait"]:
        failures.append(f"weighted, V = 0.9: {j['gait']} at D = {j['step']} (analytic {analytic['step']}), objective "
                        f"{j['free_step']['answer']['objective']} against {analytic['objective']}")
    weighted = j["answer"]["objective"]
    if abs(weighted / j["free_step"]["answer"]["objective"] - 1) > 0:
        failures.append("weighted: answer.objective is not the free step's")


def check_no_dearer_than_fixed(gaitopt, work, failures):
    # The free step minimises over D what the fixed step evaluates at one D: its answer may exceed
    # none of theirs by more than the two estimated errors.
    free, _ = optimize(gaitopt, os.path.join(work, "free_0.9.json"), "--speed", 0.9, "--free-step",
                       "--swing-cost", C, "--solver", "ipopt")
    ours = free["free_step"]["answer"]
    for d in (0.5, 0.65, 0.75, 0.85, 1.1):
        fixed, _ = optimize(gaitopt, os.path.join(work, f"fixed_0.9_{d}.json"), "--speed", 0.9, "--step", d,
                            "--swing-cost", C, "--solver", "ipopt")
        slack = (ours["estimated_error"] or 0) + (fixed["answer"]["estimated_error"] or 0)
        if ours["objective"] > fixed["answer"]["objective"] + slack:
            failures.append(f"D = {d}: the fixed step's objective {fixed['answer']['objective']} is below the "
                            f"free step's {ours['objective']} (slack {slack:.1e})")


def check_lower_bound(gaitopt, work, failures):
    # c -> 0: the work alone falls with D, and D goes to A.
    path = os.path.join(work, "tiny_c.json")
    j, stderr = optimize(gaitopt, path, "--speed", 0.5, "--free-step", "0.2:1.5", "--swing-cost", 1e-9)
    if abs(j["step"] - 0.2) > 1e-6 or not j["free_step"]["at_lower_bound"]:
        failures.append(f"c = 1e-9: D = {j['step']}, at_lower_bound {j['free_step']['at_lower_bound']}")
    if "lies on the free step's lower bound 0.2" not in stderr:
        failures.append(f"c = 1e-9: no warning of the lower bound: {stderr!r}")


def check_readers(gaitopt, work, failures):
    path = os.path.join(work, "free_0.9.json")
    p = run(gaitopt, "simulate", path, "-o", os.path.join(work, "replay.json"))
    if p.returncode != 0:
        failures.append(f"simulate of a free-step gait: exit {p.returncode}: {p.stderr[-500:]}")
    else:
        with open(os.path.join(work, "replay.json")) as f:
            replay = json.load(f)
        # MuJoCo's replay at the D found: the work to 1e-6 and the periodicity to 1e-8, as sim/'s tests.
        if replay["step"] != j_step(path) or replay["work_relative_error"] > 1e-6 or \
                replay["periodicity_residual"] > 1e-8:
            failures.append(f"the MuJoCo replay of a free-step gait: D {replay['step']}, work error "
                            f"{replay['work_relative_error']:.1e}, periodicity {replay['periodicity_residual']:.1e}")
    p = run(gaitopt, "plot", path, "-o", os.path.join(work, "free.png"))
    if p.returncode != 0:
        failures.append(f"plot of a free-step gait: exit {p.returncode}: {p.stderr[-500:]}")
    # A D changed by hand is caught by the reader's rechecks (the periodicity is D's).
    with open(path) as f:
        j = json.load(f)
    j["step"] *= 1.01
    bad = os.path.join(work, "bad.json")
    with open(bad, "w") as f:
        json.dump(j, f)
    p = run(gaitopt, "simulate", bad)
    if p.returncode != 2:
        failures.append(f"a gait file with D moved by 1 %: simulate exit {p.returncode}, expected 2")


def j_step(path):
    with open(path) as f:
        return json.load(f)["step"]


def main(gaitopt, work):
    failures = []
    check_against_analytic(gaitopt, work, failures)
    check_no_dearer_than_fixed(gaitopt, work, failures)
    check_near_a_gait_boundary(gaitopt, work, failures)
    check_weighted(gaitopt, work, failures)
    check_lower_bound(gaitopt, work, failures)
    check_readers(gaitopt, work, failures)
    for f in failures:
        print("FAIL:", f)
    if failures:
        sys.exit(1)
    print("free step: D*, the objective and the gait against the analytic at three speeds on both solvers; "
          "no dearer than five fixed steps; the lower bound; the readers")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
