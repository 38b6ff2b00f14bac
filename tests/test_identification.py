"""Object identification (eqs. 14, 15, 21-24) on synthetic lifts with noise, tare and a tilt."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.models import (
    GRAVITY,
    HandModel,
    LiftOffDetector,
    ObjectIdentifier,
    WristSample,
    com_from_wrist_moments,
)

G = np.array([0.0, 0.0, -GRAVITY])
ROBOT_MASS = 90.0
HAND_MASS = 1.2  # gripper below each wrist sensor
HAND_COM = np.array([0.0, 0.0, -0.05])  # in the sensor frame
SENSOR_BIAS = np.array([[1.5, -2.0, 3.0, 0.1, -0.2, 0.05], [-1.0, 0.5, -2.5, -0.1, 0.1, 0.0]])


def _lift(
    m_o: float,
    com_grasp: np.ndarray,
    rng: np.random.Generator,
    f_noise: float = 0.0,
    tau_noise: float = 0.0,
    tilt_deg: float = 0.0,
    dt: float = 0.002,
) -> tuple[list[WristSample], list[WristSample]]:
    """Pre-contact samples (hands only) and the samples of a lift: ramp, hold, tilt, hold."""
    grasp0 = np.array([0.45, 0.0, 1.0])
    half_width = np.array([0.0, 0.2, 0.0])
    com_robot = np.array([0.0, 0.0, 0.85])
    phases = [(0.5, "free"), (1.0, "ramp"), (1.0, "hold"), (1.0, "tilt"), (1.0, "hold_tilt")]
    pre, lift = [], []
    for duration, phase in phases:
        for k in range(int(duration / dt)):
            s = k * dt / duration
            share = {"free": 0.0, "ramp": s}.get(phase, 1.0)  # weight on the hands (rest on table)
            angle = np.deg2rad(tilt_deg) * {"tilt": s, "hold_tilt": 1.0}.get(phase, 0.0)
            c, s_ = np.cos(angle), np.sin(angle)
            R = np.array([[c, 0.0, s_], [0.0, 1.0, 0.0], [-s_, 0.0, c]])  # about y
            o = grasp0 + np.array([0.0, 0.0, 0.2 * share])
            p_H = np.stack([o + R @ half_width, o - R @ half_width])
            F = share * m_o * G  # object's force on the robot (quasi-static)
            N = np.cross(R @ com_grasp, F)  # its moment about o
            squeeze = R @ np.array([0.0, 6.0, 0.0])
            f_H = np.stack([F / 2 - squeeze, F / 2 + squeeze])
            tau_H = np.tile((N - np.cross(p_H - o, f_H).sum(axis=0)) / 2, (2, 1))
            f_H = f_H + HAND_MASS * G  # the sensors also weigh the hands
            tau_H = tau_H + np.cross(R @ HAND_COM, HAND_MASS * G)
            f_H, tau_H = f_H + SENSOR_BIAS[:, :3], tau_H + SENSOR_BIAS[:, 3:]
            f_H = f_H + rng.normal(0, f_noise, (2, 3))
            tau_H = tau_H + rng.normal(0, tau_noise, (2, 3))
            p_o = o + R @ com_grasp
            zmp = (ROBOT_MASS * com_robot[:2] + share * m_o * p_o[:2]) / (ROBOT_MASS + share * m_o)
            zmp = zmp + rng.normal(0, 0.002 if f_noise else 0.0, 2)
            sample = WristSample(
                p_H, f_H, tau_H, R, o, zmp=zmp, com=com_robot, R_world_hands=np.stack([R, R])
            )
            (pre if phase == "free" else lift).append(sample)
    return pre, lift


def _identify(
    pre: list[WristSample], lift: list[WristSample], hand_models: bool = True
) -> ObjectIdentifier:
    """Tare on ``pre``, then stream ``lift``; the hands' weight from the model or by the tare."""
    ident = ObjectIdentifier(
        robot_mass=ROBOT_MASS,
        lift_detector=LiftOffDetector(100, 3.0, 5.0),
        hand_models=[HandModel(HAND_MASS, HAND_COM)] * 2 if hand_models else None,
    )
    for sample in pre:
        ident.tare(sample)
    for sample in lift:
        ident.push(sample)
    return ident


CASES = [
    (3.0, [0.0, 0.0, 0.0]),
    (8.5, [0.03, -0.04, 0.05]),
    (15.0, [-0.05, 0.06, -0.08]),
    (25.0, [0.08, 0.02, 0.1]),
]


@pytest.mark.parametrize(("m_o", "com"), CASES)
def test_noise_free_lift_with_tilt(m_o: float, com: list[float]) -> None:
    com_grasp = np.array(com)
    ident = _identify(*_lift(m_o, com_grasp, np.random.default_rng(0), tilt_deg=25.0))
    est = ident.estimate
    assert est.lifted and est.vertical_observable
    assert est.mass == pytest.approx(m_o, rel=0.02)
    np.testing.assert_allclose(est.com_grasp[:2], com_grasp[:2], atol=0.01)
    np.testing.assert_allclose(est.com_grasp[2], com_grasp[2], atol=0.02)
    np.testing.assert_allclose(est.com_from_zmp_std, 0.0, atol=0.01)


