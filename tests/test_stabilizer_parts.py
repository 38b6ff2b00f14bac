"""The stabilizer's parts without simulation: the DCM integral's anti-windup, the hand
wrenches' uncompensated ZMP shift, the ZMP split between the feet, foot damping's bounds."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.dcm import DcmFeedback, LeakyIntegrator
from wbc.control.foot_damping import FootDamping, FootDampingGains
from wbc.control.hand_wrench import HandWrenchOffset, uncompensated_zmp_shift
from wbc.control.zmp_split import Sole, center_targets, split_zmp
from wbc.models._common import GRAVITY as G
from wbc.models.zmp import zmp_from_hand_wrenches
from wbc.robot.model import load_robot
from wbc.sim.sensors import SensorReadings, Wrench

DT = 0.005


# -- DCM integral --------------------------------------------------------------------
def test_leaky_integrator_is_bounded_and_leaks():
    integ = LeakyIntegrator(leak_s=2.0, bound=0.01)
    for _ in range(10_000):  # 50 s of a 1 m error: stays at the bound (anti-windup)
        value = integ.add(np.array([1.0, -1.0]), DT)
    np.testing.assert_allclose(value, [0.01, -0.01])
    for _ in range(400):  # the error gone: one tick back from the bound, then the leak
        value = integ.add(np.zeros(2), DT)
    np.testing.assert_allclose(value, 0.01 * (1 - DT / 2.0) ** 400 * np.array([1, -1]))
    integ.reset()
    assert not integ.value.any()
    with pytest.raises(ValueError):
        LeakyIntegrator(0.0)


def test_leaky_integrator_without_bound_is_a_first_order_filter():
    integ = LeakyIntegrator(leak_s=1.0)
    for _ in range(4000):  # 20 s: I -> T e
        value = integ.add(np.array([0.02, 0.0]), DT)
    np.testing.assert_allclose(value, [0.02, 0.0], rtol=1e-6)


def _constant_error(fb: DcmFeedback, ticks: int, error: float = 0.01, **kw) -> np.ndarray:
    """``ticks`` updates with the measured CoM ``error`` [m] ahead of a still plan."""
    out = np.zeros(2)
    for _ in range(ticks):
        out = fb.update(np.zeros(2), np.array([error, 0.0]), **kw)
    return out


def test_dcm_integral_removes_a_constant_error_and_its_offset_is_bounded():
    p_only = DcmFeedback(1.0, 0.9, DT, max_offset=0.04)
    pi = DcmFeedback(1.0, 0.9, DT, max_offset=0.04, integral_gain=2.0, integral_max=0.015)
    off_p = _constant_error(p_only, 400)
    off_pi = _constant_error(pi, 400)
    assert off_p[0] == pytest.approx(-0.01)  # proportional: -k e
    assert off_pi[0] < off_p[0] - 0.01  # the integral adds up against the error
    # anti-windup: 100 s of error leave the integral's part at its bound
    off_pi = _constant_error(pi, 20_000)
    assert -pi.integral_gain * pi.integral.value[0] == pytest.approx(-0.015)
    assert off_pi[0] == pytest.approx(-0.025)


def test_dcm_integral_is_reset_when_the_plan_is_forgotten_or_no_walk_runs():
    fb = DcmFeedback(1.0, 0.9, DT, integral_gain=2.0)
    _constant_error(fb, 200)
    assert fb.integral.value[0] > 0.0
    fb.forget_plan()
    assert not fb.integral.value.any()
    _constant_error(fb, 200)
    off = _constant_error(fb, 1, integrate=False)
    assert not fb.integral.value.any()
    assert off[0] == pytest.approx(-0.01)  # the proportional part stays


# -- hand wrenches -------------------------------------------------------------------
M = 90.0
HANDS = np.array([[0.35, 0.2, 0.9], [0.35, -0.2, 0.9]])


def _held(mass: float, com: np.ndarray, squeeze: float = 100.0) -> tuple[np.ndarray, ...]:
    """Wrenches on the robot at the wrists of a box of ``mass`` [kg] whose CoG ``com`` [m]
    lies between them (half the weight each, the moment in the torques), squeezed."""
    f = np.array([[0.0, squeeze, -0.5 * mass * G], [0.0, -squeeze, -0.5 * mass * G]])
    tau = np.array([np.cross(com - p, fi * [0, 0, 1]) for p, fi in zip(HANDS, f, strict=True)])
    return HANDS, f, tau


def test_hand_load_the_model_carries_shifts_nothing():
    com = np.array([0.4, 0.0, 0.9])
    p, f, tau = _held(10.0, com)
    shift = uncompensated_zmp_shift(M, np.array([0.02, 0.01]), p, f, tau, 10.0, com)
    np.testing.assert_allclose(shift, 0.0, atol=1e-12)


@pytest.mark.parametrize("true_mass, model_mass", [(10.0, 0.0), (12.0, 10.0), (8.0, 10.0)])
def test_the_com_offset_puts_the_zmp_back_on_the_models(true_mass, model_mass):
    """The robot CoM at the model's compensated position plus the offset, under the measured
    wrenches, has its (static) ZMP where the model's object put it: counted once."""
    box = np.array([0.4, 0.03, 0.95])
    zmp_ref = np.array([0.01, 0.0, 0.0])
    # the compensation: the robot CoM whose augmented CoM with the model's box is at zmp_ref
    com = np.r_[((M + model_mass) * zmp_ref[:2] - model_mass * box[:2]) / M, 0.87]
    p, f, tau = _held(true_mass, box)
    shift = uncompensated_zmp_shift(M, zmp_ref, p, f, tau, model_mass, box)
    uncorrected = zmp_from_hand_wrenches(M, com, np.zeros(3), p, f, tau)
    corrected = zmp_from_hand_wrenches(M, com - np.r_[shift, 0.0], np.zeros(3), p, f, tau)
    np.testing.assert_allclose(corrected[:2], zmp_ref[:2], atol=1e-12)
    assert np.linalg.norm(uncorrected[:2] - zmp_ref[:2]) > 1e-3


