"""The robot state an IK tick works on, with its kinematics computed once.

:class:`Configuration` holds ``q`` and a Pinocchio ``Data`` on which joint
Jacobians and frame placements are computed once per tick
(``computeJointJacobians`` + ``updateFramePlacements``); every task then reads
frame placements and Jacobians from that cache instead of recomputing them.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbc.robot import Robot

_LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


class Configuration:
    """Kinematic state of a robot at configuration ``q``.

    Args:
        robot: the robot (Pinocchio model with a free-flyer).
        q: configuration, shape (nq,). Defaults to ``robot.q_nominal``.

    Attributes:
        q: current configuration, shape (nq,).
        model: the Pinocchio model.
        data: the Pinocchio data holding this configuration's kinematics.
    """

    def __init__(self, robot: Robot, q: np.ndarray | None = None) -> None:
        self.robot = robot
        self.model = robot.model
        self.data = robot.new_data()
        self.nq = int(self.model.nq)
        self.nv = int(self.model.nv)
        self._frame_jacobians: dict[int, np.ndarray] = {}
        self._placements: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._com: np.ndarray | None = None
        self._com_jacobian: np.ndarray | None = None
        self.q = np.array(robot.q_nominal if q is None else q, dtype=float)
        self.update(self.q)

    def update(self, q: np.ndarray) -> None:
        """Set ``q`` [shape (nq,)] and recompute the kinematics shared by all tasks."""
        q = np.asarray(q, dtype=float)
        if q.shape != (self.nq,):
            raise ValueError(f"q must have shape ({self.nq},), got {q.shape}")
        self.q = q
        pin.computeJointJacobians(self.model, self.data, q)
        pin.updateFramePlacements(self.model, self.data)
        self._frame_jacobians.clear()
        self._com = None
        self._com_jacobian = None

    def T_world_frame(self, frame_id: int) -> pin.SE3:
        """Placement of a frame in the world (a reference into the cache)."""
        return self.data.oMf[frame_id]

    def frame_placement(self, frame_id: int) -> tuple[np.ndarray, np.ndarray]:
        """Rotation (shape (3, 3)) and translation [m] (shape (3,)) of a frame in the world.

        Views into :attr:`data`, made once per frame: :meth:`update` refreshes them in
        place, so the tasks that read a frame every tick skip Pinocchio's accessors.
        """
        views = self._placements.get(frame_id)
        if views is None:
            T = self.data.oMf[frame_id]
            views = self._placements[frame_id] = (T.rotation, T.translation)
        return views

    def frame_jacobian(self, frame_id: int) -> np.ndarray:
        """Frame Jacobian in the LOCAL_WORLD_ALIGNED frame, shape (6, nv): [linear; angular].

        The linear rows give the velocity of the frame origin in world axes [m/s],
        the angular rows the angular velocity in world axes [rad/s].
        """
        J = self._frame_jacobians.get(frame_id)
        if J is None:
            J = pin.getFrameJacobian(self.model, self.data, frame_id, _LWA)
            self._frame_jacobians[frame_id] = J
        return J

    def com(self) -> np.ndarray:
        """Centre of mass of the robot in the world [m], shape (3,)."""
        if self._com is None:
            self._compute_com()
        assert self._com is not None
        return self._com

    def com_jacobian(self) -> np.ndarray:
        """Jacobian of the centre of mass, shape (3, nv)."""
        if self._com_jacobian is None:
            self._compute_com()
        assert self._com_jacobian is not None
        return self._com_jacobian

    def _compute_com(self) -> None:
        # jacobianCenterOfMass also fills data.com[0]; cheaper than two passes. Its overload
        # without q reuses update()'s joint placements and Jacobians (the same bits as
        # recomputing them from q, half the time); it returns a fresh array (not data.Jcom)
        self._com_jacobian = pin.jacobianCenterOfMass(self.model, self.data, False)
        self._com = np.array(self.data.com[0])

    def integrate(self, v: np.ndarray, dt: float) -> np.ndarray:
        """Configuration reached by applying velocity ``v`` [shape (nv,)] for ``dt`` [s]."""
        return pin.integrate(self.model, self.q, np.asarray(v) * dt)
