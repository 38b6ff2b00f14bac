"""The full-column-rank active set (least distance in ``y = R z``) against a QP backend."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.ik.hierarchy import Cascade
from wbc.ik.least_distance import LeastDistance
from wbc.ik.solvers import QPSolver


def random_level(seed: int, m: int, n: int, p: int) -> tuple[np.ndarray, ...]:
    """A tall level ``M`` (m, n) whose unconstrained optimum violates several of p rows."""
    rng = np.random.default_rng(seed)
    M = rng.normal(size=(m, n)) * np.geomspace(1.0, 1e-3, n)  # graded columns, as with damping
    r = 3.0 * rng.normal(size=m)
    C = rng.normal(size=(p, n))
    d = 0.05 + 0.5 * rng.uniform(size=p)
    # the cascade hands every level its room plus feas_tol (rounding of a higher level's step)
    return M, r, C, d + 1e-9


@pytest.mark.parametrize("seed", range(12))
def test_least_distance_matches_the_qp_optimum(seed: int) -> None:
    M, r, C, d = random_level(seed, 20, 8, 16)
    cascade = Cascade(QPSolver("clarabel"))
    z_ls = np.linalg.lstsq(M, r, rcond=None)[0]
    assert np.any(C @ z_ls > d), "the test needs active rows"
    z = cascade._least_distance(M, r, C, d, np.zeros(0, dtype=int))
    assert z is not None
    z_ref = QPSolver("clarabel").solve(M.T @ M, -M.T @ r, C, d)
    cost = float(np.sum((M @ z - r) ** 2))
    cost_ref = float(np.sum((M @ z_ref - r) ** 2))
    assert np.all(C @ z <= d + 1e-10)
    assert cost <= cost_ref * (1.0 + 1e-7) + 1e-12
    np.testing.assert_allclose(z, z_ref, atol=1e-6)
    # the KKT multipliers it reports: the rows fixed for lower levels are active at z
    assert np.allclose(C[cascade._local_fixed] @ z, d[cascade._local_fixed], atol=1e-10)


@pytest.mark.parametrize("seed", range(6))
def test_least_distance_warm_start_gives_the_same_optimum(seed: int) -> None:
    M, r, C, d = random_level(100 + seed, 20, 8, 16)
    cascade = Cascade(QPSolver("clarabel"))
    cascade.active_set_iterations = 60  # cold starts from z = 0 on these take up to 40
    cold = cascade._least_distance(M, r, C, d, np.zeros(0, dtype=int))
    assert cold is not None
    active = cascade._local_active
    warm = cascade._least_distance(M, r, C, d, active)
    assert warm is not None
    assert cascade.stats["active set (warm)"] >= 1
    np.testing.assert_allclose(warm, cold, atol=1e-10)


def test_rank_deficient_rows_are_left_to_the_general_method() -> None:
    M, r, C, d = random_level(7, 20, 8, 16)
    M[:, 3] = M[:, 2]  # dependent columns: no unique R^-1
    assert not LeastDistance(M, r, C, d).ok
