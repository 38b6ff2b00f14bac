"""Joint position limits, as velocity bounds for one time step."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Bounds, Constraint, span_of
from wbc.ik.naming import resolve_joints
from wbc.ik.params import BuildContext, ConstraintParams
from wbc.ik.registry import CONSTRAINTS

if TYPE_CHECKING:
    from wbc.robot import Robot


@CONSTRAINTS.register("joint_limits")
class JointLimits(Constraint):
    """``lower <= q + v dt <= upper`` on actuated joints with finite limits.

    Written as ``gain (lower - q) / dt <= v <= gain (upper - q) / dt``: with
    ``gain < 1`` a joint may close only that fraction of its distance to the
    limit per tick, which keeps the linearisation safe. Outside its limits a
    joint may not move further out (bound clipped at 0).

    Args:
        name: constraint name.
        robot: the robot; limits from its URDF.
        joints: actuated joint indices (into ``q[7:]``), default all with finite limits.
        gain: fraction of the distance to a limit allowed per tick, in (0, 1].
        margin: kept away from each limit [rad].
    """

    class Params(ConstraintParams):
        joints: list[str] | None = None
        gain: float = Field(1.0, gt=0.0, le=1.0)
        margin: float = Field(0.0, ge=0.0)  # [rad]

    def __init__(
        self,
        name: str,
        robot: Robot,
        *,
        joints: list[int] | None = None,
        gain: float = 1.0,
        margin: float = 0.0,
    ) -> None:
        super().__init__(name)
        lower = np.asarray(robot.model.lowerPositionLimit[7:], dtype=float)
        upper = np.asarray(robot.model.upperPositionLimit[7:], dtype=float)
        idx = np.arange(lower.size) if joints is None else np.asarray(joints, dtype=int)
        finite = np.isfinite(lower[idx]) & np.isfinite(upper[idx]) & (upper[idx] > lower[idx])
        finite &= upper[idx] - lower[idx] < 1e6  # unbounded joints are written as huge limits
        self.joints = idx[finite]
        self.lower = lower[self.joints] + margin
        self.upper = upper[self.joints] - margin
        self.gain = gain
        names = robot.joint_names
        self.labels = [names[j] for j in self.joints]
        self._indices = 6 + self.joints
        self._span = span_of(self._indices)
        # the joints' entries of q: a slice (a view, no copy) when they are contiguous
        q_span = span_of(7 + self.joints)
        self._q_index: slice | np.ndarray = 7 + self.joints if q_span is None else q_span

    def compute(self, configuration: Configuration, dt: float) -> Bounds:
        q = configuration.q[self._q_index]
        k = self.gain / dt
        # a joint already past a limit (measured q from a simulator or a robot) may not
        # go further but is not forced back in one tick, which could conflict with the
        # velocity limits: the bound is clipped at 0 (in place: the same arithmetic)
        lower = np.subtract(self.lower, q)
        np.multiply(k, lower, out=lower)
        np.minimum(lower, 0.0, out=lower)
        upper = np.subtract(self.upper, q)
        np.multiply(k, upper, out=upper)
        np.maximum(upper, 0.0, out=upper)
        return Bounds(self._indices, lower, upper, self.labels, self._span)

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> JointLimits:
        joints = (
            None if params.joints is None else resolve_joints(robot, params.joints, key="joints")
        )
        return cls(params.name, robot, joints=joints, gain=params.gain, margin=params.margin)
