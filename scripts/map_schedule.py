#!/usr/bin/python3
"""Predicts the wall time of a `gaitopt map` on many MPI ranks from a finished map's cells.jsonl.

Every cell records its core seconds (the CPU time of the thread that solved it). The map is cut
into pieces as gaitopt cuts it (SweepPieces in optimizer/sweep.h: each D's speeds in pieces of
`piece_length`, handed out slowest speeds first, chain by chain within each), and the scheduling
rank hands the next piece to
whichever solving thread is free first (mpi/mpi_sweep.cc); every rank, the scheduling one
included, runs --jobs solving threads. This replays that list schedule with the measured seconds:

  wall(R) = the time the last of R x jobs threads finishes,  efficiency = sum of seconds / (R x jobs x wall).

A cell's seconds depend a little on the piece length (a piece's first cell has no neighbour to
start from), so only the file's own piece length is replayed exactly; other lengths regroup the
same cells. Usage:

  scripts/map_schedule.py DIR/cells.jsonl [DIR/fig4_cells.jsonl] [--ranks 16,64,256] [--jobs 1]
                          [--piece-lengths 0,8,4]
"""
import argparse
import heapq
import json
import sys


def read_cells(path):
    """The header and the cells of a cells.jsonl (a last line cut short by a kill is skipped)."""
    with open(path) as f:
        lines = f.read().splitlines()
    if not lines:
        raise ValueError(f"{path}: empty")
    header = json.loads(lines[0])
    if header.get("sweep") != "gaitopt.sweep/1":
        raise ValueError(f"{path}: first line is not a gaitopt sweep header")
    cells = []
    for k, line in enumerate(lines[1:], start=2):
        try:
            cells.append(json.loads(line))
        except json.JSONDecodeError:
            if k != len(lines):
                raise ValueError(f"{path}: line {k} is damaged")
    return header, cells


def cell_seconds(cell):
    # Files from before core_seconds: the wall seconds of a single-threaded solve.
    return cell["core_seconds"] if "core_seconds" in cell else cell["seconds"]


def pieces(header, cells, piece_length):
    """(first speed index, seconds) of each piece, in the order the scheduling rank hands them out
    (0: whole chains)."""
    speeds, steps = len(header["speeds"]), len(header["steps"])
    seconds = {(c["chain"], c["speed_index"]): cell_seconds(c) for c in cells}
    if len(seconds) != speeds * steps:
        raise ValueError(f"the map is not finished: {len(seconds)} of {speeds * steps} cells")
    length = piece_length if piece_length > 0 else speeds
    return [(first, sum(seconds[(chain, i)] for i in range(first, min(first + length, speeds))))
            for first in range(0, speeds, length) for chain in range(steps)]


def piece_seconds(header, cells, piece_length):
    """Seconds of each piece of one sweep, in the order they are handed out."""
    return [d for _, d in pieces(header, cells, piece_length)]


def merged_seconds(sweeps, piece_length):
    """Seconds of the pieces of several sweeps ([(header, cells)], the map's first) scheduled
    together, as RunSweepsOnRanks does: slowest speeds first, the sweeps in order within a speed."""
    tagged = [(first, s, k, d) for s, (header, cells) in enumerate(sweeps)
              for k, (first, d) in enumerate(pieces(header, cells, piece_length))]
    return [d for *_, d in sorted(tagged, key=lambda t: (t[0], t[1], t[2]))]


def list_schedule(durations, workers):
    """Wall time when `workers` threads take the pieces in order, each as soon as it is free."""
    free = [0.0] * workers  # a heap of the times the threads become free
    for d in durations:
        heapq.heappush(free, heapq.heappop(free) + d)
    return max(free)


def predict(durations, workers):
    wall = list_schedule(durations, workers)
    total = sum(durations)
    return {"workers": workers, "wall_seconds": wall, "efficiency": total / (workers * wall),
            "bound_seconds": max(total / workers, max(durations))}


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cells", nargs="+",
                        help="the map's cells.jsonl, and optionally its fig4_cells.jsonl (scheduled together)")
    parser.add_argument("--ranks", default="1,16,64,256")
    parser.add_argument("--jobs", type=int, default=1, help="solving threads per rank")
    parser.add_argument("--piece-lengths", default=None,
                        help="comma separated (0: whole chains); default: the file's, then 0")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    args = parser.parse_args(argv)
    try:
        sweeps = [read_cells(path) for path in args.cells]
        header = sweeps[0][0]
        cells = [c for _, sweep_cells in sweeps for c in sweep_cells]
        ranks = [int(r) for r in args.ranks.split(",")]
        if args.jobs < 1 or min(ranks) < 1:
            raise ValueError("--ranks and --jobs must be positive")
        own = header.get("piece_length", 0)
        lengths = ([int(x) for x in args.piece_lengths.split(",")] if args.piece_lengths
                   else sorted({own, 0}, key=lambda x: x != own))
        rows = []
        for length in lengths:
            durations = merged_seconds(sweeps, length)
            for r in ranks:
                row = predict(durations, r * args.jobs)
                row.update(ranks=r, jobs=args.jobs, piece_length=length, pieces=len(durations),
                           exact=length == own, longest_piece_seconds=max(durations))
                rows.append(row)
    except (OSError, ValueError, KeyError) as e:
        print(f"map_schedule: error: {e}", file=sys.stderr)
        return 2
    total = sum(cell_seconds(c) for c in cells)
    if args.json:
        print(json.dumps({"cells": len(cells), "core_seconds": total, "predictions": rows}, indent=1))
        return 0
    print(f"{len(cells)} cells, {total:.0f} core seconds ({total / len(cells):.3f} per cell)")
    print("| piece length | pieces | ranks x jobs | predicted wall [s] | efficiency | longest piece [s] |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        length = f"{row['piece_length'] or 'whole chain'}{'' if row['exact'] else ' (regrouped)'}"
        print(f"| {length} | {row['pieces']} | {row['ranks']} x {row['jobs']} | {row['wall_seconds']:.1f} | "
              f"{100 * row['efficiency']:.0f} % | {row['longest_piece_seconds']:.1f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
