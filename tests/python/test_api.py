"""The package against the CLI on the same inputs: the same numbers to the last digit.

Run by ctest (python.api) with PYTHONPATH on the build tree's package and GAITOPT the program.
"""

import csv
import inspect
import json
import re
import subprocess
import threading
import time

import numpy as np
import pytest

import gaitopt
from conftest import WALK, cli, cli_error, without_run_details


def test_optimize_gives_the_clis_gait_file(walk, cli_walk):
    _, expected = cli_walk
    assert without_run_details(walk.data) == without_run_details(expected)
    assert walk.status == "converged" and walk.gait == "walking"
    assert walk.cost == expected["cost"]
    assert walk.cost_extrapolated == expected["cost_extrapolated"]
    assert walk.cost_extrapolated_quadratic is None  # two grids: no quadratic fit
    assert "gaitopt.optimize(speed=0.5, step=0.5" in walk.data["provenance"]["command"]
    assert walk.data["provenance"]["options"] == expected["provenance"]["options"]


def test_a_gaits_arrays_are_its_finest_grids_knots(walk, cli_walk):
    _, expected = cli_walk
    n = expected["problem"]["knots"]
    knots = expected["knots"]
    for name, key in [("time", "t"), ("leg_force", "F"), ("leg_length", "leg_length"),
                      ("leg_speed", "leg_speed")]:
        array = getattr(walk, name)
        assert array.shape == (n + 1,) and array.dtype == np.float64
        assert array.tolist() == knots[key]
    assert walk.state.shape == (n + 1, 4)
    assert walk.state[:, 1].tolist() == knots["y"]
    # The leg is the foot-to-mass distance: l = sqrt(x^2 + y^2) at every knot (foot at the origin).
    leg = np.hypot(walk.state[:, 0], walk.state[:, 1])
    np.testing.assert_allclose(leg, walk.leg_length, rtol=0, atol=1e-12)


def test_save_writes_the_clis_bytes_and_load_reads_them_back(walk, cli_walk, tmp_path):
    cli_path, expected = cli_walk
    path = tmp_path / "walk.json"
    walk.save(path)
    text = path.read_text()
    # The same layout as the CLI's file: strip the two provenance objects and the seconds, and
    # the texts are equal.
    saved = json.loads(text)
    assert without_run_details(saved) == without_run_details(expected)
    again = gaitopt.load(path)
    assert again.data == walk.data
    again.save(tmp_path / "again.json")
    assert (tmp_path / "again.json").read_text() == text
    assert text.endswith("}\n") and text.startswith('{\n "')
    # The CLI's own file, loaded and saved, is the same bytes.
    gaitopt.load(cli_path).save(tmp_path / "copy.json")
    assert (tmp_path / "copy.json").read_bytes() == cli_path.read_bytes()
    # An edited gait is refused as the CLI refuses its file, before anything is written.
    edited = gaitopt.Gait(dict(walk.data, cost=walk.data["cost"] * 1.01))
    with pytest.raises(ValueError, match="cost"):
        edited.save(tmp_path / "edited.json")
    assert not (tmp_path / "edited.json").exists()
    with pytest.raises(ValueError, match="path is empty"):
        walk.save("")
    # And the CLI reads what the package wrote.
    assert "periodicity residual" in cli("simulate", path).stdout
    cli_loaded = gaitopt.load(cli_path)
    assert cli_loaded.data == expected


