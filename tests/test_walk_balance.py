"""Balance while walking on narrow soles: the legs' feed-forward of the gait's planned CoM
acceleration (``controller.leg_feedforward_dynamics``), the DCM feedback measured against
the support (``stabilizer.dcm_gain``) and faded out after a walk, and the IK's joint speed
bounds (a stack's ``velocity_limits.limits``; the old ``controller.ik_joint_speed`` key is
refused)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from wbc.control.carry_ik import CarryIK, StackChoice
from wbc.control.controller import CarryController
from wbc.control.dcm import DcmFeedback
from wbc.control.modes import ArmsHeld, Modes
from wbc.control.statics import standing_torques
from wbc.ik.constraints import VelocityLimits
from wbc.models._common import GRAVITY
from wbc.robot.config import BalanceConfig
from wbc.robot.model import load_robot
from wbc.scenario.model import StabilizerConfig


@pytest.fixture(scope="module")
def g1():
    return load_robot("g1")


def _sole_wrenches(robot, q, tau, acc):
    """The sole wrenches [N, N m] (world-aligned, at the sole origins) that close the
    floating-base rows with ``tau``, shape (12,)."""
    model, data = robot.model, robot.model.createData()
    g = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv))
    g = g + robot.mass * (pin.jacobianCenterOfMass(model, data, q).T @ acc)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    J = [
        pin.getFrameJacobian(model, data, robot.frame_id(robot.frame(f"{s}_sole")), frame)
        for s in ("left", "right")
    ]
    A = np.hstack([j.T for j in J])
    rhs = g - np.r_[np.zeros(6), tau]
    w, *_ = np.linalg.lstsq(A, rhs, rcond=None)
    assert np.abs(A @ w - rhs).max() < 1e-6
    return w, data


def test_the_dynamic_feed_forward_puts_the_stance_centre_of_pressure_at_the_planned_zmp(g1):
    robot = g1
    q = robot.q_nominal.copy()
    data = robot.model.createData()
    c = pin.centerOfMass(robot.model, data, q).copy()
    pin.framesForwardKinematics(robot.model, data, q)
    sole = data.oMf[robot.frame_id(robot.frame("left_sole"))].translation.copy()
    p = sole[:2] + np.array([0.01, -0.005])  # the planned ZMP on the left sole
    a = GRAVITY / (c[2] - sole[2]) * (c[:2] - p)  # LIPM: c'' = omega^2 (c - p)
    acc = np.r_[a, 0.0]
    tau = standing_torques(robot, robot.model.createData(), q, 1.0, None, a)
    w, _ = _sole_wrenches(robot, q, tau, acc)
    f, m = w[:3], w[3:6]
    cop = sole[:2] + np.array([-m[1], m[0]]) / f[2]
    assert cop == pytest.approx(p, abs=1e-3)
    assert f[:2] == pytest.approx(robot.mass * a, rel=5e-3)  # the sole pushes the CoM along
    assert np.abs(w[6:]).max() < 0.01 * f[2]  # the swing foot carries nothing
    # static (no acceleration): the centre of pressure is under the CoM instead
    tau0 = standing_torques(robot, robot.model.createData(), q, 1.0)
    w0, _ = _sole_wrenches(robot, q, tau0, np.zeros(3))
    cop0 = sole[:2] + np.array([-w0[4], w0[3]]) / w0[2]
    assert cop0 == pytest.approx(c[:2], abs=1e-3)


def test_the_dcm_error_is_measured_against_the_support():
    """Feet and CoM 2 cm ahead of their plan together: no DCM error once the support
    shift is counted; 2 cm of error (bounded offset) if it is not."""
    plan = np.array([0.3, 0.0])
    ahead = plan + np.array([0.02, 0.0])
    shifted, world = (DcmFeedback(1.0, 0.6, 0.005, max_offset=0.04) for _ in range(2))
    for _ in range(50):
        o_shift = shifted.update(plan, ahead, support_shift=np.array([-0.02, 0.0]))
        o_world = world.update(plan, ahead)
    assert np.allclose(o_shift, 0.0, atol=1e-9)
    assert o_world == pytest.approx([-0.02, 0.0], abs=1e-9)


def _dcm_controller(walking: bool, error: float):  # type: ignore[no-untyped-def]
    """A stand-in controller whose robot CoM is ``error`` [m] ahead (x) of the asked one."""
    st = StabilizerConfig(dcm_gain=1.0, dcm_fade_s=1.0, dcm_cutoff_hz=8.0, dcm_max_offset=0.04)
    return SimpleNamespace(
        config=SimpleNamespace(controller=SimpleNamespace(stabilizer=st)),
        robot=SimpleNamespace(config=SimpleNamespace(balance=BalanceConfig())),
        refs=SimpleNamespace(walking=walking),
        dt=0.01,
        dcm=None,
        _dcm_weight=0.0,
        walk_height=lambda: 0.8,
        data=SimpleNamespace(com=[np.array([error, 0.0, 0.8])]),
        _support_shift=lambda: np.zeros(2),
    )


def test_the_dcm_offset_fades_in_as_a_walk_starts_and_out_after_it():
    """The weight moves by dt / dcm_fade_s per tick: no jump of the CoM target at a walk's
    start or end, the full feedback (-gain * error) after dcm_fade_s of walking."""
    c = _dcm_controller(walking=True, error=0.01)
    offsets = [CarryController._dcm_offset(c, np.zeros(2))[0] for _ in range(150)]
    assert offsets[0] == pytest.approx(-0.01 * 0.01)  # one tick of weight
    assert np.all(np.abs(np.diff(offsets)) <= 0.01 * 0.01 + 1e-12)  # never a jump
    assert offsets[-1] == pytest.approx(-0.01)  # the full feedback
    c.refs.walking = False
    after = [CarryController._dcm_offset(c, np.zeros(2))[0] for _ in range(120)]
    assert after[0] == pytest.approx(-0.01 * 0.99)
    assert after[-1] == pytest.approx(0.0)
    assert np.all(np.abs(np.diff(after)) <= 0.01 * 0.01 + 1e-12)


def test_held_position_controlled_arms_keep_their_joint_targets():
    """``hold_arms`` freezes torque-controlled arms at their measured angles, position-
    controlled ones at the IK's reference (their sagging measured angles would drop the
    hands)."""
    names = ["a", "b", "c"]

    def fake(n_torque):
        return SimpleNamespace(
            modes=Modes(),
            readings=SimpleNamespace(q=np.r_[np.zeros(7), 0.1, 0.2, 0.3]),
            ik=SimpleNamespace(q=np.r_[np.zeros(7), 1.0, 2.0, 3.0]),
            robot=SimpleNamespace(joint_names=names),
            refs=SimpleNamespace(hands_active=False),
            impedance=SimpleNamespace(n_torque_joints=n_torque, joints={"left": [0], "right": [2]}),
        )

    c = fake(0)
    CarryController.hold_arms(c)
    assert c.modes.arms == ArmsHeld({"a": 1.0, "c": 3.0})
    c = fake(7)
    CarryController.hold_arms(c)
    assert c.modes.arms == ArmsHeld({"a": 0.1, "c": 0.3})
    assert c.impedance.n_torque_joints == 0


def test_joint_speed_patterns_first_match_wins(g1):
    c = VelocityLimits("v", g1, limits={"waist_*": 0.5, "*_elbow_*": 1.0, "left_*": 2.0})
    speeds = dict(zip(c.labels, c.vmax, strict=True))
    assert speeds["waist_pitch_joint"] == 0.5
    assert speeds["left_elbow_joint"] == 1.0  # before "left_*"
    assert speeds["left_knee_joint"] == 2.0
    knee = g1.joint_index("right_knee_joint")
    assert speeds["right_knee_joint"] == g1.model.velocityLimit[6 + knee]  # the URDF's


@pytest.mark.parametrize("engine", ["wbc", "placo"])
def test_the_ik_respects_the_joint_speed_bounds(g1, engine):
    """The stack's velocity_limits (here a stack override, as carry_box_g1 writes it) bound
    the IK's joint speeds, on both engines."""
    dt, bound = 0.005, 0.5
    limited = StackChoice.of("carry", {"velocity_limits": {"limits": {"*": bound}}})

    def first_step(choice: StackChoice) -> np.ndarray:
        ik = CarryIK(g1, dt, choice, engine=engine)
        q0 = ik.q.copy()
        for s in ("left", "right"):
            ik.set_hand(s, ik.frame_pose(f"{s}_hand")[:3, 3] + np.array([0.2, 0.0, 0.3]), None)
        ik.set_com(ik.com_position())
        return np.abs(ik.solve()[7:] - q0[7:])

    assert first_step(limited).max() <= bound * dt * (1 + 1e-5) + 1e-9
    assert first_step(StackChoice.of("carry")).max() > 5 * bound * dt  # without: much faster


