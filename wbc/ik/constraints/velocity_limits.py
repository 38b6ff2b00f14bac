"""Joint velocity limits: ``|v_j| <= scale * v_max_j``, or a bound by joint-name pattern."""

from __future__ import annotations

import fnmatch
from typing import TYPE_CHECKING, Annotated, Any

import numpy as np
from pydantic import Field

from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Bounds, Constraint, span_of
from wbc.ik.naming import resolve_joints
from wbc.ik.params import BuildContext, ConstraintParams
from wbc.ik.registry import CONSTRAINTS

if TYPE_CHECKING:
    from wbc.robot import Robot


@CONSTRAINTS.register("velocity_limits")
class VelocityLimits(Constraint):
    """Velocity bounds [rad/s] on actuated joints, from the URDF times ``scale``.

    Args:
        name: constraint name.
        robot: the robot.
        joints: actuated joint indices (into ``v[6:]``), default all with a positive limit.
        scale: fraction of the URDF limit allowed, > 0.
        default: limit [rad/s] for joints whose URDF limit is 0 or missing (None: skip them).
        limits: [rad/s] by fnmatch pattern of joint names, first match wins; replaces the
            scaled URDF limit of the joints it matches (e.g. ``{"waist_*": 0.5}``).
    """

    class Params(ConstraintParams):
        joints: list[str] | None = None
        scale: float = Field(1.0, gt=0.0)
        default: float | None = Field(None, gt=0.0)  # [rad/s]
        limits: dict[str, Annotated[float, Field(gt=0.0)]] = Field(default_factory=dict)

    def __init__(
        self,
        name: str,
        robot: Robot,
        *,
        joints: list[int] | None = None,
        scale: float = 1.0,
        default: float | None = None,
        limits: dict[str, float] | None = None,
    ) -> None:
        super().__init__(name)
        vmax = np.asarray(robot.model.velocityLimit[6:], dtype=float).copy()
        if default is not None:
            vmax[~(vmax > 0.0) | ~np.isfinite(vmax)] = default
        vmax *= scale
        for j, joint in enumerate(robot.joint_names):
            for pattern, speed in (limits or {}).items():
                if fnmatch.fnmatchcase(joint, pattern):
                    vmax[j] = speed
                    break
        idx = np.arange(vmax.size) if joints is None else np.asarray(joints, dtype=int)
        keep = (vmax[idx] > 0.0) & np.isfinite(vmax[idx])
        self.joints = idx[keep]
        self.vmax = vmax[self.joints]
        self.labels = [robot.joint_names[j] for j in self.joints]
        self._indices = 6 + self.joints
        self._bounds = Bounds(
            self._indices, -self.vmax, self.vmax, self.labels, span_of(self._indices)
        )

    def compute(self, configuration: Configuration, dt: float) -> Bounds:
        return self._bounds

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> VelocityLimits:
        joints = (
            None if params.joints is None else resolve_joints(robot, params.joints, key="joints")
        )
        return cls(
            params.name,
            robot,
            joints=joints,
            scale=params.scale,
            default=params.default,
            limits=params.limits,
        )
