#!/usr/bin/python3
"""scripts/map_schedule.py: pieces cut as SweepPieces cuts them, the list schedule worked by hand,
and bad input as one line and exit 2."""
import contextlib
import io
import json
import os
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "scripts"))
import map_schedule  # noqa: E402

failures = []


def check(ok, what):
    if not ok:
        failures.append(what)


def write_cells(path, speeds, steps, piece_length, seconds, drop=0):
    header = {"sweep": "gaitopt.sweep/1", "speeds": speeds, "steps": steps, "piece_length": piece_length}
    with open(path, "w") as f:
        f.write(json.dumps(header) + "\n")
        cells = [(chain, i) for chain in range(len(steps)) for i in range(len(speeds))]
        for chain, i in cells[:len(cells) - drop]:
            f.write(json.dumps({"chain": chain, "speed_index": i, "seconds": 99,
                                "core_seconds": seconds[chain][i]}) + "\n")


with tempfile.TemporaryDirectory() as tmp:
    path = os.path.join(tmp, "cells.jsonl")
    # Two chains of five speeds; pieces of 2, slowest speeds first: 1+2 and 1+1, 3+4 and 1+1, 5 and 1.
    write_cells(path, [0.1 * k for k in range(1, 6)], [0.5, 1.0], 2, [[1, 2, 3, 4, 5], [1, 1, 1, 1, 1]])
    header, cells = map_schedule.read_cells(path)
    check(map_schedule.piece_seconds(header, cells, 2) == [3, 2, 7, 2, 5, 1], "pieces of 2")
    check(map_schedule.piece_seconds(header, cells, 0) == [15, 5], "whole chains")
    # Two threads take 3 | 2, then 7 at t = 2 (-> 9), 2 at 3 (-> 5), 5 at 5 (-> 10), 1 at 9 (-> 10).
    check(map_schedule.list_schedule([3, 2, 7, 2, 5, 1], 2) == 10, "the list schedule on 2 threads")
    check(map_schedule.list_schedule([3, 2, 7, 2, 5, 1], 1) == 20, "one thread: the sum")
    # In another order the same pieces leave a tail: 7 | 5, 3 at 5 (-> 8), 2 at 7 (-> 9), 2 at 8, 1 at 9.
    check(map_schedule.list_schedule([7, 5, 3, 2, 2, 1], 2) == 10, "another order")
    check(map_schedule.list_schedule([1, 2, 2, 3, 5, 7], 2) == 12, "the largest last")
    p = map_schedule.predict([3, 2, 7, 2, 5, 1], 2)
    check(p["efficiency"] == 1.0 and p["bound_seconds"] == 10, f"prediction {p}")
    check(map_schedule.predict([15, 5], 4)["efficiency"] == 20 / 60, "whole chains on 4 threads")
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        status = map_schedule.main([path, "--ranks", "1,2", "--json"])
    rows = json.loads(out.getvalue())["predictions"]
    check(status == 0 and [r["wall_seconds"] for r in rows] == [20, 10, 20, 15]
          and [r["exact"] for r in rows] == [True, True, False, False], f"main --json: {rows}")
    # A second sweep (one chain: 6, then 1) is merged in by first speed, after the map's: 3 2 6 | 7 2 1 | 5 1.
    second = os.path.join(tmp, "fig4_cells.jsonl")
    write_cells(second, [0.1 * k for k in range(1, 6)], [0.7], 2, [[3, 3, 1, 0, 0]])
    both = [map_schedule.read_cells(path), map_schedule.read_cells(second)]
    check(map_schedule.merged_seconds(both, 2) == [3, 2, 6, 7, 2, 1, 5, 1, 0], "two sweeps merged")
    # An unfinished map, and a file that is not a sweep: one line on stderr, exit 2.
    write_cells(path, [0.1, 0.2], [0.5], 0, [[1, 1]], drop=1)
    for bad in (path, os.path.join(tmp, "missing.jsonl")):
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            status = map_schedule.main([bad])
        check(status == 2 and err.getvalue().count("\n") == 1 and "error" in err.getvalue(),
              f"bad input {bad}: status {status}, {err.getvalue()!r}")

# Files with core_seconds only (docs/data), and files from before it (seconds only).
check(map_schedule.cell_seconds({"core_seconds": 2}) == 2 and map_schedule.cell_seconds({"seconds": 3}) == 3,
      "cell_seconds")
# docs/gait-map.md's prediction, from the 96 x 96 map's cell times in docs/data: pieces of 2 on 256
# ranks, the map and Fig. 4 scheduled together, 11.0 s at 90 %.
data = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "docs", "data")
sweeps = [map_schedule.read_cells(os.path.join(data, name))
          for name in ("map96_piece2_cells.jsonl", "map96_piece2_fig4_cells.jsonl")]
p = map_schedule.predict(map_schedule.merged_seconds(sweeps, 2), 256)
check(round(p["wall_seconds"], 1) == 11.0 and round(p["efficiency"], 2) == 0.90, f"the documented prediction: {p}")

for f in failures:
    print("FAIL:", f)
print("map_schedule: %d failures" % len(failures))
sys.exit(1 if failures else 0)
