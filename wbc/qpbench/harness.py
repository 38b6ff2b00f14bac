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
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import qpsolvers
import scipy.sparse as sp

from wbc.errors import SolverNotFound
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
from wbc.qpbench.testsets import TestSet


def check_solvers(names: Sequence[str]) -> list[str]:
    """The requested backends, all installed; :class:`SolverNotFound` otherwise."""
    for name in names:
        if name not in qpsolvers.available_solvers:
            raise SolverNotFound(name, qpsolvers.available_solvers)
    return list(names)


def _problem_for(rec: QPRecord, fmt: str) -> qpsolvers.Problem:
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


@dataclass
class _Solve:
    runtime_s: float
    solution: qpsolvers.Solution | None
    message: str


def _timed_solve(
    problem: qpsolvers.Problem, solver: str, x0: np.ndarray | None, options: dict, repeat: int
) -> _Solve:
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
    return _Solve(best, first, message)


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
) -> ResultRow:
    """Solve one record with one backend in one settings group; a solver failure is a row."""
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
    try:
        problem = _problem_for(rec, matrix_format(solver, settings))
        run = _timed_solve(problem, solver, rec.x0 if warm_start else None, options, repeat)
    except Exception as exc:  # any backend error is a result, not a crash of the benchmark
        row.status = "exception"
        row.message = f"{type(exc).__name__}: {exc}".splitlines()[0][:200]
        return row
    sol = run.solution
    row.runtime_us = run.runtime_s * 1e6
    row.message = run.message
    if sol is not None and not sol.found:
        status = solver_status(sol)
        row.message = (
            f"status {status}" + (f"; {run.message}" if run.message else "")
            if status
            else run.message
        )
    row.found = bool(sol is not None and sol.found)
    if sol is not None and row.found:
        try:
            res = residuals(rec, sol.x, sol.y, sol.z, sol.z_box)
        except ValueError as exc:  # duals of the wrong shape
            row.message = f"bad duals: {exc}"[:200]
        else:
            row.primal_residual, row.dual_residual, row.duality_gap = res.primal, res.dual, res.gap
            x = np.asarray(sol.x)
            row.objective = float(0.5 * x @ rec.P @ x + rec.q @ x)
    tol = group.tolerance
    within = row.primal_residual <= tol.primal and row.dual_residual <= tol.dual
    within = within and row.duality_gap <= tol.gap
    if rec.meta.get("expected") == "infeasible":
        # A test QP without solution: detecting it is the right answer.
        row.status = "inaccurate" if row.found else "success"
        row.success = not row.found
    elif not row.found:
        row.status = "not_found"
    elif group.time_limit is not None and run.runtime_s > group.time_limit:
        row.status = "timeout"
    elif within:
        row.status, row.success = "success", True
    else:
        row.status = "inaccurate"
    return row


class Progress:
    """A one-line progress indicator on stderr, redrawn at most every 0.2 s."""

    def __init__(self, total: int, stream=sys.stderr) -> None:  # type: ignore[no-untyped-def]
        self.total, self.count, self.stream = total, 0, stream
        self.start = self._last = time.monotonic()

    def step(self, label: str) -> None:
        self.count += 1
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
    on_row: Callable[[ResultRow], None] | None = None,
) -> list[ResultRow]:
    """Run every (problem, solver, group, warm start) not yet in ``writer``; returns all rows."""
    check_solvers(solvers)
    settings = load_settings()
    for g in groups:
        settings_group(g, settings)
    issues = load_known_issues()
    problems = [(ts.name, pid, rec) for ts in testsets for pid, rec in ts.problems()]
    features = {(t, pid): problem_features(rec) for t, pid, rec in problems}
    total = len(problems) * len(solvers) * len(groups) * len(warm_starts)
    bar = Progress(total) if progress else None
    for group in groups:
        for solver in solvers:
            if problems:  # first call of a backend pays imports and allocations: not timed
                _, _, first = problems[0]
                solve_one("warmup", "warmup", first, solver, group, False, settings=settings)
            for warm in warm_starts:
                for ts_name, pid, rec in problems:
                    label = f"{solver} {group} {'warm' if warm else 'cold'}"
                    if not writer.done((ts_name, pid, solver, group, warm)):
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
                        )
                        writer.write(row)
                        if on_row is not None:
                            on_row(row)
                    if bar is not None:
                        bar.step(label)
    if bar is not None:
        bar.close()
    return writer.rows
