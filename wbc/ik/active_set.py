"""Exact level solutions without a QP backend: least-squares repair and active sets.

Each level of the cascade asks for ``min ||M z - r||^2 s.t. C z <= d`` (``d > 0``,
so ``z = 0`` is feasible). These methods try, in order of cost:

1. *zero-cost repair* (velocity space): if ``M z = r`` is solvable its optimum is 0,
   so any feasible ``z`` meeting it exactly is optimal; violated rows are added as
   equalities to one least squares.
2. *warm guess*: the equality-constrained optimum on last tick's active rows.
3. a *primal active-set method* (Nocedal & Wright, alg. 16.3) with ratio tests.

Every answer is accepted only when it passes the KKT test (feasible, stationary,
multipliers >= 0); otherwise the caller solves the level with the QP backend.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from wbc.ik.least_distance import LeastDistance
from wbc.ik.linalg import RowSpace, lstsq_nullspace, lstsq_step, ratio_test

_NONE = np.zeros(0, dtype=int)


class ActiveSetMixin:
    """The shortcut solvers of :class:`wbc.ik.hierarchy.Cascade` (state lives there)."""

    rank_tol: float
    feas_tol: float
    active_set_iterations: int
    stats: Counter[str]
    _active: dict[int, np.ndarray]
    _local_active: np.ndarray
    _local_fixed: np.ndarray
    _repair_rows: np.ndarray

    def _zero_cost_repair(
        self,
        A: np.ndarray,
        r: np.ndarray,
        N: np.ndarray,
        Nz: np.ndarray,
        G: np.ndarray,
        d: np.ndarray,
        k: int,
    ) -> np.ndarray | None:
        """A feasible step with the level's residual at zero, if one is found cheaply.

        When ``M z = r`` is solvable (the level can be met exactly) its optimal cost is
        0, so *any* feasible ``z`` with ``M z = r`` is optimal, with all multipliers 0.
        Violated rows (and the rows active here last tick) are added as equalities
        ``C_i z = d_i`` and the stacked system is solved in least squares; the step is
        used only if it meets the level exactly and every row holds. Returns the
        velocity step ``N z`` or None.
        """
        excess = G @ Nz - d
        if excess.max(initial=0.0) <= 0.0:  # every row holds (the common case: no slack needed)
            return Nz
        slack = 1e-12 * (1.0 + np.abs(d))
        if not (excess > slack).any():
            return Nz
        if np.abs(A @ Nz - r).max() > 1e-10 * (1.0 + np.abs(r).max()):
            return None  # the level cannot be met exactly: its cost is not 0
        in_work = excess > slack  # (boolean masks: np.union1d sorts, ~20 us a call)
        last = self._active.get(k, _NONE)
        in_work[last[last < G.shape[0]]] = True
        work = np.flatnonzero(in_work)
        for _ in range(3):
            M = A @ N
            stacked = np.vstack((M, G[work] @ N))
            Nz2, _, _ = lstsq_step(stacked, np.concatenate((r, d[work])), N, self.rank_tol)
            if np.abs(A @ Nz2 - r).max() > 1e-10 * (1.0 + np.abs(r).max()):
                return None  # the added rows take freedom the level needs
            excess = G @ Nz2 - d
            bad = excess > slack
            if not bad.any():
                self.stats["least squares + rows at bounds"] += 1
                self._repair_rows = work
                return Nz2
            in_work |= bad
            work = np.flatnonzero(in_work)
        return None

    def _eqp(
        self, M: np.ndarray, r: np.ndarray, C: np.ndarray, d: np.ndarray, idx: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, float] | None:
        """``min ||M z - r||^2 s.t. C_W z = d_W`` (W = idx): ``(z, multipliers, scale)``.

        None if the rows of W are dependent or stationarity fails numerically.
        """
        Cw = C[idx]
        rows_w = RowSpace(Cw, self.rank_tol)
        zp = rows_w.particular(d[idx])
        if zp is None:
            return None
        K = rows_w.kernel
        w, _, _ = lstsq_nullspace(M @ K, r - M @ zp, self.rank_tol)
        zc = zp + K @ w
        g = M.T @ (M @ zc - r)
        lam = rows_w.multipliers(g)
        scale = 1.0 + float(np.abs(g).max())
        if np.abs(Cw.T @ lam + g).max() > 1e-8 * scale:
            return None
        return zc, lam, scale

    def _active_set(
        self,
        M: np.ndarray,
        r: np.ndarray,
        z: np.ndarray,
        C: np.ndarray,
        d: np.ndarray,
        prev: np.ndarray,
    ) -> np.ndarray | None:
        """Exact optimum of ``min ||M z - r||^2 s.t. C z <= d``, or None (then use a QP).

        ``z`` is the unconstrained minimum-norm solution. First guesses: last tick's
        active rows, then those plus the row their optimum violates most. Then a primal
        active-set method (Nocedal & Wright, alg. 16.3) from a feasible point (the guess if
        feasible, else ``z = 0``, feasible since ``d > 0``): step toward the equality-constrained
        optimum of the working set, stop at the first blocking row and add it; at an
        optimum of the working set, drop the most negative multiplier. The result is
        accepted only if it passes the KKT test (feasible, multipliers >= 0).
        """
        slack = 1e-12 * (1.0 + np.abs(d))  # rounding only: d already holds feas_tol
        if not (C @ z - d > slack).any():
            self._local_active = self._local_fixed = _NONE
            return z
        if M.shape[0] >= M.shape[1]:
            tall = self._least_distance(M, r, C, d, prev)
            if tall is not None:
                return tall
        z_cur, work = np.zeros_like(z), []
        # guesses: last tick's rows (a feasible optimum there with a negative multiplier is
        # the usual case, one row to drop: the iterations start from it), then those plus
        # the row their optimum violates most
        idx = prev if prev.size else np.array([int(np.argmax(C @ z - d))])
        for attempt in range(2):
            guess = self._eqp(M, r, C, d, idx)
            if guess is None:
                break
            zc, lam, scale = guess
            excess = C @ zc - d
            if (excess <= slack).all():
                if lam.min(initial=0.0) >= -1e-10 * scale:
                    return self._accept(idx, zc, lam, scale, "active set (warm)")
                z_cur, work = zc, list(idx)
                break
            if attempt == 0:
                idx = np.unique(np.append(idx, int(np.argmax(excess))))
        for _ in range(self.active_set_iterations):
            idx = np.array(sorted(work), dtype=int)
            if idx.size:
                sol = self._eqp(M, r, C, d, idx)
                if sol is None:
                    self.stats["qp: dependent working set"] += 1
                    return None
                z_eq, lam, scale = sol
            else:
                z_eq, lam, scale = z, np.zeros(0), 1.0
            p = z_eq - z_cur
            if np.abs(p).max() <= 1e-12 * (1.0 + np.abs(z_cur).max()):
                if lam.size == 0 or lam.min() >= -1e-10 * scale:
                    if (C @ z_eq <= d + slack).all():
                        return self._accept(idx, z_eq, lam, scale, "active set")
                    self.stats["qp: infeasible iterate"] += 1
                    return None
                work.remove(int(idx[int(np.argmin(lam))]))
                continue
            alpha, block = ratio_test(C, d, z_cur, p, idx)
            z_cur = z_cur + alpha * p
            if block >= 0:
                work.append(block)
        self.stats["qp: iterations"] += 1
        return None

    def _least_distance(
        self,
        M: np.ndarray,
        r: np.ndarray,
        C: np.ndarray,
        d: np.ndarray,
        prev: np.ndarray,
        ld: LeastDistance | None = None,
    ) -> np.ndarray | None:
        """The active set of a full-column-rank level in ``y = R z`` (:mod:`wbc.ik.least_distance`).

        Its answer passes the same KKT test as the general method's, in the level's own
        coordinates; None (use the general method) if ``M`` is rank deficient, the working
        set degenerates or the test fails.
        """
        ld = LeastDistance(M, r, C, d) if ld is None else ld
        if not ld.ok:
            return None
        sol = ld.solve(prev, self.active_set_iterations)
        if sol is None:
            return None
        y, idx, lam, how = sol
        z = ld.z(y)
        slack = 1e-12 * (1.0 + np.abs(d))
        if (C @ z > d + slack).any():
            z = ld.refine(z, idx)  # the rounding of R^-1 (ill-conditioned levels)
            if (C @ z > d + slack).any():
                return None
        g = M.T @ (M @ z - r)
        scale = 1.0 + float(np.abs(g).max())
        if idx.size:
            if lam.min() < -1e-10 * scale or np.abs(C[idx].T @ lam + g).max() > 1e-8 * scale:
                return None
        elif np.abs(g).max() > 1e-8 * scale:
            return None
        return self._accept(idx, z, lam, scale, how)

    def _accept(
        self, idx: np.ndarray, z: np.ndarray, lam: np.ndarray, scale: float, how: str
    ) -> np.ndarray:
        self._local_active = idx
        self._local_fixed = idx[lam > 1e-6 * scale]
        self.stats[how] += 1
        return z

    def _strictly_active(
        self, M: np.ndarray, r: np.ndarray, z: np.ndarray, C: np.ndarray, active: np.ndarray
    ) -> np.ndarray:
        """Active rows with a positive multiplier at ``z``, or none if no valid multiplier is found.

        Multipliers solve the stationarity ``M^T (M z - r) + C_A^T lam = 0`` in least squares;
        they count only if that holds and ``lam >= 0``.
        """
        if active.size == 0:
            return active
        g = M.T @ (M @ z - r)
        Ca = C[active]
        rows_a = RowSpace(Ca, self.rank_tol)
        if rows_a.rank == active.size:
            lam = rows_a.multipliers(g)
        else:  # dependent active rows: any valid multiplier vector will do
            lam, _, _ = lstsq_nullspace(Ca.T, -g, self.rank_tol)
        scale = 1.0 + float(np.abs(g).max())
        if np.abs(Ca.T @ lam + g).max() > 1e-7 * scale or lam.min() < -1e-7 * scale:
            return np.zeros(0, dtype=int)
        return active[lam > 1e-6 * scale]
