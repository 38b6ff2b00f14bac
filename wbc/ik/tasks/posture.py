"""Posture task: actuated joints toward target angles (the nominal posture by default)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration
from wbc.ik.constraint import span_of
from wbc.ik.naming import resolve_joints
from wbc.ik.params import BuildContext, TaskParams
from wbc.ik.registry import TASKS
from wbc.ik.task import Task

if TYPE_CHECKING:
    from wbc.robot import Robot


@TASKS.register("posture")
class PostureTask(Task):
    """Joint angles ``q[7 + j] - q*_j`` [rad] of the selected actuated joints, shape (k,).

    Args:
        name: task name.
        joints: indices into ``q[7:]`` of the controlled joints.
        joint_names: their names (for the report).
        nv: velocity dimension of the model.
        target: target angles [rad], shape (k,).

    Attributes:
        target: target angles [rad], shape (k,); assignable at run time.
    """

    constant_jacobian = True

    class Params(TaskParams):
        joints: list[str] | None = None  # default: every actuated joint
        # [rad] per joint; the others keep the nominal posture
        targets: dict[str, float] = Field(default_factory=dict)

    def __init__(
        self,
        name: str,
        *,
        joints: list[int],
        joint_names: list[str],
        nv: int,
        target: np.ndarray,
        **kwargs: Any,
    ) -> None:
        self.joints = np.asarray(joints, dtype=int)
        self.joint_names = list(joint_names)
        self.error_units = tuple("rad" for _ in joints)
        self.row_labels = tuple(joint_names)
        super().__init__(name, **kwargs)
        self._target = np.array(target, dtype=float).reshape(len(joints))
        self._jacobian = np.zeros((len(joints), nv))
        self._jacobian[np.arange(len(joints)), 6 + self.joints] = 1.0
        # the joints' entries of q: a slice (a view) when contiguous, as usual (all joints)
        q_span = span_of(7 + self.joints)
        self._q_index: slice | np.ndarray = 7 + self.joints if q_span is None else q_span

    @property
    def target(self) -> np.ndarray:
        return self._target

    @target.setter
    def target(self, value: Any) -> None:
        value = np.array(value, dtype=float).reshape(-1)
        if value.shape != self._target.shape:
            raise ValueError(f"posture target must have shape {self._target.shape}")
        self._target = value

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        # revolute joints only (nq = nv after the free-flyer), so a plain difference
        return configuration.q[self._q_index] - self._target

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        return self._jacobian

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> PostureTask:
        names = list(params.joints) if params.joints is not None else list(robot.joint_names)
        if not names:
            raise ConfigError("posture task needs at least one joint", key="joints")
        idx = resolve_joints(robot, names, key="joints")
        target = robot.q_nominal[7 + np.asarray(idx)].copy()
        for joint, value in params.targets.items():
            j = robot.joint_index(joint, key=f"targets.{joint}")
            if j not in idx:
                raise ConfigError(
                    f"target for joint '{joint}' which the task does not control",
                    key=f"targets.{joint}",
                    choices=names,
                )
            target[idx.index(j)] = value
        return cls(
            params.name,
            joints=idx,
            joint_names=names,
            nv=robot.model.nv,
            target=target,
            gain=params.gain,
            weight=params.weight,
            mask=params.mask,
        )