def test_step_width_sets_the_landings_symmetric_about_the_body():
    from wbc.gait import plan_footsteps_to

    kept = plan_footsteps_to([0.0, 0.13], [0.0, -0.11], (0.5, 0.01, 0.0), 5)
    assert kept.positions[2:, 1].round(6).tolist() == [-0.11, 0.13, -0.11, 0.13, -0.11]
    narrow = plan_footsteps_to([0.0, 0.13], [0.0, -0.11], (0.5, 0.01, 0.0), 5, step_width=0.2)
    ys = narrow.positions[2:, 1].round(6).tolist()
    assert ys == [-0.09, 0.11, -0.09, 0.11, -0.09]  # 0.2 apart about the start midpoint 0.01


def test_held_position_controlled_arms_get_their_targets_on_the_ik_hands():
    from wbc.control.references import References

    feet = {s: np.eye(4) for s in ("left", "right")}
    refs = References(feet=feet, balance_xy=np.zeros(2), com_z=0.6, zmp_ref=np.zeros(2),
                      box_center=np.array([0.3, 0.0, 0.40]))  # fmt: skip
    refs.hands_active, refs.half_width = True, 0.15
    hands = {"left": np.array([0.28, 0.17, 0.43]), "right": np.array([0.29, -0.16, 0.42])}

    def pose(role):
        T = np.eye(4)
        T[:3, 3] = hands[role.split("_")[0]]
        return T

    c = SimpleNamespace(refs=refs, ik=SimpleNamespace(frame_pose=pose))
    CarryController._targets_on_ik_hands(c)
    assert refs.box_center == pytest.approx(0.5 * (hands["left"] + hands["right"]))
    for s in ("left", "right"):  # along the palm normal exactly; across it, the midpoint's
        n = refs.normal(s)
        assert float(refs.hand_target(s) @ n) == pytest.approx(float(hands[s] @ n))


