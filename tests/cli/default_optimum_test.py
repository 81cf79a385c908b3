"""A single `gaitopt optimize` at its defaults finds the global optimum (docs/optimizing.md,
"Basins", "Solvers"): near the pendular/impulsive boundary at long steps, in the slow corner and at
the canonical points, the gait is the analytic optimum's and the answer is within 1e-4 (relative)
of its cost, and within the answer's own estimated error plus 1e-9 relative. The analytic optimum
judges here only; no start reads it.

Usage: default_optimum_test.py GAITOPT WORKDIR
"""
import json
import os
import subprocess
import sys

# (V, D): long steps near V = 1, where SLSQP alone ends in impulsive running 5 % above the pendular
# optimum; next to the pendular/impulsive boundary, where the pendular run is a basin from N = 64 on
# only (the pendular start's retry, docs/optimizing.md, "Basins"); the slow corner, where the
# default stopped 5.8e-4 above it at N = 64; a canonical walk.
POINTS = [(1.02, 1.5), (0.95, 1.7), (0.9, 1.3), (1.009, 0.648), (0.12, 0.8), (0.15, 1.2), (0.25, 0.1),
          (0.5, 0.5)]


def main(gaitopt, work):
    failures = []
    for v, d in POINTS:
        path = os.path.join(work, f"gait_{v}_{d}.json")
        run = subprocess.run([gaitopt, "optimize", "--speed", str(v), "--step", str(d), "-q", "-o", path],
                             capture_output=True, text=True)
        if run.returncode != 0:
            failures.append(f"({v}, {d}): exit {run.returncode}: {run.stderr.strip()}")
            continue
        with open(path) as f:
            gait = json.load(f)
        answer = gait["answer"]
        optimum = answer["optimal_collisional"]
        error = answer["cost"] - optimum["cost"]
        bar = answer["estimated_error"]
        line = (f"({v}, {d}): {gait['gait']} {answer['cost']:.8f} ± {bar:.1e}, analytic {optimum['gait']} "
                f"{optimum['cost']:.8f} ({optimum['relative_error']:+.1e})")
        print(line)
        if gait["gait"] != optimum["gait"]:
            failures.append(line + ": another gait")
        if abs(optimum["relative_error"]) > 1e-4:
            failures.append(line + ": more than 1e-4 from the analytic optimum")
        if abs(error) > bar + 1e-9 * optimum["cost"]:
            failures.append(line + ": the error is outside the answer's estimated error")
    # The canonical impulsive run lies on its stance bound: one more solve at epsilon / 2 says what the
    # bound costs (1.1e-6 here, N = 64), which the answer's estimated error includes.
    path = os.path.join(work, "impulsive.json")
    subprocess.run([gaitopt, "optimize", "--speed", "1.5", "--step", "0.5", "-q", "-o", path], check=True,
                   capture_output=True)
    with open(path) as f:
        gait = json.load(f)
    stance = gait["active_bounds"]["min_stance"]
    print(f"(1.5, 0.5): active bounds {gait['active_bounds']}, ± {gait['answer']['estimated_error']:.2e}")
    if gait["active_bounds"]["force_max"] is not None:
        failures.append("(1.5, 0.5): the default force bound is active")
    if not stance or stance["bound"] != 1e-3 or stance["relaxed"] != 5e-4 or stance["cost_change"] is None:
        failures.append(f"(1.5, 0.5): stance bound {stance}")
    elif not (-1e-12 <= stance["cost_change"] <= 1e-4 * gait["answer"]["cost"]
              and gait["answer"]["estimated_error"] >= stance["cost_change"]):
        failures.append(f"(1.5, 0.5): the stance bound's effect {stance['cost_change']} is out of place")
    if abs(gait["answer"]["optimal_collisional"]["relative_error"]) > 1e-6:
        failures.append("(1.5, 0.5): the impulsive run is more than 1e-6 from D / (8 V^2)")
    for f in failures:
        print("FAIL " + f)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2]))
