"""Centre-of-mass task, optionally on the object-augmented CoM (Harada et al., eq. 16).

See :mod:`wbc.ik.payload` for the augmented CoM; the payload is shared with the
support-polygon constraint so both see the same estimated object.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.ik.configuration import Configuration
from wbc.ik.params import BuildContext, TaskParams
from wbc.ik.payload import Payload, augmented_com
from wbc.ik.registry import TASKS
from wbc.ik.task import ArrayAttribute, Task

if TYPE_CHECKING:
    from wbc.robot import Robot


@TASKS.register("com")
class CoMTask(Task):
    """Drive the (augmented) CoM to a target position.

    Args:
        name: task name.
        target: CoM target [m], shape (3,), or None to hold the CoM of the first tick.
        payload: held-object model; used only when ``augmented`` is true.
        augmented: track the augmented CoM (eq. 16) instead of the robot's CoM.
        waist_shift: this task carries the paper's waist shift (eqs. 12-13): a controller
            writes it into :attr:`offset` (the body moves with its waist, so shifting the
            waist by ``d`` shifts the CoM by ``d``).

    Attributes:
        target: CoM target [m], shape (3,) (assignable).
        offset: added to the target [m], shape (3,) (assignable; zero by default).
    """

    error_units = ("m", "m", "m")
    row_labels = ("x", "y", "z")

    target = ArrayAttribute((3,))  # [m], assignable at run time
    offset = ArrayAttribute((3,))  # [m], assignable at run time

    class Params(TaskParams):
        target: tuple[float, float, float] | None = None  # [m], None: hold the first tick's CoM
        augmented: bool = False  # track the object-augmented CoM of eq. 16
        waist_shift: bool = False  # the controller's waist shift (eqs. 12-13) is its offset

    def __init__(
        self,
        name: str,
        *,
        target: np.ndarray | None = None,
        payload: Payload | None = None,
        augmented: bool = False,
        waist_shift: bool = False,
        **kwargs: Any,
    ) -> None:
        super().__init__(name, **kwargs)
        self.target = target
        self.offset = np.zeros(3)
        self.waist_shift = waist_shift
        self.payload = payload if payload is not None else Payload()
        self.augmented = augmented

    def point(self, configuration: Configuration) -> tuple[np.ndarray, np.ndarray]:
        """Tracked point [m] (shape (3,)) and its Jacobian (shape (3, nv))."""
        return augmented_com(configuration, self.payload if self.augmented else None)

    def initialize(self, configuration: Configuration) -> None:
        if self.target is None:
            self.target = self.point(configuration)[0].copy()

    def compute_error_and_jacobian(
        self, configuration: Configuration
    ) -> tuple[np.ndarray, np.ndarray]:
        if self.target is None:
            self.initialize(configuration)
        c, J = self.point(configuration)
        return c - (self.target + self.offset), J

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        return self.compute_error_and_jacobian(configuration)[0]

    def write_qp_objective(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> None:
        # Task.write_qp_objective's arithmetic (the same bits) without its layers of calls
        target = self.target
        if target is None:
            super().write_qp_objective(configuration, dt, A, b)
            return
        c, J = augmented_com(configuration, self.payload if self.augmented else None)
        self._write_rows(c - (target + self.offset), J, dt, A, b)

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        return self.point(configuration)[1]

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> CoMTask:
        return cls(
            params.name,
            target=params.target,
            payload=context.payload,
            augmented=params.augmented,
            waist_shift=params.waist_shift,
            gain=params.gain,
            weight=params.weight,
            mask=params.mask,
        )
