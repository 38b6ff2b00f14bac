"""Identification as the carry runs it (issue 18, item 3): restart for the hold, the CoG's
standard deviations in the grasp frame, the grippers' model from the robot, the hold's tilt."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.estimation import hand_model
from wbc.control.phases import Stand, axis_rotation
from wbc.models import GRAVITY, HandModel, LiftOffDetector, ObjectIdentifier, WristSample
from wbc.robot import load_robot
from wbc.robot.mujoco_model import build_mujoco
from wbc.scenario.model import Action, PhaseConfig, PhaseTargets

G = np.array([0.0, 0.0, -GRAVITY])
HAND = HandModel(1.2, (0.0, 0.0, -0.05))


def _sample(m_o: float, c: np.ndarray, pitch: float, bias: float = 0.0) -> WristSample:
    """Both hands holding a box of ``m_o`` [kg], CoG ``c`` [m] in the grasp frame pitched by
    ``pitch`` [rad] about y; ``bias`` [N] adds a wrong vertical force (a transient)."""
    R = axis_rotation(np.array([0.0, 1.0, 0.0]), pitch)
    o = np.array([0.45, 0.0, 0.9])
    p_H = np.stack([o + R @ [0.0, 0.2, 0.0], o - R @ [0.0, 0.2, 0.0]])
    F = m_o * G + np.array([0.0, 0.0, bias])
    N = np.cross(R @ c, m_o * G)
    f_H = np.stack([F / 2, F / 2]) + HAND.mass * G
    tau = (N - np.cross(p_H - o, np.stack([F / 2, F / 2])).sum(axis=0)) / 2
    hand_tau = np.cross(R @ np.asarray(HAND.com), HAND.mass * G)
    tau_H = np.tile(tau + hand_tau, (2, 1))
    return WristSample(p_H, f_H, tau_H, R, o, R_world_hands=np.stack([R, R]))


def _identifier() -> ObjectIdentifier:
    return ObjectIdentifier(lift_detector=LiftOffDetector(20, 3.0, 5.0), hand_models=[HAND] * 2)


@pytest.mark.parametrize(("m_o", "c"), [(5.0, (0.04, -0.03, 0.04)), (20.0, (-0.04, 0.04, -0.04))])
def test_restart_forgets_a_biased_transient_and_a_tilt_finds_the_height(
    m_o: float, c: tuple[float, float, float]
) -> None:
    c_true = np.array(c)
    ident = _identifier()
    for _ in range(200):  # the lift's transient: the box's weight seen 8 % high
        ident.push(_sample(m_o, c_true, 0.0, bias=-0.08 * m_o * GRAVITY))
    assert ident.estimate.mass == pytest.approx(1.08 * m_o, rel=1e-6)
    assert not ident.estimate.vertical_observable
    assert np.isinf(ident.estimate.com_grasp_std[2])
    ident.restart(forgetting=1.0)
    assert ident.detector.lifted and ident.estimate.n_samples == 0
    for k in range(400):  # the hold: pitched 0.2 rad and back
        ident.push(_sample(m_o, c_true, 0.2 * np.sin(np.pi * k / 400) ** 2))
    est = ident.estimate
    assert est.vertical_observable
    assert est.mass == pytest.approx(m_o, rel=1e-9)
    np.testing.assert_allclose(est.com_grasp, c_true, atol=1e-9)
    assert np.all(np.isfinite(est.com_grasp_std))


def test_std_in_the_grasp_frame_covers_the_noise() -> None:
    rng = np.random.default_rng(3)
    c_true = np.array([0.03, 0.01, -0.03])
    ident = _identifier()
    for k in range(2000):
        s = _sample(10.0, c_true, 0.2 * np.sin(np.pi * k / 2000) ** 2)
        tau = np.asarray(s.tau_hands) + rng.normal(0.0, 0.2, (2, 3))
        f = np.asarray(s.f_hands) + rng.normal(0.0, 2.0, (2, 3))
        ident.push(WristSample(s.p_hands, f, tau, s.R_world_grasp, s.p_grasp,
                               R_world_hands=s.R_world_hands))  # fmt: skip
    est = ident.estimate
    err = np.abs(est.com_grasp - c_true)
    assert np.all(err < 4.0 * est.com_grasp_std), (err, est.com_grasp_std)
    assert est.com_grasp_std[2] > est.com_grasp_std[0]  # the height is the weakest
    assert abs(est.mass - 10.0) < 4.0 * est.mass_std


def test_hand_model_weighs_what_mujoco_puts_below_the_wrist_sensor() -> None:
    robot = load_robot("talos")
    mm = build_mujoco(robot)
    for side in ("left", "right"):
        hand = hand_model(robot, robot.frame(f"{side}_wrist_ft"), robot.q_nominal)
        assert hand.mass == pytest.approx(mm.ft[f"{side}_wrist_ft"].mass_below, abs=1e-6)
        assert 0.02 < float(np.linalg.norm(hand.com)) < 0.2  # the gripper hangs below


def test_hold_tilt_profile() -> None:
    phase = PhaseConfig(name="hold", action=Action.STAND, duration=5.0,
                        targets=PhaseTargets(tilt=0.2))  # fmt: skip
    stand = Stand(phase)
    stand.tilting, stand.span = True, 5.0 - Stand.SETTLE_S - Stand.AFTER_S
    t = np.linspace(0.0, 5.0, 1001)
    a = np.array([stand.tilt_angle(x) for x in t])
    assert a[t <= Stand.SETTLE_S].max() == 0.0 and a[t >= 5.0 - Stand.AFTER_S].max() == 0.0
    assert a.max() == pytest.approx(0.2) and a.min() >= 0.0
    assert np.abs(np.diff(a)).max() < 0.2 * 2.0 * 0.005 / (Stand.TILT_UP * stand.span)
    # no identification samples while the box turns, nor PAUSE_S after
    da = np.r_[0.0, np.abs(np.diff(a))]
    turning = np.array([stand.turning(x) for x in t])
    assert not (da[~turning] > 1e-12).any()
    up_end = Stand.SETTLE_S + Stand.TILT_UP * stand.span
    assert turning[(t > up_end) & (t < up_end + Stand.PAUSE_S - 0.01)].all()
    held = (t > up_end + Stand.PAUSE_S + 0.01) & (
        t < 5.0 - Stand.AFTER_S - Stand.TILT_UP * stand.span
    )
    assert held.any() and not turning[held].any()  # held tilted: identified
    R = axis_rotation(np.array([0.0, 1.0, 0.0]), 0.2)
    np.testing.assert_allclose(R @ [1.0, 0.0, 0.0], [np.cos(0.2), 0.0, -np.sin(0.2)])
