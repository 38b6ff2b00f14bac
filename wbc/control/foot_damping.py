"""Foot damping control (HRP-2's ankle strategy) on position-controlled ankles.

For each foot carrying weight, the measured centre of pressure (its ankle F/T
sensor) is driven to a desired one (the reference ZMP clipped into that sole) by
offsetting the ankle pitch and roll joint targets:
``d(delta)/dt = k (cop_desired - cop_measured) - delta / T``, clamped. A stiff
position-controlled ankle shifts the CoP by centimetres for milliradians, so this
keeps each sole flat on the floor and its CoP off the edges, where the foot would
start to tip.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc.models.zmp import cop_from_foot_wrenches
from wbc.robot.model import Robot
from wbc.sim.sensors import SensorReadings

SIDES = ("left", "right")


@dataclass
class FootDampingGains:
    """Gains: ``k`` [rad/(m s)] on the CoP error, leak time ``T`` [s], bound [rad]."""

    k: float = 2.0
    leak: float = 1.0
    max_angle: float = 0.08
    min_force: float = 50.0  # [N] a foot with less is not regulated


class FootDamping:
    """Ankle pitch/roll target offsets from the ankle F/T sensors.

    Args:
        robot: the robot (ankle joints ``leg_<side>_5/6_joint``-like: found as the joints
            moving the sole frame about y and x).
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
        self.half = np.array([0.5 * sole.length, 0.5 * sole.width]) - 0.02
        self.center = np.array(sole.center)

    def update(
        self, readings: SensorReadings, soles: dict[str, np.ndarray], zmp_ref: np.ndarray
    ) -> None:
        """One tick; ``soles`` are the reference sole poses (4, 4) by side."""
        g = self.gains
        fz = {s: readings.wrenches[f"{s}_ankle_ft"].force[2] for s in SIDES}
        total = max(fz["left"] + fz["right"], 1e-6)
        for side in SIDES:
            w = readings.wrenches[f"{side}_ankle_ft"]
            d = self.delta[side]
            if w.force[2] < g.min_force:
                d -= self.dt * d / g.leak
                continue
            cop = cop_from_foot_wrenches([w.point], [w.force], [w.torque])[:2]
            T = soles[side]
            centre = T[:2, 3] + T[:2, :2] @ self.center
            local_ref = T[:2, :2].T @ (np.asarray(zmp_ref)[:2] - centre)
            # Single support: the stance foot's CoP at the reference ZMP; double support:
            # each CoP at its sole centre (the split between the feet is the body's).
            share = fz[side] / total
            local_ref = local_ref * np.clip((share - 0.6) / 0.3, 0.0, 1.0)
            desired = centre + T[:2, :2] @ np.clip(local_ref, -self.half, self.half)
            err = T[:2, :2].T @ (desired - cop)  # in the sole frame
            # pitch (about y): +angle presses the toe (+x); roll (about x): +angle presses -y
            rate = np.array([g.k * err[0], -g.k * err[1]]) - d / g.leak
            d += self.dt * rate
            np.clip(d, -g.max_angle, g.max_angle, out=d)

    def apply(self, q_target: np.ndarray) -> None:
        """Add the offsets to the ankle joint targets [rad], shape (n,), in place."""
        for side in SIDES:
            pitch, roll = self.joints[side]
            q_target[pitch] += self.delta[side][0]
            q_target[roll] += self.delta[side][1]
