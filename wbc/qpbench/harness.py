"""Run QP backends on test sets: one :class:`ResultRow` per (problem, solver, settings, warm start).

A backend that raises, returns garbage or takes too long on a problem gets a
failed row; the run goes on. Residuals are recomputed from the record
(:mod:`wbc.qpbench.residuals`). The runtime is the wall time of
``qpsolvers.solve_problem`` (wrapper + solver), the minimum over ``repeat``
calls; matrices are handed over in the format the backend wants (dense or
CSC, per ``settings.yaml``), converted before the clock starts.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Callable, Sequence
from typing import TextIO

import numpy as np
import qpsolvers

from wbc.errors import SolverNotFound
from wbc.qpbench.isolation import BackendError, SolverWorker, WorkerCrashed, WorkerTimeout
from wbc.qpbench.known_issues import (
    KnownIssue,
    load_known_issues,
    matching_issues,
    problem_features,
)
from wbc.qpbench.problem import QPRecord
from wbc.qpbench.residuals import residuals
from wbc.qpbench.results import ResultRow, ResultsWriter
from wbc.qpbench.settings import (
    SettingsFile,
    load_settings,
    matrix_format,
    settings_group,
    solver_options,
)
from wbc.qpbench.solve import timed_solve
from wbc.qpbench.testsets import TestSet


def check_solvers(names: Sequence[str]) -> list[str]:
    """The requested backends, all installed; :class:`SolverNotFound` otherwise."""
    for name in names:
        if name not in qpsolvers.available_solvers:
            raise SolverNotFound(name, qpsolvers.available_solvers)
    return list(names)


def solve_one(
    testset: str,
    problem_id: str,
    rec: QPRecord,
    solver: str,
    group_name: str,
    warm_start: bool,
    *,
    settings: SettingsFile | None = None,
    issues: tuple[KnownIssue, ...] | None = None,
    features: frozenset[str] | None = None,
    repeat: int = 1,
    worker: SolverWorker | None = None,
) -> ResultRow:
    """Solve one record with one backend in one settings group; a solver failure is a row.

    With a ``worker``, the solve runs in its child process (hangs and crashes become rows).
    """
    settings = settings or load_settings()
    group = settings_group(group_name, settings)
    features = problem_features(rec) if features is None else features
    known = matching_issues(solver, features, warm_start, issues)
    row = ResultRow(
        testset=testset,
        problem=problem_id,
        robot=rec.robot,
        scenario=rec.scenario,
        phase=rec.phase,
        tick=rec.tick,
        level=rec.level,
        n_levels=rec.n_levels,
        n=rec.n,
        n_eq=rec.n_eq,
        n_ineq=rec.n_ineq,
        solver=solver,
        settings=group_name,
        warm_start=warm_start,
        status="",
        success=False,
        found=False,
        runtime_us=np.nan,
        primal_residual=np.inf,
        dual_residual=np.inf,
        duality_gap=np.inf,
        objective=np.nan,
        known_issues="; ".join(f"{i.when}: {i.reason}" for i in known),
        message="",
    )
    if warm_start and rec.x0 is None:
        row.status = "no_warm_start"
        return row
    if any(i.action == "skip" for i in known):
        row.status = "known_issue"
        return row
    options = solver_options(solver, group_name, settings)
    fmt = matrix_format(solver, settings)
    x0 = rec.x0 if warm_start else None
    try:
        if worker is not None:
            out = worker.solve(rec, solver, fmt, x0, options, repeat)
        else:
            out = timed_solve(rec, solver, fmt, x0, options, repeat)
    except WorkerTimeout as exc:
        row.status, row.message = "timeout", str(exc)
        return row
    except (WorkerCrashed, BackendError) as exc:
        row.status, row.message = "exception", str(exc).splitlines()[0][:200]
        return row
    except Exception as exc:  # any backend error is a result, not a crash of the benchmark
        row.status = "exception"
        row.message = f"{type(exc).__name__}: {exc}".splitlines()[0][:200]
        return row
    row.runtime_us = out.runtime_s * 1e6
    row.message = out.message
    row.found = out.found
    if out.found:
        try:
            res = residuals(rec, out.x, out.y, out.z, out.z_box)
        except ValueError as exc:  # duals of the wrong shape
            row.message = f"bad duals: {exc}"[:200]
        else:
            row.primal_residual, row.dual_residual, row.duality_gap = res.primal, res.dual, res.gap
        if out.x is not None and out.x.shape == (rec.n,):
            row.objective = float(0.5 * out.x @ rec.P @ out.x + rec.q @ out.x)
    tol = group.tolerance
    within = row.primal_residual <= tol.primal and row.dual_residual <= tol.dual
    within = within and row.duality_gap <= tol.gap
    if rec.meta.get("expected") == "infeasible":
        # A test QP without solution: detecting it is the right answer.
        row.status = "inaccurate" if row.found else "success"
        row.success = not row.found
    elif not row.found:
        row.status = "not_found"
    elif group.time_limit is not None and out.runtime_s > group.time_limit:
        row.status = "timeout"
    elif within:
        row.status, row.success = "success", True
    else:
        row.status = "inaccurate"
    return row


class Progress:
    """A one-line progress indicator on stderr, redrawn at most every 0.2 s."""

    def __init__(self, total: int, enabled: bool = True, stream: TextIO = sys.stderr) -> None:
        self.total, self.count, self.stream, self.enabled = total, 0, stream, enabled
        self.start = self._last = time.monotonic()

    def step(self, label: str) -> None:
        self.count += 1
        if not self.enabled:
            return
        now = time.monotonic()
        if now - self._last < 0.2 and self.count < self.total:
            return
        self._last = now
        rate = self.count / max(now - self.start, 1e-9)
        eta = (self.total - self.count) / rate if rate > 0 else 0.0
        pct = 100.0 * self.count / max(self.total, 1)
        self.stream.write(
            f"\r[{self.count:>6}/{self.total}] {pct:5.1f}%  eta {eta:5.0f} s  {label:<40}"
        )
        self.stream.flush()

    def close(self) -> None:
        if not self.enabled:
            return
        self.stream.write("\n")
        self.stream.flush()


def run_benchmark(
    testsets: Sequence[TestSet],
    solvers: Sequence[str],
    groups: Sequence[str],
    writer: ResultsWriter,
    *,
    warm_starts: Sequence[bool] = (False, True),
    repeat: int = 1,
    progress: bool = True,
    isolate: bool = False,
    hard_timeout: float = 10.0,
    on_row: Callable[[ResultRow], None] | None = None,
) -> list[ResultRow]:
    """Run every (problem, solver, group, warm start) not yet in ``writer``; returns all rows.

    With ``isolate``, solves run in a child process killed after ``hard_timeout`` [s].
    """
    check_solvers(solvers)
    settings = load_settings()
    for g in groups:
        settings_group(g, settings)
    issues = load_known_issues()
    problems = [(ts.name, pid, rec) for ts in testsets for pid, rec in ts.problems()]
    features = {(t, pid): problem_features(rec) for t, pid, rec in problems}
    bar = Progress(len(problems) * len(solvers) * len(groups) * len(warm_starts), progress)
    worker = SolverWorker(hard_timeout) if isolate else None
    try:
        for group, solver in ((g, s) for g in groups for s in solvers):
            if problems:  # the first call of a backend pays imports and allocations: untimed
                solve_one("warmup", "-", problems[0][2], solver, group, False, worker=worker)
            for warm, (ts_name, pid, rec) in ((w, p) for w in warm_starts for p in problems):
                bar.step(f"{solver} {group} {'warm' if warm else 'cold'}")
                if writer.done((ts_name, pid, solver, group, warm)):
                    continue
                row = solve_one(
                    ts_name,
                    pid,
                    rec,
                    solver,
                    group,
                    warm,
                    settings=settings,
                    issues=issues,
                    features=features[(ts_name, pid)],
                    repeat=repeat,
                    worker=worker,
                )
                writer.write(row)
                if on_row is not None:
                    on_row(row)
    finally:
        if worker is not None:
            worker.close()
        bar.close()
    return writer.rows