def test_the_planned_box_acceleration_is_part_of_the_model():
    box = np.array([0.4, 0.0, 0.95])
    acc = np.array([0.3, -0.2])
    p, f, tau = _held(10.0, box)
    f_inertial = f - 0.5 * 10.0 * np.r_[acc, 0.0]  # the box pulls back on the hands
    tau_inertial = np.array(
        [np.cross(box - pi, fi - f0) + t for pi, fi, f0, t in zip(p, f_inertial, f, tau,
                                                                  strict=True)]
    )  # fmt: skip
    shift = uncompensated_zmp_shift(M, np.zeros(2), p, f_inertial, tau_inertial, 10.0, box, acc)
    np.testing.assert_allclose(shift, 0.0, atol=1e-12)
    still = uncompensated_zmp_shift(M, np.zeros(2), p, f_inertial, tau_inertial, 10.0, box)
    assert np.linalg.norm(still) > 1e-3


def test_hand_wrench_offset_is_low_passed_and_bounded():
    hw = HandWrenchOffset(DT, cutoff_hz=1.0, max_offset=0.02)
    first = hw.update(np.array([0.01, 0.0]))
    assert -0.01 < first[0] < 0.0  # low-passed, against the shift
    for _ in range(2000):
        off = hw.update(np.array([0.5, 0.5]))
    assert np.linalg.norm(off) == pytest.approx(0.02)
    for _ in range(2000):
        off = hw.fade()
    assert np.linalg.norm(off) < 1e-6


# -- the ZMP split -------------------------------------------------------------------
def _soles(yaw_left: float = 0.0, ahead: float = 0.0) -> dict[str, Sole]:
    def sole(x: float, y: float, yaw: float) -> Sole:
        c, s = np.cos(yaw), np.sin(yaw)
        return Sole(np.array([x, y]), np.array([[c, -s], [s, c]]), np.array([0.1, 0.06]))

    return {"left": sole(ahead, 0.1, yaw_left), "right": sole(0.0, -0.1, 0.0)}


@pytest.mark.parametrize("seed", range(5))
def test_split_conserves_the_total_wrench(seed):
    """Vertical forces f s and f (1 - s) at the CoPs: their sum is the total, their moment
    about the desired ZMP zero (the total's), for ZMPs the soles can realise."""
    rng = np.random.default_rng(seed)
    soles = _soles(yaw_left=rng.uniform(-0.3, 0.3), ahead=rng.uniform(-0.1, 0.1))
    for _ in range(50):
        s_true = rng.uniform(0.0, 1.0)
        r = rng.uniform(-0.04, 0.04, 2)  # a residual both soles can take
        c_l, c_r = soles["left"].center, soles["right"].center
        zmp = s_true * c_l + (1 - s_true) * c_r + r
        t = split_zmp(zmp, soles, ("left", "right"))
        assert t["left"].share + t["right"].share == pytest.approx(1.0)
        moment = t["left"].share * (t["left"].cop - zmp) + t["right"].share * (t["right"].cop - zmp)
        np.testing.assert_allclose(moment, 0.0, atol=1e-12)
        for side in ("left", "right"):  # each CoP inside its sole
            local = soles[side].rotation.T @ (t[side].cop - soles[side].center)
            assert np.all(np.abs(local) <= soles[side].half + 1e-12)


