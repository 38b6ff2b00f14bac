"""Small dense linear algebra for the null-space cascade, on LAPACK directly.

``numpy.linalg.svd``/``lstsq`` cost 30-40 us on the 12x38 matrices of one IK
tick; column-pivoted QR through ``scipy.linalg.lapack`` costs a few us and
reveals the rank just as well for this use (rank-revealing, not singular values).
"""

from __future__ import annotations

import numpy as np
from scipy.linalg import lapack


def _full_q(qr: np.ndarray, tau: np.ndarray) -> np.ndarray:
    """Full orthogonal factor (shape (n, n)) of a Householder QR of an (n, m) matrix."""
    n, m = qr.shape
    if m >= n:
        a, t = qr[:, :n], tau[:n]
    else:
        a = np.zeros((n, n), order="F")
        a[:, :m] = qr
        t = np.zeros(n)
        t[: tau.size] = tau
    q, _, info = lapack.dorgqr(a, t, lwork=max(1, 64 * n))
    if info != 0:
        raise np.linalg.LinAlgError(f"dorgqr failed (info={info})")
    return np.asarray(q)


def lstsq_nullspace(
    M: np.ndarray, r: np.ndarray, rank_tol: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """Minimum-norm least-squares solution of ``M z = r`` and an orthonormal basis of ker(M).

    Uses a column-pivoted QR of ``M^T`` (``M^T P = Q R``); rows of ``R`` whose
    diagonal is below ``rank_tol * |R_00|`` are treated as zero.

    Args:
        M: matrix, shape (m, n).
        r: right-hand side, shape (m,).
        rank_tol: relative rank threshold.

    Returns:
        z: shape (n,); N: shape (n, n - rank), ``M N = 0``, ``N^T N = I``; rank.
    """
    m, n = M.shape
    if m == 0 or n == 0:
        return np.zeros(n), np.eye(n), 0
    if m > n:
        tall = _tall_full_rank(M, r, rank_tol)
        if tall is not None:
            return tall, np.zeros((n, 0)), n
    qr, jpvt, tau, _, info = lapack.dgeqp3(np.asfortranarray(M.T))
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeqp3 failed (info={info})")
    k = min(m, n)
    diag = np.abs(qr.diagonal()[:k])
    if diag[0] == 0.0:
        return np.zeros(n), np.eye(n), 0
    rank = int(np.count_nonzero(diag > rank_tol * diag[0]))
    Q = _full_q(qr, tau)
    rp = r[jpvt - 1]  # P^T r
    if rank == m:
        # M^T P = Q1 R1 with R1 square upper triangular (dtrtrs reads the upper part only)
        y, info = lapack.dtrtrs(qr[:rank, :rank], rp, lower=0, trans=1)
    else:
        # least squares on R1^T (m, rank), full column rank
        R1 = np.triu(qr[:rank, :])
        qr2, tau2, _, _ = lapack.dgeqrf(np.asfortranarray(R1.T))
        qtr, _, _ = lapack.dormqr("L", "T", qr2, tau2, rp.reshape(-1, 1), lwork=max(1, 64 * m))
        y, info = lapack.dtrtrs(np.triu(qr2[:rank, :rank]), qtr[:rank, 0], lower=0)
    z = Q[:, :rank] @ y
    return z, Q[:, rank:], rank


def _tall_full_rank(M: np.ndarray, r: np.ndarray, rank_tol: float) -> np.ndarray | None:
    """Least squares of a tall (m > n) matrix of full column rank; None if rank-deficient.

    Pivoted QR of ``M`` itself (``M P = Q R``): ``z = P R^-1 (Q^T r)[:n]``, no kernel.
    """
    n = M.shape[1]
    qr, jpvt, tau, _, info = lapack.dgeqp3(np.asfortranarray(M))
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeqp3 failed (info={info})")
    diag = np.abs(qr.diagonal()[:n])
    if diag[0] == 0.0 or diag[-1] <= rank_tol * diag[0]:
        return None
    qtr, _, _ = lapack.dormqr("L", "T", qr, tau, r.reshape(-1, 1), lwork=max(1, 64 * M.shape[0]))
    y, _ = lapack.dtrtrs(qr[:n, :n], qtr[:n, 0], lower=0)
    z = np.empty(n)
    z[jpvt - 1] = y
    return z


class RowSpace:
    """Factorisation of a set of constraint rows ``C`` (shape (m, n)) for an active-set step.

    One pivoted QR of ``C^T`` (``C^T P = Q R``) gives the minimum-norm solution of
    ``C z = d``, an orthonormal basis of ker(C), and the multipliers ``lam`` of
    ``C^T lam = -g`` (exact when the rows are independent).
    """

    def __init__(self, C: np.ndarray, rank_tol: float) -> None:
        m, n = C.shape
        self.m, self.n = m, n
        qr, jpvt, tau, _, info = lapack.dgeqp3(np.asfortranarray(C.T))
        if info != 0:
            raise np.linalg.LinAlgError(f"dgeqp3 failed (info={info})")
        diag = np.abs(qr.diagonal()[: min(m, n)])
        self.rank = int(np.count_nonzero(diag > rank_tol * diag[0])) if diag[0] > 0.0 else 0
        self._qr, self._perm = qr, jpvt - 1
        self.Q = _full_q(qr, tau)

    @property
    def kernel(self) -> np.ndarray:
        """Orthonormal basis of ker(C), shape (n, n - rank)."""
        return self.Q[:, self.rank :]

    def particular(self, d: np.ndarray) -> np.ndarray | None:
        """Minimum-norm ``z`` with ``C z = d`` (shape (n,)); None if the rows are dependent."""
        if self.rank < self.m:
            return None
        y, _ = lapack.dtrtrs(self._qr[: self.m, : self.m], d[self._perm], lower=0, trans=1)
        return self.Q[:, : self.m] @ y

    def multipliers(self, g: np.ndarray) -> np.ndarray:
        """``lam`` (shape (m,)) minimising ``||C^T lam + g||``, for independent rows."""
        Q1 = self.Q[:, : self.m]
        y, _ = lapack.dtrtrs(self._qr[: self.m, : self.m], -(Q1.T @ g), lower=0)
        lam = np.empty(self.m)
        lam[self._perm] = y
        return lam


def lstsq_step(
    M: np.ndarray, r: np.ndarray, N: np.ndarray, rank_tol: float
) -> tuple[np.ndarray, np.ndarray, int]:
    """One cascade step in velocity space: ``(N z, N ker(M), rank)`` for the min-norm ``z``.

    Same result as :func:`lstsq_nullspace` followed by ``N @ z`` and ``N @ ker``, but
    the orthogonal factor is applied to ``N`` (shape (nv, n)) directly (``dormqr``)
    instead of being formed, which saves calls on the hot path.
    """
    m, n = M.shape
    if m == 0 or n == 0:
        return np.zeros(N.shape[0]), N, 0
    if m > n:
        tall = _tall_full_rank(M, r, rank_tol)
        if tall is not None:
            return N @ tall, N[:, :0], n
    qr, jpvt, tau, _, info = lapack.dgeqp3(np.asfortranarray(M.T))
    if info != 0:
        raise np.linalg.LinAlgError(f"dgeqp3 failed (info={info})")
    k = min(m, n)
    diag = np.abs(qr.diagonal()[:k])
    if diag[0] == 0.0:
        return np.zeros(N.shape[0]), N, 0
    rank = int(np.count_nonzero(diag > rank_tol * diag[0]))
    if rank < m:  # rank-deficient rows: the general routine
        z, ker, rank = lstsq_nullspace(M, r, rank_tol)
        return N @ z, N @ ker, rank
    NQ, _, info = lapack.dormqr(
        "R", "N", qr, tau, np.asfortranarray(N), lwork=max(1, 64 * N.shape[0])
    )
    if info != 0:
        raise np.linalg.LinAlgError(f"dormqr failed (info={info})")
    y, _ = lapack.dtrtrs(qr[:rank, :rank], r[jpvt - 1], lower=0, trans=1)
    return NQ[:, :rank] @ y, NQ[:, rank:], rank


def ratio_test(
    C: np.ndarray, d: np.ndarray, x: np.ndarray, p: np.ndarray, working: np.ndarray
) -> tuple[float, int]:
    """Primal active-set step: the largest ``alpha <= 1`` keeping ``C (x + alpha p) <= d``.

    Args:
        C, d: inequality rows, shapes (m, n) and (m,).
        x: current feasible point, shape (n,); p: step direction, shape (n,).
        working: indices of the working-set rows, which stay active and never block.

    Returns:
        ``(alpha, block)``: the step length and the blocking row (-1 when none blocks).
    """
    Cp = C @ p
    room = d - C @ x
    can_block = Cp > 1e-14 * (1.0 + np.abs(room))
    can_block[working] = False  # rows of the working set stay active
    moving = np.flatnonzero(can_block)
    if moving.size:
        ratios = np.maximum(room[moving], 0.0) / Cp[moving]
        j = int(np.argmin(ratios))
        if ratios[j] < 1.0:
            return float(ratios[j]), int(moving[j])
    return 1.0, -1
