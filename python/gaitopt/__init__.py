"""gaitopt: least-work periodic gaits of a point mass on a massless telescoping leg.

After Srinivasan & Ruina, "Computer optimization of a minimal biped model discovers walking and
running", Nature 439, 72-75 (2006). Units everywhere: m = g = l_max = 1 (V = v/sqrt(g l_max),
D = d/l_max, forces in body weights, times in sqrt(l_max/g)).

The same C++ code as the `gaitopt` command line, with the same numbers:

    optimize(speed, step, ...) -> Gait      the least-work gait at (V, D)    (gaitopt optimize)
    load(path) -> Gait, Gait.save(path)     gait files                       (docs/gait-file.md)
    simulate(gait, ...) -> Replay           a MuJoCo replay                  (gaitopt simulate)
    render(gait, path, ...)                 an MP4 (and a PNG) off-screen    (gaitopt render)
    collisional(speed, step) -> dict        the analytic collisional gaits   (gaitopt collisional)
    boundaries(steps) -> dict of arrays     the analytic map's boundaries    (gaitopt boundaries)
    map(speeds, steps, ...) -> dict         the gait map, map.csv's columns  (gaitopt map)

Bad arguments raise ValueError with the CLI's message, the flags in it named as this package's
keywords ("speed = nan: ...", not "--speed = nan: ..."; "--step-lengths" is map's `steps`,
"--ipopt-option" `ipopt_options`); a gait file that does not exist raises FileNotFoundError, a
directory in its place IsADirectoryError; a failure of the environment (ffmpeg missing or
failing, a file that cannot be written, a figure script failing: the CLI's exit status 1) raises
OSError; a solver or MuJoCo failure raises RuntimeError. Long calls release the GIL, and Ctrl-C
stops optimize, map, simulate and render within a second (KeyboardInterrupt; a map's directory
then resumes; a video leaves no file).
"""

import json
import operator
import os
import re
import sys
import tempfile
import warnings as _warnings

from . import _gaitopt
from ._gait import Gait, Replay, load
from ._map import read_map_csv

__all__ = ["optimize", "Gait", "load", "simulate", "Replay", "render", "collisional", "boundaries", "map",
           "versions"]

_OPTIMIZE = _gaitopt.OptimizeArgs()
_MAP = _gaitopt.MapArgs()
_SIMULATE = _gaitopt.SimulateArgs()
_RENDER = _gaitopt.RenderArgs()


def versions():
    """gaitopt's version and those of every library it was built against, as gait files record them."""
    return json.loads(_gaitopt.versions())


def _command(name, arguments):
    """The call as provenance records it, in place of the CLI's command line."""
    shown = ", ".join(f"{k}={v!r}" for k, v in arguments.items())
    return f"gaitopt.{name}({shown}) [Python {sys.version.split()[0]}]"


# The CLI's flags that are not their Python keyword with dashes as underscores, by function.
_RENAMED = {
    "optimize": {"--ipopt-option": "ipopt_options"},
    "map": {"--ipopt-option": "ipopt_options", "--step-lengths": "steps", "--no-figures": "figures"},
    "boundaries": {"--step-lengths": "steps"},
    "render": {"--output": "path", "-o": "path"},
}
_FLAG = re.compile(r"(?<![\w-])(--[a-z][a-z0-9-]*|-o\b)")


def _python_names(message, function):
    """The CLI's message with each flag it names as the Python keyword of `function`:
    "--speed = nan: ..." -> "speed = nan: ...", map's "--step-lengths" -> "steps"."""
    renamed = _RENAMED.get(function, {})
    return _FLAG.sub(lambda m: renamed.get(m.group(1), m.group(1).lstrip("-").replace("-", "_")), message)


def _call(function, *args):
    """_gaitopt.FUNCTION(*args), its ValueError (bad input, the CLI's message) naming the Python keywords."""
    try:
        return getattr(_gaitopt, function)(*args)
    except ValueError as e:
        raise ValueError(_python_names(str(e), function)) from None


