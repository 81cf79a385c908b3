"""optimize --tendon-stiffness (docs/tendon.md): at Srinivasan (2011)'s case, k = 16, V = 0.39,
D = 1.38, a spring-mass gait of zero muscle work exists (the file's spring_mass block, solved by
analytic/spring_mass.cc), and both solvers' answers come out at C = 0 within their error bars
(|C_inf| <= 2e-3, with its label spring_mass_running); at (1, 1), k = 20 the optimum is that bounce
itself; the MuJoCo replay integrates the muscle's
work itself and agrees to 1e-6 with the muscle's net work equal to the leg's; the reader rechecks
the muscle's works; on one grid a stiff tendon (k = 1e12) is the rigid leg to 1e-6.

Usage: tendon_test.py GAITOPT WORKDIR
"""
import json
import os
import subprocess
import sys

CASE = ("--speed", 0.39, "--step", 1.38, "--tendon-stiffness", 16)


def run(gaitopt, *args):
    return subprocess.run([gaitopt] + [str(a) for a in args], capture_output=True, text=True)


def optimize(gaitopt, path, *args):
    p = run(gaitopt, "optimize", *args, "-q", "-o", path)
    if p.returncode != 0:
        sys.exit(f"FAIL: optimize {args}: exit {p.returncode}: {p.stderr[-2000:]}")
    with open(path) as f:
        return json.load(f)


def check_zero_muscle_work(gaitopt, work, failures):
    for solver in ("ipopt", "slsqp"):
        path = os.path.join(work, f"srinivasan_{solver}.json")
        j = optimize(gaitopt, path, *CASE, "--solver", solver)
        where = f"k = 16, V = 0.39, D = 1.38, {solver}"
        if j["problem"].get("tendon_stiffness") != 16:
            failures.append(f"{where}: problem.tendon_stiffness {j['problem'].get('tendon_stiffness')}")
        if j["spring_mass"] is None or j["spring_mass"]["rest_length"] > 1:
            failures.append(f"{where}: no spring-mass gait in the file: {j['spring_mass']}")
        answer = j["answer"]
        if j["status"] != "converged" or abs(answer["cost"]) > 2e-3:
            failures.append(f"{where}: {j['status']}, answer {answer['cost']} (|C_inf| <= 2e-3 expected)")
        if j["gait"] != "spring_mass_running":
            failures.append(f"{where}: gait {j['gait']}, expected spring_mass_running")
        # The finest grid's muscle does a small share of the leg's work; the spring the rest.
        if not j["muscle_positive_work"] < 0.05 * j["positive_work"]:
            failures.append(f"{where}: muscle W+ {j['muscle_positive_work']} against the leg's {j['positive_work']}")
        if answer["optimal_collisional"] is not None:
            failures.append(f"{where}: the rigid leg's collisional optimum is given as this model's")


def check_the_analytic_bounce(gaitopt, work, failures):
    # At (1.0, 1.0), k = 20, the optimiser lands on the L0 = 1 bounce of analytic/spring_mass.cc
    # itself (measured: flight 0.297 of the period against 0.2960, C_inf -0.000000 +- 3.1e-6).
    j = optimize(gaitopt, os.path.join(work, "bounce.json"), "--speed", 1.0, "--step", 1.0, "--tendon-stiffness", 20)
    bounce = j["spring_mass"]
    if bounce is None:
        failures.append("(1, 1), k = 20: no spring-mass gait in the file")
        return
    flight = bounce["flight_time"] / (bounce["stance_time"] + bounce["flight_time"])
    if abs(j["features"]["flight_fraction"] - flight) > 1e-2 or abs(j["answer"]["cost"]) > 1e-4 or \
            j["gait"] != "spring_mass_running":
        failures.append(f"(1, 1), k = 20: {j['gait']}, flight {j['features']['flight_fraction']} against the "
                        f"bounce's {flight} (1e-2), answer {j['answer']['cost']} (|C| <= 1e-4)")


