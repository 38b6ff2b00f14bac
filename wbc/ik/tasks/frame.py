"""Frame tasks: pose, position and orientation of one frame in the world.

Errors are in world axes: position ``p - p*`` [m] and orientation
``log3(R R*^T)`` [rad] (the rotation that takes the target to the frame, as a
rotation vector), so masks select world axes (e.g. free the yaw of a torso).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from wbc.ik.configuration import Configuration
from wbc.ik.naming import resolve_frame
from wbc.ik.params import BuildContext, TaskParams
from wbc.ik.registry import TASKS
from wbc.ik.task import ArrayAttribute, PairedTask, Task

if TYPE_CHECKING:
    from wbc.robot import Robot


def rotation_error(R: np.ndarray, R_target: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rotation error ``log3(R R*^T)`` [rad] (shape (3,)) and ``d e / d w_world`` (shape (3, 3)).

    With ``R_err = R R*^T`` and a world angular velocity ``w``, ``R_err`` moves as
    ``exp(w dt) R_err = R_err exp(R_err^T w dt)``, hence ``Jlog3(R_err) R_err^T``.
    """
    # ndarray.dot, not @: on arrays this small the @ operator costs 2 us more a call
    # (numpy 2), same result bit for bit
    R_err = R.dot(R_target.T)
    return pin.log3(R_err), pin.Jlog3(R_err).dot(R_err.T)


def as_se3(value: Any) -> pin.SE3:
    """An SE3 from an ``pin.SE3`` or a homogeneous matrix, shape (4, 4)."""
    if isinstance(value, pin.SE3):
        return pin.SE3(value)
    arr = np.asarray(value, dtype=float)
    if arr.shape != (4, 4):
        raise ValueError(f"pose target must be a pin.SE3 or a (4, 4) matrix, got shape {arr.shape}")
    return pin.SE3(arr)


class FrameParams(TaskParams):
    frame: str  # frame role (left_hand, ...) or model frame name
    position: tuple[float, float, float] | None = None  # [m] world target, None: hold
    rpy: tuple[float, float, float] | None = None  # [rad] world target, None: hold


class _FrameTask(Task):
    """Common part: a frame resolved on the robot and a target set at the first tick."""

    Params = FrameParams

    def __init__(self, name: str, *, frame_id: int, frame: str = "", **kwargs: Any) -> None:
        super().__init__(name, **kwargs)
        self.frame_id = frame_id
        self.frame = frame

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> Task:
        frame, fid = resolve_frame(robot, params.frame, key="frame")
        task = cls(
            params.name,
            frame_id=fid,
            frame=frame,
            gain=params.gain,
            weight=params.weight,
            mask=params.mask,
        )
        task.set_partial_target(params.position, params.rpy)
        return task

    def set_partial_target(self, position: Any, rpy: Any) -> None:
        """Targets given in YAML; missing parts are taken from the first tick."""
        self._yaml_position = None if position is None else np.array(position, dtype=float)
        self._yaml_rotation = None if rpy is None else pin.rpy.rpyToMatrix(np.array(rpy))


