"""Small pieces of the carry controller: moving the references rigidly, the DCM feedback's
sign and bound."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.control.dcm import DcmFeedback
from wbc.control.references import References, move_base, rot_z


def test_move_base_is_the_same_rigid_motion_as_the_references():
    rng = np.random.default_rng(4)
    base = np.r_[rng.normal(size=3), pin.Quaternion(pin.exp3(rng.normal(size=3))).coeffs()]
    d, yaw, pivot = np.array([0.1, -0.05]), 0.2, np.array([0.3, 0.1])
    S = pin.SE3(rot_z(yaw), np.r_[pivot + d, 0.0] - rot_z(yaw) @ np.r_[pivot, 0.0])
    expected = pin.SE3ToXYZQUAT(S * pin.XYZQUATToSE3(base))
    assert np.allclose(move_base(base, d, yaw, pivot), expected, atol=1e-12)
    feet = {s: np.eye(4) for s in ("left", "right")}
    feet["left"][:3, 3] = [0.0, 0.1, 0.0]
    feet["right"][:3, 3] = [0.0, -0.1, 0.0]
    refs = References(feet=feet, balance_xy=np.zeros(2), com_z=0.8, zmp_ref=np.zeros(2),
                      box_center=np.array([0.4, 0.0, 0.7]))  # fmt: skip
    normal0 = refs.normal("left")
    left = (S * pin.SE3(feet["left"].copy())).homogeneous  # move() works in place
    refs.move(d, yaw, pivot)
    box = S.act(np.array([0.4, 0.0, 0.7]))
    assert np.allclose(refs.box_center, box, atol=1e-12)
    assert np.allclose(refs.feet["left"], left, atol=1e-12)
    assert np.allclose(refs.normal("left"), rot_z(yaw) @ normal0)


def test_dcm_feedback_moves_the_com_against_the_error_and_is_bounded():
    fb = DcmFeedback(gain=1.0, height=0.8, dt=0.005, max_offset=0.03)
    plan = np.zeros(2)
    for k in range(200):  # the real CoM runs ahead of a still plan, faster and faster
        offset = fb.update(plan, np.array([0.0005 * k * k / 100, 0.0]))
    assert offset[0] < 0.0 and abs(offset[1]) < 1e-12
    assert np.linalg.norm(offset) == pytest.approx(0.03)
    fb.reset()
    assert np.allclose(fb.update(plan, plan), 0.0)
