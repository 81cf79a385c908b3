"""Gait and Replay: a gait file and a replay report, as Python objects with NumPy arrays."""

import errno
import json
import os

import numpy as np

from . import _gaitopt


def _optional(value):
    """A gait file's number, or None where the file has null."""
    return None if value is None else float(value)


class Gait:
    """One optimised periodic gait: the contents of a gait file (docs/gait-file.md).

    Units m = g = l_max = 1. Positions are relative to the stance foot, in the ground's frame.

    Scalars: ``speed`` (V), ``step`` (D), ``slope`` (G, rad), ``gait`` (the label: walking,
    pendular_running, impulsive_running or other), ``status`` (converged, infeasible or failed),
    ``cost`` (exact C = W+/D at the finest grid), ``cost_extrapolated`` (the linear C_inf),
    ``cost_extrapolated_quadratic``, ``max_violation``, ``answer`` (the one number every output
    reports, with its source and error) and ``warnings``. Every cost is None unless the solve
    converged: a non-converged solve has no cost.

    Arrays of the finest grid's knots i = 0..N: ``time`` (t_i), ``leg_force`` (F_i, body weights),
    ``leg_length``, ``leg_speed`` (dl/dt) and ``state`` ((N+1) x 4: x, y, xdot, ydot of the mass).

    ``solves`` lists every grid's and start's solve as a dict; ``data`` is the whole file.
    """

    def __init__(self, data):
        self.data = data

    @property
    def converged(self):
        """True where the reported solve converged to a feasible gait."""
        return self.data["status"] == "converged"

    def _cost(self, key):
        return _optional(self.data.get(key)) if self.converged else None

    speed = property(lambda self: float(self.data["speed"]), doc="V, along the ground")
    step = property(lambda self: float(self.data["step"]), doc="D, along the ground")
    slope = property(lambda self: float(self.data.get("slope", 0.0)), doc="G [rad], positive uphill")
    gait = property(lambda self: self.data["gait"], doc="the gait's label")
    status = property(lambda self: self.data["status"], doc="converged, infeasible or failed")
    cost = property(lambda self: self._cost("cost"), doc="exact C at the finest grid, or None")
    cost_extrapolated = property(lambda self: self._cost("cost_extrapolated"),
                                 doc="linear C_inf, or None")
    cost_extrapolated_quadratic = property(
        lambda self: self._cost("cost_extrapolated_quadratic"), doc="quadratic C_inf, or None")
    max_violation = property(lambda self: float(self.data["max_violation"]),
                             doc="worst constraint violation at the reported point")
    solves = property(lambda self: self.data["solves"], doc="every solve, as a list of dicts")
    warnings = property(lambda self: list(self.data.get("warnings", [])),
                        doc="sentences to read before trusting the answer")

    @property
    def answer(self):
        """The answer (docs/gait-file.md): cost, source, estimated_error; None if not converged."""
        return self.data.get("answer") if self.converged else None

    def _knots(self, key):
        return np.asarray(self.data["knots"][key], dtype=float)

    time = property(lambda self: self._knots("t"), doc="knot times t_i of the finest grid")
    leg_force = property(lambda self: self._knots("F"), doc="leg force F_i [body weights]")
    leg_length = property(lambda self: self._knots("leg_length"), doc="leg length l_i")
    leg_speed = property(lambda self: self._knots("leg_speed"), doc="leg lengthening speed dl/dt")

    @property
    def state(self):
        """The mass's state at the knots, (N+1) x 4: x, y, xdot, ydot."""
        return np.column_stack([self._knots(k) for k in ("x", "y", "xdot", "ydot")])

    @property
    def stance_time(self):
        """tau_s, the stance's duration [sqrt(l_max/g)]."""
        return float(self.data["knots"]["stance_time"])

    @property
    def flight_time(self):
        """The flight's duration, D/V - tau_s (0 for a walk)."""
        return float(self.data["knots"]["flight_time"])

    def save(self, path):
        """Writes the gait file (the same bytes `gaitopt optimize -o` writes, provenance aside).

        Raises RuntimeError for a solve that did not converge: a gait file holds a gait.
        """
        if not self.converged:
            ended = "ended infeasible" if self.status == "infeasible" else "failed"
            raise RuntimeError(f"{path} not written: the solve {ended}")
        _gaitopt.write_gait(json.dumps(self.data, allow_nan=False), str(path))

    def __repr__(self):
        cost = "None" if self.cost is None else f"{self.cost:.6f}"
        return (f"Gait(speed={self.speed:g}, step={self.step:g}, slope={self.slope:g}, gait={self.gait!r}, "
                f"status={self.status!r}, cost={cost}, knots={len(self.data['knots']['t']) - 1})")


def load(path):
    """Reads a gait file written by `gaitopt optimize -o`, `gaitopt run` or Gait.save.

    Checked as the CLI checks it (every number recomputed from the decision vector); ValueError
    with the CLI's message where it does not check. FileNotFoundError where nothing is at `path`,
    IsADirectoryError where a directory is.
    """
    path = os.fspath(path)
    if os.path.isdir(path):
        raise IsADirectoryError(errno.EISDIR, "gait file: is a directory, not a gait file", path)
    if not os.path.exists(path):
        raise FileNotFoundError(errno.ENOENT, "gait file: no such file", path)
    _gaitopt.check_gait_file(path)
    with open(path, encoding="utf-8") as f:
        return Gait(json.load(f))


class Replay:
    """A MuJoCo replay of a gait: the keys of `gaitopt simulate -o`'s report as attributes.

    Among them ``periodicity_residual``, ``cost_mujoco``, ``cost_optimizer``,
    ``work_relative_error``, ``net_work``, ``max_leg_length``, ``min_leg_force``,
    ``floquet_multipliers``, ``stability``, ``growth_per_step``, ``warnings`` and ``steps`` (one
    dict per gait step); ``data`` is the whole report.

    Arrays: ``knot_state`` ((N+1) x 4: x, y, xdot, ydot at the grid knots of the first step, as
    MuJoCo integrated them), and the trajectory at every RK4 step as the video shows it (each step
    started from the periodic touchdown, its foot at k D; world frame, the first foot at x = 0):
    ``time``, ``x``, ``y``, ``foot_x``, ``stance`` (bool) and ``leg_force``.
    """

    def __init__(self, data, knot_state, trajectory):
        self.data = data
        self.knot_state = knot_state
        for key, value in trajectory.items():
            setattr(self, key, value)

    def __getattr__(self, key):
        # Only called for names not set above: the report's keys.
        data = self.__dict__.get("data", {})
        if key in data:
            return data[key]
        raise AttributeError(key)

    def __repr__(self):
        return (f"Replay(periodicity_residual={self.data['periodicity_residual']:.3g}, "
                f"cost_mujoco={self.data['cost_mujoco']:.9f}, stability={self.data['stability']!r})")

