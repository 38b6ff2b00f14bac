"""Optimality conditions of a QP solution, computed from the record, not trusted from the solver.

With the sign conventions of qpsolvers (z >= 0 for ``G x <= h``, z_box < 0 on an
active lower bound and > 0 on an active upper bound), the KKT conditions are

* primal residual  ``r_p = max(|A x - b|_inf, [G x - h]^+, [lb - x]^+, [x - ub]^+)``
* dual residual    ``r_d = |P x + q + A^T y + G^T z + z_box|_inf``
* duality gap      ``r_g = |x^T P x + q^T x + b^T y + h^T z + lb^T z_box^- + ub^T z_box^+|``

all zero at the optimum (see Caron 2022, "Optimality conditions and numerical
tolerances in QP solvers"). Missing duals make the dual residual and gap
infinite: a solution that cannot be checked is not counted as a success.
Empty blocks (zero rows) and infinite bounds are handled, unlike a plain
``np.max`` over an empty array.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc.qpbench.problem import QPRecord


@dataclass(frozen=True)
class Residuals:
    """Primal residual, dual residual and duality gap of one solution (inf if undefined)."""

    primal: float
    dual: float
    gap: float

    def within(self, primal_tol: float, dual_tol: float, gap_tol: float) -> bool:
        """True if every residual is finite and below its tolerance."""
        return self.primal <= primal_tol and self.dual <= dual_tol and self.gap <= gap_tol


INF_RESIDUALS = Residuals(np.inf, np.inf, np.inf)


def _max0(v: np.ndarray) -> float:
    return float(max(0.0, np.max(v))) if v.size else 0.0


def primal_residual(rec: QPRecord, x: np.ndarray) -> float:
    """Largest constraint violation of ``x``, shape (n,), in the units of the constraints."""
    r = 0.0
    if rec.A is not None and rec.b is not None and rec.n_eq:
        r = max(r, float(np.max(np.abs(rec.A @ x - rec.b))))
    if rec.G is not None and rec.h is not None:
        r = max(r, _max0(rec.G @ x - rec.h))
    if rec.lb is not None:
        r = max(r, _max0(rec.lb - x))
    if rec.ub is not None:
        r = max(r, _max0(x - rec.ub))
    return r


def _box_dual(rec: QPRecord, z_box: np.ndarray | None) -> np.ndarray | None:
    if rec.lb is None and rec.ub is None:
        return np.zeros(rec.n)
    return z_box


def dual_residual(
    rec: QPRecord,
    x: np.ndarray,
    y: np.ndarray | None,
    z: np.ndarray | None,
    z_box: np.ndarray | None,
) -> float:
    """Stationarity residual ``|P x + q + A^T y + G^T z + z_box|_inf``."""
    grad = rec.P @ x + rec.q
    if rec.n_eq:
        if y is None or rec.A is None:
            return np.inf
        grad = grad + rec.A.T @ y
    if rec.n_ineq:
        if z is None or rec.G is None:
            return np.inf
        grad = grad + rec.G.T @ z
    zb = _box_dual(rec, z_box)
    if zb is None:
        return np.inf
    return float(np.max(np.abs(grad + zb))) if grad.size else 0.0


def duality_gap(
    rec: QPRecord,
    x: np.ndarray,
    y: np.ndarray | None,
    z: np.ndarray | None,
    z_box: np.ndarray | None,
) -> float:
    """Duality gap ``|x^T P x + q^T x + b^T y + h^T z + lb^T z_box^- + ub^T z_box^+|``."""
    gap = float(x @ rec.P @ x + rec.q @ x)
    if rec.n_eq:
        if y is None or rec.b is None:
            return np.inf
        gap += float(rec.b @ y)
    if rec.n_ineq:
        if z is None or rec.h is None:
            return np.inf
        gap += float(rec.h @ z)
    zb = _box_dual(rec, z_box)
    if zb is None:
        return np.inf
    # An infinite bound carries no multiplier; skip it rather than form inf * 0.
    if rec.lb is not None:
        finite = np.isfinite(rec.lb)
        gap += float(rec.lb[finite] @ np.minimum(zb, 0.0)[finite])
    if rec.ub is not None:
        finite = np.isfinite(rec.ub)
        gap += float(rec.ub[finite] @ np.maximum(zb, 0.0)[finite])
    return abs(gap)


def residuals(
    rec: QPRecord,
    x: np.ndarray | None,
    y: np.ndarray | None = None,
    z: np.ndarray | None = None,
    z_box: np.ndarray | None = None,
) -> Residuals:
    """All three residuals of a primal-dual solution; all inf if ``x`` is None or not finite."""
    if x is None:
        return INF_RESIDUALS
    x = np.asarray(x, dtype=np.float64).reshape(-1)
    if x.shape != (rec.n,) or not np.all(np.isfinite(x)):
        return INF_RESIDUALS
    values = (
        primal_residual(rec, x),
        dual_residual(rec, x, y, z, z_box),
        duality_gap(rec, x, y, z, z_box),
    )
    clean = [v if np.isfinite(v) else np.inf for v in values]
    return Residuals(*clean)
