"""The map's table: map.csv (docs/gait-map.md) as a dict of NumPy arrays, one per column."""

import csv

import numpy as np

# Columns that are not numbers: labels and statuses as strings, flags as bools, the grid sizes as
# the space-separated list map.csv holds.
_TEXT = {"gait", "analytic_label", "status", "knots"}
_FLAGS = {"walking_feasible", "analytic_at_lower_bound", "analytic_upper_bound_only"}
_COUNTS = {"iterations"}


def read_map_csv(path):
    """map.csv's columns by name; an empty number (no cost: the cell did not converge) is NaN."""
    with open(path, newline="", encoding="utf-8") as f:
        rows = list(csv.DictReader(f))
        names = list(rows[0].keys()) if rows else []
    columns = {}
    for name in names:
        values = [row[name] for row in rows]
        if name in _TEXT:
            columns[name] = np.array(values, dtype=str)
        elif name in _FLAGS:
            columns[name] = np.array([v == "true" for v in values], dtype=bool)
        elif name in _COUNTS:
            columns[name] = np.array([int(v) for v in values], dtype=np.int64)
        else:
            columns[name] = np.array([float(v) if v else np.nan for v in values], dtype=float)
    return columns
