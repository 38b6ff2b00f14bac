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

from wbc.errors import ConfigError
from wbc.models._common import GRAVITY
from wbc.models.polygon import convex_hull
from wbc.models.zmp import cop_from_foot_wrenches
from wbc.robot.model import Robot
from wbc.sim.sensors import SensorReadings

SIDES = ("left", "right")


def _sole_local(robot: Robot) -> np.ndarray:
    """Sole rectangle corners in the sole frame [m], shape (4, 3)."""
    sole = robot.config.sole
    cx, cy = sole.center
    hl, hw = 0.5 * sole.length, 0.5 * sole.width
    return np.array(
        [[cx + hl, cy + hw, 0], [cx - hl, cy + hw, 0], [cx - hl, cy - hw, 0], [cx + hl, cy - hw, 0]]
    )


def sole_corners(robot: Robot, data: pin.Data) -> dict[str, np.ndarray]:
    """Sole rectangle corners in the world [m], shape (4, 3), by side; needs frame placements."""
    local = _sole_local(robot)
    out = {}
    for side in SIDES:
        T = data.oMf[robot.frame_id(robot.frame(f"{side}_sole"))]
        out[side] = local @ T.rotation.T + T.translation
    return out


class SupportMonitor:
    """Measured ZMP, support polygon and ZMP margin from :class:`SensorReadings`.

    Args:
        robot: the Pinocchio robot (for the sole frames and rectangle).
        contact_force: vertical ankle force [N] above which a foot counts as in contact;
            default 5 % of the robot weight.
        foot_gravity: add the weight of each foot below its sensor (the body of the ankle
            joint, from the URDF) to the ZMP, as a static correction; otherwise it is
            neglected (an error of about ``m_foot / M`` times the foot-CoG-to-ZMP distance).
    """

    def __init__(
        self, robot: Robot, contact_force: float | None = None, *, foot_gravity: bool = True
    ) -> None:
        self.robot = robot
        self.data = robot.model.createData()
        self.contact_force = (
            contact_force if contact_force is not None else 0.05 * robot.mass * 9.81
        )
        self.foot_gravity = foot_gravity
        self._kinematics_q: np.ndarray | None = None
        #: (data, q): a caller's frame placements at q (:meth:`share_kinematics`)
        self._shared: tuple[pin.Data, np.ndarray] | None = None
        self._polygon_key: tuple[object, ...] | None = None
        self._polygon: np.ndarray | None = None
        self._edges: tuple[np.ndarray, np.ndarray] = (np.zeros((0, 2)), np.zeros(0))
        # The foot below an ankle sensor is the body of the ankle joint: no joint below it.
        self._foot_joints = []
        for side in SIDES:
            role = f"{side}_ankle_ft"
            joint = robot.model.frames[robot.frame_id(robot.frame(role))].parentJoint
            if len(robot.model.subtrees[joint]) != 1:
                raise ConfigError(
                    "the ankle F/T frame must be on the last body of the leg",
                    file=robot.config.source,
                    key=f"frames.{role}",
                )
            self._foot_joints.append(joint)
        # constant per tick: each foot's CoG lever in its joint frame and weight [N]
        # (model.inertias[j] builds a new Inertia at every access), the soles' corners
        self._foot_weights = [
            (j, robot.model.inertias[j].lever.copy(), robot.model.inertias[j].mass * GRAVITY)
            for j in self._foot_joints
        ]
        self._sole_local = _sole_local(robot)
        self._sole_ids = {s: robot.frame_id(robot.frame(f"{s}_sole")) for s in SIDES}

    def share_kinematics(self, data: pin.Data, q: np.ndarray) -> None:
        """Read the joint and frame placements at ``q``, shape (nq,), from ``data`` (the
        caller's ``framesForwardKinematics``, kept at ``q`` until the next call) rather
        than computing them again."""
        self._shared = (data, q)

    def placements(self, q: np.ndarray) -> pin.Data:
        """The joint and frame placements (``oMi``, ``oMf``) at ``q``, shape (nq,): the
        shared ones (:meth:`share_kinematics`), else :attr:`data`'s (computed once per
        configuration)."""
        if self._shared is not None and (
            q is self._shared[1] or np.array_equal(q, self._shared[1])
        ):
            return self._shared[0]
        if self._kinematics_q is None or not np.array_equal(q, self._kinematics_q):
            pin.framesForwardKinematics(self.robot.model, self.data, q)
            self._kinematics_q = np.array(q, copy=True)
        return self.data

    def feet_in_contact(self, readings: SensorReadings) -> list[str]:
        """Sides whose ankle sensor carries more than :attr:`contact_force` upwards."""
        return [
            side
            for side in SIDES
            if readings.wrenches[f"{side}_ankle_ft"].force[2] > self.contact_force
        ]

    def zmp(self, readings: SensorReadings) -> np.ndarray | None:
        """Measured ZMP [m], shape (3,), from both ankle sensors; None if airborne.

        The feet's own mass below the sensors is neglected (see
        :func:`wbc.models.zmp.cop_from_foot_wrenches`).
        """
        wrenches = [readings.wrenches[f"{side}_ankle_ft"] for side in SIDES]
        if sum(w.force[2] for w in wrenches) < self.contact_force:
            return None
        points = [w.point for w in wrenches]
        forces = [w.force for w in wrenches]
        torques = [w.torque for w in wrenches]
        if self.foot_gravity:
            # Ground on foot = reading - gravity on foot: the foot weight acts at its CoG.
            oMi = self.placements(readings.q).oMi
            for j, lever, weight in self._foot_weights:
                points.append(oMi[j].act(lever))
                forces.append(np.array([0.0, 0.0, weight]))
                torques.append(np.zeros(3))
        return cop_from_foot_wrenches(points, forces, torques, min_force=self.contact_force)

    def support_polygon(self, readings: SensorReadings) -> np.ndarray | None:
        """Convex hull of the soles in contact, CCW, shape (n, 2) [m]; None if no contact."""
        sides = self.feet_in_contact(readings)
        if not sides:
            return None
        oMf, local = self.placements(readings.q).oMf, self._sole_local
        ids = self._sole_ids
        points = np.vstack(
            [(local.dot(oMf[ids[s]].rotation.T) + oMf[ids[s]].translation)[:, :2] for s in sides]
        )
        # The hull is the costly part; feet rarely move: reuse it within 0.1 mm. The key is
        # the rounded corners' bytes (+ 0.0: -0.0 and 0.0, equal, get the same bytes; a NaN,
        # equal to nothing, gets no key)
        rounded = np.round(points, 4) + 0.0
        key = (tuple(sides), rounded.tobytes()) if np.isfinite(rounded).all() else None
        if key is None or key != self._polygon_key:
            polygon = convex_hull(points)
            edge = np.roll(polygon, -1, axis=0) - polygon
            normal = np.stack([edge[:, 1], -edge[:, 0]], axis=1)  # outward (CCW polygon)
            normal /= np.linalg.norm(normal, axis=1, keepdims=True)
            self._polygon_key, self._polygon = key, polygon
            self._edges = (normal, np.einsum("ij,ij->i", normal, polygon))
        return self._polygon

    def zmp_margin(self, readings: SensorReadings) -> tuple[float, np.ndarray | None]:
        """Signed distance [m] of the measured ZMP to the support polygon edge (positive
        inside) and the ZMP; ``-inf`` and None when no foot is in contact.

        Outside, the value is minus the largest distance to an edge line (as
        :func:`wbc.models.polygon.signed_margin`).
        """
        zmp = self.zmp(readings)
        polygon = self.support_polygon(readings)
        if zmp is None or polygon is None:
            return float("-inf"), zmp
        normal, offset = self._edges
        return float((offset - normal.dot(zmp[:2])).min()), zmp