def check_replay(gaitopt, work, failures):
    path = os.path.join(work, "srinivasan_ipopt.json")
    out = os.path.join(work, "replay.json")
    p = run(gaitopt, "simulate", path, "-o", out)
    if p.returncode != 0:
        failures.append(f"simulate: exit {p.returncode}: {p.stderr[-500:]}")
        return
    with open(out) as f:
        r = json.load(f)
    step = r["steps"][0]
    net_muscle = step["muscle_positive_work"] + step["muscle_negative_work"]
    if r["work_relative_error"] > 1e-6 or abs(net_muscle - r["net_work"]) > 1e-9:
        failures.append(f"replay: muscle cost error {r['work_relative_error']:.1e} (1e-6), muscle net "
                        f"{net_muscle} against the leg's {r['net_work']} (1e-9)")
    if "muscle work" not in p.stdout:
        failures.append("simulate prints no muscle work line")


def check_replay_with_loaded_touchdown(gaitopt, work, failures):
    # Srinivasan's gait lands unloaded (F_0 ~ 0); a walk with a soft tendon (k = 4) does not, so
    # that the replay's jumps +F_0^2/(2k) and -F_N^2/(2k) are tested too.
    path = os.path.join(work, "walk_k4.json")
    j = optimize(gaitopt, path, "--speed", 0.5, "--step", 0.5, "--tendon-stiffness", 4, "--knots", "8,16",
                 "--refine", 0)
    n = j["problem"]["knots"]
    if not (j["decision"][4] > 0.1 and j["decision"][4 + n] > 0.1):
        failures.append(f"the k = 4 walk lands or lifts off unloaded: F_0 {j['decision'][4]}, F_N "
                        f"{j['decision'][4 + n]}")
    out = os.path.join(work, "replay_k4.json")
    p = run(gaitopt, "simulate", path, "-o", out)
    if p.returncode != 0:
        failures.append(f"simulate of the k = 4 walk: exit {p.returncode}: {p.stderr[-500:]}")
        return
    with open(out) as f:
        r = json.load(f)
    if r["work_relative_error"] > 1e-6:
        failures.append(f"replay of the k = 4 walk: muscle cost error {r['work_relative_error']:.1e} (1e-6)")


def check_rechecks(gaitopt, work, failures):
    with open(os.path.join(work, "srinivasan_ipopt.json")) as f:
        j = json.load(f)
    for key in ("muscle_positive_work", "muscle_negative_work"):
        bad = dict(j)
        bad[key] = j[key] * 1.01 + 1e-3
        path = os.path.join(work, f"bad_{key}.json")
        with open(path, "w") as f:
            json.dump(bad, f)
        p = run(gaitopt, "simulate", path)
        if p.returncode != 2 or key not in p.stderr:
            failures.append(f"an edited {key}: simulate exit {p.returncode}, {p.stderr.strip()[:200]}")


def check_stiff_is_rigid(gaitopt, work, failures):
    # One grid, so that the peak force is bounded (the limits k -> inf and N -> inf do not commute:
    # docs/tendon.md, "The rigid limit").
    grid = ("--speed", 0.5, "--step", 0.5, "--knots", 16, "--refine", 0)
    rigid = optimize(gaitopt, os.path.join(work, "rigid.json"), *grid)
    stiff = optimize(gaitopt, os.path.join(work, "stiff.json"), *grid, "--tendon-stiffness", 1e12)
    if abs(stiff["cost"] / rigid["cost"] - 1) > 1e-6 or stiff["gait"] != rigid["gait"]:
        failures.append(f"k = 1e12: C {stiff['cost']} ({stiff['gait']}) against the rigid {rigid['cost']} "
                        f"({rigid['gait']}), 1e-6")
    if "tendon_stiffness" in rigid["problem"] or "muscle_positive_work" in rigid:
        failures.append("the rigid leg's file records a tendon")


def main(gaitopt, work):
    failures = []
    check_zero_muscle_work(gaitopt, work, failures)
    check_the_analytic_bounce(gaitopt, work, failures)
    check_replay(gaitopt, work, failures)
    check_replay_with_loaded_touchdown(gaitopt, work, failures)
    check_rechecks(gaitopt, work, failures)
    check_stiff_is_rigid(gaitopt, work, failures)
    for f in failures:
        print("FAIL:", f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
