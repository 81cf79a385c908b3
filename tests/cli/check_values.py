#!/usr/bin/env python3
"""CLI outputs checked against known answers with stated tolerances (not key names, not "any number").

  check_values.py collisional GAITOPT         `collisional` at (0.7, 1.0) against docs/collisional.md,
                                              evaluated independently (collisional_ref.py)
  check_values.py map GAITOPT WORK            a 3 x 2 map: labels, costs, Fig. 4 data and summary.json
                                              recomputed from map.csv and collisional_ref.py
  check_values.py edited_gait GAITOPT GAIT WORK   a gait file with an edited cost is refused (exit 2)
  check_values.py report WORK                 the tables of a `gaitopt run` report.md
  check_values.py slopes GAITOPT WORK         `gaitopt slopes` at (0.5, 0.5) on three slopes against
                                              collisional_slope_ref.py and the identities S2a-S2c
  check_values.py default_map DIR             the statistics of the default map in docs/maps-and-mpi.md
                                              ("The default map"), on a DIR
                                              made by `gaitopt map --out DIR` (110-120 s on 2 cores; not
                                              in ctest)

Exit status 0 when every check holds; otherwise each failure is printed and the status is 1.
"""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys

# The analytic references live with the analytic tests (tests/analytic/).
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "analytic"))
import collisional_ref as ref  # noqa: E402

failures = []


def check(condition, what):
    if not condition:
        failures.append(what)
        print("FAIL: " + what)


def near(value, expected, tolerance, what, relative=False):
    """|value - expected| <= tolerance (times |expected| if relative)."""
    bound = tolerance * abs(expected) if relative else tolerance
    check(value is not None and abs(value - expected) <= bound,
          f"{what}: {value!r}, expected {expected!r} within {tolerance:g}{' (relative)' if relative else ''}")


def run(args, cwd=None):
    return subprocess.run(args, cwd=cwd, capture_output=True, text=True, timeout=600)


def collisional(gaitopt):
    """`collisional --speed 0.7 --step 1.0` against the formulas of docs/collisional.md.

    Costs to 1e-8 (relative; the reference's Simpson rule is good to ~1e-10 there), the pendular
    optimum's angle and the quantities that follow it to 1e-5 (the cost is flat in phi at its
    minimum, so phi is known to ~sqrt(1e-16) only)."""
    speed, step = 0.7, 1.0
    p = run([gaitopt, "collisional", "--speed", str(speed), "--step", str(step)])
    check(p.returncode == 0, f"collisional exit status {p.returncode}: {p.stderr}")
    j = json.loads(p.stdout)
    walk = ref.walking(speed, step)
    near(j["walking"]["cost"], walk["cost"], 1e-8, "walking.cost", True)
    near(j["walking"]["cost"], 0.120578, 5e-7, "walking.cost (docs/optimizing.md)")
    near(j["walking"]["pushoff_speed"], walk["pushoff_speed"], 1e-8, "walking.pushoff_speed", True)
    near(j["walking"]["angle"], math.pi / 6, 1e-15, "walking.angle = asin(D/2)")
    check(j["walking"]["feasible"] == walk["feasible"] is True, "walking.feasible")
    near(j["impulsive_running"]["cost"], 1.0 / (8 * 0.49), 1e-15, "impulsive_running.cost = D/(8V^2)", True)
    run_ = ref.optimal_pendular_run(speed, step)
    near(j["pendular_running"]["cost"], run_["cost"], 1e-8, "pendular_running.cost", True)
    near(j["pendular_running"]["cost"], 0.104372, 5e-7, "pendular_running.cost (docs/optimizing.md)")
    for key in ("angle", "arc_speed", "pushoff_impulse", "flight_fraction"):
        near(j["pendular_running"][key], run_[key], 1e-5, "pendular_running." + key, True)
    check(j["pendular_running"]["feasible"] is True, "pendular_running.feasible")
    flat = ref.flat_walking(step)
    near(j["flat_walking"]["cost"], flat["cost"], 1e-14, "flat_walking.cost", True)
    near(j["flat_walking"]["height"], math.sqrt(0.75), 1e-15, "flat_walking.height")
    check(j["optimal"] == "pendular_running" == ref.optimal(speed, step)[0], f"optimal: {j['optimal']}")