@pytest.mark.parametrize(("m_o", "com"), CASES)
def test_noisy_lift(m_o: float, com: list[float]) -> None:
    """F/T noise 2 N / 0.2 N m: mass within 3 %, CoG within 1 cm (horizontal), 2 cm (vertical)."""
    com_grasp = np.array(com)
    rng = np.random.default_rng(int(m_o))
    ident = _identify(*_lift(m_o, com_grasp, rng, f_noise=2.0, tau_noise=0.2, tilt_deg=25.0))
    est = ident.estimate
    assert est.mass == pytest.approx(m_o, rel=0.03)
    assert abs(est.mass - m_o) < 4 * est.mass_std + 1e-3 * m_o  # the std is honest
    np.testing.assert_allclose(est.com_grasp[:2], com_grasp[:2], atol=0.01)
    np.testing.assert_allclose(est.com_grasp[2], com_grasp[2], atol=0.02)
    assert np.all(est.com_std < 0.02)


def test_without_tilt_vertical_is_unobservable_but_horizontal_is_found() -> None:
    com_grasp = np.array([0.04, -0.03, 0.07])
    pre, lift = _lift(8.5, com_grasp, np.random.default_rng(1), f_noise=2.0, tau_noise=0.2)
    ident = _identify(pre, lift[: int(2.0 / 0.002)], hand_models=False)  # ramp + hold, tare only
    est = ident.estimate
    assert est.lifted and not est.vertical_observable
    assert est.com_std[2] == np.inf
    assert est.mass == pytest.approx(8.5, rel=0.03)
    p_o = np.array([0.45, 0.0, 1.2]) + com_grasp
    np.testing.assert_allclose(est.com[:2], p_o[:2], atol=0.01)
    # Independently from the ZMP (eqs. 14/15 corrected).
    np.testing.assert_allclose(est.com_from_zmp, p_o[:2], atol=0.01)


def test_tare_alone_is_biased_by_a_tilt() -> None:
    """Why hand models exist: a tare in the world frame misses the hands' moment once tilted."""
    com_grasp = np.array([0.0, 0.0, 0.0])
    with_model = _identify(*_lift(3.0, com_grasp, np.random.default_rng(0), tilt_deg=25.0))
    tare_only = _identify(*_lift(3.0, com_grasp, np.random.default_rng(0), tilt_deg=25.0), False)
    assert abs(with_model.estimate.com_grasp[2]) < 1e-3
    assert abs(tare_only.estimate.com_grasp[2]) > 0.02


def test_eq24_horizontal_cog() -> None:
    rng = np.random.default_rng(3)
    p_o, m_o = rng.normal(size=3), 7.0
    p_H = rng.normal(size=(2, 3))
    f_H = np.array([m_o * G / 2, m_o * G / 2])
    tau_H = np.tile((np.cross(p_o, m_o * G) - np.cross(p_H, f_H).sum(axis=0)) / 2, (2, 1))
    np.testing.assert_allclose(
        com_from_wrist_moments(p_H, f_H, tau_H, m_o)[:2], p_o[:2], atol=1e-12
    )


def test_samples_on_the_table_are_excluded() -> None:
    """Without the lift-off detector the ramp would bias the mass low."""
    pre, lift = _lift(10.0, np.zeros(3), np.random.default_rng(2), f_noise=1.0)
    ident = _identify(pre, lift[: int(1.3 / 0.002)])  # ramp + 0.3 s hold
    assert ident.estimate.lifted
    assert ident.estimate.mass == pytest.approx(10.0, rel=0.02)
    ramp_only = _identify(pre, lift[: int(0.9 / 0.002)])
    assert not ramp_only.estimate.lifted and np.isnan(ramp_only.estimate.mass)


def test_update_returns_the_estimate() -> None:
    pre, lift = _lift(5.0, np.zeros(3), np.random.default_rng(4))
    ident = _identify(pre, lift[:-1])
    est = ident.update(lift[-1])
    assert est.n_samples == ident.estimate.n_samples and est.mass == ident.estimate.mass


def test_lift_off_detector_plateau() -> None:
    det = LiftOffDetector(window=20, rise_threshold=1.0, min_load=5.0)
    loads = [0.0] * 30 + list(np.linspace(0, 50, 50)) + [50.0] * 40
    fired = [det.update(x) for x in loads]
    first = fired.index(True)
    assert 80 <= first <= 100
    assert all(fired[first:])


def test_a_closed_gate_holds_the_lift_off_back() -> None:
    """A plateau of a load commanded up while the box still rests (the hand-over) is no
    lift-off: with ``gate`` False nothing latches; opened, the plateau latches at once."""
    det = LiftOffDetector(window=20, rise_threshold=1.0, min_load=5.0)
    det.gate = False
    assert not any(det.update(x) for x in [0.0] * 10 + [40.0] * 40)
    det.gate = True
    assert det.update(40.0)
