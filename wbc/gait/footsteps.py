"""Footstep plans: where each foot lands, for forward, lateral and turning walks.

A plan holds the two initial feet and the sequence of landings; sides
alternate. Footstep positions are sole centres on the ground [m], yaws are
unwrapped headings [rad]. Arrays, not lists of objects, so that a 100-step
plan costs microseconds.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wbc.models._common import FloatArray, ModelError
from wbc.models.polygon import rectangle


class Side(enum.Enum):
    """Which foot."""

    LEFT = "left"
    RIGHT = "right"

    @property
    def other(self) -> Side:
        return Side.RIGHT if self is Side.LEFT else Side.LEFT


@dataclass(frozen=True)
class FootstepPlan:
    """Initial feet and landings.

    Attributes:
        positions: sole centres [m], shape (n + 2, 2): ``[initial swing-side foot,
            initial stance foot, landing 1, ..., landing n]``; landing k moves the
            foot at index k to index k + 2.
        yaws: sole headings [rad], shape (n + 2,).
        first_swing: side of the first swinging foot (sides alternate from it).
        foot_length: sole length [m].
        foot_width: sole width [m].
    """

    positions: FloatArray
    yaws: FloatArray
    first_swing: Side
    foot_length: float = 0.2
    foot_width: float = 0.1

    def __post_init__(self) -> None:
        if self.positions.ndim != 2 or self.positions.shape[1] != 2 or len(self.positions) < 2:
            raise ModelError(f"positions must have shape (n + 2, 2), got {self.positions.shape}")
        if self.yaws.shape != (len(self.positions),):
            raise ModelError(
                f"yaws must have shape ({len(self.positions)},), got {self.yaws.shape}"
            )

    @property
    def n_steps(self) -> int:
        """Number of landings."""
        return len(self.positions) - 2

    def side(self, index: int) -> Side:
        """Side of the foot at ``positions[index]``."""
        return self.first_swing if index % 2 == 0 else self.first_swing.other

    def sole(self, index: int) -> FloatArray:
        """Sole rectangle of ``positions[index]`` [m], shape (4, 2), counter-clockwise."""
        return rectangle(
            self.positions[index], float(self.yaws[index]), self.foot_length, self.foot_width
        )

    def initial(self, side: Side) -> tuple[FloatArray, float]:
        """Initial sole centre [m], shape (2,), and yaw [rad] of ``side``."""
        index = 0 if side is self.first_swing else 1
        return self.positions[index].copy(), float(self.yaws[index])


def plan_footsteps(
    n_steps: int,
    step_length: float = 0.2,
    lateral: float = 0.0,
    turn: float = 0.0,
    step_width: float = 0.2,
    start: tuple[float, float, float] = (0.0, 0.0, 0.0),
    first_swing: Side = Side.LEFT,
    foot_length: float = 0.2,
    foot_width: float = 0.1,
) -> FootstepPlan:
    """A walk with a constant per-step command, ending with the feet side by side.

    Each of the first ``n_steps - 1`` landings advances a body frame by
    ``(step_length, lateral, turn)`` (in the body frame) and lands the swinging
    foot at half the step width beside it; the last landing brings the feet
    side by side.

    Args:
        n_steps: landings (>= 1).
        step_length: forward advance per step [m].
        lateral: leftward advance per step [m].
        turn: yaw change per step [rad].
        step_width: distance between the sole centres across the body [m].
        start: initial body pose ``(x [m], y [m], yaw [rad])``; the feet start beside it.
        first_swing: the foot that moves first.
        foot_length: sole length [m].
        foot_width: sole width [m].
    """
    if n_steps < 1:
        raise ModelError(f"n_steps must be >= 1, got {n_steps}")
    x0, y0, yaw0 = start
    k = np.arange(n_steps)
    advances = np.minimum(k + 1, n_steps - 1)  # the closing step does not advance the body
    body_yaw = yaw0 + advances * turn
    # Body displacement per step, rotated by the yaw before the step.
    step_yaw = yaw0 + k * turn
    moving = (k < n_steps - 1).astype(float)
    dx = moving * (step_length * np.cos(step_yaw) - lateral * np.sin(step_yaw))
    dy = moving * (step_length * np.sin(step_yaw) + lateral * np.cos(step_yaw))
    body_x, body_y = x0 + np.cumsum(dx), y0 + np.cumsum(dy)
    sign_first = 1.0 if first_swing is Side.LEFT else -1.0
    sign = np.where(k % 2 == 0, sign_first, -sign_first)  # +1 left of the body
    half = step_width / 2.0
    positions, yaws = _beside(body_x, body_y, body_yaw, sign, half)
    positions[0] = [x0 - sign_first * half * np.sin(yaw0), y0 + sign_first * half * np.cos(yaw0)]
    positions[1] = [x0 + sign_first * half * np.sin(yaw0), y0 - sign_first * half * np.cos(yaw0)]
    yaws[:2] = yaw0
    return FootstepPlan(positions, yaws, first_swing, foot_length, foot_width)


def _beside(
    body_x: FloatArray,
    body_y: FloatArray,
    body_yaw: FloatArray,
    sign: FloatArray,
    half: FloatArray | float,
) -> tuple[FloatArray, FloatArray]:
    """Landings at ``half`` [m] beside each body pose (``sign`` +1: to its left), in a plan's
    ``positions`` (shape (n + 2, 2)) and ``yaws`` (shape (n + 2,)); the first two rows, the
    initial feet, are the caller's to fill."""
    n = len(body_x)
    positions = np.empty((n + 2, 2))
    yaws = np.empty(n + 2)
    positions[2:, 0] = body_x - sign * half * np.sin(body_yaw)
    positions[2:, 1] = body_y + sign * half * np.cos(body_yaw)
    yaws[2:] = body_yaw
    return positions, yaws


