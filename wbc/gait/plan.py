"""Walking patterns for a robot that carries an object: plan once, sample at any dt.

The generators work on the CoM of robot + object (the augmented CoM, eq. 16)
at a constant height; the robot CoM is recovered by eq. 18 with the object
held at a fixed offset ``d`` from the robot CoM in the torso's yaw frame:
``p_G = p~_G - m_o / (M + m_o) R(psi) d``. With ``m_o = 0`` this is the plain LIPM.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from numpy.typing import ArrayLike

from wbc.gait.analytic import solve_analytic_com
from wbc.gait.footsteps import FootstepPlan
from wbc.gait.preview import PreviewController
from wbc.gait.swing import feet_trajectories
from wbc.gait.zmp_reference import GaitTiming, ZmpReference, build_zmp_reference
from wbc.models._common import GRAVITY, FloatArray, ModelError
from wbc.models.polygon import signed_margin


class Generator(enum.Enum):
    """CoM generator."""

    ANALYTIC = "analytic"
    PREVIEW = "preview"


class CoMTrajectory(Protocol):
    def evaluate(self, t: ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]: ...


@dataclass(frozen=True)
class CarriedObject:
    """The held object as the gait sees it (from identification).

    Attributes:
        mass: m_o [kg].
        offset: object CoG minus robot CoM in the torso yaw frame [m], shape (3,).
    """

    mass: float = 0.0
    offset: FloatArray = field(default_factory=lambda: np.zeros(3))

    @classmethod
    def from_world(
        cls, mass: float, object_com: ArrayLike, com: ArrayLike, torso_yaw: float = 0.0
    ) -> CarriedObject:
        """From an identified mass [kg] and world CoG [m], the robot CoM [m] and torso yaw [rad]."""
        delta = np.asarray(object_com, dtype=float)[:3] - np.asarray(com, dtype=float)[:3]
        c, s = np.cos(torso_yaw), np.sin(torso_yaw)
        local = np.array([c * delta[0] + s * delta[1], -s * delta[0] + c * delta[1], delta[2]])
        return cls(mass, local)


@dataclass(frozen=True)
class GaitSamples:
    """A walking pattern sampled at times ``t``: positions [m], velocities [m/s], accel. [m/s^2].

    Attributes:
        t: sample times [s], shape (N,).
        com: robot CoM, shape (N, 3); com_vel, com_acc likewise.
        com_augmented: CoM of robot + object, shape (N, 3).
        object_com: where the object's CoG is carried, shape (N, 3).
        zmp_ref: ZMP reference, shape (N, 3).
        zmp: ZMP of the planned augmented CoM by eq. 16, shape (N, 3).
        phase: support phase (:class:`~wbc.gait.zmp_reference.Phase` values), shape (N,).
        left_foot, right_foot: sole centres, shape (N, 3); left_yaw, right_yaw [rad], shape (N,).
        left_foot_vel, right_foot_vel: sole velocities, shape (N, 3).
        torso_yaw: mean of the feet yaws [rad], shape (N,).
        segment: index of the ZMP segment, shape (N,).
    """

    t: FloatArray
    com: FloatArray
    com_vel: FloatArray
    com_acc: FloatArray
    com_augmented: FloatArray
    object_com: FloatArray
    zmp_ref: FloatArray
    zmp: FloatArray
    phase: np.ndarray
    left_foot: FloatArray
    left_yaw: FloatArray
    right_foot: FloatArray
    right_yaw: FloatArray
    left_foot_vel: FloatArray
    right_foot_vel: FloatArray
    torso_yaw: FloatArray
    segment: np.ndarray


@dataclass(frozen=True)
class GaitPlan:
    """A planned walk: ZMP reference, augmented-CoM trajectory, feet; see :meth:`sample`."""

    reference: ZmpReference
    com_trajectory: CoMTrajectory
    robot_mass: float
    carried: CarriedObject
    height: float  # augmented CoM above the ground [m]
    robot_com_height: float
    step_height: float
    g: float
    ground: float = 0.0

    @property
    def duration(self) -> float:
        """Total duration [s]."""
        return self.reference.duration

    def zmp_of_com(self, t: ArrayLike) -> FloatArray:
        """Eq. 16 on the planned augmented CoM: ``x~ - (z~ - z_Z) x~'' / g`` [m], shape (N, 2)."""
        pos, _, acc = self.com_trajectory.evaluate(t)
        return pos - self.height / self.g * acc

    def sample(self, dt: float, t_end: float | None = None) -> GaitSamples:
        """Sample everything the controller tracks every ``dt`` [s] from 0 to ``t_end``."""
        end = self.duration if t_end is None else t_end
        t = np.arange(0.0, end + 0.5 * dt, dt)
        return self.at(t)

    def at(self, t: ArrayLike) -> GaitSamples:
        """Everything the controller tracks at times ``t`` [s], shape (N,)."""
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        n = len(tt)
        seg, _ = self.reference.segment(tt)
        pos, vel, acc = self.com_trajectory.evaluate(tt)
        feet = feet_trajectories(self.reference, tt, self.step_height, self.ground)
        psi = 0.5 * (feet.left_yaw + feet.right_yaw)
        dpsi, ddpsi = 0.5 * feet.yaw_rate, 0.5 * feet.yaw_acc
        d = np.asarray(self.carried.offset, dtype=float)
        c, s = np.cos(psi), np.sin(psi)
        rd = np.stack([c * d[0] - s * d[1], s * d[0] + c * d[1]], axis=1)  # R(psi) d
        jrd = np.stack([-rd[:, 1], rd[:, 0]], axis=1)  # d/dpsi of R(psi) d
        mu = self.carried.mass / (self.robot_mass + self.carried.mass)
        com = np.empty((n, 3))
        com_vel = np.zeros((n, 3))
        com_acc = np.zeros((n, 3))
        com[:, :2] = pos - mu * rd  # eq. 18
        com_vel[:, :2] = vel - mu * dpsi[:, None] * jrd
        com_acc[:, :2] = acc - mu * (ddpsi[:, None] * jrd - (dpsi**2)[:, None] * rd)
        com[:, 2] = self.ground + self.robot_com_height
        augmented = np.column_stack([pos, np.full(n, self.ground + self.height)])
        obj = com + np.column_stack([rd, np.full(n, d[2])])
        ground = np.full((n, 1), self.ground)
        zmp = pos - self.height / self.g * acc
        return GaitSamples(
            t=tt,
            com=com,
            com_vel=com_vel,
            com_acc=com_acc,
            com_augmented=augmented,
            object_com=obj,
            zmp_ref=np.hstack([self.reference.evaluate(tt), ground]),
            zmp=np.hstack([zmp, ground]),
            phase=self.reference.phase[seg],
            left_foot=feet.left,
            left_yaw=feet.left_yaw,
            right_foot=feet.right,
            right_yaw=feet.right_yaw,
            left_foot_vel=feet.left_vel,
            right_foot_vel=feet.right_vel,
            torso_yaw=psi,
            segment=seg,
        )

    def zmp_margin(self, t: ArrayLike, zmp: ArrayLike) -> FloatArray:
        """Signed distance [m] of ZMP points to the support polygon at ``t`` (negative = outside).

        Args:
            t: times [s], shape (N,).
            zmp: ZMP points [m], shape (N, 2) or (N, 3).
        """
        seg, _ = self.reference.segment(t)
        points = np.asarray(zmp, dtype=float)[:, :2]
        margin = np.empty(len(seg))
        for j in np.unique(seg):
            mask = seg == j
            margin[mask] = signed_margin(points[mask], self.reference.support_polygon(int(j)))
        return margin


class GaitPlanner:
    """Plans walks on footsteps with the analytic (eqs. 16-20) or the preview generator.

    Args:
        robot_mass: M [kg].
        com_height: robot CoM height above the ground [m] (kept constant).
        timing: durations.
        carried: the held object (mass 0: plain LIPM).
        generator: which CoM generator.
        preview_dt: sample period of the preview controller [s].
        step_height: swing apex [m].
        ground: ground height [m].
        g: gravity magnitude [m/s^2].
        zmp_inset: single-support ZMP inside the stance sole's centre, towards the other
            foot [m] (:func:`~wbc.gait.zmp_reference.build_zmp_reference`).
    """

    def __init__(
        self,
        robot_mass: float,
        com_height: float,
        timing: GaitTiming | None = None,
        carried: CarriedObject | None = None,
        generator: Generator = Generator.ANALYTIC,
        preview_dt: float = 0.005,
        step_height: float = 0.05,
        ground: float = 0.0,
        g: float = GRAVITY,
        zmp_inset: float = 0.0,
    ) -> None:
        if robot_mass <= 0 or com_height <= 0:
            raise ModelError(
                f"robot_mass and com_height must be positive: {robot_mass}, {com_height}"
            )
        self.robot_mass = robot_mass
        self.com_height = com_height
        self.timing = timing if timing is not None else GaitTiming()
        self.carried = carried if carried is not None else CarriedObject()
        self.generator = Generator(generator)
        self.step_height, self.ground, self.g = step_height, ground, g
        self.zmp_inset = zmp_inset
        mu = self.carried.mass / (robot_mass + self.carried.mass)
        self.height = com_height + mu * float(np.asarray(self.carried.offset)[2])
        self._preview = (
            PreviewController(preview_dt, self.height, g=g)
            if self.generator is Generator.PREVIEW
            else None
        )

    def plan(self, footsteps: FootstepPlan, com_start: ArrayLike) -> GaitPlan:
        """Plan a walk from the robot CoM ``com_start`` [m], shape (2,) or (3,), at rest."""
        x0 = np.asarray(com_start, dtype=float)[:2]
        d = np.asarray(self.carried.offset, dtype=float)
        psi0 = 0.5 * float(footsteps.yaws[0] + footsteps.yaws[1])
        rot = np.array([[np.cos(psi0), -np.sin(psi0)], [np.sin(psi0), np.cos(psi0)]])
        mu = self.carried.mass / (self.robot_mass + self.carried.mass)
        aug0 = x0 + mu * rot @ d[:2]  # static equilibrium: the ZMP starts under it
        reference = build_zmp_reference(footsteps, self.timing, aug0, self.zmp_inset)
        if signed_margin(aug0, reference.support_polygon(0)) < 0:
            raise ModelError(f"the augmented CoM {aug0} is outside the initial support polygon")
        trajectory: CoMTrajectory
        if self._preview is None:
            trajectory = solve_analytic_com(reference, aug0, height=self.height, g=self.g)
        else:
            t = np.arange(0.0, reference.duration + 0.5 * self._preview.dt, self._preview.dt)
            trajectory = self._preview.generate(reference.evaluate(t), aug0)
        return GaitPlan(
            reference, trajectory, self.robot_mass, self.carried, self.height,
            self.com_height, self.step_height, self.g, self.ground,
        )  # fmt: skip
