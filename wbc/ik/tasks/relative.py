"""Relative pose of two frames, e.g. both hands holding one box.

The error is expressed in frame ``a``: ``[p_ab - p_ab*; log3(R_ab R_ab*^T)]``
with ``T_ab = T_world_a^-1 T_world_b``. Only the relative motion matters, so the
task leaves the pair free to move together.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from wbc.ik.configuration import Configuration
from wbc.ik.naming import resolve_frame
from wbc.ik.params import BuildContext, TaskParams
from wbc.ik.registry import TASKS
from wbc.ik.task import PairedTask
from wbc.ik.tasks.frame import as_se3, rotation_error

if TYPE_CHECKING:
    from wbc.robot import Robot


@TASKS.register("relative_pose")
class RelativePoseTask(PairedTask):
    """Pose of frame ``b`` in frame ``a``; error shape (6,), in frame ``a`` axes.

    Attributes:
        target: ``T_a_b`` target (``pin.SE3``); None holds the first tick's relative pose.
    """

    error_units = ("m", "m", "m", "rad", "rad", "rad")
    row_labels = ("x", "y", "z", "rx", "ry", "rz")

    class Params(TaskParams):
        frame_a: str  # frame role or model frame name
        frame_b: str

    def __init__(
        self, name: str, *, frame_a_id: int, frame_b_id: int, target: Any = None, **kwargs: Any
    ) -> None:
        super().__init__(name, **kwargs)
        self.frame_a_id = frame_a_id
        self.frame_b_id = frame_b_id
        self._target: pin.SE3 | None = None if target is None else as_se3(target)

    @property
    def target(self) -> pin.SE3 | None:
        return self._target

    @target.setter
    def target(self, value: Any) -> None:
        self._target = as_se3(value)

    def initialize(self, configuration: Configuration) -> None:
        if self._target is None:
            Ta = configuration.T_world_frame(self.frame_a_id)
            Tb = configuration.T_world_frame(self.frame_b_id)
            self._target = Ta.actInv(Tb)

    def compute_error_and_jacobian(
        self, configuration: Configuration
    ) -> tuple[np.ndarray, np.ndarray]:
        if self._target is None:
            self.initialize(configuration)
        assert self._target is not None
        Ta = configuration.T_world_frame(self.frame_a_id)
        Tb = configuration.T_world_frame(self.frame_b_id)
        Ja = configuration.frame_jacobian(self.frame_a_id)
        Jb = configuration.frame_jacobian(self.frame_b_id)
        Ra_T = Ta.rotation.T
        d = Tb.translation - Ta.translation
        p_ab = Ra_T @ d
        R_ab = Ra_T @ Tb.rotation
        # d/dt R_a^T (p_b - p_a) = R_a^T (v_b - v_a + [d]x w_a)
        J_pos = Ra_T @ (Jb[:3] - Ja[:3] + pin.skew(d) @ Ja[3:])
        # R_ab moves by the relative angular velocity R_a^T (w_b - w_a), on the left
        e_rot, D = rotation_error(R_ab, self._target.rotation)
        J_rot = D @ (Ra_T @ (Jb[3:] - Ja[3:]))
        e = np.concatenate((p_ab - self._target.translation, e_rot))
        return e, np.vstack((J_pos, J_rot))

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> RelativePoseTask:
        _, a = resolve_frame(robot, params.frame_a, key="frame_a")
        _, b = resolve_frame(robot, params.frame_b, key="frame_b")
        return cls(
            params.name,
            frame_a_id=a,
            frame_b_id=b,
            gain=params.gain,
            weight=params.weight,
            mask=params.mask,
        )
