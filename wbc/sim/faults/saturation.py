"""Joint velocity saturation: actuators that cannot follow a fast command.

Applied to the commanded velocity after the QP, before integration into joint
targets (``v_cmd = saturation.apply(v_cmd)``; the free-flyer part is left alone),
or to joint position targets sent at the control period
(``q_target = saturation.apply_targets(q_prev, q_target, dt)``).
"""

from __future__ import annotations

import numpy as np


class JointVelocitySaturation:
    """Clips commanded joint velocities to ``+-limit``.

    Args:
        limit: the cap [rad/s], one value or one per actuated joint, shape (n,).

    Attributes:
        saturated_ticks: calls in which at least one joint was clipped.
        max_excess: largest ``|v| - limit`` seen [rad/s].
    """

    def __init__(self, limit: float | np.ndarray) -> None:
        limit_arr = np.asarray(limit, dtype=float)
        if np.any(~np.isfinite(limit_arr)) or np.any(limit_arr <= 0.0):
            raise ValueError("joint velocity limits must be finite and positive")
        self.limit = limit_arr
        self.saturated_ticks = 0
        self.max_excess = 0.0

    def apply(self, v: np.ndarray, *, floating_base: bool = True) -> np.ndarray:
        """The velocity with joints clipped, shape as ``v`` ((nv,) with a free-flyer first).

        Args:
            v: commanded velocity; the first 6 entries are the free-flyer twist when
                ``floating_base`` (never clipped: the base is not actuated).
            floating_base: whether ``v`` starts with the free-flyer twist.
        """
        start = 6 if floating_base else 0
        joints = v[start:]
        excess = np.abs(joints) - self.limit
        if np.any(excess > 0.0):
            self.saturated_ticks += 1
            self.max_excess = max(self.max_excess, float(np.max(excess)))
            out = v.copy()
            out[start:] = np.clip(joints, -self.limit, self.limit)
            return out
        return v

    def apply_targets(self, q_prev: np.ndarray, q_target: np.ndarray, dt: float) -> np.ndarray:
        """Joint targets moved from ``q_prev`` by at most ``limit * dt``, shape (n,) [rad].

        Args:
            q_prev: the targets sent at the previous tick [rad], shape (n,).
            q_target: the new targets the controller asks for [rad], shape (n,).
            dt: control period [s].
        """
        v = (np.asarray(q_target) - np.asarray(q_prev)) / dt
        v_sat = self.apply(v, floating_base=False)
        if v_sat is v:
            return np.asarray(q_target)
        return np.asarray(q_prev) + v_sat * dt
