"""The ``--json`` summary of a run: one entry per solver, settings group and start."""

from __future__ import annotations

import datetime as dt
import json
import math
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from wbc.qpbench.machine import machine_info
from wbc.qpbench.results import ResultRow
from wbc.qpbench.settings import load_settings
from wbc.qpbench.stats import DEFAULT_PENALTY_US, SHIFT_US, fastest_by_slice, summarize
from wbc.qpbench.testsets import TestSet


def penalty_of(settings: str) -> float:
    """Runtime [us] counted for a failure in a settings group: its time limit."""
    group = load_settings().groups.get(settings)
    limit = group.time_limit if group else None
    return limit * 1e6 if limit else DEFAULT_PENALTY_US


def _clean(value: Any) -> Any:
    """JSON-safe copy: non-finite floats become null."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    return value


def summary_json(
    rows: Sequence[ResultRow], testsets: Sequence[TestSet], command: str
) -> dict[str, Any]:
    """The ``--json`` summary: ``solvers`` (one entry per solver, settings, warm start) and more."""
    solvers = sorted({r.solver for r in rows})
    return _clean(
        {
            "command": command,
            "date": dt.datetime.now(dt.timezone.utc).isoformat(timespec="seconds"),
            "machine": machine_info(solvers),
            "testsets": [{"name": t.name, "n_problems": len(t), "tags": t.tags} for t in testsets],
            "settings": {k: v.model_dump() for k, v in load_settings().groups.items()},
            "shift_us": SHIFT_US,
            "solvers": [asdict(s) for s in summarize(rows, penalty_of)],
            "fastest": [asdict(f) for f in fastest_by_slice(rows, penalty_of)],
        }
    )


def write_json(path: str | Path, summary: dict[str, Any]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(summary, indent=2) + "\n")
    return path