@TASKS.register("pose")
class PoseTask(_FrameTask, PairedTask):
    """Pose of a frame: error ``[p - p*; log3(R R*^T)]``, shape (6,), world axes.

    Attributes:
        target: ``T_world_target`` (``pin.SE3``); assign a ``pin.SE3`` or a (4, 4) matrix.
    """

    error_units = ("m", "m", "m", "rad", "rad", "rad")
    row_labels = ("x", "y", "z", "rx", "ry", "rz")

    def __init__(self, name: str, *, frame_id: int, target: Any = None, **kwargs: Any) -> None:
        super().__init__(name, frame_id=frame_id, **kwargs)
        self._target: pin.SE3 | None = None if target is None else as_se3(target)
        self._views: tuple[pin.SE3, np.ndarray, np.ndarray] | None = None
        self._yaml_position = self._yaml_rotation = None

    @property
    def target(self) -> pin.SE3 | None:
        return self._target

    @target.setter
    def target(self, value: Any) -> None:
        self._target = as_se3(value)

    def _target_views(self) -> tuple[np.ndarray, np.ndarray]:
        """Views of the target's rotation and translation, made once per target object."""
        target = self._target
        assert target is not None
        views = self._views
        if views is None or views[0] is not target:
            views = self._views = (target, target.rotation, target.translation)
        return views[1], views[2]

    def initialize(self, configuration: Configuration) -> None:
        if self._target is None:
            T = pin.SE3(configuration.T_world_frame(self.frame_id))
            if self._yaml_position is not None:
                T.translation = self._yaml_position
            if self._yaml_rotation is not None:
                T.rotation = self._yaml_rotation
            self._target = T

    def compute_error_and_jacobian(
        self, configuration: Configuration
    ) -> tuple[np.ndarray, np.ndarray]:
        if self._target is None:
            self.initialize(configuration)
        assert self._target is not None
        T = configuration.T_world_frame(self.frame_id)
        J = configuration.frame_jacobian(self.frame_id)
        e_rot, D = rotation_error(T.rotation, self._target.rotation)
        e = np.concatenate((T.translation - self._target.translation, e_rot))
        return e, np.vstack((J[:3], D.dot(J[3:])))

    def _write_unmasked(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> bool:
        if self._target is None:
            return False
        # the rows straight into the level's buffer: no stacked error or Jacobian
        R, p = configuration.frame_placement(self.frame_id)
        R_target, p_target = self._target_views()
        J = configuration.frame_jacobian(self.frame_id)
        e_rot, D = rotation_error(R, R_target)
        scale = math.sqrt(self.weight)
        k = -scale * self.gain / dt
        np.multiply(J[:3], scale, out=A[:3])
        np.dot(scale * D, J[3:], out=A[3:])
        np.multiply(p - p_target, k, out=b[:3])
        np.multiply(e_rot, k, out=b[3:])
        return True


@TASKS.register("position")
class PositionTask(_FrameTask):
    """Position of a frame origin: error ``p - p*`` [m], shape (3,), world axes.

    Attributes:
        target: world position target [m], shape (3,).
    """

    error_units = ("m", "m", "m")
    row_labels = ("x", "y", "z")
    target = ArrayAttribute((3,))

    def __init__(self, name: str, *, frame_id: int, target: Any = None, **kwargs: Any) -> None:
        super().__init__(name, frame_id=frame_id, **kwargs)
        self.target = target
        self._yaml_position = self._yaml_rotation = None

    def initialize(self, configuration: Configuration) -> None:
        if self.target is None:
            current = configuration.T_world_frame(self.frame_id).translation
            self.target = np.array(current if self._yaml_position is None else self._yaml_position)

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        if self.target is None:
            self.initialize(configuration)
        return configuration.T_world_frame(self.frame_id).translation - self.target

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        return configuration.frame_jacobian(self.frame_id)[:3]

    def _write_unmasked(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> bool:
        target = self.target
        if target is None:
            return False
        scale = math.sqrt(self.weight)
        np.multiply(configuration.frame_jacobian(self.frame_id)[:3], scale, out=A)
        np.subtract(configuration.frame_placement(self.frame_id)[1], target, out=b)
        np.multiply(b, -scale * self.gain / dt, out=b)
        return True


@TASKS.register("orientation")
class OrientationTask(_FrameTask, PairedTask):
    """Orientation of a frame: error ``log3(R R*^T)`` [rad], shape (3,), world axes.

    Attributes:
        target: world rotation target, shape (3, 3).
    """

    error_units = ("rad", "rad", "rad")
    row_labels = ("rx", "ry", "rz")
    target = ArrayAttribute((3, 3))

    def __init__(self, name: str, *, frame_id: int, target: Any = None, **kwargs: Any) -> None:
        super().__init__(name, frame_id=frame_id, **kwargs)
        self.target = target
        self._yaml_position = self._yaml_rotation = None

    def initialize(self, configuration: Configuration) -> None:
        if self.target is None:
            current = configuration.T_world_frame(self.frame_id).rotation
            self.target = np.array(current if self._yaml_rotation is None else self._yaml_rotation)

    def compute_error_and_jacobian(
        self, configuration: Configuration
    ) -> tuple[np.ndarray, np.ndarray]:
        if self.target is None:
            self.initialize(configuration)
        assert self.target is not None
        R = configuration.T_world_frame(self.frame_id).rotation
        e, D = rotation_error(R, self.target)
        return e, D.dot(configuration.frame_jacobian(self.frame_id)[3:])

    def _write_unmasked(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> bool:
        target = self.target
        if target is None:
            return False
        e, D = rotation_error(configuration.frame_placement(self.frame_id)[0], target)
        scale = math.sqrt(self.weight)
        np.dot(D, configuration.frame_jacobian(self.frame_id)[3:], out=A)
        np.multiply(A, scale, out=A)
        np.multiply(e, -scale * self.gain / dt, out=b)
        return True
