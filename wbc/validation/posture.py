"""Small damped least-squares IK on chosen joints, to pose the hands for the test benches.

Not the controller's IK (``wbc.ik``): a few Gauss-Newton steps on frame poses with
the base and all other joints fixed, enough to put the grasp frames where a bench
wants them (around a box in front of the robot, lifted, or tilted).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pinocchio as pin

from wbc.errors import WbcError
from wbc.robot.model import Robot


class IKError(WbcError):
    """The bench posture could not be reached."""


def frame_poses(robot: Robot, q: np.ndarray, frames: Sequence[str]) -> dict[str, pin.SE3]:
    """World poses of ``frames`` at configuration ``q``, shape (nq,)."""
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, q)
    return {f: data.oMf[robot.frame_id(f)].copy() for f in frames}


def reach(
    robot: Robot,
    q0: np.ndarray,
    targets: Mapping[str, pin.SE3],
    joints: Sequence[str],
    orientation_weight: float = 1.0,
    iterations: int = 200,
    tolerance: float = 1e-5,
    damping: float = 1e-3,
) -> np.ndarray:
    """Move ``joints`` so that each frame of ``targets`` reaches its world pose.

    Args:
        robot: the robot.
        q0: start configuration, shape (nq,); base and other joints are kept.
        targets: target world pose per frame name.
        joints: joint names the IK may move (within their limits).
        orientation_weight: weight of the orientation error [m/rad] (0: positions only).
        iterations: Gauss-Newton steps.
        tolerance: stop when the weighted error is below this [m].
        damping: Levenberg-Marquardt damping.

    Returns:
        the configuration, shape (nq,).

    Raises:
        IKError: the targets are not reached within 1 mm / 0.01 rad.
    """
    model, data = robot.model, robot.model.createData()
    idx_v = [6 + robot.joint_index(j) for j in joints]  # revolute joints: one q, one v each
    idx_q = [7 + robot.joint_index(j) for j in joints]
    lower, upper = model.lowerPositionLimit[idx_q], model.upperPositionLimit[idx_q]
    q = np.asarray(q0, dtype=float).copy()
    w = np.r_[np.ones(3), orientation_weight * np.ones(3)]
    err = np.inf
    for _ in range(iterations):
        pin.framesForwardKinematics(model, data, q)
        pin.computeJointJacobians(model, data, q)
        rows, errs = [], []
        for name, T in targets.items():
            fid = robot.frame_id(name)
            cur = data.oMf[fid]
            e = np.r_[T.translation - cur.translation, pin.log3(T.rotation @ cur.rotation.T)]
            J = pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED)[:, idx_v]
            rows.append(w[:, None] * J)
            errs.append(w * e)
        J, e = np.vstack(rows), np.concatenate(errs)
        err = float(np.abs(e).max())
        if err < tolerance:
            break
        dq = J.T @ np.linalg.solve(J @ J.T + damping * np.eye(len(e)), e)
        q[idx_q] = np.clip(q[idx_q] + dq, lower, upper)
    if err > 1e-3:
        raise IKError(f"bench posture not reached: error {err:.3g} (targets {list(targets)})")
    return q
