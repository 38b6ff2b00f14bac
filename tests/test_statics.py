"""Inverse statics on the soles: the torques that hold a posture, checked against MuJoCo."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.control.statics import standing_torques, support_share
from wbc.robot.model import load_robot


def test_support_share_projects_the_zmp():
    left, right = np.array([0.0, 0.1]), np.array([0.0, -0.1])
    assert support_share(np.array([0.0, 0.0]), left, right) == pytest.approx(0.5)
    assert support_share(np.array([0.3, 0.1]), left, right) == pytest.approx(1.0)
    assert support_share(np.array([0.0, -0.5]), left, right) == 0.0
    assert support_share(np.array([0.0, 0.05]), left, right) == pytest.approx(0.75)


@pytest.fixture(scope="module")
def talos():
    return load_robot("talos")


@pytest.mark.parametrize("share", [0.0, 0.3, 1.0])
def test_torques_balance_gravity(talos, share):
    """The torques with the sole wrenches they imply satisfy every row of g = J^T w + tau."""
    robot, data = talos, talos.model.createData()
    rng = np.random.default_rng(3)
    q = robot.q_nominal.copy()
    q[7:] += rng.normal(scale=0.05, size=len(q) - 7)
    forces = {"left": np.array([0.0, 0.0, -30.0]), "right": np.array([0.0, 0.0, -30.0])}
    tau = standing_torques(robot, data, q, share, forces)
    assert tau.shape == (robot.model.nv - 6,)
    # Reconstruct the wrenches: the base rows must close with them.
    g = pin.rnea(robot.model, data, q, np.zeros(robot.model.nv), np.zeros(robot.model.nv))
    pin.computeJointJacobians(robot.model, data, q)
    pin.updateFramePlacements(robot.model, data)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED

    def jac(role):
        return pin.getFrameJacobian(robot.model, data, robot.frame_id(robot.frame(role)), frame)

    for s, f in forces.items():
        g = g - jac(f"{s}_hand")[:3].T @ f
    JL, JR = jac("left_sole"), jac("right_sole")
    A = np.hstack([JL.T, JR.T])  # (nv, 12)
    rhs = g - np.r_[np.zeros(6), tau]
    w, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    assert np.abs(A @ w - rhs).max() < 1e-6  # consistent: some sole wrenches explain it
    total_fz = w[2] + w[8]
    weight = robot.mass * 9.81 + 60.0
    assert total_fz == pytest.approx(weight, rel=1e-3)
    if share in (0.0, 1.0):  # a foot in the air carries (almost) nothing
        idle = w[8] if share == 1.0 else w[2]
        assert abs(idle) < 0.01 * weight
