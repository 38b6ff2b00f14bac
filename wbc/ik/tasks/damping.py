"""Joint-velocity damping: the regularisation ``||v||^2`` that makes the lowest level unique."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.ik.configuration import Configuration
from wbc.ik.params import BuildContext, TaskParams
from wbc.ik.registry import TASKS
from wbc.ik.task import Task, TaskRows

if TYPE_CHECKING:
    from wbc.robot import Robot


@TASKS.register("damping")
class DampingTask(Task):
    """Minimise ``weight * ||v||^2`` over all velocity coordinates; error ``0``, shape (nv,).

    Its "error" is the velocity itself, so the report shows 0; the QP rows are
    ``sqrt(weight) * I v = 0``.
    """

    constant_jacobian = True

    class Params(TaskParams):
        weight: float = 1e-6

    def __init__(self, name: str, *, nv: int, **kwargs: Any) -> None:
        self.error_units = tuple("rad/s" for _ in range(nv))
        self.row_labels = tuple(f"v{i}" for i in range(nv))
        super().__init__(name, **kwargs)
        self._identity = np.eye(nv)
        self._zero = np.zeros(nv)

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        return self._zero

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        return self._identity

    def compute_qp_objective(self, configuration: Configuration, dt: float) -> TaskRows:
        A = np.sqrt(self.weight) * self._identity
        if self.mask is not None:
            A = A[self.mask]
        return TaskRows(A, np.zeros(A.shape[0]))

    def write_qp_objective(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> None:
        rows = self._identity if self.mask is None else self._identity[self.mask]
        np.multiply(rows, np.sqrt(self.weight), out=A)
        b[:] = 0.0

    def write_qp_vector(self, configuration: Configuration, dt: float, b: np.ndarray) -> None:
        b[:] = 0.0

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> DampingTask:
        return cls(params.name, nv=robot.model.nv, weight=params.weight, gain=0.0, mask=params.mask)
