"""Kajita's ZMP preview control (Kajita et al., ICRA 2003) on the cart-table model.

State ``X = [x, x', x'']`` per axis, input the jerk, output the ZMP
``p = x - (h / g) x''``. The optimal servo with integral action (Katayama)
minimises ``sum Q_e e^2 + R du^2`` and gives
``u_k = -G_I sum_{i<=k} e_i - G_x X_k - sum_{j=1..N} G_d(j) p_ref(k + j)``.
The closed loop is linear time-invariant in the reference, so it is run in
modal form through ``scipy.signal.lfilter`` instead of a Python loop over ticks.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike
from scipy import signal
from scipy.linalg import solve_discrete_are

from wbc.models._common import GRAVITY, FloatArray, ModelError


class PreviewController:
    """Gains of the preview servo for one sample period and CoM height.

    Args:
        dt: sample period [s].
        height: CoM height above the ground h [m].
        preview_time: preview horizon [s].
        q_error: weight on the ZMP error [1/m^2].
        r_input: weight on the jerk increment [s^6/m^2].
        g: gravity magnitude [m/s^2].
    """

    def __init__(
        self,
        dt: float = 0.005,
        height: float = 0.8,
        preview_time: float = 1.6,
        q_error: float = 1.0,
        r_input: float = 1e-6,
        g: float = GRAVITY,
    ) -> None:
        if dt <= 0 or height <= 0 or preview_time <= 0:
            raise ModelError(
                f"dt, height, preview_time must be positive: {dt}, {height}, {preview_time}"
            )
        self.dt, self.height, self.g = dt, height, g
        self.A = np.array([[1.0, dt, dt * dt / 2], [0.0, 1.0, dt], [0.0, 0.0, 1.0]])
        self.B = np.array([dt**3 / 6, dt * dt / 2, dt])
        self.C = np.array([1.0, 0.0, -height / g])
        # Incremental (Katayama) form: state [e, dX], input du.
        At = np.zeros((4, 4))
        At[0, 0], At[0, 1:], At[1:, 1:] = 1.0, self.C @ self.A, self.A
        Bt = np.concatenate([[self.C @ self.B], self.B])[:, None]
        Qt = np.zeros((4, 4))
        Qt[0, 0] = q_error
        P = solve_discrete_are(At, Bt, Qt, np.array([[r_input]]))
        denom = r_input + (Bt.T @ P @ Bt).item()
        K = (Bt.T @ P @ At) / denom
        self.G_I, self.G_x = float(K[0, 0]), K[0, 1:].copy()
        n_preview = round(preview_time / dt)
        Ac = At - Bt @ K
        X = -Ac.T @ P @ np.array([1.0, 0.0, 0.0, 0.0])
        G_d = np.empty(n_preview)
        G_d[0] = -self.G_I
        for j in range(1, n_preview):
            G_d[j] = float(Bt[:, 0] @ X) / denom
            X = Ac.T @ X
        self.G_d = G_d
        # Closed loop on z_k = [sum e_{<k}, X_k], inputs [p_ref(k), f_k] (f = preview term).
        B, C = self.B[:, None], self.C[None, :]
        self._phi = np.block(
            [
                [np.ones((1, 1)), C],
                [-B * self.G_I, self.A - B * self.G_I @ C - B @ self.G_x[None, :]],
            ]
        )
        gamma = np.block([[-np.ones((1, 1)), np.zeros((1, 1))], [B * self.G_I, -B]])
        self._eigvals, self._eigvecs = np.linalg.eig(self._phi)
        self._modal_gamma = np.linalg.solve(self._eigvecs, gamma.astype(complex))

    def generate(self, zmp_ref: ArrayLike, com_start: ArrayLike) -> PreviewCoM:
        """CoM from a sampled ZMP reference, starting at rest.

        Args:
            zmp_ref: reference at ``t_k = k dt`` [m], shape (N, d); extended by its last value.
            com_start: initial CoM [m], shape (d,) (at rest).
        """
        ref = np.asarray(zmp_ref, dtype=float)
        x0 = np.asarray(com_start, dtype=float)
        p = ref - x0  # the loop is linear: start at the origin, at rest
        n = len(p)
        n_prev = len(self.G_d)
        padded = np.vstack([p, np.repeat(p[-1:], n_prev + 1, axis=0)])
        preview = signal.oaconvolve(padded[1:], self.G_d[::-1, None], mode="valid", axes=0)[:n]
        # Modal form of the closed loop: each eigenvalue is a first-order filter (well
        # conditioned, unlike a transfer function, whose poles cluster near 1 for small dt).
        forcing = self._modal_gamma @ np.stack([p, preview], axis=1).astype(complex)
        modes = np.empty_like(forcing)
        for i, lam in enumerate(self._eigvals):
            modes[:, i] = signal.lfilter([0.0, 1.0], [1.0, -lam], forcing[:, i], axis=0)
        states = (self._eigvecs[1:] @ modes).real
        err = states[:, 0] + self.C[2] * states[:, 2] - p
        integral = np.cumsum(err, axis=0)
        jerk = -self.G_I * integral - np.tensordot(states, self.G_x, axes=([1], [0])) - preview
        states[:, 0] += x0
        return PreviewCoM(self.dt, states, jerk)


@dataclass(frozen=True)
class PreviewCoM:
    """CoM sampled at ``k dt`` with piecewise-constant jerk in between (exact for the model).

    Attributes:
        dt: sample period [s].
        states: ``[x, x', x'']`` at each sample, shape (N, 3, d).
        jerk: jerk held over ``[k dt, (k+1) dt)`` [m/s^3], shape (N, d).
    """

    dt: float
    states: FloatArray
    jerk: FloatArray

    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """CoM position [m], velocity [m/s], acceleration [m/s^2] at times ``t``, each (N, d)."""
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        k = np.clip(np.floor(tt / self.dt + 1e-9).astype(int), 0, len(self.jerk) - 1)
        tau = np.clip(tt - k * self.dt, 0.0, self.dt)[:, None]
        x, v, a, j = self.states[k, 0], self.states[k, 1], self.states[k, 2], self.jerk[k]
        return (
            x + v * tau + a * tau**2 / 2 + j * tau**3 / 6,
            v + a * tau + j * tau**2 / 2,
            a + j * tau,
        )