def _number(name, value):
    """A real number argument as a float; ValueError naming the argument otherwise."""
    if isinstance(value, (bool, str, bytes, complex)):
        raise ValueError(f"{name} = {value!r}: expected a number")
    try:
        return float(value)  # also a NumPy scalar or 0-d array
    except (TypeError, ValueError):
        raise ValueError(f"{name} = {value!r}: expected a number") from None


def _integer(name, value):
    """An integer argument (int or NumPy integer, not a float); ValueError otherwise."""
    if isinstance(value, bool):
        raise ValueError(f"{name} = {value!r}: expected an integer")
    try:
        return operator.index(value)
    except TypeError:
        raise ValueError(f"{name} = {value!r}: expected an integer") from None


def _seed(seed):
    seed = _integer("seed", seed)
    if not 0 <= seed < 2**64:
        raise ValueError(f"seed = {seed}: must be an integer in [0, 2^64)")
    return seed


def _sequence(name, values, convert):
    """A list argument (a scalar counts as a list of one), each item converted."""
    if isinstance(values, str):
        raise ValueError(f"{name} = {values!r}: expected a list of numbers")
    try:
        items = list(values)
    except TypeError:  # a scalar, a NumPy scalar or a 0-d array
        items = [values]
    return [convert(name, v) for v in items]


def _values(name, values):
    """Numbers as the CLI's a,b,c (exact: repr round-trips), or a start:stop:count text as it is."""
    if isinstance(values, str):
        return values
    items = _sequence(name, values, _number)
    if not items:
        raise ValueError(f"{name}: at least one value is needed")
    return ",".join(repr(v) for v in items)


def _jobs(jobs):
    """Threads; None (or 0, as the CLI's --jobs 0): all cores."""
    return 0 if jobs is None else _integer("jobs", jobs)


def _ipopt_options(options):
    """IPOPT's options as the CLI's NAME=VALUE texts, from a dict, one such text or a list of them."""
    if options is None:
        return []
    if isinstance(options, str):
        return [options]
    if isinstance(options, dict):
        return [f"{name}={value}" for name, value in options.items()]
    return [str(option) for option in options]


def _path(name, path, optional=False):
    if path is None and optional:
        return ""
    if not isinstance(path, (str, os.PathLike)) or str(path) == "":
        raise ValueError(f"{name} = {path!r}: expected a file path")
    return os.fspath(path)