def plan_footsteps_to(
    left: ArrayLike,
    right: ArrayLike,
    goal: tuple[float, float, float],
    n_steps: int,
    step_width: float | None = None,
    first_swing: Side | None = None,
    foot_length: float = 0.2,
    foot_width: float = 0.1,
) -> FootstepPlan:
    """A walk from the feet where they stand to a goal pose of the body, in ``n_steps``.

    The body frame (midpoint of the sole centres, heading the mean of the feet yaws) moves
    in equal advances, in a straight line and turning evenly, from its start to ``goal``;
    each landing puts the swinging foot at half the step width beside it (the leading foot
    of a sideways walk one advance further out) and a last landing brings the feet side by
    side at the goal (a purely sideways walk ends so without one). Any direction: forward,
    backward, sideways, turning on the spot, or a mix.

    Args:
        left, right: initial sole centres [m], shape (2,) or more (x, y used), and the yaws
            [rad] as a trailing element when the shape is (3,) ``(x, y, yaw)``.
        goal: body pose at the end ``(x [m], y [m], yaw [rad])`` (world).
        n_steps: landings (>= 1), the closing one included; a walk with a sideways part
            takes one more when its last advancing landing would be the leading foot's.
        step_width: distance of the sole centres across the body [m] (None: the start's).
        first_swing: the foot that moves first; None: the foot on the side the walk goes to
            (left for a leftward or a left turn), else the right one, so that the first
            step opens the stance rather than crossing the feet.
        foot_length: sole length [m].
        foot_width: sole width [m].
    """
    if n_steps < 1:
        raise ModelError(f"n_steps must be >= 1, got {n_steps}")
    lf = np.asarray(left, dtype=float)
    rf = np.asarray(right, dtype=float)
    yaw_l = float(lf[2]) if len(lf) > 2 else 0.0
    yaw_r = float(rf[2]) if len(rf) > 2 else 0.0
    yaw0 = yaw_l + 0.5 * float(np.arctan2(np.sin(yaw_r - yaw_l), np.cos(yaw_r - yaw_l)))
    mid0 = 0.5 * (lf[:2] + rf[:2])
    gx, gy, gyaw = (float(v) for v in goal)
    dyaw = float(np.arctan2(np.sin(gyaw - yaw0), np.cos(gyaw - yaw0)))
    if first_swing is None:
        c, s = np.cos(yaw0), np.sin(yaw0)
        lateral = -s * (gx - mid0[0]) + c * (gy - mid0[1])  # in the start body frame
        towards = dyaw if abs(dyaw) > 1e-6 else lateral
        first_swing = Side.LEFT if towards > 1e-6 else Side.RIGHT
    if step_width is None:
        step_width = float(np.hypot(*(lf[:2] - rf[:2])))
    sign_first = 1.0 if first_swing is Side.LEFT else -1.0
    c, s = np.cos(yaw0), np.sin(yaw0)
    forward = c * (gx - mid0[0]) + s * (gy - mid0[1])
    lateral = -s * (gx - mid0[0]) + c * (gy - mid0[1])
    sideways = abs(lateral) > 1e-9
    # A closing landing brings the feet side by side at the goal; a purely sideways walk
    # ends side by side without one (its last landing is the trailing foot's).
    closing = 1 if (abs(forward) > 1e-9 or abs(dyaw) > 1e-9 or not sideways) else 0
    n_adv = max(n_steps - closing, 1)
    if sideways and (n_adv - 1) % 2 == (0 if sign_first * lateral > 0 else 1):
        n_adv += 1  # the last advancing landing must be the trailing foot's
    n_steps = n_adv + closing
    k = np.arange(n_steps)
    share = np.minimum(k + 1, n_adv) / n_adv
    body_x = mid0[0] + share * (gx - mid0[0])
    body_y = mid0[1] + share * (gy - mid0[1])
    body_yaw = yaw0 + share * dyaw
    sign = np.where(k % 2 == 0, sign_first, -sign_first)  # +1 left of the body
    # Sideways, the leading foot lands one advance further out, so that the trailing foot
    # closes the stance to the step width and never crosses it (with both at half the width
    # beside each body pose the stance would alternate between width +- the advance).
    leading = (sign * lateral > 0) & (k < n_adv)
    half = step_width / 2.0 + np.where(leading, abs(lateral) / n_adv, 0.0)
    positions, yaws = _beside(body_x, body_y, body_yaw, sign, half)
    first, other = (lf, rf) if first_swing is Side.LEFT else (rf, lf)
    positions[0], positions[1] = first[:2], other[:2]
    yaws[0], yaws[1] = (yaw_l, yaw_r) if first_swing is Side.LEFT else (yaw_r, yaw_l)
    return FootstepPlan(positions, yaws, first_swing, foot_length, foot_width)


def steps_needed(
    start: tuple[float, float, float],
    goal: tuple[float, float, float],
    max_forward: float,
    max_backward: float,
    max_lateral: float,
    max_turn: float,
) -> int:
    """The fewest landings of :func:`plan_footsteps_to` from body pose ``start`` to ``goal``
    (each ``(x [m], y [m], yaw [rad])``) with no advance beyond the bounds: forward and
    backward [m], sideways [m] and turn [rad] per step, in the start's body frame."""
    if min(max_forward, max_backward, max_lateral, max_turn) <= 0.0:
        raise ModelError("step bounds must be positive")
    x0, y0, yaw0 = start
    dx, dy = goal[0] - x0, goal[1] - y0
    c, s = np.cos(yaw0), np.sin(yaw0)
    fwd, lat = c * dx + s * dy, -s * dx + c * dy
    turn = float(np.arctan2(np.sin(goal[2] - yaw0), np.cos(goal[2] - yaw0)))
    advances = max(
        fwd / max_forward if fwd > 0 else -fwd / max_backward,
        abs(lat) / max_lateral,
        abs(turn) / max_turn,
    )
    return int(np.ceil(advances - 1e-9)) + 1