def test_the_squeeze_lever_is_the_cog_offset_from_the_palms():
    """The adaptive squeeze and the compensation take the identified CoG's offset from the
    palms' midpoint (the grasp), not from the wrist sensors' (7.9 cm behind the G1's palms)."""
    from wbc.control.controller import squeeze_needed
    from wbc.scenario.model import SqueezeConfig

    cfg = SqueezeConfig(safety=2.0, friction=0.8, pad_radius=0.03)
    n = np.array([0.0, 1.0, 0.0])
    centred = squeeze_needed(2.0, np.zeros(3), n, cfg)
    assert centred == pytest.approx(2.0 * 2.0 * GRAVITY / 1.6)
    ahead = squeeze_needed(2.0, np.array([0.03, 0.05, 0.0]), n, cfg)  # y along the normal
    assert ahead == pytest.approx(centred * (1.0 + 0.03 / 0.03))
    hands = {"left": np.array([0.30, 0.17, 0.57]), "right": np.array([0.30, -0.17, 0.57])}
    c = SimpleNamespace(hand_measured=hands, palm_midpoint=np.array([0.30, 0.0, 0.57]))
    off = CarryController._grasp_offset(c, np.array([0.315, 0.002, 0.65]))
    assert off == pytest.approx([0.015, 0.002, 0.0])


def test_joint_speeds_are_the_stacks_not_scenario_keys():
    """The G1's joint speed bounds live in its stack file (tasks/carry_g1.yaml); the old
    scenario key is rejected rather than validated and ignored."""
    import yaml

    from wbc.ik import load_stack
    from wbc.paths import resolve
    from wbc.robot import load_robot
    from wbc.scenario.model import Scenario

    g1 = load_robot("g1")
    limits = load_stack("carry_g1", g1).constraint("velocity_limits")
    assert dict(zip(limits.labels, limits.vmax, strict=True))["waist_pitch_joint"] == 0.5
    data = yaml.safe_load(resolve("scenarios", "carry_box_g1").read_text())
    data["controller"]["ik_joint_speed"] = {"*": 1.0}
    with pytest.raises(ValueError, match="ik_joint_speed"):
        Scenario.model_validate(data)


def test_a_reanchored_plan_is_no_dcm_velocity():
    """Feet and CoM 2 cm ahead of their plan (no DCM error, the support shift counted); the
    reanchor moves the plan onto them: its 2 cm jump must not read as a velocity."""

    def walked() -> DcmFeedback:
        fb = DcmFeedback(1.0, 0.8, 0.005, max_offset=0.04)
        for _ in range(20):
            fb.update(np.zeros(2), np.array([0.02, 0.0]), support_shift=np.array([-0.02, 0.0]))
        return fb

    fb = walked()
    fb.forget_plan()
    assert fb.update(np.array([0.02, 0.0]), np.array([0.02, 0.0])) == pytest.approx([0.0, 0.0])
    jumped = walked()
    assert np.linalg.norm(jumped.update(np.array([0.02, 0.0]), np.array([0.02, 0.0]))) > 0.03