def optimize(speed, step=None, knots=tuple(_OPTIMIZE.knots), starts=_OPTIMIZE.starts, seed=_OPTIMIZE.seed,
             force_max=_OPTIMIZE.force_max, force_min=_OPTIMIZE.force_min, min_stance=_OPTIMIZE.min_stance,
             end_refinement=_OPTIMIZE.end_refinement, smoothing=_OPTIMIZE.smoothing,
             smoothing_speed=_OPTIMIZE.smoothing_speed, slope=_OPTIMIZE.slope,
             work_weights=tuple(_OPTIMIZE.work_weights), swing_cost=tuple(_OPTIMIZE.swing_cost),
             refine=_OPTIMIZE.refine, max_knots=_OPTIMIZE.max_knots, max_evaluations=_OPTIMIZE.max_evaluations,
             solver=_OPTIMIZE.solver, ipopt_options=None, jobs=None, quiet=False, free_step=None,
             tendon_stiffness=_OPTIMIZE.tendon_stiffness):
    """The least-positive-work periodic gait at speed V and step length D (`gaitopt optimize`).

    speed, step: V and D along the ground (D in (0, 2)). free_step: instead of step, D a decision
    variable in (A, B) or "A:B" (True: 0.05:1.9), chosen by the objective with swing_cost
    (docs/swing-cost.md, "The free step"); the Gait's step is the D found. knots: the grids N solved, coarse to fine;
    starts: seeded starts on the coarsest (walking-, running-, pendular-like, then random from
    `seed`), each optimum they find (a basin) warm-started onto every finer grid. force_max, force_min: bounds on the leg force [body
    weights]; min_stance: the shortest stance. end_refinement: m of (T11), the grid intervals at
    each end of the stance halved toward it (0: the paper's even grid). smoothing, smoothing_speed:
    c and V_s of the smoothed positive work (T4). slope: G [rad], positive uphill. work_weights:
    B1, B2 of C_w = (B1 W+ + B2 |W-|)/D. swing_cost: (c,) or (c, k) of the leg-swing cost
    C_swing = c (V/D)^k / V (k = 4 where not given; docs/swing-cost.md). tendon_stiffness: k of a
    linear tendon in series with the muscle, the cost the muscle's work (math.inf, the default: the
    paper's rigid leg; docs/tendon.md). refine: grids 2N are added, up to max_knots, while the
    linear and quadratic C_inf differ by more than this (0: off). max_evaluations: per solve (0:
    300 + 40 N). solver: "auto" (IPOPT where the build has it, SLSQP where IPOPT fails), "slsqp"
    (NLopt, the paper's single shooting) or "ipopt" (sparse multiple shooting), with ipopt_options by IPOPT's names ({name: value}, or ["name=value", ...]).
    jobs: threads (None: all cores); the result does not depend on it. quiet: the CLI's -q;
    optimize prints nothing either way (no summary; the warnings are RuntimeWarnings).

    The CLI's -o is Gait.save, its --simulate and --report simulate(gait) and its Replay.

    Returns a Gait; a solve that did not converge is a Gait whose status says so and whose costs
    are None. Warnings (OptimizeWarnings) are issued as RuntimeWarning, the flags they name as
    keywords (Gait.warnings keeps the file's text).
    """
    a = _gaitopt.OptimizeArgs()
    a.speed = _number("speed", speed)
    a.step = float("nan") if step is None else _number("step", step)
    _free_step_args(a, free_step)
    a.knots, a.starts = _sequence("knots", knots, _integer), _integer("starts", starts)
    a.seed = _seed(seed)
    a.force_max, a.force_min = _number("force_max", force_max), _number("force_min", force_min)
    a.min_stance = _number("min_stance", min_stance)
    a.end_refinement = _integer("end_refinement", end_refinement)
    a.smoothing = _number("smoothing", smoothing)
    a.smoothing_speed = _number("smoothing_speed", smoothing_speed)
    a.slope, a.work_weights = _number("slope", slope), _sequence("work_weights", work_weights, _number)
    a.swing_cost = _sequence("swing_cost", swing_cost, _number)
    a.tendon_stiffness = _number("tendon_stiffness", tendon_stiffness)
    a.refine, a.max_knots = _number("refine", refine), _integer("max_knots", max_knots)
    a.max_evaluations = _integer("max_evaluations", max_evaluations)
    a.solver, a.ipopt_options, a.jobs = str(solver), _ipopt_options(ipopt_options), _jobs(jobs)
    called = dict(speed=a.speed, step=a.step, knots=tuple(a.knots), starts=a.starts, seed=a.seed,
                  force_max=a.force_max, force_min=a.force_min, min_stance=a.min_stance,
                  end_refinement=a.end_refinement, smoothing=a.smoothing, smoothing_speed=a.smoothing_speed,
                  slope=a.slope, work_weights=tuple(a.work_weights), swing_cost=tuple(a.swing_cost),
                  refine=a.refine, max_knots=a.max_knots,
                  max_evaluations=a.max_evaluations, solver=a.solver, ipopt_options=a.ipopt_options,
                  jobs=jobs, quiet=bool(quiet))
    if a.free_step:
        called.pop("step")
        called["free_step"] = a.free_step_range
    if a.tendon_stiffness != float("inf"):
        called["tendon_stiffness"] = a.tendon_stiffness
    gait = Gait(json.loads(_call("optimize", a, _command("optimize", called))))
    for w in gait.warnings:
        _warnings.warn(_python_names(w, "optimize"), RuntimeWarning, stacklevel=2)
    return gait


def _free_step_args(a, free_step):
    # free_step: None or False (D fixed), True (the default range), (A, B) or "A:B".
    if free_step is not None and free_step is not False:
        a.free_step = True
        if free_step is not True:
            a.free_step_range = free_step if isinstance(free_step, str) else ":".join(
                repr(_number("free_step", x)) for x in free_step)


