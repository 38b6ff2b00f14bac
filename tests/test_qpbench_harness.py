"""The benchmark harness on tiny QPs with known solutions: rows, failures, known issues, resume."""

from __future__ import annotations

import math
import multiprocessing as mp
import os
import time
from pathlib import Path

import numpy as np
import pytest
import qpsolvers

from wbc.errors import SolverNotFound
from wbc.qpbench.harness import run_benchmark, solve_one
from wbc.qpbench.isolation import SolverWorker
from wbc.qpbench.known_issues import KnownIssue
from wbc.qpbench.problem import QPRecord
from wbc.qpbench.results import STATUSES, ResultsFileError, ResultsWriter, read_results
from wbc.qpbench.testsets import TestSet, get_testset, tiny_records

SOLVERS = list(qpsolvers.available_solvers)
TINY = {rec.phase: rec for rec in tiny_records()}
#: optimal objective 1/2 x'Px + q'x of the feasible tiny QPs (x* in tiny_records' docstring)
OPTIMUM = {"box": 0.5 * 2.25 - (2.0 + 0.25 + 3.0), "equality": 1.5, "inequality": 1.0 - 4.0}


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("group", ["default", "high_accuracy"])
def test_every_backend_gets_a_row_and_successes_are_right(solver: str, group: str) -> None:
    for phase, rec in TINY.items():
        for warm in (False, True):
            row = solve_one("tiny", phase, rec, solver, group, warm)
            assert row.status in STATUSES
            assert row.solver == solver and row.settings == group and row.warm_start == warm
            if phase == "infeasible":
                assert not (row.success and row.found)  # a "solution" of it is never a success
            elif row.success:
                assert row.found
                assert row.objective == pytest.approx(OPTIMUM[phase], abs=1e-4)
                assert row.runtime_us > 0.0


def test_at_least_eight_backends_solve_the_tiny_set(tmp_path: Path) -> None:
    testset = get_testset("tiny")
    with ResultsWriter(tmp_path / "r.csv") as writer:
        rows = run_benchmark([testset], SOLVERS, ["high_accuracy"], writer, progress=False)
    assert len(rows) == len(testset) * len(SOLVERS) * 2
    assert {r.solver for r in rows} == set(SOLVERS)
    solved_all = {
        s
        for s in SOLVERS
        if all(r.success for r in rows if r.solver == s and r.phase != "infeasible")
    }
    assert len(solved_all) >= 8, solved_all
    # the infeasible QP is detected (success = reported failure) by most backends
    detected = {r.solver for r in rows if r.phase == "infeasible" and r.success}
    assert len(detected) >= 8


def test_a_raising_backend_is_a_row_not_a_crash() -> None:
    singular = QPRecord(
        P=np.diag([1.0, 0.0]), q=np.array([1.0, -1.0]), lb=-np.ones(2), ub=np.ones(2)
    )
    row = solve_one("t", "singular", singular, "quadprog", "default", False)
    assert row.status == "exception"
    assert "positive definite" in row.message
    assert "P_not_positive_definite" in row.known_issues  # annotated from known_issues.yaml
    assert not row.success


def test_skip_action_does_not_call_the_solver(monkeypatch: pytest.MonkeyPatch) -> None:
    def explode(*args: object, **kwargs: object) -> None:
        raise AssertionError("solver called despite a skip issue")

    monkeypatch.setattr(qpsolvers, "solve_problem", explode)
    issue = KnownIssue(solvers=["daqp"], when="no_constraints", action="skip", reason="hangs")
    rec = QPRecord(P=np.eye(2), q=np.ones(2))
    row = solve_one("t", "free", rec, "daqp", "default", False, issues=(issue,))
    assert row.status == "known_issue" and not row.success
    assert "hangs" in row.known_issues


def test_warm_start_without_x0_is_flagged() -> None:
    rec = QPRecord(P=np.eye(2), q=np.ones(2))
    assert solve_one("t", "p", rec, "daqp", "default", True).status == "no_warm_start"
    assert solve_one("t", "p", rec, "daqp", "default", False).status == "success"


