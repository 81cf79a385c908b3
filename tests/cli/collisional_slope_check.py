#!/usr/bin/env python3
"""`gaitopt collisional --slope` against the independent reference tests/analytic/collisional_slope_ref.py.

The reference evaluates docs/collisional.md's slope derivations (S3-S18) its own way (Simpson's
rule on substituted integrals, bisection) where the C++ uses elliptic integrals, Gauss-Kronrod and
TOMS 748. Walking (both arc cases: over the top and, at |G| > phi, on one side), impulsive running
passive walking, and the optimum with the pendular family's (S16; its angles to 1e-6, the minimum
being flat), uphill and downhill, to 1e-8. Usage: collisional_slope_check.py GAITOPT
"""
import json
import math
import os
import subprocess
import sys

# The reference lives with the analytic tests (tests/analytic/).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "analytic"))
import collisional_slope_ref as ref  # noqa: E402

POINTS = [(0.5, 0.5, 0.03), (0.5, 0.5, -0.1), (0.3, 0.6, -0.3), (0.4, 1.0, 0.3), (0.8, 1.3, -0.2),
          (0.35, 0.6, 0.45), (0.9, 0.6, -0.45), (1.5, 0.5, 0.05), (0.7, 1.0, -0.05), (1.0, 0.5, -0.2)]


def close(a, b, tol=1e-8):
    return abs(a - b) <= tol * max(1.0, abs(b))


# The gaits that may be null as a whole: one that does not exist at (V, D, G) (flat walking on a
# slope; walking or pendular running where it has no solution). Every other value keeps its keys.
GAITS = ("walking", "impulsive_running", "pendular_running", "flat_walking", "passive_walking")


def shape_differences(level, slope, path=""):
    """Where the level and the slope outputs differ in keys, recursively (docs/commands.md: one shape)."""
    if set(level) != set(slope):
        return [f"{path or 'top level'}: keys only on level ground {sorted(set(level) - set(slope))}, "
                f"only on the slope {sorted(set(slope) - set(level))}"]
    out = []
    for key in sorted(level):
        a, b = level[key], slope[key]
        if isinstance(a, dict) and isinstance(b, dict):
            out += shape_differences(a, b, f"{path}{key}.")
        elif (isinstance(a, dict) or isinstance(b, dict)) and not (path == "" and key in GAITS and None in (a, b)):
            out.append(f"{path}{key}: an object on one ground only")
    return out


def main():
    gaitopt = sys.argv[1]
    failures = []
    level = json.loads(subprocess.run([gaitopt, "collisional", "--speed", "0.5", "--step", "0.5"], check=True,
                                      capture_output=True, text=True).stdout)
    if level["flat_walking"] is None or level["passive_walking"]["exists"] is not False:
        failures.append("level ground: flat_walking null or passive_walking.exists not false")
    for speed, step, slope in POINTS:
        out = subprocess.run([gaitopt, "collisional", "--speed", str(speed), "--step", str(step), "--slope",
                              str(slope)], check=True, capture_output=True, text=True).stdout
        got = json.loads(out)
        walk, run, passive = ref.walking(speed, step, slope), ref.running(speed, step, slope), \
            ref.passive_walking(step, slope)
        where = f"(V, D, G) = ({speed}, {step}, {slope})"
        failures += [f"{where}: {d}" for d in shape_differences(level, got)]
        if got["flat_walking"] is not None:
            failures.append(f"{where}: flat_walking {got['flat_walking']!r}, expected null on a slope")
        pairs = [("walking.cost", got["walking"]["cost"], walk["cost"]),
                 ("walking.negative_work", got["walking"]["negative_work"], walk["w_neg"]),
                 ("walking.pushoff_impulse", got["walking"]["pushoff_impulse"], walk["pushoff"]),
                 ("walking.heelstrike_speed", got["walking"]["heelstrike_speed"], walk["v0"]),
                 ("impulsive_running.cost", got["impulsive_running"]["cost"], run["cost"]),
                 ("impulsive_running.negative_work", got["impulsive_running"]["negative_work"], run["w_neg"]),
                 ("lower_bound", got["lower_bound"], max(0.0, math.sin(slope)))]
        for name, a, b in pairs:
            if not close(a, b):
                failures.append(f"{where}: {name} {a!r}, reference {b!r}")
        best = ref.optimal_pendular(speed, step, slope)
        if not close(got["optimal_cost"], best[0]) or got["optimal"] != best[1]:
            failures.append(f"{where}: optimal {got['optimal']} {got['optimal_cost']!r}, reference {best[1]} {best[0]!r}")
        if best[1] == "pendular_running":
            for key, ref_key in (("heelstrike_angle", "alpha"), ("pushoff_angle", "beta")):
                if not close(got["pendular_running"][key], best[2][ref_key], 1e-6):
                    failures.append(f"{where}: pendular_running.{key} {got['pendular_running'][key]!r}, "
                                    f"reference {best[2][ref_key]!r}")
        if got["walking"]["feasible"] != walk["feasible"]:
            failures.append(f"{where}: walking.feasible {got['walking']['feasible']}, reference {walk['feasible']}")
        if got["passive_walking"]["exists"] != bool(passive.get("exists")):
            failures.append(f"{where}: passive_walking.exists {got['passive_walking']['exists']}")
        elif passive.get("exists") and not close(got["passive_walking"]["speed"], passive["speed"]):
            failures.append(f"{where}: passive_walking.speed {got['passive_walking']['speed']}, "
                            f"reference {passive['speed']}")
    for f in failures:
        print(f)
    print(f"{len(POINTS)} points, {len(failures)} disagreements")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
