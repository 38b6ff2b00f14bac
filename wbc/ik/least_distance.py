"""Exact active set of a level whose rows have full column rank, as a least-distance problem.

When ``M`` (shape (m, n), m >= n) has full column rank, ``M = Q R`` turns the level
``min ||M z - r||^2 s.t. C z <= d`` into ``min ||y - y0||^2 s.t. B y <= d`` with
``y = R z``, ``y0 = (Q^T r)[:n]`` and ``B = C R^-1``. An equality-constrained step on
a working set ``W`` is then one small Cholesky solve, ``(B_W B_W^T) lam = B_W y0 - d_W``,
``y = y0 - B_W^T lam``, instead of a pivoted QR of ``C_W`` and a least squares in its
kernel. The multipliers are those of the original problem (``M^T (M z - r) = -C_W^T lam``),
so the caller's KKT test applies unchanged. The lowest level of a stack (posture and
damping) has this shape, and it is the level whose active set runs every tick.
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack

from wbc.ik.linalg import ratio_test

#: ``R`` with a diagonal below this times its largest entry is left to the general method
_COND_TOL = 1e-8


class LeastDistance:
    """``min ||M z - r||^2 s.t. C z <= d`` for ``M`` of full column rank, in ``y = R z``.

    Args:
        M: shape (m, n), m >= n. r: shape (m,). C: shape (p, n). d: shape (p,).

    Attributes:
        ok: False if ``M`` is (numerically) rank deficient; then nothing else is set.
    """

    def __init__(self, M: np.ndarray, r: np.ndarray, C: np.ndarray, d: np.ndarray) -> None:
        m, n = M.shape
        qr, tau, _, info = lapack.dgeqrf(np.asfortranarray(M))
        diag = np.abs(qr.diagonal())
        self.ok = bool(info == 0 and n > 0 and diag.min() > _COND_TOL * diag.max())
        if not self.ok:
            return
        self.n = n
        self._R = qr[:n, :n]  # dtrtrs reads the upper triangle only
        qtr, _, _ = lapack.dormqr("L", "T", qr, tau, r.reshape(-1, 1), lwork=max(1, 64 * m))
        self.y0 = qtr[:n, 0]
        # B = C R^-1 by an explicit inverse of the small triangle: OpenBLAS's multi-RHS
        # triangular solve (trsm) takes milliseconds on a loaded machine, a GEMM microseconds
        R_inv, info = lapack.dtrtri(self._R, lower=0)
        self.ok = info == 0
        self.B = C @ np.triu(R_inv)
        self.d = d
        self._C = C

    def z(self, y: np.ndarray) -> np.ndarray:
        """``z = R^-1 y``, shape (n,)."""
        z, _ = lapack.dtrtrs(self._R, y, lower=0)
        return np.asarray(z)

    def refine(self, z: np.ndarray, idx: np.ndarray) -> np.ndarray:
        """``z`` (shape (n,)) corrected so that the rows ``idx`` hold to rounding.

        ``B`` holds the rounding of ``R^-1`` (up to ``cond(R) eps``), so ``C_W z`` can
        miss ``d_W`` by more than the KKT test allows; one step of iterative refinement,
        the minimum-norm correction in ``y``, removes it.
        """
        if idx.size == 0:
            return z
        Bw = self.B[idx]
        c, info = lapack.dpotrf(Bw @ Bw.T, lower=0, clean=0)
        if info != 0:
            return z
        mu, _ = lapack.dpotrs(c, self.d[idx] - self._C[idx] @ z, lower=0)
        dz, _ = lapack.dtrtrs(self._R, Bw.T @ mu, lower=0)
        return np.asarray(z + dz)

    def eqp(self, idx: np.ndarray) -> tuple[np.ndarray, np.ndarray] | None:
        """``(y, lam)`` of ``min ||y - y0||^2 s.t. B_W y = d_W``; None if the rows are dependent."""
        if idx.size == 0:
            return self.y0, np.zeros(0)
        Bw = self.B[idx]
        H = Bw @ Bw.T
        c, info = lapack.dpotrf(H, lower=0, clean=0)
        if info != 0:
            return None
        dc = np.abs(c.diagonal())
        # a pivot far below the others: dependent rows (their multipliers are not unique)
        if dc.min() <= 1e-7 * np.sqrt(max(float(H.diagonal().max()), 1e-300)):
            return None
        lam, info = lapack.dpotrs(c, Bw @ self.y0 - self.d[idx], lower=0)
        if info != 0:
            return None
        return self.y0 - Bw.T @ lam, lam

    def solve(
        self, prev: np.ndarray, iterations: int
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, str] | None:
        """Primal active set from last tick's rows: ``(y, working rows, lam, how)`` or None.

        First guess: ``prev`` plus the most violated row. Otherwise the primal
        active-set method (Nocedal & Wright, alg. 16.3) from the guess if feasible, else
        from ``y = 0`` (feasible: ``d > 0``). The caller checks the KKT conditions.
        """
        B, d = self.B, self.d
        # B carries the rounding of R^-1: rows are checked loosely here, exactly (in z,
        # after refinement) by the caller's KKT test
        slack = 1e-9 * (1.0 + np.abs(d))
        y_cur = np.zeros(self.n)
        work: list[int] = []
        # guesses: last tick's rows, then those plus the row their optimum violates most
        idx = prev if prev.size else np.array([int(np.argmax(B @ self.y0 - d))])
        for attempt in range(2):
            guess = self.eqp(idx)
            if guess is None:
                break
            y, lam = guess
            excess = B @ y - d
            if (excess <= slack).all():
                if lam.min(initial=0.0) >= -1e-10 * (1.0 + float(np.abs(lam).max(initial=0.0))):
                    return y, idx, lam, "active set (warm)"
                y_cur, work = y, list(idx)  # feasible: the iterations start here
                break
            if attempt == 0:
                idx = np.unique(np.append(idx, int(np.argmax(excess))))
        for _ in range(iterations):
            idx = np.array(sorted(work), dtype=int)
            sol = self.eqp(idx)
            if sol is None:
                return None
            y_eq, lam = sol
            p = y_eq - y_cur
            if np.abs(p).max() <= 1e-12 * (1.0 + np.abs(y_cur).max()):
                if lam.size == 0 or lam.min() >= 0.0:
                    return y_eq, idx, lam, "active set"
                work.remove(int(idx[int(np.argmin(lam))]))
                continue
            alpha, block = ratio_test(B, d, y_cur, p, idx)
            y_cur = y_cur + alpha * p
            if block >= 0:
                work.append(block)
        return None
