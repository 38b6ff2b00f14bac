"""Feet trajectories: stance feet stay put, the swing foot follows a smooth arc.

In single support of landing k the swing foot goes from ``positions[k]`` to
``positions[k + 2]``. Horizontally and in yaw it follows the quintic
``s(u) = 10u^3 - 15u^4 + 6u^5`` (zero velocity and acceleration at lift-off and
touch-down); vertically ``z = h 64 u^3 (1 - u)^3`` (peak h at mid-swing, zero
velocity and acceleration at both ends).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wbc.gait.footsteps import Side
from wbc.gait.zmp_reference import Phase, ZmpReference
from wbc.models._common import FloatArray


def quintic_blend(u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``s(u)`` and its first two derivatives with respect to u, for u in [0, 1]."""
    s = u**3 * (10 - 15 * u + 6 * u**2)
    ds = 30 * u**2 * (1 - u) ** 2
    dds = 60 * u * (1 - u) * (1 - 2 * u)
    return s, ds, dds


def lift_profile(u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
    """``64 u^3 (1-u)^3`` (peak 1 at u = 0.5) and its first two derivatives in u."""
    f = 64 * u**3 * (1 - u) ** 3
    df = 192 * u**2 * (1 - u) ** 2 * (1 - 2 * u)
    ddf = 384 * u * (1 - u) * (1 - 5 * u + 5 * u**2)
    return f, df, ddf


@dataclass(frozen=True)
class FeetSamples:
    """Feet poses at sample times; position [m] (x, y, z of the sole centre), yaw [rad].

    Attributes:
        left: left sole position [m], shape (N, 3).
        left_yaw: [rad], shape (N,).
        right: right sole position [m], shape (N, 3).
        right_yaw: [rad], shape (N,).
        left_vel: left sole linear velocity [m/s], shape (N, 3).
        right_vel: right sole linear velocity [m/s], shape (N, 3).
        yaw_rate: sum of the two feet yaw rates [rad/s], shape (N,).
        yaw_acc: sum of the two feet yaw accelerations [rad/s^2], shape (N,).
    """

    left: FloatArray
    left_yaw: FloatArray
    right: FloatArray
    right_yaw: FloatArray
    left_vel: FloatArray
    right_vel: FloatArray
    yaw_rate: FloatArray
    yaw_acc: FloatArray


def feet_trajectories(
    reference: ZmpReference, t: ArrayLike, step_height: float = 0.05, ground: float = 0.0
) -> FeetSamples:
    """Feet poses at times ``t`` [s] for the reference's footstep plan.

    Args:
        reference: the ZMP reference (segments and plan).
        t: times [s], shape (N,).
        step_height: swing apex above the ground [m].
        ground: ground height [m].
    """
    plan = reference.plan
    seg, tau = reference.segment(t)
    n = len(seg)
    T = reference.durations[seg]
    swinging = reference.phase[seg] != Phase.DOUBLE  # single support of landing seg // 2 - 1
    # The feet in use are always two consecutive indices (lo, lo + 1); in single support of
    # landing k the swing foot is lo = k (it lands at k + 2), the stance foot k + 1.
    lo = np.where(swinging, seg // 2 - 1, reference.feet[seg, 0])
    u = np.where(swinging, tau / T, 0.0)
    s, ds, dds = quintic_blend(u)
    lift, dlift, _ = lift_profile(u)
    pos = {0: np.zeros((n, 3)), 1: np.zeros((n, 3))}
    vel = {0: np.zeros((n, 3)), 1: np.zeros((n, 3))}
    yaw = {0: np.zeros(n), 1: np.zeros(n)}
    yaw_rate, yaw_acc = np.zeros(n), np.zeros(n)
    for parity in (0, 1):  # even indices: first swing side; odd: the other
        idx = np.where(lo % 2 == parity, lo, lo + 1)
        moving = swinging & (idx == lo)
        target = np.where(moving, idx + 2, idx)
        p0, p1 = plan.positions[idx], plan.positions[target]
        y0, y1 = plan.yaws[idx], plan.yaws[target]
        pos[parity][:, :2] = p0 + s[:, None] * (p1 - p0)
        pos[parity][:, 2] = ground + np.where(moving, step_height * lift, 0.0)
        vel[parity][:, :2] = (ds / T)[:, None] * (p1 - p0)
        vel[parity][:, 2] = np.where(moving, step_height * dlift / T, 0.0)
        yaw[parity] = y0 + s * (y1 - y0)
        yaw_rate += ds / T * (y1 - y0)
        yaw_acc += dds / T**2 * (y1 - y0)
    first_is_left = plan.first_swing is Side.LEFT
    left, right = (0, 1) if first_is_left else (1, 0)
    return FeetSamples(
        left=pos[left],
        left_yaw=yaw[left],
        right=pos[right],
        right_yaw=yaw[right],
        left_vel=vel[left],
        right_vel=vel[right],
        yaw_rate=yaw_rate,
        yaw_acc=yaw_acc,
    )
