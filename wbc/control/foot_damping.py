"""Foot damping (ankle CoP admittance, HRP-2's and mc_rtc's) on position-controlled ankles.

For each foot carrying weight, the measured centre of pressure (its ankle F/T sensor) is
driven to its desired one (:mod:`wbc.control.zmp_split`: the desired ZMP split between the
feet) by offsetting the ankle pitch and roll joint targets as an admittance on the ankle
torque error:

``d(delta)/dt = A f_z (cop_desired - cop_measured) - delta / T``

``A`` [rad/(N m s)] the ankle's angular velocity per N m of torque error (mc_rtc's CoP
admittance, 0.01 on HRP-4, acts the same way on its foot tasks' couple error), ``f_z`` the
foot's measured vertical force [N], ``T`` [s] the leak that brings the offsets back to the
IK's ankles; the rate and the angle are bounded. A stiff position-controlled ankle moves
the CoP by centimetres for milliradians: this keeps each CoP where the split wants it and
off the sole's edges, where the foot would start to tip.

On stiff position-controlled legs the ankles and the DCM feedback act on the same ZMP: in
single support the stance foot's CoP is the ZMP, and an ankle offset held for longer than a
moment leans the whole body (the feet stay flat), moving the CoM and with it the CoP the
other way (with a 1 s leak the squat's CoP ran to the toes while the ankles pressed the
heels, 0.05 rad). So the leak is short (0.1 s: a damper, not a posture), and the ankles hand
the ZMP over to the DCM feedback while walking: the admittance fades out as a walk starts
and back in after it, over ``fade_s``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc.control.zmp_split import Sole, center_targets, split_zmp
from wbc.models._common import clamp
from wbc.models.zmp import cop_from_foot_wrenches
from wbc.robot.config import BalanceConfig
from wbc.robot.model import Robot
from wbc.scenario.model import StabilizerConfig
from wbc.sim.sensors import SensorReadings

SIDES = ("left", "right")


@dataclass
class FootDampingGains:
    """Admittance ``A`` [rad/(N m s)], leak ``T`` [s], bounds of the angle [rad] and of its
    rate [rad/s], the least vertical force [N] of a regulated foot, the desired CoPs' margin
    inside the sole [m], and whether the desired ZMP is split between the feet in double
    support (False: each desired CoP at its sole centre), and the fade [s] of the admittance
    out as a walk starts and back in after it."""

    admittance: float = 0.01
    leak: float = 0.1
    max_angle: float = 0.05
    max_rate: float = 0.2
    min_force: float = 50.0
    margin: float = 0.02
    split: bool = True
    fade_s: float = 1.0

    @classmethod
    def of(cls, st: StabilizerConfig, balance: BalanceConfig) -> FootDampingGains:
        """The gains of a scenario's ``controller.stabilizer`` (the admittance, if None
        there, the robot file's ``balance``)."""
        admittance = st.foot_damping_admittance
        return cls(
            admittance=balance.foot_damping_admittance if admittance is None else admittance,
            leak=st.foot_damping_leak_s,
            max_angle=st.foot_damping_max_angle,
            max_rate=st.foot_damping_max_rate,
            min_force=st.foot_damping_min_force,
            margin=st.foot_damping_cop_margin,
            split=st.zmp_split,
            fade_s=st.dcm_fade_s,
        )


class FootDamping:
    """Ankle pitch/roll target offsets from the ankle F/T sensors.

    Args:
        robot: the robot (ankle joints found as the joints moving the sole frame about y
            and x).
        dt: control period [s].
        gains: controller gains.
    """

    def __init__(self, robot: Robot, dt: float, gains: FootDampingGains | None = None) -> None:
        self.robot = robot
        self.dt = dt
        self.gains = gains or FootDampingGains()
        model = robot.model
        self.joints: dict[str, tuple[int, int]] = {}
        for side in SIDES:
            jid = model.frames[robot.frame_id(robot.frame(f"{side}_sole"))].parentJoint
            roll = model.joints[jid].idx_v - 6
            pitch = model.joints[model.parents[jid]].idx_v - 6
            self.joints[side] = (pitch, roll)
        self.delta = {s: np.zeros(2) for s in SIDES}  # (pitch, roll) [rad]
        sole = robot.config.sole
        self.half = np.array([0.5 * sole.length, 0.5 * sole.width])
        self.center = np.array(sole.center)
        #: this tick's desired and measured CoPs [m], shape (2,), and desired shares, by side
        self.cop_desired = {s: np.zeros(2) for s in SIDES}
        self.cop_measured = {s: np.full(2, np.nan) for s in SIDES}
        self.share = {s: 0.0 for s in SIDES}
        self.weight = 1.0  # of the admittance: 0 while walking, 1 standing

    def soles(self, feet: dict[str, np.ndarray]) -> dict[str, Sole]:
        """The soles of the reference foot poses (4, 4) by side."""
        out = {}
        for s in SIDES:
            T = feet[s]
            c, sn = T[0, 0], T[1, 0]
            norm = float(np.hypot(c, sn)) or 1.0
            R = np.array([[c, -sn], [sn, c]]) / norm
            out[s] = Sole(T[:2, 3] + R.dot(self.center), R, self.half)
        return out

    def update(
        self,
        readings: SensorReadings,
        feet: dict[str, np.ndarray],
        zmp_ref: np.ndarray,
        down: tuple[str, ...] = SIDES,
        walking: bool = False,
    ) -> None:
        """One tick; ``feet`` are the reference sole poses (4, 4) by side, ``zmp_ref`` the
        desired ZMP [m], shape (2,), ``down`` the sides the contact schedule has down,
        ``walking`` whether a walk runs (the admittance fades out)."""
        g = self.gains
        step = self.dt / g.fade_s if g.fade_s > 0.0 else 1.0
        self.weight += float(clamp((0.0 if walking else 1.0) - self.weight, -step, step))
        soles = self.soles(feet)
        targets = (split_zmp if g.split else center_targets)(zmp_ref, soles, down, g.margin)
        for side in SIDES:
            w = readings.wrenches[f"{side}_ankle_ft"]
            d = self.delta[side]
            self.cop_desired[side] = targets[side].cop
            self.share[side] = targets[side].share
            fz = float(w.force[2])
            if fz < g.min_force or side not in down:
                self.cop_measured[side] = np.full(2, np.nan)
                d -= self.dt * d / g.leak
                continue
            cop = cop_from_foot_wrenches([w.point], [w.force], [w.torque])[:2]
            self.cop_measured[side] = cop
            err = soles[side].rotation.T.dot(targets[side].cop - cop)  # in the sole frame [m]
            # pitch (about y): +angle presses the toe (+x); roll (about x): +angle presses -y
            torque_error = fz * np.array([err[0], -err[1]])  # [N m]
            rate = self.weight * g.admittance * torque_error - d / g.leak
            d += self.dt * np.clip(rate, -g.max_rate, g.max_rate)
            np.clip(d, -g.max_angle, g.max_angle, out=d)

    def apply(self, q_target: np.ndarray) -> None:
        """Add the offsets to the ankle joint targets [rad], shape (n,), in place."""
        for side in SIDES:
            pitch, roll = self.joints[side]
            q_target[pitch] += self.delta[side][0]
            q_target[roll] += self.delta[side][1]
