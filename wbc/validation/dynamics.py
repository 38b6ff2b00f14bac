"""Centroidal dynamics of a robot split at its wrist sensors (pinocchio), and MuJoCo accelerations.

Eq. 5/7 is Newton-Euler on "the robot" whose external wrenches are the ground
reaction and the wrist sensor readings: that robot is the part on the body side
of the wrist sensors, so its mass, CoM and momentum exclude what hangs below the
sensors (the grippers). :class:`CentroidalSplit` computes, from ``q, v, a``:
the whole robot's centroidal quantities (``pin.computeCentroidalMomentumTimeVariation``),
those of every part below a sensor frame (rigid pieces of the pinocchio model), and
of the rest (the part above the sensors) by subtraction.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.robot.model import Robot
from wbc.robot.mujoco_model import MujocoModel


@dataclass(frozen=True)
class BodyDynamics:
    """Centroidal quantities of a set of bodies, world frame.

    Attributes:
        mass: mass [kg].
        com: centre of mass [m], shape (3,).
        com_acc: centre-of-mass acceleration [m/s^2], shape (3,).
        dL: rate of change of the angular momentum about ``com`` [N m], shape (3,).
    """

    mass: float
    com: np.ndarray
    com_acc: np.ndarray
    dL: np.ndarray

    @classmethod
    def from_origin_rate(
        cls, mass: float, com: np.ndarray, force: np.ndarray, torque_origin: np.ndarray
    ) -> BodyDynamics:
        """From the momentum rate: ``force`` = m a_G [N], ``torque_origin`` = dL about 0 [N m]."""
        return cls(mass, com, force / mass, torque_origin - _cross(com, force))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Cross product of two (3,) vectors (np.cross is slow on tiny arrays)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


@dataclass(frozen=True)
class _Piece:
    joint: int
    inertia: pin.Inertia  # in the joint frame


class CentroidalSplit:
    """The robot's centroidal dynamics, split at sensor frames.

    Args:
        robot: the Pinocchio robot.
        sensor_frames: names of the sensor (link) frames; everything kinematically
            beyond each one is a "part below" it.
    """

    def __init__(self, robot: Robot, sensor_frames: Sequence[str]) -> None:
        self.model = robot.model
        self.data = robot.model.createData()
        self.parts = [self._pieces(robot.frame_id(name)) for name in sensor_frames]

    def _below(self, frame: int, stop: set[int]) -> bool:
        """Whether the parent-frame chain of ``frame`` reaches one of ``stop``."""
        frames = self.model.frames
        while frame != 0:
            if frame in stop:
                return True
            frame = frames[frame].parentFrame
        return False

    def _pieces(self, sensor: int) -> list[_Piece]:
        model = self.model
        f_s = model.frames[sensor]
        parent = model.frames[f_s.parentFrame]
        stop = {sensor, f_s.parentFrame}
        pieces = []
        if parent.type == pin.FrameType.JOINT:
            # The sensor link is a moving joint's body: all of it (and what is fused to it).
            stop = {sensor}
            pieces.append(_Piece(f_s.parentJoint, model.inertias[f_s.parentJoint]))
        else:
            # Links fused into the sensor's joint beyond the sensor: the fixed-joint frames
            # carry their link inertia (pinocchio 3), expressed in that frame.
            for fr in model.frames:
                if (
                    fr.type == pin.FrameType.FIXED_JOINT
                    and fr.parentJoint == f_s.parentJoint
                    and self._below(model.getFrameId(fr.name, fr.type), stop)
                ):
                    pieces.append(_Piece(fr.parentJoint, fr.placement.act(fr.inertia)))
        for j in range(1, model.njoints):
            if j == f_s.parentJoint:
                continue
            jf = model.getFrameId(model.names[j], pin.FrameType.JOINT)
            if self._below(jf, stop):
                pieces.append(_Piece(j, model.inertias[j]))
        return pieces

    def part_masses(self) -> list[float]:
        """Mass of each part below a sensor [kg]."""
        return [sum(p.inertia.mass for p in part) for part in self.parts]

    def compute(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray
    ) -> tuple[BodyDynamics, BodyDynamics, list[BodyDynamics]]:
        """Whole robot, the part above the sensors, and each part below one.

        Args:
            q: configuration, shape (nq,); v: velocity, shape (nv,); a: acceleration, shape (nv,)
                (Pinocchio conventions: free-flyer twist and its derivative in the base frame).
        """
        model, data = self.model, self.data
        pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
        mass = float(data.mass[0])
        com = data.com[0].copy()
        force = data.dhg.linear.copy()
        torque = data.dhg.angular + _cross(com, force)  # about the world origin
        whole = BodyDynamics.from_origin_rate(mass, com, force, torque)
        below = []
        for part in self.parts:
            m_p, mc_p, f_p, t_p = 0.0, np.zeros(3), np.zeros(3), np.zeros(3)
            for piece in part:
                j = piece.joint
                Y, vj = piece.inertia, data.v[j]
                rate = data.oMi[j].act(Y * data.a[j] + vj.cross(Y * vj))  # about the origin
                m_p += Y.mass
                mc_p += Y.mass * data.oMi[j].act(Y.lever)
                f_p += rate.linear
                t_p += rate.angular
            below.append(BodyDynamics.from_origin_rate(m_p, mc_p / m_p, f_p, t_p))
        m_a = mass - sum(b.mass for b in below)
        c_a = (mass * com - sum(b.mass * b.com for b in below)) / m_a
        f_a = force - sum(b.mass * b.com_acc for b in below)
        t_a = torque - sum(b.dL + _cross(b.com, b.mass * b.com_acc) for b in below)
        return whole, BodyDynamics.from_origin_rate(m_a, c_a, f_a, t_a), below


def pin_acceleration(mm: MujocoModel, qpos: np.ndarray, qvel: np.ndarray, qacc: np.ndarray):
    """Pinocchio acceleration, shape (nv,), of MuJoCo ``qacc`` at ``qpos``, ``qvel``.

    MuJoCo's free joint: linear velocity of the base origin in the world, angular in the
    base frame; Pinocchio differentiates the base-frame twist, so its linear part is
    ``R^T p̈ - ω_b × (R^T ṗ)``.
    """
    q = mm.q_from_qpos(qpos)
    R = pin.Quaternion(q[3:7]).toRotationMatrix()
    r = mm.root_qvel
    v_lin, w_b = R.T @ qvel[r : r + 3], qvel[r + 3 : r + 6]
    lin = R.T @ qacc[r : r + 3] - np.cross(w_b, v_lin)
    return np.concatenate([lin, qacc[r + 3 : r + 6], qacc[mm.qvel_index]])