def _gait_text(gait):
    if isinstance(gait, (str, os.PathLike)):
        gait = load(gait)
    if not isinstance(gait, Gait):
        raise ValueError(f"gait: expected a Gait or a gait file's path, got {type(gait).__name__}")
    if not gait.converged:
        raise ValueError(f"gait: the solve {gait.status}: there is no gait to replay or render")
    return json.dumps(gait.data, allow_nan=False)


def simulate(gait, steps=_SIMULATE.steps, timestep=_SIMULATE.timestep, model=None):
    """Replays a gait in MuJoCo (`gaitopt simulate`): periodicity, work and stability.

    gait: a Gait or a gait file's path (FileNotFoundError where nothing is there, IsADirectoryError
    for a directory). steps: gait steps replayed; timestep: the largest RK4 step
    (each grid interval gets a whole number). model: an MJCF file (None: the shipped
    models/point_mass_leg.xml). Returns a Replay.
    """
    a = _gaitopt.SimulateArgs()
    a.steps, a.timestep = _integer("steps", steps), _number("timestep", timestep)
    a.model = _path("model", model, optional=True)
    called = dict(steps=a.steps, timestep=a.timestep, model=model)
    text, knot_state, trajectory = _call("simulate", a, _gait_text(gait), _command("simulate", called))
    return Replay(json.loads(text), knot_state, trajectory)


def render(gait, path, steps=_RENDER.steps, width=_RENDER.width, height=_RENDER.height, fps=_RENDER.fps,
           still=None, slowmo=_RENDER.slowmo, camera=_RENDER.camera, model=None):
    """Renders a gait off-screen to an MP4 at `path` (`gaitopt render`), and a stroboscopic PNG at `still`.

    steps: gait steps shown; width, height: pixels (even); fps: frames per second; slowmo: video
    seconds per time unit sqrt(l_max/g) (0: per gait); camera: "follow" or "fixed". Needs ffmpeg.
    gait: a Gait or a gait file's path, as simulate's. Returns the line `gaitopt render` prints.
    """
    a = _gaitopt.RenderArgs()
    a.output, a.still = _path("path", path), _path("still", still, optional=True)
    a.steps, a.fps = _integer("steps", steps), _integer("fps", fps)
    a.width, a.height = _integer("width", width), _integer("height", height)
    a.slowmo, a.camera, a.model = _number("slowmo", slowmo), str(camera), _path("model", model, optional=True)
    return _call("render", a, _gait_text(gait))


def collisional(speed, step=None, slope=0.0, swing_cost=(0.0,), free_step=None):
    """The collisional gaits' costs at (V, D) on slope G (`gaitopt collisional`, docs/collisional.md).

    A dict: walking, impulsive_running, pendular_running (cost, feasibility and geometry each),
    flat_walking, passive_walking, optimal (the cheapest gait's label), swing_cost (c, k, C_swing
    and the optimum with it) and more on a slope. swing_cost: (c,) or (c, k). free_step: instead of
    step, a range (A, B) or "A:B" (True: the default 0.05:1.9), and the dict is the step length each
    gait would choose there with the swing cost (docs/swing-cost.md).
    """
    a = _gaitopt.CollisionalArgs()
    a.speed, a.slope = _number("speed", speed), _number("slope", slope)
    a.step = 0.0 if step is None else _number("step", step)
    a.swing_cost = _sequence("swing_cost", swing_cost, _number)
    _free_step_args(a, free_step)
    return json.loads(_call("collisional", a))


def boundaries(steps, slope=0.0, jobs=None):
    """The analytic gait map's boundaries at each step length D (`gaitopt boundaries`).

    steps: a list of D, or "start:stop:count". A dict of arrays: step, walk_to_pendular (the speed
    where walking stops being optimal), pendular_to_impulsive, walk_feasibility (NaN where a
    boundary does not exist at that D).
    """
    a = _gaitopt.BoundariesArgs()
    a.steps, a.slope, a.jobs = _values("steps", steps), _number("slope", slope), _jobs(jobs)
    return _call("boundaries", a)