def test_unknown_solver_is_refused(tmp_path: Path) -> None:
    with ResultsWriter(tmp_path / "r.csv") as writer, pytest.raises(SolverNotFound):
        run_benchmark([get_testset("tiny")], ["no_such_qp"], ["default"], writer)


def test_resume_skips_existing_rows(tmp_path: Path) -> None:
    path = tmp_path / "results.csv"
    testset = get_testset("tiny")
    with ResultsWriter(path) as writer:
        run_benchmark([testset], ["daqp", "quadprog"], ["default"], writer, progress=False)
    first = read_results(path)
    assert len(first) == 2 * 2 * len(testset)
    # an interrupted run: keep the header and the first 5 rows only
    lines = path.read_text().splitlines(keepends=True)
    path.write_text("".join(lines[:6]))
    with ResultsWriter(path, resume=True) as writer:
        rows = run_benchmark(
            [testset], ["daqp", "quadprog", "piqp"], ["default"], writer, progress=False
        )
    again = read_results(path)
    assert len(rows) == len(again) == 3 * 2 * len(testset)
    assert len({r.key for r in again}) == len(again)  # no duplicate
    assert [r.key for r in again[:5]] == [r.key for r in first[:5]]  # old rows kept as they were
    # without --resume the file starts over
    with ResultsWriter(path) as writer:
        run_benchmark([testset], ["daqp"], ["default"], writer, progress=False)
    assert len(read_results(path)) == 2 * len(testset)


def test_results_file_of_another_schema_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "other.csv"
    path.write_text("problem,solver,runtime\np,daqp,1.0\n")
    with pytest.raises(ResultsFileError, match="schema"):
        ResultsWriter(path, resume=True)


def test_results_round_trip_keeps_values(tmp_path: Path) -> None:
    path = tmp_path / "r.csv"
    ts = TestSet("t", "one QP", lambda: [TINY["box"]])
    with ResultsWriter(path) as writer:
        written = run_benchmark([ts], ["daqp"], ["default"], writer, progress=False)
    assert read_results(path) == written


needs_fork = pytest.mark.skipif(
    "fork" not in mp.get_all_start_methods(), reason="the patched backend reaches the child by fork"
)


@needs_fork
def test_isolated_hang_and_crash_become_rows(monkeypatch: pytest.MonkeyPatch) -> None:
    real = qpsolvers.solve_problem

    def misbehave(problem: object, solver: str, **kwargs: object) -> object:
        if solver == "daqp":
            time.sleep(30.0)  # a backend that never returns
        if solver == "quadprog":
            os._exit(11)  # a backend that takes the process down
        return real(problem, solver, **kwargs)

    monkeypatch.setattr(qpsolvers, "solve_problem", misbehave)
    rec = TINY["box"]
    with SolverWorker(hard_timeout=0.5) as worker:
        hung = solve_one("t", "box", rec, "daqp", "default", False, worker=worker)
        crashed = solve_one("t", "box", rec, "quadprog", "default", False, worker=worker)
        fine = solve_one("t", "box", rec, "piqp", "default", False, worker=worker)
        assert worker.restarts == 2
    assert hung.status == "timeout" and "killed" in hung.message
    assert crashed.status == "exception" and "died" in crashed.message
    assert fine.status == "success"  # the worker came back for the next solve
    assert fine.objective == pytest.approx(OPTIMUM["box"], abs=1e-6)


def test_isolated_rows_equal_in_process_rows() -> None:
    with SolverWorker() as worker:
        for phase, rec in TINY.items():
            a = solve_one("t", phase, rec, "quadprog", "high_accuracy", True, worker=worker)
            b = solve_one("t", phase, rec, "quadprog", "high_accuracy", True)
            assert (a.status, a.found, a.objective) == (b.status, b.found, b.objective) or (
                math.isnan(a.objective) and a.status == b.status
            )
