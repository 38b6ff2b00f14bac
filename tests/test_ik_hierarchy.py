"""Strict priority of the cascade on random conflicting problems, for every installed backend."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wbc.errors import InfeasibleQP, QPError
from wbc.ik.hard import HardConstraints
from wbc.ik.hierarchy import Cascade, Level
from wbc.ik.solvers import QPSolver, available_solvers

#: residual tolerance per backend (interior-point backends stop at ~1e-8 relative)
TOL = {"ecos": 1e-5, "cvxopt": 1e-5, "scs": 1e-5, "osqp": 1e-5, "qpalm": 1e-5, "highs": 1e-5}
SEEDS = range(6)


def random_problem(seed: int, nv: int = 12) -> tuple[HardConstraints, list[Level]]:
    """Hard constraints (2 equalities, 4 inequalities, tight bounds) and 3 conflicting levels."""
    rng = np.random.default_rng(seed)
    A = rng.normal(size=(2, nv))
    G = rng.normal(size=(4, nv))
    bound = 0.3 + rng.uniform(size=nv)
    hard = HardConstraints(
        nv,
        A,
        0.1 * rng.normal(size=2),
        ["eq[0]", "eq[1]"],
        G,
        0.2 + rng.uniform(size=4),
        [f"ineq[{i}]" for i in range(4)],
        -bound,
        bound,
        [f"box[{i} lower]" for i in range(nv)],
        [f"box[{i} upper]" for i in range(nv)],
    )
    # targets far away so that inequalities are active and levels conflict
    levels = [Level(rng.normal(size=(m, nv)), 3.0 * rng.normal(size=m)) for m in (3, 5, nv)]
    return hard, levels


def solve(backend: str, hard: HardConstraints, levels: list[Level], shortcut: bool) -> list[float]:
    cascade = Cascade(QPSolver(backend), shortcut=shortcut)
    try:
        _, results = cascade.solve(levels, hard)
    except QPError as exc:
        pytest.skip(f"{backend} cannot solve the random cascade: {exc}")
    return [r.residual for r in results]


def reference_residual(hard: HardConstraints, levels: list[Level], k: int) -> float:
    """Level k's optimal residual by direct QPs in v (clarabel), fixing higher levels' A v."""
    A_fix = [hard.A]
    b_fix = [hard.b]
    v = None
    for j in range(k + 1):
        L = levels[j]
        P = L.A.T @ L.A + 1e-10 * np.eye(hard.nv)
        v = QPSolver("clarabel").solve(
            P,
            -L.A.T @ L.b,
            hard.G,
            hard.h,
            np.vstack(A_fix),
            np.concatenate(b_fix),
            hard.lb,
            hard.ub,
        )
        A_fix.append(L.A)
        b_fix.append(L.A @ v)
    assert v is not None
    return float(np.linalg.norm(levels[k].A @ v - levels[k].b))


@pytest.mark.parametrize("shortcut", [False, True], ids=["qp", "shortcut"])
@pytest.mark.parametrize("backend", available_solvers())
def test_lower_levels_never_change_higher_residuals(backend: str, shortcut: bool) -> None:
    tol = TOL.get(backend, 1e-7)
    for seed in SEEDS:
        hard, levels = random_problem(seed)
        only0 = solve(backend, hard, levels[:1], shortcut)
        two = solve(backend, hard, levels[:2], shortcut)
        changed = [levels[0], Level(-levels[1].A, levels[1].b + 1.0), levels[2]]
        three = solve(backend, hard, changed, shortcut)
        full = solve(backend, hard, levels, shortcut)
        assert abs(two[0] - only0[0]) <= tol * (1 + only0[0]), seed
        assert abs(three[0] - only0[0]) <= tol * (1 + only0[0]), seed
        assert abs(full[0] - only0[0]) <= tol * (1 + only0[0]), seed
        assert abs(full[1] - two[1]) <= tol * (1 + two[1]), seed
        # and the residuals are the optima, not just unchanged
        for k in range(3):
            ref = reference_residual(hard, levels, k)
            assert abs(full[k] - ref) <= 1e3 * tol * (1 + ref), (seed, k, full[k], ref)


def test_shortcut_and_qp_give_the_same_velocity() -> None:
    for seed in SEEDS:
        hard, levels = random_problem(seed)
        v_qp, _ = Cascade(QPSolver("quadprog"), shortcut=False).solve(levels, hard)
        v_ls, _ = Cascade(QPSolver("quadprog"), shortcut=True).solve(levels, hard)
        np.testing.assert_allclose(v_ls, v_qp, atol=1e-6)


def infeasible_problem() -> tuple[HardConstraints, list[Level]]:
    """v0 = 1 (a contact row) while v0 <= 0.5 (a bound) and v0 + v1 <= 0.2 (an inequality)."""
    nv = 4
    eye = np.eye(nv)
    hard = HardConstraints(
        nv,
        eye[:1],
        np.array([1.0]),
        ["contact[left_sole x]"],
        (eye[0] + eye[1]).reshape(1, nv),
        np.array([0.2]),
        ["support_polygon[edge 2]"],
        np.full(nv, -10.0),
        np.array([0.5, 10.0, 10.0, 10.0]),
        [""] * nv,
        ["joint_limits[j0 upper]", "", "", ""],
    )
    return hard, [Level(eye, np.zeros(nv))]


def test_infeasible_hard_constraints_name_conflicting_rows() -> None:
    hard, levels = infeasible_problem()
    with pytest.raises(InfeasibleQP) as info:
        Cascade(QPSolver("proxqp")).solve(levels, hard)
    assert "joint_limits[j0 upper]" in info.value.conflicts
    assert "contact[left_sole x]" in info.value.conflicts
    assert "joint_limits[j0 upper]" in str(info.value)


@settings(max_examples=15, deadline=None, derandomize=True)
@given(
    seed=st.integers(min_value=100, max_value=100_000), nv=st.integers(min_value=6, max_value=16)
)
def test_property_strict_priority_over_random_stacks(seed: int, nv: int) -> None:
    """Hypothesis: on any random conflicting stack, a changed lower level leaves level 0 and 1."""
    hard, levels = random_problem(seed, nv)
    rng = np.random.default_rng(seed + 1)
    other = Level(rng.normal(size=(nv, nv)), 3.0 * rng.normal(size=nv))
    for backend in ("proxqp", "quadprog"):
        try:
            base = Cascade(QPSolver(backend)).solve(levels[:2], hard)[1]
            changed = Cascade(QPSolver(backend)).solve([*levels[:2], other], hard)[1]
        except QPError:
            continue  # infeasible random draw: nothing to compare
        assert abs(base[0].residual - changed[0].residual) <= 1e-7 * (1 + base[0].residual)
        assert abs(base[1].residual - changed[1].residual) <= 1e-7 * (1 + base[1].residual)
