"""The Simulation interface: reset, step, time, shapes, ground truth."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.errors import SimulationError
from wbc.robot.model import load_robot
from wbc.robot.world import WorldConfig
from wbc.sim.simulation import Simulation


@pytest.fixture(scope="module")
def g1():
    return load_robot("g1")


def test_reset_puts_the_nominal_posture_at_rest(g1):
    sim = Simulation(g1)
    readings = sim.reset()
    assert sim.time == 0.0
    # at the static equilibrium: joints sagged a little under gravity, at rest
    assert np.abs(readings.q[7:] - g1.q_nominal[7:]).max() < 0.05
    assert abs(readings.q[2] - g1.q_nominal[2]) < 0.01
    assert np.allclose(readings.v, 0.0)
    r = sim.mm.root_qvel
    assert np.linalg.norm(sim.data.qacc[r : r + 3]) < 0.2  # no drop at the start [m/s^2]
    raw = sim.reset(settle=False)  # exactly the posture asked for
    assert np.allclose(raw.q, g1.q_nominal)


def test_step_advances_one_control_period_with_substeps(g1):
    sim = Simulation(g1, dt=0.004, physics_dt=0.001)
    assert sim.substeps == 4
    for _ in range(5):
        sim.step(g1.q_nominal[7:])
    assert sim.time == pytest.approx(0.02)


def test_targets_move_the_joints(g1):
    sim = Simulation(g1)
    q_target = g1.q_nominal[7:].copy()
    elbow = g1.joint_index("left_elbow_joint")
    q_target[elbow] += 0.3
    for _ in range(1000):
        sim.step(q_target)
    assert abs(sim.read_sensors().q[7 + elbow] - q_target[elbow]) < 0.02


def test_a_zero_pd_scale_makes_a_joint_a_torque_source(g1):
    """``pd_scale`` scales the servo's gains joint by joint: at 0 the actuator's force is
    the feed-forward alone, whatever the position error; back to None, the PD acts again."""
    sim = Simulation(g1)
    sim.reset()
    elbow = g1.joint_index("left_elbow_joint")
    act = sim.mm.actuator_index[elbow]
    q_target = g1.q_nominal[7:].copy()
    q_target[elbow] += 0.3  # a large position error
    tau = np.zeros(len(q_target))
    tau[elbow] = 1.5
    scale = np.ones(len(q_target))
    scale[elbow] = 0.0
    sim.step(q_target, tau_ff=tau, pd_scale=scale)
    assert sim.data.actuator_force[act] == pytest.approx(1.5)
    sim.step(q_target, tau_ff=tau)
    assert abs(sim.data.actuator_force[act] - 1.5) > 1.0  # the PD pulls towards the target


def test_bad_inputs(g1):
    sim = Simulation(g1)
    with pytest.raises(SimulationError, match="shape"):
        sim.step(np.zeros(3))
    with pytest.raises(SimulationError, match="finite"):
        sim.step(np.full(len(g1.joint_names), np.nan))
    with pytest.raises(SimulationError, match="multiple"):
        Simulation(g1, dt=0.0015, physics_dt=0.001)


def test_ground_truth_of_a_resting_box(g1):
    world = WorldConfig.model_validate(
        {
            "object": {
                "mass": 4.0,
                "size": [0.2, 0.2, 0.2],
                "position": [1.0, 0.0, 0.1],
                "com_offset": [0.03, 0.0, 0.0],
            }
        }
    )
    sim = Simulation(g1, world)
    for _ in range(500):
        sim.step(g1.q_nominal[7:])
    truth = sim.ground_truth
    assert truth.object_mass == pytest.approx(4.0)
    pose = truth.object_pose()
    com = truth.object_com()
    assert pose is not None and com is not None
    assert abs(pose[0][2] - 0.1) < 0.002  # resting on the floor
    assert np.allclose(com - pose[0], pose[1] @ [0.03, 0.0, 0.0], atol=1e-9)
    # the floor carries the box: its contacts push up with its weight
    on_box = [c for c in truth.contacts() if sim.mm.object_body in (c.body1, c.body2)]
    fz = sum(c.force[2] if c.body1 == sim.mm.object_body else -c.force[2] for c in on_box)
    assert fz == pytest.approx(4.0 * 9.81, rel=0.01)
