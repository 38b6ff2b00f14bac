"""Kinematic terms of a whole-body velocity IK, for the built-in QP test sets.

The decision variable is the configuration increment ``dq`` over one control
tick, shape (nv,), free-flyer first (linear [m] then angular [rad], in the base
frame), then joints [rad]. Each term linearises a task or a limit at the
current configuration ``q``, shape (nq,). This is a self-contained generator
of realistic problems for the benchmark, not the controller of ``wbc.ik``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from wbc.models.polygon import convex_hull
from wbc.robot import Robot

#: Joint speed cap [rad/s] on top of the URDF limits (G1's URDF allows 32 rad/s).
MAX_JOINT_SPEED = 4.0
#: Base speed bounds per tick: linear [m/s], angular [rad/s].
MAX_BASE_LINEAR_SPEED = 0.5
MAX_BASE_ANGULAR_SPEED = 1.0
#: Margin [m] kept between the CoM and the support-polygon edges.
SUPPORT_MARGIN = 0.01


@dataclass
class Kinematics:
    """Forward kinematics and Jacobians of one configuration.

    Attributes:
        q: configuration, shape (nq,).
        com: centre of mass in the world [m], shape (3,).
        J_com: CoM Jacobian, shape (3, nv).
    """

    robot: Robot
    q: np.ndarray
    data: pin.Data
    com: np.ndarray
    J_com: np.ndarray

    @classmethod
    def at(cls, robot: Robot, q: np.ndarray) -> Kinematics:
        model = robot.model
        data = model.createData()
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        J_com = pin.jacobianCenterOfMass(model, data, q)
        return cls(robot, q.copy(), data, data.com[0].copy(), np.array(J_com))

    def T_world_frame(self, frame: str) -> pin.SE3:
        """Placement of a frame in the world."""
        return self.data.oMf[self.robot.frame_id(frame)].copy()

    def jacobian(self, frame: str, reference: pin.ReferenceFrame) -> np.ndarray:
        """Frame Jacobian, shape (6, nv), linear rows first."""
        fid = self.robot.frame_id(frame)
        return np.array(pin.getFrameJacobian(self.robot.model, self.data, fid, reference))


def contact_rows(
    kin: Kinematics, frame: str, T_world_target: pin.SE3
) -> tuple[np.ndarray, np.ndarray]:
    """Rigid contact ``J dq = log6(T^-1 T_target)``: the frame stays at its target.

    Returns:
        J (6, nv) in the local frame and the error (6,) [m, rad].
    """
    J = kin.jacobian(frame, pin.LOCAL)
    error = pin.log6(kin.T_world_frame(frame).actInv(T_world_target)).vector
    return J, np.array(error)


def pose_rows(
    kin: Kinematics, frame: str, T_world_target: pin.SE3, gain: float, max_step: float
) -> tuple[np.ndarray, np.ndarray]:
    """Pose tracking rows ``J dq ~ e`` in the world-aligned frame, (6, nv) and (6,).

    The position error [m] is scaled by ``gain`` and clipped to ``max_step`` [m];
    the orientation error [rad] is ``gain * log3(R_target R^T)``.
    """
    T = kin.T_world_frame(frame)
    J = kin.jacobian(frame, pin.LOCAL_WORLD_ALIGNED)
    e_lin = gain * (T_world_target.translation - T.translation)
    norm = np.linalg.norm(e_lin)
    if norm > max_step:
        e_lin *= max_step / norm
    e_ang = gain * pin.log3(T_world_target.rotation @ T.rotation.T)
    return J, np.concatenate([e_lin, e_ang])


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull of 2D points, shape (k, 2) (fewer than 3: the points)."""
    pts = np.unique(np.round(points, 12), axis=0)
    return pts if len(pts) < 3 else convex_hull(pts)


def support_polygon(kin: Kinematics) -> np.ndarray:
    """Vertices of the support polygon of both soles on the ground [m], shape (k, 2), CCW."""
    sole = kin.robot.config.sole
    cx, cy = sole.center
    half_l, half_w = sole.length / 2, sole.width / 2
    corners = [
        np.array([cx + sx * half_l, cy + sy * half_w, 0.0]) for sx in (-1, 1) for sy in (-1, 1)
    ]
    points = [
        kin.T_world_frame(kin.robot.frame(role)).act(c)[:2]
        for role in ("left_sole", "right_sole")
        for c in corners
    ]
    return _convex_hull(np.array(points))


def support_polygon_rows(kin: Kinematics) -> tuple[np.ndarray, np.ndarray]:
    """CoM-in-support-polygon inequalities ``G dq <= h``, shapes (k, nv) and (k,).

    Each edge gives ``n^T (com + J_com dq)_xy <= n^T v - margin``. If the CoM is
    already beyond an edge, the bound is floored at "do not move further out",
    so that ``dq = 0`` stays feasible.
    """
    vertices = support_polygon(kin)
    edges = np.roll(vertices, -1, axis=0) - vertices
    normals = np.stack([edges[:, 1], -edges[:, 0]], axis=1)  # outward for a CCW polygon
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    offsets = np.einsum("ij,ij->i", normals, vertices) - SUPPORT_MARGIN
    G = normals @ kin.J_com[:2]
    h = np.maximum(offsets - normals @ kin.com[:2], 0.0)
    return G, h


def velocity_box(robot: Robot, q: np.ndarray, dt: float) -> tuple[np.ndarray, np.ndarray]:
    """Bounds ``lb <= dq <= ub``, shape (nv,), from position and speed limits over ``dt`` [s]."""
    model = robot.model
    v_max = np.minimum(np.asarray(model.velocityLimit[6:]), MAX_JOINT_SPEED) * dt
    lower = np.asarray(model.lowerPositionLimit[7:]) - q[7:]
    upper = np.asarray(model.upperPositionLimit[7:]) - q[7:]
    base = np.array([MAX_BASE_LINEAR_SPEED] * 3 + [MAX_BASE_ANGULAR_SPEED] * 3) * dt
    lb = np.concatenate([-base, np.minimum(np.maximum(lower, -v_max), 0.0)])
    ub = np.concatenate([base, np.maximum(np.minimum(upper, v_max), 0.0)])
    return lb, ub


def least_squares_cost(
    J: np.ndarray, e: np.ndarray, weights: np.ndarray, damping: float
) -> tuple[np.ndarray, np.ndarray]:
    """``1/2 |W^(1/2) (J dq - e)|^2 + 1/2 damping |dq|^2`` as (P, q), shapes (nv, nv), (nv,)."""
    Jw = J * weights[:, None]
    P = J.T @ Jw + damping * np.eye(J.shape[1])
    return 0.5 * (P + P.T), -(Jw.T @ e)
