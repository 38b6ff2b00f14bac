"""Pieces of the carry controller: stabilizer, foot damping, estimation, arm impedance."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.control.arm_impedance import ArmImpedance
from wbc.control.estimation import Estimator
from wbc.control.foot_damping import FootDamping
from wbc.control.stabilizer import ZmpStabilizer
from wbc.robot.model import load_robot
from wbc.scenario.model import StabilizerConfig
from wbc.sim.sensors import SensorReadings, Wrench


@pytest.fixture(scope="module")
def talos():
    return load_robot("talos")


def _readings(robot, wrist=None, ankle_force=450.0, ankle_torque=(0.0, 0.0, 0.0)):
    wr = {}
    for side in ("left", "right"):
        f = np.zeros(3) if wrist is None else np.asarray(wrist[side], dtype=float)
        wr[f"{side}_wrist_ft"] = Wrench(f, np.zeros(3), np.array([0.3, 0.2, 0.8]))
        wr[f"{side}_ankle_ft"] = Wrench(
            np.array([0.0, 0.0, ankle_force]), np.asarray(ankle_torque, float),
            np.array([0.0, 0.085 if side == "left" else -0.085, 0.1]),
        )  # fmt: skip
    return SensorReadings(time=0.0, q=robot.q_nominal.copy(), v=np.zeros(robot.model.nv),
                          wrenches=wr)  # fmt: skip


def test_stabilizer_moves_com_against_zmp_error_and_is_bounded():
    cfg = StabilizerConfig(zmp_gain=0.5, cutoff_hz=1000.0, max_offset=0.02)
    stab = ZmpStabilizer(cfg, 0.005)
    off = stab.update(np.array([0.01, 0.0]), np.zeros(2))  # ZMP ahead: CoM back
    assert off[0] < 0.0 and off[1] == 0.0
    off = stab.update(np.array([1.0, -1.0]), np.zeros(2))
    assert np.all(np.abs(off) <= 0.02 + 1e-12)


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_foot_damping_finds_ankle_pitch_and_roll(name):
    robot = load_robot(name)
    fd = FootDamping(robot, 0.005)
    model = robot.model
    for side in ("left", "right"):
        pitch, roll = fd.joints[side]
        # moving the roll joint turns the sole about x, the pitch joint about y
        for j, axis in ((roll, 0), (pitch, 1)):
            q = robot.q_nominal.copy()
            data = model.createData()
            pin.framesForwardKinematics(model, data, q)
            R0 = data.oMf[robot.frame_id(robot.frame(f"{side}_sole"))].rotation.copy()
            q[7 + j] += 1e-3
            pin.framesForwardKinematics(model, data, q)
            R1 = data.oMf[robot.frame_id(robot.frame(f"{side}_sole"))].rotation
            w = pin.log3(R0.T @ R1)
            assert abs(w[axis]) > 0.9e-3


def test_foot_damping_presses_the_toe_when_the_cop_is_behind(talos):
    fd = FootDamping(talos, 0.005)
    # CoP 3 cm behind the ankle: tau_y = -(x_cop - x_sensor) f_z for a wrench on the robot
    readings = _readings(talos, ankle_torque=(0.0, 0.03 * 450.0, 0.0))
    soles = {s: np.eye(4) for s in ("left", "right")}
    for s, y in (("left", 0.085), ("right", -0.085)):
        soles[s][:3, 3] = [0.0, y, 0.0]
    for _ in range(20):
        fd.update(readings, soles, np.zeros(2))
    assert fd.delta["left"][0] != 0.0
    assert np.sign(fd.delta["left"][0]) == np.sign(fd.delta["right"][0])
    q = np.zeros(len(talos.joint_names))
    fd.apply(q)
    assert q[fd.joints["left"][0]] == fd.delta["left"][0]


def test_estimator_tares_hands_and_reads_squeeze_and_load(talos):
    est = Estimator(talos, 0.005, cutoff_hz=1000.0, identification=False)
    hand_weight = {s: [0.0, 0.0, -13.6] for s in ("left", "right")}
    for _ in range(5):
        est.tare(_readings(talos, wrist=hand_weight))
    # a box of 5 kg squeezed with 40 N: it pushes the left palm to +y, the right to -y
    held = {"left": [0.0, 40.0, -13.6 - 24.5], "right": [0.0, -40.0, -13.6 - 24.5]}
    for _ in range(50):
        est.update(_readings(talos, wrist=held), np.zeros(3))
    assert est.squeeze_force("left", np.array([0.0, -1.0, 0.0])) == pytest.approx(40.0, rel=1e-3)
    assert est.squeeze_force("right", np.array([0.0, 1.0, 0.0])) == pytest.approx(40.0, rel=1e-3)
    assert est.load == pytest.approx(49.0, rel=1e-3)


def test_arm_impedance_gravity_only_at_target(talos):
    imp = ArmImpedance(talos)
    q = talos.q_nominal.copy()
    data = talos.model.createData()
    pin.framesForwardKinematics(talos.model, data, q)
    targets, axes, normals = {}, {}, {}
    for s in ("left", "right"):
        T = data.oMf[talos.frame_id(talos.frame(f"{s}_hand"))]
        targets[s] = T.translation.copy()
        normals[s] = np.array([0.0, -1.0 if s == "left" else 1.0, 0.0])
        axes[s] = [(np.array([1.0, 0.0, 0.0]), T.rotation[:, 0].copy()),
                   (np.array([0.0, 0.0, 1.0]), T.rotation[:, 2].copy())]  # fmt: skip
    tau = imp.torques(q, np.zeros(talos.model.nv), targets, axes, normals, 0.0,
                      {s: np.zeros(3) for s in ("left", "right")}, free_normal=False)  # fmt: skip
    g = pin.rnea(talos.model, data, q, np.zeros(talos.model.nv), np.zeros(talos.model.nv))[6:]
    for s in ("left", "right"):
        assert np.allclose(tau[s], g[imp.joints[s]], atol=1e-9)
        assert len(imp.joints[s]) == 7
