"""``sweep.csv``: one row per run, the swept parameters then every metric, flattened.

Nested metrics become dotted columns (``solve_time_us.median``); lists are
joined with ``|`` (``phases_completed``). Read it with ``pandas.read_csv`` or
``numpy.genfromtxt(names=True, delimiter=",", dtype=None)``.
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from wbc.sweep.grid import Value, format_value
from wbc.sweep.task import RunResult

#: Columns every row has, before the parameters.
BASE_COLUMNS = ("run_id", "status", "returncode", "wall_time_s")


def flatten(data: Mapping[str, Any], prefix: str = "") -> dict[str, Any]:
    """Nested dicts to dotted keys; lists of scalars to ``a|b|c``, other lists to JSON."""
    out: dict[str, Any] = {}
    for key, value in data.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(value, Mapping):
            out.update(flatten(value, name))
        elif isinstance(value, list | tuple):
            if all(isinstance(v, str | int | float | bool) or v is None for v in value):
                out[name] = "|".join("" if v is None else str(v) for v in value)
            else:
                out[name] = json.dumps(value)
        else:
            out[name] = value
    return out


def _cell(value: Any) -> str:
    if value is None:
        return ""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, bool | int | float):
        return format_value(value)
    return str(value)


def write_csv(
    path: Path,
    points: Sequence[Mapping[str, Value]],
    results: Sequence[RunResult],
) -> list[str]:
    """Write the table, rows in sweep order; returns the column names.

    Args:
        path: the CSV file.
        points: the swept values of each run, by index.
        results: one result per run (any order).
    """
    by_index = {r.index: r for r in results}
    param_keys: list[str] = []
    for point in points:
        for key in point:
            if key not in param_keys:
                param_keys.append(key)
    rows: list[dict[str, Any]] = []
    metric_keys: list[str] = []
    for index, point in enumerate(points):
        result = by_index.get(index)
        row: dict[str, Any] = dict(point)
        if result is not None:
            row.update(
                run_id=result.run_id,
                status=result.status,
                returncode=result.returncode,
                wall_time_s=round(result.wall_time_s, 3),
            )
            for key, value in flatten(result.metrics).items():
                if key in param_keys or key in BASE_COLUMNS:
                    key = f"metrics.{key}"
                row[key] = value
                if key not in metric_keys:
                    metric_keys.append(key)
        else:
            row["status"] = "not_run"
        rows.append(row)
    columns = [*BASE_COLUMNS, *param_keys, *metric_keys]
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(columns)
        for row in rows:
            writer.writerow([_cell(row.get(c)) for c in columns])
    return columns
