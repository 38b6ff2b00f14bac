"""Residuals computed from the record: analytic KKT points, missing duals, qpsolvers agreement."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers
from hypothesis import given, settings
from hypothesis import strategies as st

from wbc.qpbench.problem import QPRecord
from wbc.qpbench.residuals import duality_gap, primal_residual, residuals
from wbc.qpbench.testsets import tiny_records

BOX, EQUALITY, INEQUALITY, INFEASIBLE = tiny_records()

#: analytic primal-dual solutions (x, y, z, z_box) of the tiny QPs, qpsolvers' sign conventions
KKT = {
    "box": (np.array([1.0, -0.5, -1.0]), None, None, np.array([1.0, 0.0, -2.0])),
    "equality": (np.ones(3), np.array([-1.0]), None, None),
    "inequality": (np.ones(2), None, np.array([1.0]), None),
}


@pytest.mark.parametrize("rec", [BOX, EQUALITY, INEQUALITY], ids=lambda r: r.phase)
def test_analytic_solutions_have_zero_residuals(rec: QPRecord) -> None:
    x, y, z, z_box = KKT[rec.phase]
    res = residuals(rec, x, y, z, z_box)
    assert res.primal == pytest.approx(0.0, abs=1e-15)
    assert res.dual == pytest.approx(0.0, abs=1e-15)
    assert res.gap == pytest.approx(0.0, abs=1e-15)
    assert res.within(1e-12, 1e-12, 1e-12)


def test_known_violations() -> None:
    x, _, _, z_box = KKT["box"]
    # x_0 = 1.5 violates ub = 1 by 0.5; the stationarity error is then 0.5 too
    x_bad = x + np.array([0.5, 0.0, 0.0])
    assert primal_residual(BOX, x_bad) == pytest.approx(0.5)
    assert residuals(BOX, x_bad, None, None, z_box).dual == pytest.approx(0.5)
    # wrong sign of the box multiplier: stationarity fails by 2 max|z| = 4
    assert residuals(BOX, x, None, None, -z_box).dual == pytest.approx(4.0)
    # doubled multipliers: x'Px + q'x = -3, lb'z- = 4, ub'z+ = 2, so the gap is 3
    assert residuals(BOX, x, None, None, 2 * z_box).gap == pytest.approx(3.0)
    x_eq = KKT["equality"][0]
    assert primal_residual(EQUALITY, 2 * x_eq) == pytest.approx(3.0)


def test_missing_duals_or_primal_are_infinite() -> None:
    x, _, _, _ = KKT["box"]
    assert residuals(BOX, x, None, None, None).dual == np.inf
    assert residuals(EQUALITY, KKT["equality"][0], None, None, None).gap == np.inf
    assert residuals(BOX, None).primal == np.inf
    assert residuals(BOX, np.array([np.nan, 0.0, 0.0])).primal == np.inf
    assert residuals(BOX, np.zeros(2)).primal == np.inf  # wrong size


def test_empty_blocks_and_infinite_bounds() -> None:
    rec = QPRecord(
        P=np.eye(2),
        q=np.array([-1.0, 3.0]),
        G=np.zeros((0, 2)),
        h=np.zeros(0),
        A=np.zeros((0, 2)),
        b=np.zeros(0),
        lb=np.array([-np.inf, -1.0]),
        ub=np.array([np.inf, np.inf]),
    )
    x, z_box = np.array([1.0, -1.0]), np.array([0.0, -2.0])  # lower bound of x_1 active
    res = residuals(rec, x, None, None, z_box)
    assert (res.primal, res.dual, res.gap) == (0.0, 0.0, 0.0)
    assert duality_gap(rec, x, None, None, z_box) == 0.0


@pytest.mark.parametrize("solver", ["daqp", "quadprog", "piqp", "clarabel", "osqp"])
def test_agrees_with_qpsolvers_on_random_problems(solver: str) -> None:
    if solver not in qpsolvers.available_solvers:
        pytest.skip(f"{solver} not installed")
    rng = np.random.default_rng(7)
    for _ in range(5):
        n = 6
        M = rng.normal(size=(n, n))
        rec = QPRecord(
            P=M @ M.T + np.eye(n),
            q=rng.normal(size=n),
            G=rng.normal(size=(3, n)),
            h=rng.random(3),
            A=rng.normal(size=(2, n)),
            b=rng.normal(size=2) * 0.1,
            lb=-np.ones(n),
            ub=np.ones(n),
        )
        sol = qpsolvers.solve_problem(rec.to_problem(), solver)
        assert sol.found
        res = residuals(rec, sol.x, sol.y, sol.z, sol.z_box)
        assert res.primal == pytest.approx(sol.primal_residual(), abs=1e-12)
        assert res.dual == pytest.approx(sol.dual_residual(), abs=1e-12)
        assert res.gap == pytest.approx(sol.duality_gap(), abs=1e-12)


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), shift=st.floats(1e-3, 10.0))
def test_primal_residual_is_zero_on_feasible_points_and_exact_off_them(
    seed: int, shift: float
) -> None:
    rng = np.random.default_rng(seed)
    n = 4
    x = rng.normal(size=n)
    G, A = rng.normal(size=(3, n)), rng.normal(size=(2, n))
    rec = QPRecord(
        P=np.eye(n),
        q=np.zeros(n),
        G=G,
        h=G @ x + rng.random(3),
        A=A,
        b=A @ x,
        lb=x - rng.random(n),
        ub=x + rng.random(n),
    )
    assert primal_residual(rec, x) == pytest.approx(0.0, abs=1e-12)
    # moving one coordinate beyond its upper bound by `shift` violates the box by `shift` at least
    y = x.copy()
    y[0] = rec.ub[0] + shift
    assert primal_residual(rec, y) >= shift - 1e-12
    res = residuals(rec, y, np.zeros(2), np.zeros(3), np.zeros(n))
    assert min(res.primal, res.dual, res.gap) >= 0.0