def test_split_single_support_and_margins():
    soles = _soles()
    t = split_zmp(np.array([0.3, 0.1]), soles, ("left",), margin=0.02)
    assert t["left"].share == 1.0 and t["right"].share == 0.0
    np.testing.assert_allclose(t["left"].cop, [0.08, 0.1])  # clipped into the sole, 2 cm in
    # double support: a ZMP midway and 3 cm ahead puts both CoPs 3 cm ahead, half each
    t = split_zmp(np.array([0.03, 0.0]), soles, ("left", "right"))
    assert t["left"].share == pytest.approx(0.5)
    np.testing.assert_allclose(t["left"].cop, [0.03, 0.1])
    np.testing.assert_allclose(t["right"].cop, [0.03, -0.1])
    c = center_targets(np.array([0.03, 0.0]), soles, ("left", "right"))
    np.testing.assert_allclose(c["left"].cop, soles["left"].center)


# -- foot damping --------------------------------------------------------------------
@pytest.fixture(scope="module")
def talos():
    return load_robot("talos")


def _readings(robot, cop_x: float, fz: float = 450.0) -> SensorReadings:
    """Ankle wrenches of a CoP ``cop_x`` [m] ahead of each sensor point."""
    wr = {}
    for side, y in (("left", 0.085), ("right", -0.085)):
        p = np.array([0.0, y, 0.1])
        # a vertical force fz at (cop_x, y, 0) about p: tau = (r - p) x f
        tau = np.cross(np.array([cop_x, y, 0.0]) - p, [0.0, 0.0, fz])
        wr[f"{side}_ankle_ft"] = Wrench(np.array([0.0, 0.0, fz]), tau, p)
        wr[f"{side}_wrist_ft"] = Wrench(np.zeros(3), np.zeros(3), np.zeros(3))
    return SensorReadings(time=0.0, q=robot.q_nominal.copy(), v=np.zeros(robot.model.nv),
                          wrenches=wr)  # fmt: skip


def _feet() -> dict[str, np.ndarray]:
    feet = {s: np.eye(4) for s in ("left", "right")}
    feet["left"][:3, 3] = [0.0, 0.085, 0.0]
    feet["right"][:3, 3] = [0.0, -0.085, 0.0]
    return feet


def test_foot_damping_is_bounded_in_rate_and_angle(talos):
    gains = FootDampingGains(admittance=1.0, max_angle=0.03, max_rate=0.5, leak=100.0)
    fd = FootDamping(talos, DT, gains)
    readings = _readings(talos, cop_x=-0.08)  # far behind the desired CoP
    previous = np.zeros(2)
    for _ in range(400):
        fd.update(readings, _feet(), np.zeros(2))
        step = np.abs(fd.delta["left"] - previous)
        assert np.all(step <= 0.5 * DT + 1e-12)
        previous = fd.delta["left"].copy()
    assert fd.delta["left"][0] == pytest.approx(0.03)  # presses the toe, at the bound
    np.testing.assert_allclose(fd.cop_measured["left"], [-0.08, 0.085], atol=1e-12)


def test_foot_damping_rate_is_the_admittance_times_the_torque_error(talos):
    gains = FootDampingGains(admittance=0.01, leak=1e9, margin=0.0)
    fd = FootDamping(talos, DT, gains)
    fd.update(_readings(talos, cop_x=-0.01), _feet(), np.zeros(2))
    desired = fd.cop_desired["left"][0]  # the sole centre (ZMP between the feet)
    expected = 0.01 * 450.0 * (desired - (-0.01)) * DT
    assert fd.delta["left"][0] == pytest.approx(expected, rel=1e-9)


def test_foot_damping_leaves_an_unloaded_foot_alone(talos):
    fd = FootDamping(talos, DT, FootDampingGains(admittance=0.05))
    fd.update(_readings(talos, cop_x=-0.05), _feet(), np.zeros(2), down=("right",))
    assert not fd.delta["left"].any() and fd.delta["right"].any()
    assert fd.share["right"] == 1.0


def test_foot_damping_hands_over_to_the_dcm_feedback_while_walking(talos):
    fd = FootDamping(talos, DT, FootDampingGains(admittance=0.05, fade_s=0.1))
    readings = _readings(talos, cop_x=-0.05)
    for _ in range(300):  # 1.5 s of walking: faded out, the offsets leak away
        fd.update(readings, _feet(), np.zeros(2), walking=True)
    assert fd.weight == 0.0
    assert np.abs(fd.delta["left"]).max() < 1e-6
    fd.update(readings, _feet(), np.zeros(2), walking=False)  # back in, at the fade's rate
    assert fd.weight == pytest.approx(DT / 0.1)