def test_simulate_gives_the_clis_replay_report(cli_walk, tmp_path):
    cli_path, expected_gait = cli_walk
    report = tmp_path / "replay.json"
    cli("simulate", cli_path, "--steps", 2, "-o", report)
    expected = json.loads(report.read_text())
    replay = gaitopt.simulate(cli_path, steps=2)
    ours = dict(replay.data)
    expected_but_its_path = {k: v for k, v in expected.items() if k != "gait_file"}
    assert without_run_details(ours) == without_run_details(expected_but_its_path)
    assert replay.cost_mujoco == expected["cost_mujoco"]
    assert replay.periodicity_residual < 1e-9
    # MuJoCo's knot states of the first step against the optimiser's (docs/mujoco.md: ~1e-14).
    np.testing.assert_allclose(replay.knot_state, gaitopt.load(cli_path).state, rtol=0, atol=1e-9)
    # The trajectory: two steps of stance and flight, the mass above the ground, F = 0 in flight.
    assert replay.time.shape == replay.x.shape == replay.stance.shape == replay.leg_force.shape
    # Two steps of period D/V each; time runs on across a step's end (to round-off: each step's
    # clock restarts at k D/V).
    assert np.all(np.diff(replay.time) > -1e-12)
    assert replay.time[-1] == pytest.approx(2 * expected_gait["step"] / expected_gait["speed"], abs=1e-12)
    assert np.all(replay.y > 0)
    assert np.all(replay.leg_force[~replay.stance] == 0)


def test_collisional_gives_the_clis_json():
    for speed, step, slope in [(0.8, 1.3, 0.0), (0.5, 0.5, 0.0), (0.45, 0.65, -0.1), (1.1, 1.2, 0.2)]:
        expected = json.loads(cli("collisional", "--speed", speed, "--step", step, "--slope", slope).stdout)
        assert gaitopt.collisional(speed, step, slope=slope) == expected


def test_collisional_swing_cost_and_free_step_give_the_clis_json():
    expected = json.loads(cli("collisional", "--speed", 0.7, "--step", 1.0, "--swing-cost", "0.05,3").stdout)
    assert gaitopt.collisional(0.7, 1.0, swing_cost=(0.05, 3)) == expected
    expected = json.loads(cli("collisional", "--speed", 1.5, "--free-step", "0.2:1.8", "--swing-cost", "0.01").stdout)
    assert gaitopt.collisional(1.5, free_step=(0.2, 1.8), swing_cost=(0.01,)) == expected
    assert gaitopt.collisional(1.5, free_step="0.2:1.8", swing_cost=(0.01,)) == expected
    with pytest.raises(ValueError, match="free_step: the step length is what it finds; leave out step"):
        gaitopt.collisional(1.5, 1.0, free_step=True, swing_cost=(0.01,))


def test_optimize_free_step_finds_the_step_the_cli_finds(tmp_path):
    # D a decision variable: the D of the CLI's gait file, bit for bit.
    gait = gaitopt.optimize(0.5, free_step=True, swing_cost=(0.01,), knots=(8, 16), refine=0, solver="slsqp")
    cli("optimize", "--speed", 0.5, "--free-step", "--swing-cost", 0.01, "--knots", "8,16", "--refine", 0,
        "--solver", "slsqp", "-o", tmp_path / "free.json", "-q")
    printed = json.loads((tmp_path / "free.json").read_text())
    assert gait.step == printed["step"] and gait.data["free_step"]["step"] == printed["step"]
    assert abs(gait.step - gait.data["free_step"]["analytic"]["step"]) < 1e-2
    assert gait.data["problem"]["free_step"] == [0.05, 1.9]
    with pytest.raises(ValueError, match="free_step: the step length is what it finds; leave out step"):
        gaitopt.optimize(0.5, 0.5, free_step=True, swing_cost=(0.01,))
    with pytest.raises(ValueError, match="step: required .or free_step."):
        gaitopt.optimize(0.5)