# The map: three speeds by two step lengths, the default end-refined grids 8, 16, 32, one start,
# no refinement; its cells hold the walk (0.5, 0.5) and the pendular run (0.7, 1.0) of
# docs/optimizing.md, "Convergence".
MAP_ARGS = ["map", "--speeds", "0.5,0.7,1.5", "--steps", "0.5,1.0", "--curve-steps", "0.5", "--starts", "1",
            "--refine", "0", "--out", "m"]
MAP_LABELS = {(0.5, 0.5): "walking", (0.7, 0.5): "walking", (1.5, 0.5): "impulsive_running",
              (0.5, 1.0): "pendular_running", (0.7, 1.0): "pendular_running", (1.5, 1.0): "impulsive_running"}
# Quadratic C_inf within this of the analytic optimum on every walking and pendular cell (the
# default map's worst is 9.3e-4, at V = 0.1; here 1.0e-4 at (0.5, 1.0)).
MAP_COST_TOLERANCE = 3e-4


def number(text):
    return float(text) if text != "" else None


def gait_map(gaitopt, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    p = run([gaitopt] + MAP_ARGS, cwd=work)
    check(p.returncode == 0, f"map exit status {p.returncode}: {p.stderr[-2000:]}")
    out = os.path.join(work, "m")
    for name in ("fig3_map.png", "fig4_costs.png"):
        check(os.path.getsize(os.path.join(out, name)) > 10000, name + " missing or tiny")
    with open(os.path.join(out, "map.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    check(len(rows) == 6, f"{len(rows)} map cells, expected 6")

    agree, compared, errors, linear_errors, worst = 0, 0, [], [], None
    for r in rows:
        v, d = float(r["speed"]), float(r["step"])
        label, optimum = ref.optimal(v, d)
        where = f"cell ({v}, {d})"
        check(r["status"] == "converged", where + ": status " + r["status"])
        check(label == MAP_LABELS[(v, d)], f"{where}: reference label {label}, expected {MAP_LABELS[(v, d)]}")
        check(r["analytic_label"] == label, f"{where}: analytic_label {r['analytic_label']}, reference {label}")
        near(float(r["analytic_cost"]), optimum, 1e-8, where + ": analytic_cost against the reference", True)
        near(float(r["walking_cost"]), ref.walking(v, d)["cost"], 1e-8, where + ": walking_cost", True)
        near(float(r["impulsive_running_cost"]), d / (8 * v * v), 1e-9, where + ": impulsive_running_cost", True)
        near(float(r["flat_walking_cost"]), ref.flat_walking(d)["cost"], 1e-9, where + ": flat_walking_cost", True)
        check(r["gait"] == MAP_LABELS[(v, d)], f"{where}: optimised label {r['gait']}")
        agree += r["gait"] == label
        cost, linear, quadratic = number(r["cost"]), number(r["cost_extrapolated"]), number(r["cost_extrapolated_quadratic"])
        check(cost > optimum, f"{where}: C(32) = {cost} not above the optimum {optimum}")
        if label == "impulsive_running":
            # The stance at epsilon = 1e-3 adds 0.19 % at (1.5, 0.5) (docs/collisional.md).
            check(0 < cost / optimum - 1 < 5e-3, f"{where}: C = {cost} not within 0.5 % above D/(8V^2) = {optimum}")
            continue
        compared += 1
        error = abs(quadratic / optimum - 1)
        near(quadratic, optimum, MAP_COST_TOLERANCE, where + ": quadratic C_inf", True)
        errors.append(error)
        linear_errors.append(abs(linear / optimum - 1))
        if worst is None or error >= worst[0]:
            worst = (error, v, d)
        # docs/optimizing.md, "Convergence", default end-refined grids 8, 16, 32: the printed digits, and the
        # relative error to the analytic optimum.
        if (v, d) == (0.5, 0.5):
            near(quadratic, 0.0199131, 1e-7, "walk (0.5, 0.5) quadratic C_inf (docs/optimizing.md 0.0199131)")
            near(linear, 0.0199107, 1e-7, "walk (0.5, 0.5) linear C_inf (docs/optimizing.md 0.0199107)")
            near(quadratic / optimum - 1, -1.1e-6, 1e-6, "walk (0.5, 0.5) quadratic relative error (docs/optimizing.md -1.1e-6)")
        if (v, d) == (0.7, 1.0):
            near(quadratic, 0.1043735, 2e-7, "pendular run (0.7, 1.0) quadratic C_inf (docs/optimizing.md 0.1043735)")
            near(linear, 0.1043709, 2e-7, "pendular run (0.7, 1.0) linear C_inf (docs/optimizing.md 0.1043709)")
            near(quadratic / optimum - 1, 1.1e-5, 2e-6, "pendular run (0.7, 1.0) quadratic relative error (docs/optimizing.md +1.1e-5)")

    # summary.json recomputed from the cells and the reference optimum.
    errors.sort()
    median = (errors[len(errors) // 2] if len(errors) % 2 else 0.5 * (errors[len(errors) // 2 - 1] + errors[len(errors) // 2]))
    check(summary["cells"] == 6 and summary["converged"] == 6, "summary cells/converged")
    near(summary["label_agreement"], agree / 6, 1e-15, "summary label_agreement")
    near(summary["label_agreement"], 1.0, 0, "summary label_agreement (every cell)")
    check(summary["disagreements"] == [] and summary["disagreements_not_next_to_boundary"] == 0, "summary disagreements")
    check(summary["cost_cells_compared"] == compared == 4, f"summary cost_cells_compared {summary['cost_cells_compared']}")
    check(summary["cost_cells_within_1e-3_quadratic"] == sum(e <= 1e-3 for e in errors) == 4, "summary within 1e-3")
    # The statistics are ~1e-5..1e-4; the reference optimum is good to ~1e-9 relative.
    near(summary["worst_relative_cost_error_quadratic"], worst[0], 1e-8, "summary worst quadratic")
    near(summary["worst_relative_cost_error_linear"], max(linear_errors), 1e-8, "summary worst linear")
    near(summary["median_relative_cost_error_quadratic"], median, 1e-8, "summary median quadratic")
    check(summary["worst_cell_quadratic"] == {"speed": worst[1], "step": worst[2]},
          f"summary worst cell {summary['worst_cell_quadratic']}, recomputed {worst[1:]}")
    check(f"quadratic C_inf within 1e-03 of the analytic optimum on 4 of 4" in p.stdout, "printed summary line")
    check("labels agree with the analytic map on 100.0% (0 disagreements" in p.stdout, "printed agreement line")

    # Fig. 4 data: the analytic curves at D = 0.5 against the reference at a few speeds, and the
    # points the same cells as the map's D = 0.5 chain.
    with open(os.path.join(out, "fig4_curves.csv")) as f:
        curves = list(csv.DictReader(f))
    for r in curves[::95]:
        v, d = float(r["speed"]), float(r["step"])
        near(float(r["walking"]), ref.walking(v, d)["cost"], 1e-8, f"fig4 walking at V = {v}", True)
        near(float(r["impulsive_running"]), d / (8 * v * v), 1e-9, f"fig4 impulsive at V = {v}", True)
        near(float(r["pendular_running"]), ref.optimal_pendular_run(v, d)["cost"], 1e-8, f"fig4 pendular at V = {v}", True)
        near(float(r["flat_walking"]), ref.flat_walking(d)["cost"], 1e-9, f"fig4 flat at V = {v}", True)
    with open(os.path.join(out, "fig4_points.csv")) as f:
        points = {(float(r["speed"]), float(r["step"])): r for r in csv.DictReader(f)}
    for r in rows:
        key = (float(r["speed"]), float(r["step"]))
        if key[1] == 0.5:
            check(key in points and points[key]["cost_extrapolated_quadratic"] == r["cost_extrapolated_quadratic"],
                  f"fig4 point {key} is not the map's cell")


def edited_gait(gaitopt, gait, work):
    """An edit of the stored cost (as shown in the video) is refused by every reader: one line
    naming the field and both values, exit status 2, no output file."""
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with open(gait) as f:
        j = json.load(f)
    stored = j["cost"]
    j["cost"] = round(stored * 0.9, 6)  # a plausible edit: ten per cent off, six digits
    edited = os.path.join(work, "edited.json")
    with open(edited, "w") as f:
        json.dump(j, f)
    for args, output in ((["simulate", edited, "-o", "report.json"], "report.json"),
                         (["render", edited, "-o", "walk.mp4"], "walk.mp4")):
        p = run([gaitopt] + args, cwd=work)
        check(p.returncode == 2, f"{args[0]} of an edited cost: exit status {p.returncode}, expected 2")
        lines = p.stderr.splitlines()
        check(len(lines) == 1, f"{args[0]}: {len(lines)} lines on stderr, expected 1: {p.stderr}")
        m = re.search(r"field 'cost' = ([0-9.e+-]+) does not match ([0-9.e+-]+)", p.stderr)
        check(m is not None, f"{args[0]}: the error does not name the field and both values: {p.stderr}")
        if m:
            near(float(m.group(1)), j["cost"], 1e-15, args[0] + ": the stored value in the error")
            near(float(m.group(2)), stored, 1e-12, args[0] + ": the recomputed value in the error", True)
        check(not os.path.exists(os.path.join(work, output)), f"{args[0]} wrote {output}")
    # The gait label, too: a walk relabelled as a run.
    j["cost"] = stored
    j["gait"] = "pendular_running"
    with open(edited, "w") as f:
        json.dump(j, f)
    p = run([gaitopt, "simulate", edited, "-o", "report.json"], cwd=work)
    check(p.returncode == 2 and "field 'gait' = 'pendular_running' does not match 'walking'" in p.stderr,
          f"a relabelled gait: exit {p.returncode}: {p.stderr}")


REPORT_GAITS = {"walking": (0.5, 0.5, 0.0), "pendular_running": (0.7, 1.0, 0.0), "impulsive_running": (1.5, 0.5, 0.0),
                "walking_uphill": (0.5, 0.5, 0.1), "walking_downhill": (0.5, 0.5, -0.1)}


def report(work):
    """The gait table and the map line of report.md against the gait and replay files, MuJoCo, and
    the analytic optimum on level ground and on the slope (the tiny run: one grid N = 6, one start)."""
    import collisional_slope_ref as slope_ref

    with open(os.path.join(work, "report.md")) as f:
        text = f.read()
    table = [l for l in text.splitlines() if l.startswith("|")]
    header = [c.strip() for c in table[0].strip("|").split("|")]
    column = lambda prefix: next(i for i, h in enumerate(header) if h.startswith(prefix))
    rows = [[c.strip() for c in l.strip("|").split("|")] for l in table[2:]]
    check(len(rows) == 5, f"{len(rows)} rows in the gait table")
    for r in rows:
        name = r[column("gait")].split(" ")[0]
        v, d, g = REPORT_GAITS[name]
        where = f"{v:g}, {d:g}" + (f", G = {g:+g}" if g else "")
        check(r[column("gait")] == f"{name} ({where})", "gait column " + r[column("gait")])
        check(r[column("found")] == ("walking" if g else name), f"{name}: found {r[column('found')]}")
        check(r[column("status")] == "converged", f"{name}: status {r[column('status')]}")
        with open(os.path.join(work, name + ".json")) as f:
            gait = json.load(f)
        with open(os.path.join(work, name + ".replay.json")) as f:
            replay = json.load(f)
        check(gait["slope"] == g, f"{name}: the gait file's slope {gait['slope']}")
        cost = float(r[column("C at")].split()[0])
        near(cost, gait["cost"], 5e-7, f"{name}: C in the report against the gait file")
        # One grid: the answer is C of the finest grid, and the report shows the gait file's.
        answer = r[column("the answer")]
        check(answer.endswith("(C (finest grid))"), f"{name}: answer column '{answer}'")
        near(float(answer.split()[0]), gait["answer"]["cost"], 5e-7, f"{name}: the answer against the gait file")
        if g:
            optimum, label, _ = slope_ref.optimal_pendular(v, d, g, 16, 24)
        else:
            label, optimum = ref.optimal(v, d)
        m = re.match(r"([0-9.]+) \((.+)\)$", r[column("analytic optimum")])
        check(m is not None, f"{name}: analytic optimum column '{r[column('analytic optimum')]}'")
        if m:
            near(float(m.group(1)), optimum, 5e-7, f"{name}: analytic optimum against the reference")
            # At the slope's lower bound max(0, sin G) (S19) the gaits tie: the report says so, no label.
            if g and abs(optimum - max(0.0, math.sin(g))) <= 5e-7:
                bound = "sin G" if g > 0 else "max(0, sin G) = 0"
                check(m.group(2).endswith(" tie at the lower bound " + bound),
                      f"{name}: analytic label '{m.group(2)}' at the lower bound, expected a tie at {bound}")
            else:
                check(m.group(2) == label, f"{name}: analytic label {m.group(2)}, reference {label}")
        # N = 6 lies above the optimum: the walk and the pendular run by < 30 %, the impulsive run
        # (stance at epsilon) by < 0.5 %; on a slope relative to max(C, |sin G|), where the optimum
        # is the bound of S2b (C = sin G uphill, 0 downhill), by < 1e-4.
        excess = (gait["cost"] - optimum) / max(optimum, abs(math.sin(g)))
        limit = 1e-4 if g else 5e-3 if name == "impulsive_running" else 0.3
        check(-1e-9 < excess < limit, f"{name}: C(6) {cost} vs optimum {optimum}")
        # S2a: the net leg work per step is D sin G, in the report and in the gait file.
        m = re.match(r"(-?[0-9.]+) \((-?[0-9.]+)\)", r[column("net leg work")])
        check(m is not None, f"{name}: net work column '{r[column('net leg work')]}'")
        if m:
            near(float(m.group(2)), d * math.sin(g), 5e-7, f"{name}: D sin G in the report")
            near(float(m.group(1)), d * math.sin(g), 1e-6, f"{name}: W+ + W- against D sin G")
            near(float(m.group(1)), gait["positive_work"] + gait["negative_work"], 5e-7,
                 f"{name}: net work against the gait file")
        # MuJoCo integrates the same forces independently (docs/mujoco.md): the printed 6 digits agree.
        near(float(r[column("MuJoCo C")]), cost, 2e-6, f"{name}: MuJoCo C against C")
        near(float(r[column("MuJoCo C")]), replay["cost_mujoco"], 5e-7, f"{name}: MuJoCo C against the replay file")
        check(float(r[column("periodicity residual")]) < 1e-8, f"{name}: periodicity residual {r[column('periodicity residual')]}")
    m = re.search(r"Map \(0.5,1.5 × 0.5,1.0\): (\d+) cells, optimised labels agree with the analytic labels on ([0-9.]+)%",
                  text)
    check(m is not None, "the map line of report.md")
    with open(os.path.join(work, "map", "map.csv")) as f:
        cells = list(csv.DictReader(f))
    agree = sum(c["gait"] == ref.optimal(float(c["speed"]), float(c["step"]))[0] for c in cells)
    if m:
        check(int(m.group(1)) == len(cells) == 4, f"map cells {m.group(1)}")
        near(float(m.group(2)), 100.0 * agree / 4, 0.05, "map label agreement in report.md against the reference labels")
        near(float(m.group(2)), 100.0, 0.05, "map label agreement (every cell of the tiny map)")
    # The map's answers, as its summary.json counts them.
    with open(os.path.join(work, "map", "summary.json")) as f:
        summary = json.load(f)
    a = re.search(r"the answer within 1e-4 of the analytic optimum on (\d+) of (\d+) walking and pendular cells "
                  r"\(worst ([0-9.e+-]+)\), its estimated error covering the real one on (\d+)", text)
    if summary["answer_cells_compared"] > 0:
        check(a is not None, "the map's answer clause of report.md")
        if a:
            check((int(a.group(1)), int(a.group(2)), int(a.group(4))) ==
                  (summary["answer_cells_within_1e-4"], summary["answer_cells_compared"],
                   summary["answer_cells_error_covered"]), f"the map's answer counts in report.md: {a.groups()}")


def default_map(out):
    """The numbers of the default map in docs/maps-and-mpi.md, "The default map" ("576 cells ...
    99.8 % ... the one disagreement is next to a boundary ... the answer is within 1e-4 of the
    analytic optimum on all 281 walking and pendular cells (median 4.9e-7, worst 2.8e-5 at
    (0.1, 1.12)), and its stated error covers the real one on all 281; the impulsive cells are
    within 4.3e-5"): summary.json, and the same statistics recomputed from map.csv, whose
    analytic_cost is checked against the reference on every 48th cell."""
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "map.csv")) as f:
        rows = list(csv.DictReader(f))
    check(summary["cells"] == len(rows) == 576 and summary["converged"] == 576, "576 cells, all converged")
    near(summary["label_agreement"], 575 / 576, 1e-12, "label agreement 99.8 % (575 of 576)")
    check(len(summary["disagreements"]) == 1 and summary["disagreements_not_next_to_boundary"] == 0,
          "1 disagreement, next to a boundary")
    check(summary["answer_cells_compared"] == 281 and summary["answer_cells_within_1e-4"] == 281,
          "the answer within 1e-4 on all 281 walking and pendular cells")
    check(summary["answer_cells_error_covered"] == 281, "the stated error covers the real one on all 281")
    near(summary["median_relative_answer_error"], 4.9e-7, 0.05e-7, "median 4.9e-7")
    near(summary["worst_relative_answer_error"], 2.8e-5, 0.05e-5, "worst 2.8e-5")
    check(summary["worst_cell_answer"]["speed"] == 0.1, "worst at V = 0.1")
    check(summary["impulsive_cells_compared"] == 294 and summary["worst_relative_answer_error_impulsive"] <= 4.35e-5,
          "the impulsive cells within 4.3e-5")
    answers, covered = [], 0
    for k, r in enumerate(rows):
        v, d = float(r["speed"]), float(r["step"])
        if k % 48 == 0:
            label, optimum = ref.optimal(v, d)
            near(float(r["analytic_cost"]), optimum, 1e-8, f"analytic_cost at ({v}, {d})", True)
            check(r["analytic_label"] == label, f"analytic_label at ({v}, {d}): {r['analytic_label']}, reference {label}")
        if r["gait"] == r["analytic_label"] in ("walking", "pendular_running"):
            truth = float(r["analytic_cost"])
            answers.append(abs(float(r["answer"]) / truth - 1))
            covered += abs(float(r["answer"]) - truth) <= float(r["answer_error"])
    check(len(answers) == 281, f"{len(answers)} cells compared in map.csv")
    check(sum(e <= 1e-4 for e in answers) == 281, "281 within 1e-4")
    check(covered == 281, "the stated error covers the real one on 281, from map.csv")
    near(max(answers), summary["worst_relative_answer_error"], 1e-8, "worst recomputed from map.csv (10 digits)")


SLOPES_ARGS = ["slopes", "--speed", "0.5", "--step", "0.5", "--slopes", "-0.1,0,0.1", "--starts", "2",
               "--work-weights", "4,0.8333333333333334", "--out", "s"]


def slopes(gaitopt, work):
    """`gaitopt slopes` at (0.5, 0.5), G = -0.1, 0, 0.1, Margaria's weights: each row's optimum against
    the analytic one (the Python reference, collisional_slope_ref.py), S2a, S2b and S2c on the
    optimiser's numbers, the analytic curves, the passive slope, and the files it links."""
    import collisional_slope_ref as slope_ref

    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    p = run([gaitopt] + SLOPES_ARGS, cwd=work)
    check(p.returncode == 0, f"slopes exit status {p.returncode}: {p.stderr[-2000:]}")
    out = os.path.join(work, "s")
    with open(os.path.join(out, "slopes.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(out, "slopes_analytic.csv")) as f:
        curves = list(csv.DictReader(f))
    with open(os.path.join(out, "slopes.json")) as f:
        summary = json.load(f)
    b1, b2 = 4.0, 1 / 1.2
    check(summary["work_weights"] == [b1, b2], f"weights {summary['work_weights']}")
    check(summary["provenance"]["git_revision"] != "", "slopes.json records the git revision")
    check(len(rows) == 3 and [float(r["slope"]) for r in rows] == [-0.1, 0.0, 0.1], "three rows, in order")
    for r in rows:
        g = float(r["slope"])
        check(r["status"] == "converged", f"G = {g}: status {r['status']}")
        optimum, label, _ = slope_ref.optimal_pendular(0.5, 0.5, g, 16, 24)
        if g == 0:
            label, optimum = ref.optimal(0.5, 0.5)
        near(float(r["analytic_cost"]), optimum, 1e-8, f"G = {g}: analytic optimum against the reference")
        check(r["analytic_label"] == label, f"G = {g}: analytic label {r['analytic_label']}, reference {label}")
        scale = max(optimum, abs(math.sin(g)))
        # C_inf within 1e-3 of the analytic optimum, as on level ground (the tolerance).
        near(float(r["answer"]), optimum, 1e-3 * scale, f"G = {g}: C_inf {r['answer']} against the optimum {optimum}")
        near(float(r["relative_error"]), (float(r["answer"]) - optimum) / scale, 1e-8, f"G = {g}: relative_error")
        # S2a on the finest grid: W+ + W- = D sin G.
        near(float(r["net_work_per_distance"]), math.sin(g), 1e-8, f"G = {g}: net work per distance")
        # S2b: no gait below the bound (to the extrapolation's error); S2c on the finest grid and its fits.
        check(float(r["cost"]) >= max(0.0, math.sin(g)) - 1e-9, f"G = {g}: C below max(0, sin G)")
        near(float(r["lower_bound"]), max(0.0, math.sin(g)), 1e-12, f"G = {g}: lower bound")
        near(float(r["lower_bound_weighted"]), b1 * max(0.0, math.sin(g)) + b2 * max(0.0, -math.sin(g)), 1e-12,
             f"G = {g}: weighted lower bound")
        near(float(r["cost_weighted"]), (b1 + b2) * float(r["cost"]) - b2 * math.sin(g), 1e-8,
             f"G = {g}: C_w = (B1 + B2) C - B2 sin G on the finest grid")
        near(float(r["answer_weighted"]), (b1 + b2) * float(r["answer"]) - b2 * math.sin(g), 1e-6,
             f"G = {g}: the weighted answer against S2c on the answer")
        near(float(r["cost_negative"]), float(r["cost"]) - math.sin(g), 1e-8, f"G = {g}: |W-|/D = C - sin G")
        with open(os.path.join(out, r["gait_file"])) as f:
            gait = json.load(f)
        check(gait["slope"] == g and gait["problem"]["work_weights"] == [b1, b2], f"G = {g}: the gait file's problem")
        near(gait["cost"], float(r["cost"]), 1e-9, f"G = {g}: the gait file's cost", True)
    # The analytic curves: 241 samples over [-0.1, 0.1], never below the bound, the reference at G = 0.05.
    check(len(curves) == 241, f"{len(curves)} analytic samples")
    for c in curves:
        g = float(c["slope"])
        check(float(c["analytic_cost"]) >= max(0.0, math.sin(g)) - 1e-12, f"analytic cost below the bound at G = {g}")
    mid = next(c for c in curves if abs(float(c["slope"]) - 0.05) < 1e-12)
    near(float(mid["walking_cost"]), slope_ref.walking(0.5, 0.5, 0.05)["cost"], 1e-8, "walking at G = 0.05", True)
    near(float(mid["impulsive_running_cost"]), slope_ref.running(0.5, 0.5, 0.05)["cost"], 1e-10,
         "impulsive running at G = 0.05", True)
    # The walk's passive slope: the reference's push-off bisection; the least weighted cost: the
    # least C_w* on [-0.1, 0.1] lies between G_p and 0 (S21).
    point = summary["points"][0]
    gp = slope_ref.ref.bisect(lambda g: slope_ref.walking(0.5, 0.5, g)["pushoff"], -0.45, 0.0, 60)
    near(point["passive_slope"], gp, 1e-8, "passive slope against the reference")
    least = point["analytic_least_weighted"]
    check(gp < least["slope"] < 0 and not least["at_range_end"], f"least C_w at G = {least['slope']}")
    check(least["cost_weighted"] <= min(float(c["analytic_cost_weighted"]) for c in curves) + 1e-12,
          "the least C_w is no more than every sample's")
    best = min((r for r in rows), key=lambda r: float(r["answer_weighted"]))
    near(point["optimised_least_weighted"]["cost_weighted"], float(best["answer_weighted"]), 1e-9,
         "optimised least C_w is the least row's")
    check(os.path.getsize(os.path.join(out, "fig5_slope.png")) > 20000, "fig5_slope.png missing or tiny")


def main():
    command = sys.argv[1]
    if command == "collisional":
        collisional(sys.argv[2])
    elif command == "map":
        gait_map(sys.argv[2], sys.argv[3])
    elif command == "edited_gait":
        edited_gait(sys.argv[2], sys.argv[3], sys.argv[4])
    elif command == "report":
        report(sys.argv[2])
    elif command == "slopes":
        slopes(sys.argv[2], sys.argv[3])
    elif command == "default_map":
        default_map(sys.argv[2])
    else:
        sys.exit("unknown command " + command)
    if failures:
        sys.exit(1)
    print(f"{command}: every value within its tolerance")


if __name__ == "__main__":
    main()
