"""DCM feedback on the CoM reference, for position-controlled legs.

The gait plans a CoM ``c_r`` for the linear inverted pendulum of height ``z``; the real
CoM ``c`` (encoders + base pose) drifts from it. The divergent component of motion
``xi = c + cdot / omega`` (``omega = sqrt(g / z)``) obeys ``xi_dot = omega (xi - p)``:
once the real DCM runs ahead of the planned one, the ZMP needed to bring it back grows
exponentially, and a ZMP stuck on a sole edge is what tipped the robot in single
support. Catching the error early, the commanded CoM is moved against it,

``c_c = c_r - k (xi - xi_r)``,   bounded by ``max_offset``,

so the joint PD pulls the body back (or on) before the ZMP saturates. The velocities
come from finite differences of the plan and of the measured CoM (the latter low-passed).

The plan lives in the references' frame, the measured CoM in the world; the real feet
land a centimetre or so off their plan at each step. Compared in the world, the CoM of a
robot whose feet are 2 cm ahead of their plan is a 2 cm "DCM error" that saturates the
offset and leans the body (G1: 4.7 cm between the IK's CoM and the real one at the walk's
end). So the measured CoM's position is taken relative to the support, ``support_shift``
= planned support point - measured support point (feet weighted by the ZMP reference's
share); its velocity from the world CoM, which does not jump when the support changes.

The integral term. mc_rtc's LIPM stabilizer (after Caron et al.) asks for a DCM error
``e`` that obeys ``e' = -k_p e - k_i I``, ``I`` its leaky integral, and realises it through
the ZMP (HRP-2: ``k_p`` 4 [1/s], ``k_i`` 20 [1/s^2], the ZMP offset ``(k_p e + k_i I) /
omega`` from the measured CoM's). Here the legs are stiff position servos: the CoM follows
the commanded one, ``c = c_c + d`` with ``d`` what the servos and the contacts let through,
so the DCM error is ``e = u + u'/omega + d_xi`` for a CoM offset ``u``. With
``u = -k e - k_I I``:

``e' = -(omega (1 + k) / k + k_I / k) e - (omega k_I / k) I + (omega / k) d_xi``.

The same form as mc_rtc's: ``k_p = omega (1 + k) / k + k_I / k`` and ``k_i = omega k_I /
k``, so HRP-2's ``k_i`` is ``k_I = k k_i / omega`` here (6 /s for ``k = 1``, ``omega =
3.3 /s``); a constant ``d_xi`` (a lean the servos do not correct) leaves no error.
The integrator leaks (``I' = e - I / T``) and is clamped so that ``k_I |I| <= bound``
(anti-windup: it does not grow further while saturated), and it is emptied whenever the
plan is forgotten (a reanchor) and while no walk runs (the feedback's weight is 0).
"""

from __future__ import annotations

import numpy as np

from wbc.models._common import GRAVITY as G
from wbc.models._common import lowpass_alpha, norm
from wbc.robot.config import BalanceConfig
from wbc.scenario.model import StabilizerConfig


class LeakyIntegrator:
    """``I' = e - I / T``, clamped to ``|I_i| <= bound`` componentwise.

    Args:
        leak_s: time constant ``T`` [s] of the leak.
        bound: bound of each component of the integral [unit of e * s] (inf: none).
        size: length of the integrated vector.
    """

    def __init__(self, leak_s: float, bound: float = float("inf"), size: int = 2) -> None:
        if leak_s <= 0.0:
            raise ValueError(f"leak_s = {leak_s} s: must be positive")
        self.leak_s = leak_s
        self.bound = bound
        self.value = np.zeros(size)

    def add(self, error: np.ndarray, dt: float) -> np.ndarray:
        """Integrate ``error``, shape (size,), over ``dt`` [s]; the integral."""
        self.value = self.value * (1.0 - dt / self.leak_s) + dt * np.asarray(error, float)
        np.clip(self.value, -self.bound, self.bound, out=self.value)
        return self.value.copy()

    def reset(self) -> None:
        self.value[:] = 0.0


