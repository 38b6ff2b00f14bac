"""Simulated F/T sensors and IMU on a standing robot: weights, sign convention, ZMP, noise."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.robot.model import load_robot
from wbc.sim.sensors import SensorNoise
from wbc.sim.simulation import Simulation
from wbc.sim.support import SupportMonitor

G = 9.81
ROBOTS = ("talos", "g1")


def _stand(sim: Simulation, seconds: float) -> None:
    q_target = sim.robot.q_nominal[7:]
    for _ in range(round(seconds / sim.dt)):
        sim.step(q_target)


def _mean_readings(sim: Simulation, seconds: float) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Time-averaged force and torque of each F/T sensor over ``seconds`` of standing."""
    sums: dict[str, list[np.ndarray]] = {}
    n = round(seconds / sim.dt)
    for _ in range(n):
        sim.step(sim.robot.q_nominal[7:])
        for role, w in sim.read_sensors().wrenches.items():
            acc = sums.setdefault(role, [np.zeros(3), np.zeros(3)])
            acc[0] += w.force / n
            acc[1] += w.torque / n
    return {role: (f, t) for role, (f, t) in sums.items()}


@pytest.fixture(scope="module", params=ROBOTS)
def standing(request):
    robot = load_robot(request.param)
    sim = Simulation(robot)
    _stand(sim, 2.0)
    return sim, _mean_readings(sim, 0.5)


def test_ankles_carry_the_weight_above_them(standing):
    sim, mean = standing
    feet = sum(sim.mm.ft[r].mass_below for r in ("left_ankle_ft", "right_ankle_ft"))
    expected = (sim.mm.mass - feet) * G
    total = mean["left_ankle_ft"][0] + mean["right_ankle_ft"][0]
    assert abs(total[2] - expected) < 0.01 * expected
    assert np.linalg.norm(total[:2]) < 0.01 * expected  # no net horizontal force at rest
    for role in ("left_ankle_ft", "right_ankle_ft"):  # each foot carries a fair share, upwards
        assert 0.3 * expected < mean[role][0][2] < 0.7 * expected


def test_wrists_read_the_hand_weight_downwards(standing):
    sim, mean = standing
    for role in ("left_wrist_ft", "right_wrist_ft"):
        weight = sim.mm.ft[role].mass_below * G
        force = mean[role][0]
        assert abs(force[2] + weight) < 0.01 * weight, (role, force, weight)
        assert np.linalg.norm(force[:2]) < 0.01 * weight


def test_wrist_reading_is_the_wrench_applied_to_the_robot():
    """An object pulling the hand down by 30 N at an offset reads as that wrench, in world."""
    robot = load_robot("talos")
    sim = Simulation(robot)
    _stand(sim, 1.0)
    before = _mean_readings(sim, 0.2)["left_wrist_ft"]
    hand = sim.mm.ft["left_wrist_ft"].body_id
    # The load acts on the hand body at a point 5 cm beside the sensor (world x).
    point = sim.data.site_xpos[sim.mm.ft["left_wrist_ft"].site_id] + np.array([0.05, 0.0, 0.0])
    load = np.array([0.0, 0.0, -30.0])
    for _ in range(800):
        # xfrc_applied: force and torque about the body's CoG, world frame
        lever = point - sim.data.xipos[hand]
        sim.data.xfrc_applied[hand] = np.r_[load, np.cross(lever, load)]
        sim.step(robot.q_nominal[7:])
    after = sim.read_sensors().left_wrist
    r = point - after.point
    assert np.allclose(after.force - before[0], load, atol=0.6)
    assert np.allclose(after.torque - before[1], np.cross(r, load), atol=0.1)


def test_zmp_from_ankles_matches_contact_cop(standing):
    sim, _ = standing
    monitor = SupportMonitor(sim.robot)
    sim.reset()
    errors = []
    for _ in range(1000):
        sim.step(sim.robot.q_nominal[7:])
        zmp = monitor.zmp(sim.read_sensors())
        cop = sim.ground_truth.foot_cop()
        assert zmp is not None and cop is not None
        errors.append(np.linalg.norm(zmp[:2] - cop[:2]))
    assert max(errors) < 0.003


def test_imu_at_rest(standing):
    sim, _ = standing
    r = sim.read_sensors()
    assert r.imu is not None
    R = sim.data.site_xmat[sim.mm.imu.site_id].reshape(3, 3)
    accel_world = R @ r.imu.accel  # proper acceleration: +g up, plus the slow sway
    assert abs(accel_world[2] - G) < 0.05 and np.linalg.norm(accel_world[:2]) < 0.5
    assert np.linalg.norm(r.imu.gyro) < 0.1
    base_quat = r.q[3:7]
    assert abs(abs(base_quat @ r.imu.quat) - 1.0) < 1e-9  # IMU on the pelvis = the base


def test_noise_is_seeded_and_off_by_default():
    robot = load_robot("g1")
    clean = Simulation(robot)
    noisy = [
        Simulation(robot, noise=SensorNoise(force_std=2.0, encoder_std=1e-3, seed=7))
        for _ in range(2)
    ]
    a, b = (s.read_sensors() for s in noisy)
    c = clean.read_sensors()
    assert np.array_equal(a.left_ankle.force, b.left_ankle.force)  # same seed, same noise
    assert not np.allclose(a.left_ankle.force, c.left_ankle.force, atol=1e-3)
    assert np.allclose(c.q, clean.read_sensors().q)


def test_bias_and_dropout():
    robot = load_robot("g1")
    sim = Simulation(robot, noise=SensorNoise(force_bias=(1.0, 0.0, -2.0), ft_dropout=1.0))
    clean = Simulation(robot)
    first = sim.read_sensors()
    assert np.allclose(first.left_wrist.force - clean.read_sensors().left_wrist.force, [1, 0, -2])
    for s in (sim, clean):
        s.step(robot.q_nominal[7:])
    second = sim.read_sensors()
    assert np.array_equal(second.left_wrist.force, first.left_wrist.force)  # dropped: held
