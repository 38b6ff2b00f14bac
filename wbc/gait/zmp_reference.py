"""ZMP reference: a piecewise cubic through the footsteps that never leaves the support polygon.

Segments, in order: a hold at the initial ZMP, a double-support shift to the
first stance foot, then per landing a single support (ZMP held at the stance
sole's centre) and a double support (ZMP moved along the segment joining the
two sole centres, at constant speed or by a monotone smoothstep), and a final hold at the middle of
the feet. In double support that segment lies in the convex hull of both
soles and in single support the centre lies in the sole, so the reference is
inside the support polygon at every instant, switches included; the
smoothstep makes its velocity continuous too.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wbc.gait.footsteps import FootstepPlan, Side
from wbc.models._common import FloatArray, ModelError
from wbc.models.polygon import convex_hull


class Phase(enum.IntEnum):
    """Support phase of a segment or instant."""

    DOUBLE = 0
    LEFT = 1  # left foot is the stance foot
    RIGHT = 2


@dataclass(frozen=True)
class GaitTiming:
    """Durations of a walk [s].

    Attributes:
        step_duration: single + double support of one step [s].
        double_support_ratio: fraction of a step spent in double support, in (0, 1).
        initial_shift: double support moving the ZMP onto the first stance foot [s].
        final_shift: double support moving the ZMP back between the feet [s].
        hold: time at rest at each end (lets the CoM boundary conditions settle) [s].
        transfer: how the ZMP moves from one sole to the next in double support:
            ``"linear"`` (constant speed) or ``"smooth"`` (smoothstep, its velocity
            continuous). Linear by default: carrying the 10 kg box on Talos, the smoothstep's
            1.5 times higher speed at mid-transfer put the measured ZMP on a sole edge at
            each single support's start (walk margin 0.0 cm; 3.2 cm linear).
    """

    step_duration: float = 0.8
    double_support_ratio: float = 0.2
    initial_shift: float = 0.8
    final_shift: float = 0.8
    hold: float = 1.5
    transfer: str = "linear"

    def __post_init__(self) -> None:
        if self.transfer not in ("linear", "smooth"):
            raise ModelError(f"transfer must be 'linear' or 'smooth', got {self.transfer!r}")
        if not 0.0 < self.double_support_ratio < 1.0:
            raise ModelError(
                f"double_support_ratio must be in (0, 1), got {self.double_support_ratio}"
            )
        if min(self.step_duration, self.initial_shift, self.final_shift, self.hold) <= 0.0:
            raise ModelError(f"durations must be positive: {self}")


@dataclass(frozen=True)
class ZmpReference:
    """Piecewise cubic ZMP, one polynomial in local time per segment.

    Attributes:
        t_start: segment start times [s], shape (m,).
        durations: segment durations [s], shape (m,).
        coeffs: ``coeffs[j, i]`` multiplies ``(t - t_start[j])^i``, [m / s^i], shape (m, 4, 2).
        phase: support phase per segment, shape (m,) (:class:`Phase` values).
        feet: indices into the plan's positions of the feet on the ground, shape (m, 2)
            (the same index twice in single support).
        plan: the footsteps.
    """

    t_start: FloatArray
    durations: FloatArray
    coeffs: FloatArray
    phase: np.ndarray
    feet: np.ndarray
    plan: FootstepPlan

    @property
    def duration(self) -> float:
        """Total duration [s]."""
        return float(self.t_start[-1] + self.durations[-1])

    def segment(self, t: ArrayLike) -> tuple[np.ndarray, FloatArray]:
        """Segment index and local time [s] of ``t`` clipped to the plan, each shape (N,)."""
        tt = np.clip(np.atleast_1d(np.asarray(t, dtype=float)), 0.0, self.duration)
        seg = np.clip(np.searchsorted(self.t_start, tt, side="right") - 1, 0, len(self.t_start) - 1)
        return seg, tt - self.t_start[seg]

    def evaluate(self, t: ArrayLike, derivative: int = 0) -> FloatArray:
        """ZMP [m] (or its ``derivative``-th time derivative), shape (N, 2)."""
        seg, tau = self.segment(t)
        return polyval(self.coeffs[seg], tau, derivative)

    def support_polygon(self, segment: int) -> FloatArray:
        """Support polygon of a segment [m], CCW vertices, shape (n, 2)."""
        a, b = self.feet[segment]
        if a == b:
            return self.plan.sole(int(a))
        return convex_hull(np.vstack([self.plan.sole(int(a)), self.plan.sole(int(b))]))


def polyval(coeffs: FloatArray, tau: FloatArray, derivative: int = 0) -> FloatArray:
    """Evaluate polynomials ``sum_i coeffs[:, i] tau^i`` (or a derivative), vectorised.

    Args:
        coeffs: shape (N, n + 1, d).
        tau: shape (N,).
        derivative: 0, 1, 2, ...

    Returns:
        shape (N, d).
    """
    n = coeffs.shape[1] - 1
    out = np.zeros((coeffs.shape[0], coeffs.shape[2]))
    for i in range(n, derivative - 1, -1):  # Horner on the derivative's coefficients
        factor = np.prod(np.arange(i - derivative + 1, i + 1)) if derivative else 1.0
        out = out * tau[:, None] + factor * coeffs[:, i, :]
    return out


def build_zmp_reference(
    plan: FootstepPlan,
    timing: GaitTiming,
    zmp_start: ArrayLike | None = None,
    inset: float = 0.0,
) -> ZmpReference:
    """The ZMP reference of a footstep plan.

    Args:
        plan: footsteps.
        timing: durations.
        zmp_start: initial ZMP [m], shape (2,), inside the initial double-support
            polygon (the augmented CoM's ground projection at rest); the middle of the feet if None.
        inset: the single-support ZMP this far from the stance sole's centre towards the
            other foot [m], across the sole (less than half its width: the reference stays
            in the support polygon).
    """
    n = plan.n_steps
    if not 0.0 <= inset < 0.5 * plan.foot_width:
        raise ModelError(f"inset must be in [0, {0.5 * plan.foot_width}) m, got {inset}")
    pos = plan.positions.copy()
    if inset > 0.0:  # each sole's point of single support, moved towards the other foot
        sides = np.array([1.0 if plan.side(i) is Side.LEFT else -1.0 for i in range(n + 2)])
        yaw = plan.yaws
        pos += inset * sides[:, None] * np.column_stack([np.sin(yaw), -np.cos(yaw)])
    middle_start = 0.5 * (plan.positions[0] + plan.positions[1])
    z0 = middle_start if zmp_start is None else np.asarray(zmp_start, dtype=float)[:2]
    middle_end = 0.5 * (plan.positions[n] + plan.positions[n + 1])
    m = 2 * n + 3
    start = np.empty((m, 2))
    end = np.empty((m, 2))
    durations = np.empty(m)
    phase = np.empty(m, dtype=int)
    feet = np.empty((m, 2), dtype=int)
    ss = timing.step_duration * (1.0 - timing.double_support_ratio)
    ds = timing.step_duration * timing.double_support_ratio
    k = np.arange(n)
    # hold, initial shift
    start[0], end[0], durations[0], phase[0], feet[0] = z0, z0, timing.hold, Phase.DOUBLE, (0, 1)
    start[1], end[1], durations[1], phase[1], feet[1] = (
        z0,
        pos[1],
        timing.initial_shift,
        Phase.DOUBLE,
        (0, 1),
    )
    # single supports on foot k + 1, double supports from foot k + 1 to foot k + 2
    start[2 + 2 * k] = end[2 + 2 * k] = pos[k + 1]
    durations[2 + 2 * k] = ss
    # index i is on the first swing side iff i is even
    stance_is_left = ((k + 1) % 2 == 0) == (plan.first_swing is Side.LEFT)
    phase[2 + 2 * k] = np.where(stance_is_left, Phase.LEFT, Phase.RIGHT)
    feet[2 + 2 * k] = np.stack([k + 1, k + 1], axis=1)
    start[3 + 2 * k] = pos[k + 1]
    end[3 + 2 * k] = pos[k + 2]
    end[3 + 2 * (n - 1)] = middle_end
    durations[3 + 2 * k] = ds
    durations[3 + 2 * (n - 1)] = timing.final_shift
    phase[3 + 2 * k] = Phase.DOUBLE
    feet[3 + 2 * k] = np.stack([k + 1, k + 2], axis=1)
    start[-1], end[-1], durations[-1], phase[-1], feet[-1] = (
        middle_end, middle_end, timing.hold, Phase.DOUBLE, (n, n + 1)
    )  # fmt: skip
    delta = end - start
    coeffs = np.zeros((m, 4, 2))
    coeffs[:, 0] = start
    if timing.transfer == "smooth":  # s(u) = 3u^2 - 2u^3: zero ZMP velocity at both ends
        coeffs[:, 2] = 3.0 * delta / durations[:, None] ** 2
        coeffs[:, 3] = -2.0 * delta / durations[:, None] ** 3
    else:  # at constant speed
        coeffs[:, 1] = delta / durations[:, None]
    t_start = np.concatenate([[0.0], np.cumsum(durations[:-1])])
    return ZmpReference(t_start, durations, coeffs, phase, feet, plan)
