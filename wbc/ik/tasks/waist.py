"""Waist (floating-base) position task with a run-time offset.

Harada et al. (eqs. 12-13) shift the waist to compensate the moment of a
held object: the task tracks ``target + offset``, and the controller changes
``offset`` [m] while the nominal ``target`` stays put.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.ik.configuration import Configuration
from wbc.ik.naming import resolve_frame
from wbc.ik.params import BuildContext, TaskParams
from wbc.ik.registry import TASKS
from wbc.ik.task import ArrayAttribute, Task

if TYPE_CHECKING:
    from wbc.robot import Robot


@TASKS.register("waist")
class WaistTask(Task):
    """Position of the waist frame: error ``p - (p* + offset)`` [m], shape (3,), world axes.

    Attributes:
        target: nominal waist position [m], shape (3,) (None: the first tick's).
        offset: waist shift [m], shape (3,), added to the target.
    """

    error_units = ("m", "m", "m")
    row_labels = ("x", "y", "z")

    target = ArrayAttribute((3,))
    offset = ArrayAttribute((3,))

    class Params(TaskParams):
        frame: str = "pelvis"  # frame role or model frame name
        position: tuple[float, float, float] | None = None  # [m], None: hold
        offset: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m]

    def __init__(
        self,
        name: str,
        *,
        frame_id: int,
        target: Any = None,
        offset: Any = (0.0, 0.0, 0.0),
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        self.frame_id = frame_id
        self.target = target
        self.offset = offset

    def initialize(self, configuration: Configuration) -> None:
        if self.target is None:
            self.target = configuration.T_world_frame(self.frame_id).translation.copy()

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        if self.target is None:
            self.initialize(configuration)
        p = configuration.T_world_frame(self.frame_id).translation
        return p - (self.target + self.offset)

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        return configuration.frame_jacobian(self.frame_id)[:3]

    def write_qp_objective(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> None:
        # Task.write_qp_objective's arithmetic (the same bits) without its layers of calls
        target = self.target
        if target is None:
            super().write_qp_objective(configuration, dt, A, b)
            return
        e = configuration.frame_placement(self.frame_id)[1] - (target + self.offset)
        self._write_rows(e, configuration.frame_jacobian(self.frame_id)[:3], dt, A, b)

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> WaistTask:
        _, fid = resolve_frame(robot, params.frame, key="frame")
        return cls(
            params.name,
            frame_id=fid,
            target=params.position,
            offset=params.offset,
            gain=params.gain,
            weight=params.weight,
            mask=params.mask,
        )
