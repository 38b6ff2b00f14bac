"""Axis alignment: a unit axis fixed to a frame pointed along a world direction.

Used for a hand's palm normal (pointing into a box) or a grasp axis, where the
rotation about the axis is left free, unlike an orientation task.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration
from wbc.ik.naming import resolve_frame
from wbc.ik.params import BuildContext, TaskParams
from wbc.ik.registry import TASKS
from wbc.ik.task import PairedTask
from wbc.models._common import norm

if TYPE_CHECKING:
    from wbc.robot import Robot


def _unit(value: Any, what: str) -> np.ndarray:
    arr = np.array(value, dtype=float).reshape(-1)
    if arr.shape != (3,):
        raise ValueError(f"{what} must have shape (3,), got shape {arr.shape}")
    length = norm(arr)
    if length < 1e-9:
        raise ValueError(f"{what} must be a non-zero vector, got {arr.tolist()}")
    return arr / length


@TASKS.register("axis_align")
class AxisAlignTask(PairedTask):
    """Align ``a_world = R a_local`` with a world direction ``t``: error ``R a - t``, shape (3,).

    The error is the difference of two unit vectors (dimensionless, ~ the angle
    between them [rad] when small); its Jacobian ``-[R a]x J_w`` has rank 2, the
    rotation about the axis itself being free.

    Args:
        name: task name.
        frame_id: Pinocchio frame carrying the axis.
        axis: the axis in frame coordinates, shape (3,), normalised.
        target: world direction, shape (3,), normalised; None holds the first tick's.

    Attributes:
        axis: local axis, shape (3,) (assignable; normalised).
        target: world direction, shape (3,) (assignable; normalised).
    """

    error_units = ("1", "1", "1")
    row_labels = ("x", "y", "z")

    class Params(TaskParams):
        frame: str  # frame role (left_hand, ...) or model frame name
        axis: tuple[float, float, float] = (0.0, 0.0, 1.0)  # in frame coordinates
        target: tuple[float, float, float] | None = None  # world direction, None: hold

    def __init__(
        self,
        name: str,
        *,
        frame_id: int,
        axis: Any = (0.0, 0.0, 1.0),
        target: Any = None,
        frame: str = "",
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        self.frame_id = frame_id
        self.frame = frame
        self.axis = axis
        self.target = target

    @property
    def axis(self) -> np.ndarray:
        return self._axis

    @axis.setter
    def axis(self, value: Any) -> None:
        self._axis = _unit(value, f"{type(self).__name__}.axis")

    @property
    def target(self) -> np.ndarray | None:
        return self._target

    @target.setter
    def target(self, value: Any) -> None:
        self._target = None if value is None else _unit(value, f"{type(self).__name__}.target")

    def initialize(self, configuration: Configuration) -> None:
        if self._target is None:
            self.target = configuration.T_world_frame(self.frame_id).rotation @ self._axis

    def compute_error_and_jacobian(
        self, configuration: Configuration
    ) -> tuple[np.ndarray, np.ndarray]:
        if self._target is None:
            self.initialize(configuration)
        assert self._target is not None
        a_world = configuration.T_world_frame(self.frame_id).rotation.dot(self._axis)
        # d(R a)/dt = w x (R a) = -[R a]x w, w the world angular velocity
        J = pin.skew(-a_world).dot(configuration.frame_jacobian(self.frame_id)[3:])
        return a_world - self._target, J

    def _write_unmasked(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> bool:
        target = self._target
        if target is None:
            return False
        a_world = configuration.T_world_frame(self.frame_id).rotation.dot(self._axis)
        scale = math.sqrt(self.weight)
        np.dot(pin.skew(-a_world), configuration.frame_jacobian(self.frame_id)[3:], out=A)
        np.multiply(A, scale, out=A)
        np.subtract(a_world, target, out=b)
        np.multiply(b, -scale * self.gain / dt, out=b)
        return True

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> AxisAlignTask:
        frame, fid = resolve_frame(robot, params.frame, key="frame")
        try:
            return cls(
                params.name,
                frame_id=fid,
                frame=frame,
                axis=params.axis,
                target=params.target,
                gain=params.gain,
                weight=params.weight,
                mask=params.mask,
            )
        except ValueError as exc:  # a zero axis or target in the file
            raise ConfigError(str(exc), key="axis" if "axis" in str(exc) else "target") from None