class DcmFeedback:
    """CoM-reference offset (x, y) from the measured DCM error.

    Args:
        gain: ``k`` [m/m] on the DCM error.
        height: pendulum height [m].
        dt: control period [s].
        cutoff_hz: low-pass of the measured CoM velocity [Hz].
        max_offset: bound of the offset [m].
        integral_gain: ``k_I`` [1/s] on the DCM error's leaky integral (0: off).
        integral_leak_s: the integral's leak time constant ``T`` [s].
        integral_max: bound of the integral's offset ``k_I |I|`` [m].
    """

    def __init__(
        self,
        gain: float,
        height: float,
        dt: float,
        cutoff_hz: float = 4.0,
        max_offset: float = 0.04,
        integral_gain: float = 0.0,
        integral_leak_s: float = 10.0,
        integral_max: float = 0.02,
    ) -> None:
        self.gain = gain
        self.integral_gain = integral_gain
        bound = integral_max / integral_gain if integral_gain > 0.0 else 0.0
        self.integral = LeakyIntegrator(integral_leak_s, bound)
        self.omega = float(np.sqrt(G / height))
        self.dt = dt
        self.alpha = lowpass_alpha(cutoff_hz, dt)
        self.max_offset = max_offset
        self._c_plan: np.ndarray | None = None
        self._c_meas: np.ndarray | None = None
        self.cd_meas = np.zeros(2)  # [m/s] filtered
        self.error = np.zeros(2)  # [m] DCM error
        self.offset = np.zeros(2)  # [m]

    @classmethod
    def of(
        cls, st: StabilizerConfig, balance: BalanceConfig, gain: float, height: float, dt: float
    ) -> DcmFeedback:
        """The feedback of a scenario's ``controller.stabilizer`` with proportional ``gain``
        [m/m] (the integral gain, if None there, the robot file's ``balance``), pendulum
        ``height`` [m], control period ``dt`` [s]."""
        k_i = balance.dcm_integral_gain if st.dcm_integral_gain is None else st.dcm_integral_gain
        return cls(
            gain, height, dt, st.dcm_cutoff_hz, st.dcm_max_offset, k_i,
            st.dcm_integral_leak_s, st.dcm_integral_max,
        )  # fmt: skip

    def set_height(self, height: float) -> None:
        """The pendulum's height [m] (it changes with the identified object)."""
        self.omega = float(np.sqrt(G / height))

    def forget_plan(self) -> None:
        """The plan's frame moved (the references were reanchored): its next sample starts
        a new velocity estimate instead of differencing across the move (a 2 cm reanchor is
        4 m/s for one tick at 200 Hz). The integral, of errors against the old frame, is
        emptied."""
        self._c_plan = None
        self.integral.reset()

    def reset(self) -> None:
        self._c_plan = self._c_meas = None
        self.cd_meas[:] = 0.0
        self.error[:] = 0.0
        self.offset[:] = 0.0
        self.integral.reset()

    def update(
        self,
        c_plan: np.ndarray,
        c_meas: np.ndarray,
        support_shift: np.ndarray | None = None,
        integrate: bool = True,
    ) -> np.ndarray:
        """One tick with the planned and measured CoM [m], shape (2,), and the shift [m],
        shape (2,), from the measured support to the planned one (None: none); the offset [m],
        shape (2,). ``integrate`` False empties the integral (no walk runs)."""
        c_plan = np.asarray(c_plan, float)[:2].copy()
        c_meas = np.asarray(c_meas, float)[:2].copy()
        shift = np.zeros(2) if support_shift is None else np.asarray(support_shift, float)[:2]
        cd_plan = np.zeros(2) if self._c_plan is None else (c_plan - self._c_plan) / self.dt
        if self._c_meas is not None:
            self.cd_meas += self.alpha * ((c_meas - self._c_meas) / self.dt - self.cd_meas)
        self._c_plan, self._c_meas = c_plan, c_meas
        w = self.omega
        self.error = (c_meas + shift + self.cd_meas / w) - (c_plan + cd_plan / w)
        offset = -self.gain * self.error
        if self.integral_gain > 0.0 and integrate:
            offset -= self.integral_gain * self.integral.add(self.error, self.dt)
        else:
            self.integral.reset()
        length = norm(offset)
        if length > self.max_offset:
            offset *= self.max_offset / length
        self.offset = offset
        return offset.copy()