def map(speeds, steps, knots=tuple(_MAP.knots), starts=_MAP.starts, refine=_MAP.refine,
        max_knots=_MAP.max_knots, force_max=_MAP.force_max, smoothing=_MAP.smoothing, smoothing_speed=_MAP.smoothing_speed,
        end_refinement=_MAP.end_refinement, slope=_MAP.slope, swing_cost=tuple(_MAP.swing_cost), seed=_MAP.seed,
        curve_steps=(),
        piece_length=_MAP.piece_length, solver=_MAP.solver, ipopt_options=None, figures=False, out=None,
        jobs=None, quiet=False, tendon_stiffness=_MAP.tendon_stiffness):
    """The optimiser's gait map over (V, D) next to the analytic one (`gaitopt map`).

    speeds, steps: lists, or "start:stop:count" as the CLI takes them. Each D's speeds are solved
    as a chain, each cell warm-started from its neighbour (piece_length > 0 cuts the chains).
    curve_steps: the D of Fig. 4's curves, solved too (the CLI's default is 0.5, 1.0; here none).
    The other arguments are optimize's (tendon_stiffness: docs/tendon.md). figures: draw fig3_map.png and fig4_costs.png into out.
    quiet: print nothing (no progress, no summary: MapArgs.quiet, which the C++ map honours).

    out: the map's directory (cells.jsonl, map.csv, summary.json, ...; docs/gait-map.md). A map
    left unfinished there, by Ctrl-C or otherwise, is resumed with the same arguments. None: a
    temporary directory, removed afterwards.

    Returns map.csv's columns as a dict of arrays, one row per cell (step length major): floats
    (NaN where empty, as the costs of a cell that did not converge), bools for the flags, strings
    for the labels, statuses and knots.
    """
    a = _gaitopt.MapArgs()
    a.speeds, a.steps = _values("speeds", speeds), _values("steps", steps)
    no_curves = curve_steps is None or (not isinstance(curve_steps, str)
                                        and not _sequence("curve_steps", curve_steps, _number))
    a.curve_steps = "" if no_curves else _values("curve_steps", curve_steps)
    a.knots, a.starts = _sequence("knots", knots, _integer), _integer("starts", starts)
    a.refine, a.max_knots = _number("refine", refine), _integer("max_knots", max_knots)
    a.force_max = _number("force_max", force_max)
    a.smoothing = _number("smoothing", smoothing)
    a.smoothing_speed = _number("smoothing_speed", smoothing_speed)
    a.end_refinement, a.slope = _integer("end_refinement", end_refinement), _number("slope", slope)
    a.swing_cost = _sequence("swing_cost", swing_cost, _number)
    a.tendon_stiffness = _number("tendon_stiffness", tendon_stiffness)
    a.seed, a.piece_length = _seed(seed), _integer("piece_length", piece_length)
    a.solver, a.ipopt_options = str(solver), _ipopt_options(ipopt_options)
    a.figures, a.jobs, a.quiet = bool(figures), _jobs(jobs), bool(quiet)
    called = dict(speeds=a.speeds, steps=a.steps, knots=tuple(a.knots), starts=a.starts, refine=a.refine,
                  max_knots=a.max_knots, force_max=a.force_max, smoothing=a.smoothing,
                  smoothing_speed=a.smoothing_speed, end_refinement=a.end_refinement, slope=a.slope,
                  swing_cost=tuple(a.swing_cost), seed=a.seed, curve_steps=a.curve_steps,
                  piece_length=a.piece_length, solver=a.solver, ipopt_options=a.ipopt_options,
                  figures=a.figures, out=out, jobs=jobs, quiet=bool(quiet))
    if a.tendon_stiffness != float("inf"):
        called["tendon_stiffness"] = a.tendon_stiffness
    if out is not None:
        a.out_dir = _path("out", out)
        _call("map", a, _command("map", called))
        return read_map_csv(os.path.join(a.out_dir, "map.csv"))
    if figures:
        raise ValueError("figures: needs out, the directory to draw them in")
    with tempfile.TemporaryDirectory(prefix="gaitopt-map-") as directory:
        a.out_dir = directory
        _call("map", a, _command("map", called))
        return read_map_csv(os.path.join(directory, "map.csv"))
