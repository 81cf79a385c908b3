"""Shared fixtures of the Python package's tests: the CLI they are compared with, and its runs."""

import json
import os
import subprocess

import pytest

GAITOPT = os.environ.get("GAITOPT", "gaitopt")


def cli(*args, check=True):
    """Runs the gaitopt program; returns the completed process (stdout, stderr as text)."""
    done = subprocess.run([GAITOPT, *map(str, args)], capture_output=True, text=True)
    if check and done.returncode != 0:
        raise AssertionError(f"gaitopt {' '.join(map(str, args))}: exit {done.returncode}\n{done.stderr}")
    return done


def cli_error(*args):
    """The CLI's one-line error message for bad input, without its 'gaitopt: error: ' prefix."""
    done = cli(*args, check=False)
    assert done.returncode == 2, done.stderr
    lines = done.stderr.strip().splitlines()
    assert len(lines) == 1, done.stderr
    prefix = "gaitopt: error: "
    assert lines[0].startswith(prefix), lines[0]
    return lines[0][len(prefix):]


def without_run_details(data):
    """A gait file or report without what differs between two runs of the same solve: the
    provenance (the command that made it) and every solve's wall-clock seconds."""
    data = json.loads(json.dumps(data))
    data.pop("provenance", None)
    for solve in data.get("solves", []):
        solve.pop("seconds", None)
    return data


# The walk at (0.5, 0.5) on two grids: the comparisons' common gait, a few seconds to solve.
WALK = dict(speed=0.5, step=0.5, knots=(8, 16), jobs=2)


@pytest.fixture(scope="session")
def cli_walk(tmp_path_factory):
    """The walk as `gaitopt optimize -o` writes it: (path, parsed file)."""
    path = tmp_path_factory.mktemp("cli") / "walk.json"
    cli("optimize", "--speed", 0.5, "--step", 0.5, "--knots", "8,16", "--jobs", 2, "-o", path)
    with open(path, encoding="utf-8") as f:
        return path, json.load(f)


@pytest.fixture(scope="session")
def walk():
    """The same walk from the package."""
    import gaitopt

    return gaitopt.optimize(**WALK)
