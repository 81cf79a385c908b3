"""The series tendon from Python (docs/tendon.md): optimize(tendon_stiffness=) is the CLI's
--tendon-stiffness, bit for bit, with the muscle's works in the Gait; bad stiffnesses are the CLI's
errors as ValueError."""
import json
import math

import pytest

import gaitopt
from conftest import cli


def test_optimize_with_a_tendon_is_the_clis(tmp_path):
    gait = gaitopt.optimize(0.6, 0.7, tendon_stiffness=8, knots=(8,), refine=0, solver="slsqp")
    cli("optimize", "--speed", 0.6, "--step", 0.7, "--tendon-stiffness", 8, "--knots", 8, "--refine", 0,
        "--solver", "slsqp", "-o", tmp_path / "tendon.json", "-q")
    printed = json.loads((tmp_path / "tendon.json").read_text())
    assert gait.data["problem"]["tendon_stiffness"] == 8
    assert gait.data["muscle_positive_work"] == printed["muscle_positive_work"]
    assert gait.data["cost"] == printed["cost"]
    assert abs(gait.data["cost"] - gait.data["muscle_positive_work"] / 0.7) < 1e-12
    rigid = gaitopt.optimize(0.6, 0.7, tendon_stiffness=math.inf, knots=(8,), refine=0, solver="slsqp")
    assert "tendon_stiffness" not in rigid.data["problem"]


def test_bad_stiffnesses_are_the_clis_errors():
    for bad in (0, -1, float("nan")):
        with pytest.raises(ValueError, match="tendon_stiffness = .*: must be positive"):
            gaitopt.optimize(0.5, 0.5, tendon_stiffness=bad)
    with pytest.raises(ValueError, match="tendon_stiffness = 'stiff': expected a number"):
        gaitopt.optimize(0.5, 0.5, tendon_stiffness="stiff")
