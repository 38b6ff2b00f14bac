"""One timed call of a qpsolvers backend, reduced to what the harness needs (picklable).

The clock covers ``qpsolvers.solve_problem`` only: the problem is built in the
backend's matrix format (dense or CSC, per ``settings.yaml``) before it starts.
The first warning the call emits and the backend's own status word are kept
for the results file.
"""

from __future__ import annotations

import time
import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np
import qpsolvers
import scipy.sparse as sp

from wbc.qpbench.problem import QPRecord

#: Solves slower than this [s] are not repeated: timer noise does not matter there.
REPEAT_ABOVE_S = 0.05


@dataclass
class SolveOutput:
    """What one solve returned.

    Attributes:
        runtime_s: wall time of the fastest of ``repeat`` calls [s].
        found: the backend reported a solution.
        x, y, z, z_box: primal solution (n,) and duals of A, G and the box (None if absent).
        message: first warning of the call, and the backend's status if it failed.
    """

    runtime_s: float
    found: bool
    x: np.ndarray | None
    y: np.ndarray | None
    z: np.ndarray | None
    z_box: np.ndarray | None
    message: str


def problem_for(rec: QPRecord, fmt: str) -> qpsolvers.Problem:
    """The record as a ``qpsolvers.Problem`` with dense or CSC (``fmt="sparse"``) matrices."""
    if fmt != "sparse":
        return rec.to_problem()

    def csc(m: np.ndarray | None) -> sp.csc_matrix | None:
        return None if m is None else sp.csc_matrix(m)

    return qpsolvers.Problem(
        csc(rec.P), rec.q, csc(rec.G), rec.h, csc(rec.A), rec.b, rec.lb, rec.ub
    )


def solver_status(sol: qpsolvers.Solution) -> str:
    """The backend's own status word, read from ``Solution.extras`` ("" if it gives none)."""
    extras = sol.extras or {}
    info = extras.get("info")
    for value in (
        extras.get("status"),
        extras.get("infostring"),
        getattr(info, "status", None),
        getattr(info, "status_val", None),
    ):
        if value is not None and str(value):
            return str(value)
    return ""


def _array(value: Any) -> np.ndarray | None:
    return None if value is None else np.array(value, dtype=np.float64).reshape(-1)


def timed_solve(
    rec: QPRecord,
    solver: str,
    fmt: str,
    x0: np.ndarray | None,
    options: dict[str, Any],
    repeat: int = 1,
) -> SolveOutput:
    """Solve ``rec`` ``repeat`` times with one backend; the minimum runtime and the first answer.

    Exceptions of the backend propagate (the harness turns them into rows).
    """
    problem = problem_for(rec, fmt)
    best, first, message = np.inf, None, ""
    for _ in range(max(1, repeat)):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            start = time.perf_counter()
            sol = qpsolvers.solve_problem(problem, solver, initvals=x0, **options)
            elapsed = time.perf_counter() - start
        best = min(best, elapsed)
        if first is None:
            first = sol
            if caught:
                message = str(caught[0].message).splitlines()[0][:200]
        if not sol.found or elapsed > REPEAT_ABOVE_S:
            break  # a failure or a slow solve is not worth timing again
    assert first is not None  # repeat >= 1
    found = bool(first.found)
    if not found:
        status = solver_status(first)
        if status:
            message = f"status {status}" + (f"; {message}" if message else "")
    return SolveOutput(
        runtime_s=best,
        found=found,
        x=_array(first.x),
        y=_array(first.y),
        z=_array(first.z),
        z_box=_array(first.z_box),
        message=message[:200],
    )
