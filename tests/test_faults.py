"""Faults: pushes (xfrc_applied), F/T fault injection, the sensor guard, velocity saturation."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from wbc.config.loader import validate
from wbc.errors import ConfigError, SimulationError
from wbc.sim.faults import (
    FaultHooks,
    FaultInjector,
    FaultsConfig,
    FTFaultConfig,
    JointVelocitySaturation,
    PushConfig,
    PushSchedule,
    SensorGuard,
    SensorGuardConfig,
)
from wbc.sim.sensors import ImuReading, SensorReadings, Wrench

FREE_BOX = """
<mujoco>
  <option gravity="0 0 0" timestep="0.001"/>
  <worldbody>
    <body name="box" pos="0 0 1">
      <freejoint/>
      <geom type="box" size="0.1 0.1 0.1" mass="2.0"/>
    </body>
  </worldbody>
</mujoco>
"""


def _readings(t: float = 0.0, f: float = 10.0) -> SensorReadings:
    w = {
        role: Wrench(np.array([0.0, 0.0, f]), np.array([0.1, 0.0, 0.0]), np.zeros(3))
        for role in ("left_wrist_ft", "right_wrist_ft", "left_ankle_ft", "right_ankle_ft")
    }
    imu = ImuReading(np.zeros(3), np.array([0.0, 0.0, 9.81]), np.array([0.0, 0.0, 0.0, 1.0]))
    q = np.r_[0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, np.zeros(3)]
    return SensorReadings(time=t, q=q, v=np.zeros(9), wrenches=w, imu=imu)


@pytest.mark.parametrize("offset", [(0.0, 0.0, 0.0), (0.0, 0.0, 0.1), (0.05, -0.1, 0.0)])
def test_push_gives_the_impulse_and_its_moment(offset) -> None:
    model = mujoco.MjModel.from_xml_string(FREE_BOX)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    push = PushConfig(body="box", offset=offset, force=20.0, direction=(1, 1, 0), start=0.01)
    schedule = PushSchedule.build([push], model, aliases={})
    while data.time < 0.2:
        schedule.apply(model, data, data.time)
        mujoco.mj_step(model, data)
    momentum = 2.0 * data.qvel[:3]
    expected = 20.0 * 0.1 * np.array([1.0, 1.0, 0.0]) / np.sqrt(2.0)
    np.testing.assert_allclose(momentum, expected, atol=0.03)
    # Angular momentum about the CoM: r x F dt (the box is small, its rotation slow).
    inertia = 2.0 * (0.2**2 + 0.2**2) / 12.0
    spin = inertia * data.qvel[3:]
    np.testing.assert_allclose(spin, np.cross(offset, expected), atol=0.01)
    assert not schedule.pushes[0].active(0.2) and np.all(data.xfrc_applied == 0.0)


def test_push_on_the_talos_torso_moves_it_forward() -> None:
    from wbc.robot import load_robot
    from wbc.sim.simulation import Simulation

    sim = Simulation(load_robot("talos"), dt=0.002)
    drift = {}
    for force in (0.0, 200.0):
        sim.reset()
        push = PushConfig(body="torso", force=force, direction="forward", start=0.1, duration=0.1)
        hooks = FaultHooks.build(FaultsConfig(push=push), sim.mm)
        x0 = sim.data.qpos[0]
        for _ in range(150):
            hooks.before_step(sim.model, sim.data, sim.time)
            sim.step(sim.q_target)
        drift[force] = sim.data.qpos[0] - x0
    assert drift[200.0] > drift[0.0] + 0.005
    with pytest.raises(ConfigError, match="unknown push body") as info:
        FaultHooks.build(FaultsConfig(push=PushConfig(body="no_such_link", force=1.0)), sim.mm)
    assert {"torso", "box", "torso_2_link"} <= set(info.value.choices or [])
    with pytest.raises(ConfigError, match="not in this world"):
        FaultHooks.build(FaultsConfig(push=PushConfig(body="box", force=1.0)), sim.mm)


@pytest.mark.parametrize(
    "data",
    [
        {"push": {"force": -5.0}},
        {"push": {"duration": 0.0}},
        {"push": {"direction": [0, 0, 0]}},
        {"push": {"direction": "sideways"}},
        {"ft": {"dropout": 1.5}},
        {"ft": {"sensors": ["left_knee_ft"]}},
        {"ft": {"force_std": "a lot"}},
        {"joint_velocity_limit": 0.0},
        {"pushes": {"force": 1.0}},
        {"shove": {}},
    ],
)
def test_bad_faults_sections_are_config_errors(data) -> None:
    with pytest.raises(ConfigError) as info:
        validate(FaultsConfig, data, file="s.yaml", prefix="faults")
    assert "s.yaml" in str(info.value) and "faults" in str(info.value)


def test_injector_noise_bias_dropout_statistics() -> None:
    config = FTFaultConfig(force_std=2.0, torque_std=0.2, force_bias=(1.0, 0, 0), dropout=0.01)
    injector = FaultInjector(config, seed=3)
    forces, n = [], 20000
    for k in range(n):
        out = injector.apply(_readings(k * 0.001), k * 0.001)
        forces.append(out.wrenches["left_wrist_ft"].force)
    f = np.array(forces)
    assert abs(f[:, 0].mean() - 1.0) < 0.1 and abs(f[:, 2].mean() - 10.0) < 0.1
    assert abs(f[:, 1].std() - 2.0) < 0.1
    assert 0.006 * 4 * n < injector.counts["dropout"] < 0.014 * 4 * n
    assert np.all(np.isfinite(f))  # hold mode repeats the previous reading
    # Seeded: the same seed gives the same stream, the input is untouched.
    again = FaultInjector(config, seed=3)
    r = _readings()
    first = again.apply(r, 0.0).wrenches["left_wrist_ft"].force
    np.testing.assert_array_equal(first, forces[0])
    np.testing.assert_array_equal(r.wrenches["left_wrist_ft"].force, [0.0, 0.0, 10.0])


def test_injector_nan_inf_window_and_sensor_choice() -> None:
    config = FTFaultConfig(
        sensors=["right_wrist_ft"], nan_probability=0.3, inf_probability=0.3, start=1.0, end=2.0
    )
    injector = FaultInjector(config, seed=0)
    assert injector.apply(_readings(0.5), 0.5).wrenches["right_wrist_ft"].force[2] == 10.0
    bad = 0
    for _ in range(1000):
        out = injector.apply(_readings(1.5), 1.5)
        bad += not np.all(np.isfinite(out.wrenches["right_wrist_ft"].force))
        assert np.all(np.isfinite(out.wrenches["left_wrist_ft"].force))
    assert injector.counts["nan"] > 200 and injector.counts["inf"] > 100
    assert bad == injector.counts["nan"] + injector.counts["inf"]


def test_injector_latency_delivers_the_reading_that_old() -> None:
    """10 ms latency at 1 kHz: the force read at t - 0.01 s, the first one before."""
    injector = FaultInjector(FTFaultConfig(sensors=["left_ankle_ft"], latency=0.01), seed=0)
    delivered = []
    for k in range(30):
        t = 0.001 * k
        out = injector.apply(_readings(t, f=float(k)), t)
        delivered.append(out.wrenches["left_ankle_ft"].force[2])
        assert out.wrenches["right_ankle_ft"].force[2] == float(k)  # not a faulty sensor
    assert delivered[:11] == [0.0] * 11
    assert delivered[11:] == [float(k - 10) for k in range(11, 30)]


def test_guard_rejects_nan_inf_and_absurd_and_holds_last_good() -> None:
    guard = SensorGuard(SensorGuardConfig(max_force=1000.0))
    good = guard.filter(_readings(0.0, f=12.0))
    assert guard.total_rejections == 0
    for t, value in ((0.001, np.nan), (0.002, np.inf), (0.003, -np.inf), (0.004, 5000.0)):
        out = guard.filter(_readings(t, f=value))
        for role, w in out.wrenches.items():
            np.testing.assert_array_equal(w.force, good.wrenches[role].force)
    assert guard.rejections["left_wrist_ft"] == 4 and guard.total_rejections == 16
    assert guard.filter(_readings(0.005, f=13.0)).left_wrist.force[2] == 13.0
    assert guard.consecutive["left_wrist_ft"] == 0


def test_guard_without_history_and_state_and_consecutive_limit() -> None:
    guard = SensorGuard(SensorGuardConfig(max_consecutive=3))
    out = guard.filter(_readings(0.0, f=np.nan))
    np.testing.assert_array_equal(out.left_ankle.force, np.zeros(3))
    r = _readings(0.001)
    guard.filter(r)
    broken = SensorReadings(r.time, np.full_like(r.q, np.nan), r.v, r.wrenches, r.imu)
    np.testing.assert_array_equal(guard.filter(broken).q, r.q)
    with pytest.raises(SimulationError, match="in a row"):
        for k in range(3):
            guard.filter(_readings(0.01 + k, f=np.nan))


def test_velocity_saturation_clips_joints_not_the_base() -> None:
    sat = JointVelocitySaturation(2.0)
    v = np.r_[5.0, 0, 0, 0, 0, 0, 1.0, -3.0, 2.5]
    out = sat.apply(v)
    np.testing.assert_array_equal(out, [5.0, 0, 0, 0, 0, 0, 1.0, -2.0, 2.0])
    assert sat.saturated_ticks == 1 and sat.max_excess == pytest.approx(1.0)
    assert sat.apply(np.zeros(9)) is not None and sat.saturated_ticks == 1


def test_push_timed_from_a_phase() -> None:
    model = mujoco.MjModel.from_xml_string(FREE_BOX)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    push = PushConfig(
        body="box", force=10.0, direction="left", start=0.05, duration=0.02, phase="walk"
    )
    schedule = PushSchedule.build([push], model, aliases={})
    seen = []
    while data.time < 0.3:
        phase = "stand" if data.time < 0.1 else "walk"
        f = schedule.apply(model, data, data.time, phase)
        seen.append((data.time, f[1]))
        mujoco.mj_step(model, data)
    pushed = [t for t, fy in seen if fy > 0.0]
    assert pushed and min(pushed) == pytest.approx(0.15, abs=2e-3)
    assert max(pushed) == pytest.approx(0.17, abs=2e-3)
    assert schedule.started[0] == pytest.approx(0.15, abs=2e-3)


def test_velocity_saturation_of_position_targets() -> None:
    sat = JointVelocitySaturation(1.0)
    q_prev = np.zeros(3)
    out = sat.apply_targets(q_prev, np.array([0.001, 0.5, -0.5]), dt=0.01)
    np.testing.assert_allclose(out, [0.001, 0.01, -0.01])
