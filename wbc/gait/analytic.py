"""Analytic CoM for a piecewise-polynomial ZMP (Harada et al. 2005, eqs. 16-20).

Per segment j the CoM (of robot + object) solving eq. 16,
``x_Z = x - x'' / w^2`` with ``w = sqrt(g / (z~_G - z_Z))``, is
``x(tau) = V cosh(w tau) + W sinh(w tau) + sum_i A_i tau^i`` with
``a_i = A_i - (i+1)(i+2) A_{i+2} / w^2`` (eqs. 18-20). ``V, W`` follow from
continuity of position and velocity at the boundaries plus two end
conditions (initial and final CoM position): a banded linear system solved by
``scipy.linalg.solve_banded``. It is solved in the equivalent, better
conditioned basis ``P e^{-w tau} + Q e^{w (tau - T)}`` (both terms bounded on
the segment); ``V = P + Q e^{-wT}``, ``W = Q e^{-wT} - P``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy.linalg import solve_banded

from wbc.gait.zmp_reference import ZmpReference, polyval
from wbc.models._common import GRAVITY, FloatArray, ModelError


def particular_coeffs(zmp_coeffs: FloatArray, omega: float) -> FloatArray:
    """CoM polynomial ``A`` from ZMP polynomial ``a`` (eqs. 19, 20), both shape (m, n+1, d)."""
    A = zmp_coeffs.copy()
    n = A.shape[1] - 1
    for i in range(n - 2, -1, -1):
        A[:, i] = zmp_coeffs[:, i] + (i + 1) * (i + 2) * A[:, i + 2] / omega**2
    return A


@dataclass(frozen=True)
class AnalyticCoM:
    """Solved CoM trajectory of the augmented CoM, per axis x, y.

    Attributes:
        reference: the ZMP reference.
        omega: ``w = sqrt(g / h)`` [1/s].
        height: augmented-CoM height above the ground h [m].
        A: CoM polynomial coefficients, shape (m, 4, 2).
        P: decaying-exponential coefficients [m], shape (m, 2).
        Q: growing-exponential coefficients [m], shape (m, 2).
    """

    reference: ZmpReference
    omega: float
    height: float
    A: FloatArray
    P: FloatArray
    Q: FloatArray

    @property
    def V(self) -> FloatArray:
        """Paper's cosh coefficients [m], shape (m, 2)."""
        e = np.exp(-self.omega * self.reference.durations)[:, None]
        return self.P + self.Q * e

    @property
    def W(self) -> FloatArray:
        """Paper's sinh coefficients [m], shape (m, 2)."""
        e = np.exp(-self.omega * self.reference.durations)[:, None]
        return self.Q * e - self.P

    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """CoM position [m], velocity [m/s], acceleration [m/s^2] at times ``t``, each (N, 2)."""
        seg, tau = self.reference.segment(t)
        return self.evaluate_local(seg, tau)

    def evaluate_local(
        self, seg: np.ndarray, tau: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray]:
        """Like :meth:`evaluate` at segment indices ``seg`` and local times ``tau`` [s]."""
        w = self.omega
        decay = np.exp(-w * tau)[:, None] * self.P[seg]
        grow = np.exp(w * (tau - self.reference.durations[seg]))[:, None] * self.Q[seg]
        A = self.A[seg]
        pos = decay + grow + polyval(A, tau)
        vel = w * (grow - decay) + polyval(A, tau, 1)
        acc = w * w * (decay + grow) + polyval(A, tau, 2)
        return pos, vel, acc


def solve_analytic_com(
    reference: ZmpReference,
    com_start: ArrayLike,
    com_end: ArrayLike | None = None,
    height: float = 0.8,
    g: float = GRAVITY,
) -> AnalyticCoM:
    """Solve the boundary-value problem for V, W (the paper's two-point BVP).

    Args:
        reference: piecewise-polynomial ZMP.
        com_start: initial augmented CoM [m], shape (2,).
        com_end: final augmented CoM [m], shape (2,); the final ZMP if None.
        height: augmented-CoM height above the ground [m].
        g: gravity magnitude [m/s^2].
    """
    if height <= 0.0:
        raise ModelError(f"CoM height must be positive, got {height}")
    w = float(np.sqrt(g / height))
    a = reference.coeffs
    m = len(a)
    A = particular_coeffs(a, w)
    T = reference.durations
    e = np.exp(-w * T)
    x0 = np.asarray(com_start, dtype=float)[:2]
    last = len(T) - 1
    x_end = polyval(a[-1:], T[-1:])[0] if com_end is None else np.asarray(com_end, dtype=float)[:2]
    end_pos = polyval(A, T)  # particular solution at each segment end, (m, 2)
    end_vel = polyval(A, T, 1)
    rhs = np.empty((2 * m, 2))
    rhs[0] = x0 - A[0, 0]
    rhs[1:-1:2] = A[1:, 0] - end_pos[:-1]
    rhs[2:-1:2] = (A[1:, 1] - end_vel[:-1]) / w
    rhs[-1] = x_end - end_pos[last]
    # Band storage, (l, u) = (2, 2): ab[2 + i - j, j] = M[i, j]; unknowns P_0, Q_0, P_1, ...
    ab = np.zeros((5, 2 * m))
    j = np.arange(m - 1)
    ab[2, 0], ab[1, 1] = 1.0, e[0]  # row 0: P_0 + e_0 Q_0
    ab[3, 2 * j], ab[2, 2 * j + 1] = e[:-1], 1.0  # row 2j+1, position continuity
    ab[1, 2 * j + 2], ab[0, 2 * j + 3] = -1.0, -e[1:]
    ab[4, 2 * j], ab[3, 2 * j + 1] = -e[:-1], 1.0  # row 2j+2, velocity continuity / w
    ab[2, 2 * j + 2], ab[1, 2 * j + 3] = 1.0, -e[1:]
    ab[3, 2 * m - 2], ab[2, 2 * m - 1] = e[-1], 1.0  # last row: P e + Q at the end
    sol = solve_banded((2, 2), ab, rhs, check_finite=False)
    return AnalyticCoM(reference, w, height, A, sol[0::2], sol[1::2])