def test_boundaries_give_the_clis_csv():
    steps = [0.2, 0.5, 0.95, 1.0, 1.4]
    printed = cli("boundaries", "--step-lengths", "0.2,0.5,0.95,1.0,1.4").stdout
    rows = list(csv.DictReader(printed.splitlines()))
    table = gaitopt.boundaries(steps)
    assert table["step"].tolist() == steps
    for key in ["walk_to_pendular", "pendular_to_impulsive", "walk_feasibility"]:
        # The CSV prints %.10g, and an empty field where the boundary does not exist.
        printed = ["" if np.isnan(v) else f"{v:.10g}" for v in table[key]]
        assert printed == [row[key] for row in rows], key
    # The same from the CLI's own range syntax, and on a slope.
    np.testing.assert_array_equal(gaitopt.boundaries("0.2:1.4:4")["step"], np.linspace(0.2, 1.4, 4))
    printed = cli("boundaries", "--steps", "0.5,1.0", "--slope", -0.1).stdout
    sloped = list(csv.DictReader(printed.splitlines()))
    ours = gaitopt.boundaries([0.5, 1.0], slope=-0.1)
    assert [f"{v:.10g}" for v in ours["walk_to_pendular"]] == [r["walk_to_pendular"] for r in sloped]


def read_csv_columns(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {name: [row[name] for row in rows] for name in rows[0]}


def test_map_gives_the_clis_map_csv(tmp_path):
    args = ["--speeds", "0.3,0.6,1.2", "--step-lengths", "0.5,1.0", "--knots", "8,16", "--curve-steps", "",
            "--no-figures", "--jobs", 2]
    cli("map", *args, "--out", tmp_path / "cli")
    expected = read_csv_columns(tmp_path / "cli" / "map.csv")
    table = gaitopt.map([0.3, 0.6, 1.2], [0.5, 1.0], knots=(8, 16), jobs=2, out=tmp_path / "py")
    ours = read_csv_columns(tmp_path / "py" / "map.csv")
    assert set(table) == set(expected)
    for name, column in expected.items():
        if name != "seconds":
            assert ours[name] == column, name
    # The arrays are the file's columns: numbers as parsed, labels as text, flags as bools.
    assert table["speed"].tolist() == [0.3, 0.6, 1.2, 0.3, 0.6, 1.2]
    np.testing.assert_array_equal(table["cost"], [float(v) if v else np.nan for v in expected["cost"]])
    assert table["gait"].tolist() == expected["gait"]
    assert table["walking_feasible"].tolist() == [v == "true" for v in expected["walking_feasible"]]
    assert table["iterations"].tolist() == [int(v) for v in expected["iterations"]]
    # out=None: the same map from a temporary directory, removed afterwards.
    again = gaitopt.map("0.3,0.6,1.2", "0.5,1.0", knots=(8, 16), jobs=1)
    np.testing.assert_array_equal(again["cost"], table["cost"])


def test_render_writes_the_clis_video(cli_walk, tmp_path):
    cli_path, _ = cli_walk
    expected = cli("render", cli_path, "-o", tmp_path / "cli.mp4", "--steps", 1, "--width", 160,
                   "--height", 120, "--fps", 10).stdout.strip()
    line = gaitopt.render(cli_path, tmp_path / "py.mp4", steps=1, width=160, height=120, fps=10,
                          still=tmp_path / "py.png")
    assert line.split(": ", 1)[1].split(", still")[0] == expected.split(": ", 1)[1]
    frames = int(line.split(": ")[1].split()[0])
    probed = subprocess.run(["ffprobe", "-v", "error", "-count_frames", "-select_streams", "v:0",
                             "-show_entries", "stream=nb_read_frames,width,height", "-of", "json",
                             str(tmp_path / "py.mp4")], capture_output=True, text=True, check=True)
    stream = json.loads(probed.stdout)["streams"][0]
    assert (int(stream["nb_read_frames"]), stream["width"], stream["height"]) == (frames, 160, 120)
    assert (tmp_path / "py.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


WALK_FLAGS = ["--speed", 0.5, "--step", 0.5]

# The flags whose Python keyword is not the flag with its dashes as underscores.
RENAMED_FLAGS = {"--ipopt-option": "ipopt_options", "--step-lengths": "steps", "--no-figures": "figures"}


def python_named(message, subcommand):
    """The CLI's message as the package words it: each --flag as the Python keyword."""
    renamed = dict(RENAMED_FLAGS, **({"--output": "path", "-o": "path"} if subcommand == "render" else {}))
    return re.sub(r"(?<![\w-])(--[a-z][a-z0-9-]*|-o\b)",
                  lambda m: renamed.get(m.group(1), m.group(1)[2:].replace("-", "_")), message)


@pytest.mark.parametrize("call, flags", [
    (lambda: gaitopt.optimize(-1, 0.5), ["optimize", "--speed", -1, "--step", 0.5]),
    (lambda: gaitopt.optimize(0.5, 2.5), ["optimize", "--speed", 0.5, "--step", 2.5]),
    (lambda: gaitopt.optimize(0.5, 0.5, knots=(8, 1)), ["optimize", *WALK_FLAGS, "--knots", "8,1"]),
    (lambda: gaitopt.optimize(0.5, 0.5, knots=(16, 8)), ["optimize", *WALK_FLAGS, "--knots", "16,8"]),
    (lambda: gaitopt.optimize(0.5, 0.5, max_knots=16), ["optimize", *WALK_FLAGS, "--max-knots", 16]),
    (lambda: gaitopt.map([0.5], [1.0], knots=(8, 8)), ["map", "--speeds", "0.5", "--step-lengths", "1.0",
                                                      "--knots", "8,8"]),
    (lambda: gaitopt.optimize(0.5, 0.5, starts=0), ["optimize", *WALK_FLAGS, "--starts", 0]),
    (lambda: gaitopt.optimize(0.5, 0.5, solver="snopt"), ["optimize", *WALK_FLAGS, "--solver", "snopt"]),
    (lambda: gaitopt.optimize(0.5, 0.5, work_weights=(1, 2, 3)),
     ["optimize", *WALK_FLAGS, "--work-weights", "1,2,3"]),
    (lambda: gaitopt.collisional(0.5, 0.5, slope=0.7), ["collisional", *WALK_FLAGS, "--slope", 0.7]),
    (lambda: gaitopt.boundaries([0.5, 2.5]), ["boundaries", "--steps", "0.5,2.5"]),
    (lambda: gaitopt.map([0.01], [1.0]), ["map", "--speeds", "0.01", "--step-lengths", "1.0"]),
    (lambda: gaitopt.map([0.5], [1.0], piece_length=-1), ["map", "--speeds", "0.5", "--step-lengths", "1.0",
                                                          "--piece-length", -1]),
])
def test_bad_arguments_raise_value_error_with_the_clis_message(call, flags, tmp_path, monkeypatch):
    # The CLI's message, each flag in it named as the Python keyword (python_named).
    monkeypatch.chdir(tmp_path)
    expected = python_named(cli_error(*flags), flags[0])
    with pytest.raises(ValueError) as raised:
        call()
    assert str(raised.value) == expected
    assert "--" not in str(raised.value)
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_bad_gaits_and_replay_arguments_raise_value_error(walk, cli_walk, tmp_path):
    cli_path, expected = cli_walk
    with pytest.raises(FileNotFoundError, match="missing.json"):
        gaitopt.load(tmp_path / "missing.json")
    edited = dict(expected, cost=expected["cost"] * 1.01)
    (tmp_path / "edited.json").write_text(json.dumps(edited))
    message = cli_error("simulate", tmp_path / "edited.json")
    with pytest.raises(ValueError) as raised:
        gaitopt.load(tmp_path / "edited.json")
    assert str(raised.value) == message
    assert str(raised.value).startswith(f"{tmp_path / 'edited.json'}: ")
    for call, flags in [(lambda: gaitopt.simulate(walk, timestep=1.0), ["--timestep", 1.0]),
                        (lambda: gaitopt.simulate(walk, steps=0), ["--steps", 0]),
                        (lambda: gaitopt.simulate(walk, model=tmp_path / "none.xml"),
                         ["--model", tmp_path / "none.xml"])]:
        expected_message = python_named(cli_error("simulate", cli_path, *flags), "simulate")
        with pytest.raises(ValueError) as raised:
            call()
        assert str(raised.value) == expected_message
    with pytest.raises(ValueError, match="does not exist"):
        gaitopt.render(walk, tmp_path / "missing" / "walk.mp4")
    with pytest.raises(ValueError, match="camera"):
        gaitopt.render(walk, tmp_path / "walk.mp4", camera="overhead")
    with pytest.raises(ValueError, match="expected a Gait"):
        gaitopt.simulate(42)
    assert not (tmp_path / "walk.mp4").exists()


def test_a_failed_solve_is_a_gait_without_a_cost(tmp_path):
    # 40 evaluations cannot converge at N = 8 (300 + 40 N is the default): NLopt's maxeval.
    failed = gaitopt.optimize(0.5, 0.5, knots=(8,), starts=1, max_evaluations=40, solver="slsqp")
    done = cli("optimize", *WALK_FLAGS, "--knots", 8, "--starts", 1, "--max-evaluations", 40, "--solver", "slsqp",
               check=False)
    assert done.returncode == 4 and "cost C            none" in done.stdout
    assert failed.status == "failed" and not failed.converged
    assert failed.cost is None and failed.cost_extrapolated is None and failed.answer is None
    assert "cost=None" in repr(failed)
    with pytest.raises(RuntimeError, match="not written: the solve failed"):
        failed.save(tmp_path / "failed.json")
    assert not (tmp_path / "failed.json").exists()
    with pytest.raises(ValueError, match="no gait to replay"):
        gaitopt.simulate(failed)
    # Infeasible: the leg cannot hold the body up with F <= 0.5 (cli.infeasible_bound).
    infeasible = gaitopt.optimize(0.5, 0.5, knots=(8,), starts=2, force_max=0.5)
    assert infeasible.status == "infeasible" and infeasible.cost is None
    with pytest.raises(RuntimeError, match="ended infeasible"):
        infeasible.save(tmp_path / "infeasible.json")


def test_optimize_runs_without_the_gil():
    # While optimize runs on another Python thread, this one keeps running Python: its longest
    # pause is Python's switch interval (5 ms), not the solve (~1 s). A call that held the GIL
    # would stop this loop for its whole length.
    result = {}

    def solve():
        t0 = time.monotonic()
        result["gait"] = gaitopt.optimize(0.7, 1.0, knots=(16, 32), jobs=1)
        result["seconds"] = time.monotonic() - t0

    worker = threading.Thread(target=solve)
    longest_pause, last = 0.0, time.monotonic()
    worker.start()
    while worker.is_alive():
        now = time.monotonic()
        longest_pause, last = max(longest_pause, now - last), now
    worker.join()
    assert result["gait"].converged
    assert result["seconds"] > 0.2  # long enough to tell the two apart
    assert longest_pause < result["seconds"] / 4, (longest_pause, result["seconds"])


def test_versions_name_the_libraries(walk):
    versions = gaitopt.versions()
    assert versions == walk.data["provenance"]["versions"]
    assert {"gaitopt", "mujoco", "nlopt", "eigen"} <= set(versions)


@pytest.mark.skipif("ipopt" not in gaitopt.versions(), reason="this build has no IPOPT")
def test_ipopt_and_its_options_give_the_clis_gait_file(tmp_path):
    path = tmp_path / "ipopt.json"
    cli("optimize", *WALK_FLAGS, "--knots", 6, "--starts", 1, "--solver", "ipopt", "--ipopt-option",
        "max_iter=500", "-o", path)
    expected = json.loads(path.read_text())
    for options in [{"max_iter": 500}, ["max_iter=500"]]:
        gait = gaitopt.optimize(0.5, 0.5, knots=(6,), starts=1, solver="ipopt", ipopt_options=options)
        assert without_run_details(gait.data) == without_run_details(expected)
        assert gait.data["provenance"]["options"]["solver_settings"]["options"] == {"max_iter": "500"}


@pytest.mark.parametrize("call, message", [
    (lambda: gaitopt.optimize("0.5", 0.5), "speed = '0.5': expected a number"),
    (lambda: gaitopt.optimize(0.5, 0.5, starts=1.0), "starts = 1.0: expected an integer"),
    (lambda: gaitopt.optimize(0.5, 0.5, seed=-1), "seed = -1: must be an integer in"),
    (lambda: gaitopt.optimize(0.5, 0.5, knots="8,16"), "knots = '8,16': expected a list"),
    (lambda: gaitopt.optimize(0.5, 0.5, jobs=2.7), "jobs = 2.7: expected an integer"),
    (lambda: gaitopt.optimize(0.5, 0.5, ipopt_options="bogus"), "ipopt_options bogus"),
    (lambda: gaitopt.boundaries([]), "steps: at least one value is needed"),
    (lambda: gaitopt.map([], [0.5]), "speeds: at least one value is needed"),
    (lambda: gaitopt.map([0.5], [0.5], curve_steps="x"), "curve_steps"),
    (lambda: gaitopt.simulate(gaitopt.Gait({"status": "converged"})), "gait: "),
    (lambda: gaitopt.render(gaitopt.Gait({"status": "converged"}), ""), "path = '': expected a file path"),
])
def test_wrong_types_and_empty_lists_raise_value_error_naming_the_argument(call, message):
    with pytest.raises(ValueError) as raised:
        call()
    assert message in str(raised.value)


def test_numpy_numbers_generators_and_paths_are_accepted(tmp_path):
    gait = gaitopt.optimize(np.float64(0.5), np.float32(0.5), knots=(n for n in [6]), starts=np.int64(1),
                            work_weights=np.array([1.0, 0.0]))
    assert gait.converged and gait.data["problem"]["knots"] == 6
    gait.save(tmp_path / "walk.json")
    assert gaitopt.load(str(tmp_path / "walk.json")).data == gait.data
    table = gaitopt.map(np.array([0.4, 0.6]), 0.5, knots=[6], starts=1, curve_steps=None, out=tmp_path / "map")
    assert table["speed"].tolist() == [0.4, 0.6] and table["step"].tolist() == [0.5, 0.5]


# Every bound subcommand's Python function (plot, slopes and run have none).
FUNCTIONS = {"optimize": gaitopt.optimize, "simulate": gaitopt.simulate, "render": gaitopt.render,
             "collisional": gaitopt.collisional, "boundaries": gaitopt.boundaries, "map": gaitopt.map}
# The flags that make no sense as a keyword, and why: each function returns its result as an
# object where the CLI writes a file or runs a second subcommand.
NOT_KEYWORDS = {
    ("optimize", "--output"): "optimize returns a Gait; Gait.save(path) writes the gait file",
    ("optimize", "--simulate"): "gaitopt.simulate(gait) replays the returned Gait",
    ("optimize", "--report"): "gaitopt.simulate(gait) returns the Replay, its .data the report",
    ("simulate", "--output"): "simulate returns a Replay, its .data the report -o writes",
    ("boundaries", "--output"): "boundaries returns the table as a dict of arrays",
    ("render", "--output"): "render's `path`, its required second argument: the MP4 to write",
    ("map", "--no-figures"): "figures=False, Python's default (the CLI's is to draw them)",
}


def cli_flags(subcommand):
    """`gaitopt SUBCOMMAND --help`'s options and positionals: a list of (names, ...) alias groups."""
    groups = []
    section = None
    for line in cli(subcommand, "--help").stdout.splitlines():
        if line and not line.startswith(" "):
            section = line.rstrip(":")
            continue
        words = line.split()
        if not words or section not in ("Options", "Positionals") or not line.startswith("  ") \
                or line.startswith("   "):
            continue
        names = [re.sub(r"\{.*\}$", "", name) for name in words[0].split(",")]
        if section == "Options" and not all(name.startswith("-") for name in names):
            continue
        groups.append(names)
    return groups


@pytest.mark.parametrize("subcommand", sorted(FUNCTIONS))
def test_every_cli_flag_is_a_keyword_of_the_python_function(subcommand):
    keywords = set(inspect.signature(FUNCTIONS[subcommand]).parameters)
    groups = cli_flags(subcommand)
    assert any("--speed" in g or "--steps" in g or "gait" in g for g in groups), groups  # the parse worked
    missing = []
    for names in groups:
        if "--help" in names:
            continue
        long_names = [n for n in names if n.startswith("--") or not n.startswith("-")]
        if any((subcommand, n) in NOT_KEYWORDS for n in long_names):
            continue
        as_keywords = {RENAMED_FLAGS.get(n, n.lstrip("-").replace("-", "_")) for n in long_names}
        if not as_keywords & keywords:
            missing.append(",".join(names))
    assert missing == [], f"gaitopt {subcommand}'s flags without a keyword in Python: {missing}"


@pytest.mark.parametrize("call, starts", [
    (lambda: gaitopt.optimize(float("nan"), 0.5), "speed = nan"),
    (lambda: gaitopt.optimize(0.5, 2.5), "step = 2.5"),
    (lambda: gaitopt.optimize(0.5, 0.5, knots=(8, 1)), "knots"),
    (lambda: gaitopt.optimize(0.5, 0.5, work_weights=(1, 2, 3)), "work_weights: "),
    (lambda: gaitopt.optimize(0.5, 0.5, ipopt_options="bogus"), "ipopt_options bogus"),
    (lambda: gaitopt.map([0.5], "x"), "steps"),
    (lambda: gaitopt.map([0.5], [2.5]), "steps"),
    (lambda: gaitopt.boundaries("1:0:x"), "steps"),
])
def test_errors_name_the_python_argument_not_the_cli_flag(call, starts):
    with pytest.raises(ValueError) as raised:
        call()
    message = str(raised.value)
    assert message.startswith(starts), message
    assert "--" not in message and "step-lengths" not in message and "ipopt-option" not in message, message


def test_a_missing_gait_file_raises_file_not_found_and_a_directory_is_a_directory_error(tmp_path):
    missing = tmp_path / "missing.json"
    for call in [lambda: gaitopt.load(missing), lambda: gaitopt.load(str(missing)),
                 lambda: gaitopt.simulate(missing), lambda: gaitopt.render(missing, tmp_path / "walk.mp4")]:
        with pytest.raises(FileNotFoundError) as raised:
            call()
        assert str(missing) in str(raised.value) and raised.value.filename == str(missing)
    for call in [lambda: gaitopt.load(tmp_path), lambda: gaitopt.simulate(tmp_path),
                 lambda: gaitopt.render(str(tmp_path), tmp_path / "walk.mp4")]:
        with pytest.raises(IsADirectoryError) as raised:
            call()
        assert str(tmp_path) in str(raised.value) and "directory" in str(raised.value)
    assert list(tmp_path.iterdir()) == []


def test_quiet_prints_nothing(capfd, tmp_path):
    gaitopt.map([0.4], [0.5], knots=(6,), starts=1, jobs=1, out=tmp_path / "loud")
    assert capfd.readouterr().out != ""  # the map prints its summary...
    gaitopt.map([0.4], [0.5], knots=(6,), starts=1, jobs=1, out=tmp_path / "quiet", quiet=True)
    gait = gaitopt.optimize(0.5, 0.5, knots=(6,), starts=1, jobs=1, quiet=True)
    printed = capfd.readouterr()
    assert (printed.out, printed.err) == ("", "")  # ...and nothing with quiet=True
    assert gait.converged
    gaitopt.optimize(0.5, 0.5, knots=(6,), starts=1, jobs=1)
    printed = capfd.readouterr()
    assert (printed.out, printed.err) == ("", "")  # optimize prints nothing either way
