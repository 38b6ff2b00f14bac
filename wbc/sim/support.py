"""Measured ZMP, support polygon and ZMP margin, from the simulated sensors only.

These are what a real robot could compute: the ZMP from the ankle force/torque
sensors (centre of pressure of the two feet), the support polygon as the convex
hull of the sole rectangles of the feet in contact (contact decided from the
ankle's vertical force), the sole poses from forward kinematics of the measured
configuration.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
from scipy.spatial import ConvexHull

from wbc.robot.model import Robot
from wbc.sim.sensors import SensorReadings, Wrench

SIDES = ("left", "right")


def cop_from_ankle_wrenches(
    wrenches: list[Wrench], z_ground: float = 0.0, min_force: float = 1.0
) -> np.ndarray | None:
    """Centre of pressure [m], shape (3,), on the plane ``z = z_ground``; None below ``min_force``.

    Each wrench is applied to the robot (world frame, torque about its sensor point). The
    mass of the foot below the sensor is neglected (it shifts the CoP by at most
    ``m_foot g / F_z`` times the horizontal distance of the foot's CoG from the ZMP).

    Args:
        wrenches: ankle sensor readings.
        z_ground: height of the ground [m].
        min_force: smallest total vertical force [N] for which a CoP is defined.
    """
    force = np.zeros(3)
    torque = np.zeros(3)  # about the world origin
    for w in wrenches:
        force += w.force
        torque += w.torque + np.cross(w.point, w.force)
    if force[2] < min_force:
        return None
    # Zero horizontal moment about (x, y, z_ground).
    x = (z_ground * force[0] - torque[1]) / force[2]
    y = (z_ground * force[1] + torque[0]) / force[2]
    return np.array([x, y, z_ground])


def sole_corners(robot: Robot, data: pin.Data) -> dict[str, np.ndarray]:
    """Sole rectangle corners in the world [m], shape (4, 3), by side; needs frame placements."""
    sole = robot.config.sole
    cx, cy = sole.center
    hl, hw = 0.5 * sole.length, 0.5 * sole.width
    local = np.array(
        [[cx + hl, cy + hw, 0], [cx - hl, cy + hw, 0], [cx - hl, cy - hw, 0], [cx + hl, cy - hw, 0]]
    )
    out = {}
    for side in SIDES:
        T = data.oMf[robot.frame_id(robot.frame(f"{side}_sole"))]
        out[side] = local @ T.rotation.T + T.translation
    return out


def polygon_margin(point: np.ndarray, polygon: np.ndarray) -> float:
    """Signed distance [m] from a point to the edges of a convex polygon, positive inside.

    Args:
        point: point, shape (2,) or more (only x, y are used).
        polygon: vertices in counter-clockwise order, shape (n, 2).
    """
    p = np.asarray(point, dtype=float)[:2]
    a = polygon
    b = np.roll(polygon, -1, axis=0)
    edge = b - a
    normal_out = np.stack([edge[:, 1], -edge[:, 0]], axis=1)
    normal_out /= np.linalg.norm(normal_out, axis=1, keepdims=True)
    inside = np.einsum("ij,ij->i", normal_out, a) - normal_out @ p  # >= 0 inside each edge
    if np.all(inside >= 0.0):
        return float(inside.min())
    # Outside: the Euclidean distance to the polygon, negated.
    t = np.clip(np.einsum("ij,ij->i", p - a, edge) / np.einsum("ij,ij->i", edge, edge), 0, 1)
    closest = a + t[:, None] * edge
    return -float(np.linalg.norm(closest - p, axis=1).min())


class SupportMonitor:
    """Measured ZMP, support polygon and ZMP margin from :class:`SensorReadings`.

    Args:
        robot: the Pinocchio robot (for the sole frames and rectangle).
        contact_force: vertical ankle force [N] above which a foot counts as in contact;
            default 5 % of the robot weight.
    """

    def __init__(self, robot: Robot, contact_force: float | None = None) -> None:
        self.robot = robot
        self.data = robot.model.createData()
        self.contact_force = (
            contact_force if contact_force is not None else 0.05 * robot.mass * 9.81
        )

    def feet_in_contact(self, readings: SensorReadings) -> list[str]:
        """Sides whose ankle sensor carries more than :attr:`contact_force` upwards."""
        return [
            side
            for side in SIDES
            if readings.wrenches[f"{side}_ankle_ft"].force[2] > self.contact_force
        ]

    def zmp(self, readings: SensorReadings) -> np.ndarray | None:
        """Measured ZMP [m], shape (3,), from both ankle sensors; None if airborne."""
        return cop_from_ankle_wrenches(
            [readings.wrenches[f"{side}_ankle_ft"] for side in SIDES],
            min_force=self.contact_force,
        )

    def support_polygon(self, readings: SensorReadings) -> np.ndarray | None:
        """Convex hull of the soles in contact, CCW, shape (n, 2) [m]; None if no contact."""
        sides = self.feet_in_contact(readings)
        if not sides:
            return None
        pin.framesForwardKinematics(self.robot.model, self.data, readings.q)
        corners = sole_corners(self.robot, self.data)
        pts = np.vstack([corners[s][:, :2] for s in sides])
        hull = ConvexHull(pts)
        return np.asarray(pts[hull.vertices])  # scipy: CCW in 2-D

    def zmp_margin(self, readings: SensorReadings) -> tuple[float, np.ndarray | None]:
        """Signed distance [m] of the measured ZMP to the support polygon edge (positive
        inside) and the ZMP; ``-inf`` and None when no foot is in contact."""
        zmp = self.zmp(readings)
        polygon = self.support_polygon(readings)
        if zmp is None or polygon is None:
            return float("-inf"), zmp
        return polygon_margin(zmp, polygon), zmp
