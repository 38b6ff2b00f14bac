"""The IK's grasp-point targets are rate-limited (controller.ik_hand_speed): a reset of the
references is spread over several ticks, faster while the IK drives the arms itself."""

from types import SimpleNamespace

import numpy as np
import pytest

from wbc.control.controller import CarryController
from wbc.control.modes import ArmsHeld, Modes

DT = 0.005


class _Refs:
    def __init__(self, targets):
        self.targets = targets

    def hand_target(self, side):
        return np.array(self.targets[side], dtype=float)


def _controller(speed, followed, start):
    ik = SimpleNamespace(frame_pose=lambda role: _pose(start[role.split("_")[0]]))
    return SimpleNamespace(
        refs=_Refs({"left": [0.0, 0.2, 0.5], "right": [0.0, -0.2, 0.5]}),
        config=SimpleNamespace(controller=SimpleNamespace(ik_hand_speed=speed)),
        modes=Modes(arms=ArmsHeld({"arm_left_1_joint": 0.0}) if followed else None),
        impedance=SimpleNamespace(n_torque_joints=0),
        ik=ik,
        ik_hand=None,
        dt=DT,
    )


def _pose(p):
    T = np.eye(4)
    T[:3, 3] = p
    return T


def _run(c, ticks):
    out = []
    for _ in range(ticks):
        out.append({s: CarryController._ik_hand_target(c, s) for s in ("left", "right")})
    return out


@pytest.mark.parametrize(("followed", "speed"), [(True, 0.1), (False, 0.5)])
def test_a_jump_of_the_targets_is_followed_at_the_speed_limit(followed, speed):
    start = {"left": np.array([0.0, 0.2, 0.45]), "right": np.array([0.0, -0.2, 0.45])}
    c = _controller(0.1, followed, start)  # the IK's hands 5 cm below the references
    out = _run(c, 40)
    z = np.array([o["left"][2] for o in out])
    steps = np.diff(np.r_[0.45, z])
    assert np.all(steps <= speed * DT + 1e-12)  # never faster than the limit
    n = int(np.ceil(0.05 / (speed * DT)))
    if n < 40:
        assert z[n] == pytest.approx(0.5)  # and there when the limit allows
        assert z[n - 2] < 0.5
    else:
        assert z[-1] < 0.5
    np.testing.assert_allclose(out[-1]["right"][:2], [0.0, -0.2])


def test_no_limit_passes_the_references_through():
    start = {"left": np.zeros(3), "right": np.zeros(3)}
    c = _controller(0.0, True, start)
    out = _run(c, 1)
    np.testing.assert_allclose(out[0]["left"], [0.0, 0.2, 0.5])
    assert c.ik_hand is None
