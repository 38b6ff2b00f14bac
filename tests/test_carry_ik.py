"""The carry controller's IK (CarryIK) on its two engines, wbc.ik and placo, on one stack.

Same targets through both give close motions; the hierarchy is strict where it says so:
the soles never move off their placements, held joints stay where they are held, and the
(augmented) CoM tracks its target whatever the hands are asked. The stack is data: a
phase's stack file and overrides are what is solved, and switching stacks is smooth.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from wbc.control.carry_ik import SIDES, CarryIK, StackChoice
from wbc.control.runner import run_scenario
from wbc.errors import ConfigError
from wbc.robot import Robot, load_robot
from wbc.scenario import load_scenario

ROBOTS = ("talos", "g1")
DT = 0.005  # [s], the controller's 200 Hz


@cache
def robot(name: str) -> Robot:
    return load_robot(name)


def WbcCarryIK(r: Robot, dt: float, stack: str = "carry", **overrides: dict) -> CarryIK:
    return CarryIK(r, dt, StackChoice.of(stack, overrides), engine="wbc")


def PlacoCarryIK(r: Robot, dt: float) -> CarryIK:
    return CarryIK(r, dt, StackChoice.of("carry"), engine="placo")


def drive(
    ik: CarryIK,
    ticks: int,
    *,
    hand_amplitude: float = 0.05,
    com_amplitude: tuple[float, float, float] = (0.02, 0.01, -0.05),
    sole_drift: list[float] | None = None,
) -> dict[str, np.ndarray]:
    """Smooth CoM and hand targets (down and forward), palms and wrists held; returns them."""
    com0 = ik.com_position()
    hands0 = {s: ik.frame_pose(f"{s}_hand") for s in SIDES}
    soles0 = {s: ik.frame_pose(f"{s}_sole") for s in SIDES}
    targets: dict[str, np.ndarray] = {}
    for k in range(ticks):
        s = 0.5 * (1.0 - np.cos(np.pi * k * DT))  # 0 -> 1 -> 0 over 2 s
        targets["com"] = com0 + s * np.asarray(com_amplitude)
        ik.set_com(targets["com"])
        for side, T in hands0.items():
            targets[side] = T[:3, 3] + hand_amplitude * s * np.array([1.0, 0.0, 1.0])
            ik.set_hand(side, targets[side], T[:3, :3] @ ik.palm_axis_local[side], T[:3, 2])
        ik.solve()
        if sole_drift is not None:
            sole_drift.append(max(sole_error(ik, side, soles0[side]) for side in SIDES))
    return targets


def sole_error(ik: CarryIK, side: str, T_ref: np.ndarray) -> float:
    """Distance of a sole from its placement: position [m] + 0.1 m * rotation [rad]."""
    T = ik.frame_pose(f"{side}_sole")
    rotation = np.linalg.norm(pin.log3(T[:3, :3] @ T_ref[:3, :3].T))
    return float(np.linalg.norm(T[:3, 3] - T_ref[:3, 3]) + 0.1 * rotation)


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_same_targets_give_close_motions(robot_name: str) -> None:
    r = robot(robot_name)
    placo, wbc = PlacoCarryIK(r, DT), WbcCarryIK(r, DT)
    engines = (placo, wbc)
    targets = [drive(ik, 300) for ik in engines]
    for ik, tgt in zip(engines, targets, strict=True):  # both track (the test is not vacuous)
        assert np.linalg.norm(ik.com_position() - tgt["com"]) < 5e-3  # placo's CoM is soft
        for side in SIDES:
            assert np.linalg.norm(ik.frame_pose(f"{side}_hand")[:3, 3] - tgt[side]) < 1e-2
    assert np.linalg.norm(wbc.com_position() - targets[1]["com"]) < 1e-3  # strict level 0
    assert np.linalg.norm(wbc.com_position() - placo.com_position()) < 5e-3
    for role in ("left_hand", "right_hand", "left_sole", "right_sole", "pelvis"):
        gap = wbc.frame_pose(role)[:3, 3] - placo.frame_pose(role)[:3, 3]
        assert np.linalg.norm(gap) < 1e-2, role  # placo's CoM, soft, lags ~4 mm
    assert np.max(np.abs(wbc.q[7:] - placo.q[7:])) < 0.1  # [rad]


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_feet_never_move(robot_name: str) -> None:
    """Contacts are hard: while the CoM drops 5 cm and the hands move 5 cm (with their
    palm and wrist axes held), the soles stay at their placements to 20 um."""
    drift: list[float] = []
    drive(WbcCarryIK(robot(robot_name), DT), 300, sole_drift=drift)
    assert max(drift) < 2e-5


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_unreachable_hands_move_neither_the_com_nor_the_feet_for_good(robot_name: str) -> None:
    """Hands asked 1 m ahead: joints run at their velocity limits (up to 37 rad/s on G1),
    and a one-step linearisation then moves the soles by its second-order error, as in
    placo (measured: 0.5 mm on Talos, 7-14 mm on G1, both engines); the contact removes it
    as soon as the motion is reasonable again, and the CoM (level 0) tracks throughout."""
    r = robot(robot_name)
    ik = WbcCarryIK(r, DT)
    soles = {s: ik.frame_pose(f"{s}_sole") for s in SIDES}
    com0 = ik.com_position()
    for k in range(100):
        ik.set_com(com0 + np.array([0.0, 0.0, -0.1 * k / 100]))
        for side in SIDES:  # palms turned down, 1 m in front: out of reach
            y = 0.3 if side == "left" else -0.3
            ik.set_hand(side, com0 + np.array([1.0, y, 0.3]), np.array([0.0, 0.0, -1.0]))
        ik.solve()
    assert np.linalg.norm(ik.com_position() - (com0 + np.array([0.0, 0.0, -0.099]))) < 5e-3
    for _ in range(60):  # hands held where they are; the posture returns to nominal
        for side in SIDES:
            ik.set_hand(side, ik.frame_pose(f"{side}_hand")[:3, 3], None)
        ik.solve()
    assert max(sole_error(ik, side, soles[side]) for side in SIDES) < 2e-5


def test_moved_foot_follows_its_placement() -> None:
    """A swing foot is a hard constraint too: its placement target is reached each tick."""
    r = robot("talos")
    ik = WbcCarryIK(r, DT)
    T0 = ik.frame_pose("left_sole")
    for k in range(1, 61):
        T = T0.copy()
        T[:3, 3] += np.array([0.1, 0.0, 0.04]) * k / 60
        ik.set_foot("left", T)
        ik.solve()
        np.testing.assert_allclose(ik.frame_pose("left_sole")[:3, 3], T[:3, 3], atol=1e-4)


def test_follow_joints_holds_and_releases() -> None:
    r = robot("talos")
    ik = WbcCarryIK(r, DT)
    names = [n for n in r.joint_names if n.startswith("arm_left_")][:4]
    j = np.array([r.joint_index(n) for n in names])
    rng = np.random.default_rng(0)
    held = r.q_nominal[7 + j] + rng.uniform(-0.2, 0.2, size=j.size)
    for _ in range(30):
        ik.follow_joints(dict(zip(names, held, strict=True)))
        drive(ik, 1, hand_amplitude=0.0)
        ik.set_hand("left", ik.frame_pose("left_hand")[:3, 3] + [0.02, 0.0, 0.02], None)
        ik.solve()
        np.testing.assert_allclose(ik.q[7 + j], held, atol=1e-12)
    ik.follow_joints(None)
    for _ in range(20):
        ik.solve()
    assert np.max(np.abs(ik.q[7 + j] - held)) > 1e-3  # released: the posture pulls them back


@pytest.mark.parametrize("engine", ["placo", "wbc"])
@pytest.mark.parametrize("mode", ["augmented_com", "waist_shift", "none"])
def test_the_stack_poses_the_compensation(engine: str, mode: str) -> None:
    """The same controller inputs (an 8 kg object 5 cm ahead of the hands, a 2 cm waist
    shift) move the robot CoM as the stack's compensation mode says: eq. 16 (augmented), by
    the shift (waist_shift), not at all (none); the controller does not branch on it."""
    r = robot("talos")
    ik = CarryIK(r, DT, StackChoice.of("carry", compensation=mode), engine=engine)
    mid = 0.5 * (ik.frame_pose("left_hand")[:3, 3] + ik.frame_pose("right_hand")[:3, 3])
    m_o, p_o, shift = 8.0, mid + np.array([0.05, 0.0, 0.0]), np.array([0.02, 0.0, 0.0])
    balance = ik.com_position() + np.array([0.01, 0.0, 0.0])
    for _ in range(80):
        ik.set_compensation(m_o, p_o, shift)
        ik.set_com(balance)
        for side in SIDES:
            ik.set_hand(side, ik.frame_pose(f"{side}_hand")[:3, 3], None)
        ik.solve()
    c = ik.com_position()
    expected = {
        "augmented_com": ((r.mass + m_o) * balance - m_o * p_o) / r.mass,
        "waist_shift": balance + shift,
        "none": balance,
    }[mode]
    tol = 1e-4 if engine == "wbc" else 3e-3  # placo's CoM task is soft
    assert np.linalg.norm(c[:2] - expected[:2]) < tol
    assert abs(c[2] - balance[2]) < tol  # the robot CoM's height either way
    np.testing.assert_allclose(ik.robot_com_target()[:2], expected[:2], atol=1e-9)


def test_a_stack_without_the_mode_is_refused() -> None:
    with pytest.raises(ConfigError, match="compensation"):
        CarryIK(robot("talos"), DT, StackChoice.of("reach", compensation="waist_shift"))


def test_squat_scenario_on_the_placo_engine(tmp_path: Path) -> None:
    """The controller with placo as the engine (the default is wbc): the squat succeeds."""
    scenario = load_scenario("squat", ["controller.engine=placo"])
    m = run_scenario(scenario, tmp_path, quiet=True).metrics
    assert m["success"] and not m["fell"]
    assert m["phases_completed"] == ["stand", "squat", "hold", "stand_up"]
    assert m["min_zmp_margin_m"] > 0.05
