"""Ctrl-C in the package: a running optimize or map ends with KeyboardInterrupt, and a map's
directory resumes to the uninterrupted map (ctest python.interrupt)."""

import _thread
import csv
import json
import os
import signal
import threading
import time

import pytest

import gaitopt

# A map of 2 x 10 cells on three grids: about 10 s on 2 cores.
MAP = dict(speeds="0.3:1.5:10", steps="0.5,1.0", knots=(8, 16, 32), jobs=2)

# How long after the interrupt the call must have returned. The poll is 50 ms and a solve stops at
# its next evaluation (< 10 ms at N = 64); the bound leaves room for a loaded machine.
LATENCY_BOUND = 1.0


def interrupt_after(seconds, how, cells_file=None, cells=0):
    """Interrupts the main thread after `seconds`, and once `cells_file` holds `cells` cells, by
    `how` ('thread': _thread.interrupt_main from another thread; 'signal': SIGINT to this
    process); returns a dict that gets the time it did."""
    sent = {}

    def fire():
        # Gives up after two minutes (the call under test failed early), so that no thread is left.
        give_up = time.monotonic() + 120
        while cells_file is not None and (not cells_file.exists() or len(cells_on_file(cells_file)) < cells):
            if time.monotonic() > give_up:
                return
            time.sleep(0.01)
        sent["at"] = time.monotonic()
        if how == "thread":
            _thread.interrupt_main()
        else:
            os.kill(os.getpid(), signal.SIGINT)

    timer = threading.Timer(seconds, fire)
    timer.daemon = True
    timer.start()
    return sent


def cells_on_file(path):
    with open(path) as f:
        lines = [json.loads(line) for line in f if line.endswith("\n")]  # not a line being written
    return [line for line in lines if "speed" in line]


def map_rows(path):
    with open(path, newline="") as f:
        return [{k: v for k, v in row.items() if k != "seconds"} for row in csv.DictReader(f)]


@pytest.fixture(scope="module")
def whole_map(tmp_path_factory):
    """map.csv of the same map, uninterrupted."""
    out = tmp_path_factory.mktemp("whole")
    gaitopt.map(out=out, **MAP)
    return map_rows(out / "map.csv")


@pytest.mark.parametrize("how, cells", [("thread", 2), ("signal", 2), ("thread", 20)])
def test_an_interrupted_map_raises_keyboard_interrupt_and_resumes(tmp_path, how, cells, whole_map):
    out = tmp_path / "map"
    # Once `cells` cells are on file: mid-sweep, or (20) in the analytic side that follows it,
    # whatever the machine's load.
    sent = interrupt_after(0.0, how, out / "cells.jsonl", cells=cells)
    with pytest.raises(KeyboardInterrupt):
        gaitopt.map(out=out, **MAP)
    latency = time.monotonic() - sent["at"]
    assert latency < LATENCY_BOUND, f"KeyboardInterrupt {latency:.2f} s after the interrupt"
    # The directory holds the finished cells and no map yet.
    finished = cells_on_file(out / "cells.jsonl")
    assert cells <= len(finished) <= 20 and (cells == 20 or len(finished) < 20)
    assert not (out / "map.csv").exists()
    # Resumed, it is the map of an uninterrupted run: the finished cells are not solved again.
    resumed = gaitopt.map(out=out, **MAP)
    assert len(resumed["speed"]) == 20
    assert len(cells_on_file(out / "cells.jsonl")) == 20
    assert map_rows(out / "map.csv") == whole_map


def test_an_interrupted_optimize_raises_keyboard_interrupt():
    sent = interrupt_after(1.0, "signal")
    with pytest.raises(KeyboardInterrupt):
        # A slow pendular run on N = 8 to 128 by SLSQP (the paper's method): about half a minute.
        gaitopt.optimize(0.15, 1.2, knots=(8, 16, 32, 64, 128), jobs=1, solver="slsqp")
    assert time.monotonic() - sent["at"] < LATENCY_BOUND
    # The package is usable afterwards.
    assert gaitopt.optimize(0.5, 0.5, knots=(6,), starts=1).converged


@pytest.mark.parametrize("how", ["thread", "signal"])
def test_an_interrupted_render_raises_keyboard_interrupt_and_leaves_no_file(tmp_path, how):
    gait = gaitopt.optimize(0.5, 0.5, knots=(8,), starts=1)
    sent = interrupt_after(1.0, how)
    with pytest.raises(KeyboardInterrupt):
        # Two steps at 100 video seconds per time unit: 6000 frames, minutes to render.
        gaitopt.render(gait, tmp_path / "long.mp4", steps=2, slowmo=100, width=160, height=120)
    assert time.monotonic() - sent["at"] < LATENCY_BOUND
    assert list(tmp_path.iterdir()) == []  # neither the video nor its temporary file
    # The encoder gave SIGINT back to Python: after a finished render, Ctrl-C is KeyboardInterrupt
    # again, not the end of the process.
    gaitopt.render(gait, tmp_path / "short.mp4", steps=1, width=160, height=120)
    with pytest.raises(KeyboardInterrupt):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(1)


def test_an_interrupted_simulate_raises_keyboard_interrupt():
    gait = gaitopt.optimize(0.5, 0.5, knots=(8,), starts=1)
    sent = interrupt_after(1.0, "signal")
    with pytest.raises(KeyboardInterrupt):
        gaitopt.simulate(gait, steps=20000)  # about a minute of replay
    assert time.monotonic() - sent["at"] < LATENCY_BOUND
