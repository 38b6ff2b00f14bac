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
    positions = np.empty((n_steps + 2, 2))
    yaws = np.empty(n_steps + 2)
    positions[0] = [x0 - sign_first * half * np.sin(yaw0), y0 + sign_first * half * np.cos(yaw0)]
    positions[1] = [x0 + sign_first * half * np.sin(yaw0), y0 - sign_first * half * np.cos(yaw0)]
    yaws[:2] = yaw0
    positions[2:, 0] = body_x - sign * half * np.sin(body_yaw)
    positions[2:, 1] = body_y + sign * half * np.cos(body_yaw)
    yaws[2:] = body_yaw
    return FootstepPlan(positions, yaws, first_swing, foot_length, foot_width)
