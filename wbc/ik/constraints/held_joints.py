"""Joints held where they are for a tick: ``v_j = 0`` on the joints a controller names."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Constraint, Equalities
from wbc.ik.params import BuildContext, ConstraintParams
from wbc.ik.registry import CONSTRAINTS

if TYPE_CHECKING:
    from wbc.robot import Robot


@CONSTRAINTS.register("held_joints")
class HeldJoints(Constraint):
    """The joints in :attr:`joints` do not move this tick (none by default).

    A controller fills :attr:`joints` at run time, e.g. with the arm joints under impedance
    control, whose values it writes into ``q`` from the encoders: the reference model then
    keeps the real arms, and so their share of the CoM.

    Attributes:
        joints: indices into ``q[7:]`` of the held joints (assignable).
    """

    class Params(ConstraintParams):
        pass

    def __init__(self, name: str, robot: Robot) -> None:
        super().__init__(name)
        self.robot = robot
        self.joints: list[int] = []
        self._rows: tuple[tuple[int, ...], Equalities] | None = None

    def compute(self, configuration: Configuration, dt: float) -> Equalities | None:
        if not self.joints:
            return None
        key = tuple(self.joints)
        if self._rows is None or self._rows[0] != key:  # the same joints tick after tick
            n = len(key)
            A = np.zeros((n, configuration.nv))
            A[np.arange(n), 6 + np.asarray(key)] = 1.0
            labels = [self.robot.joint_names[j] for j in key]
            self._rows = (key, Equalities(A, np.zeros(n), labels))
        return self._rows[1]

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> HeldJoints:
        return cls(params.name, robot)
