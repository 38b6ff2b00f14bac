"""The MuJoCo model agrees with the Pinocchio model it is built from."""

from __future__ import annotations

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from wbc.robot.model import load_robot
from wbc.robot.mujoco_model import FT_ROLES, build_mujoco
from wbc.robot.world import WorldConfig

ROBOTS = ("talos", "g1")


@pytest.fixture(scope="module", params=ROBOTS)
def built(request):
    robot = load_robot(request.param)
    return robot, build_mujoco(robot, visual=False)


def test_total_mass_matches_pinocchio(built):
    robot, mm = built
    assert abs(mm.mass - robot.mass) < 1e-6
    assert abs(float(mm.model.body_mass.sum()) - robot.mass) < 1e-6  # no world mass


def test_frame_placements_match_at_nominal(built):
    robot, mm = built
    data = mujoco.MjData(mm.model)
    mm.qpos_from_pin(robot.q_nominal, data.qpos)
    mujoco.mj_kinematics(mm.model, data)
    pdata = robot.model.createData()
    pin.framesForwardKinematics(robot.model, pdata, robot.q_nominal)
    for role, site in mm.frame_sites.items():
        T = pdata.oMf[robot.frame_id(robot.frame(role))]
        assert np.linalg.norm(data.site_xpos[site] - T.translation) < 1e-6, role
        assert np.abs(data.site_xmat[site].reshape(3, 3) - T.rotation).max() < 1e-6, role


def test_frame_placements_match_at_random_posture(built):
    robot, mm = built
    rng = np.random.default_rng(0)
    q = pin.randomConfiguration(robot.model)
    q[:3] = rng.normal(size=3)
    data = mujoco.MjData(mm.model)
    mm.qpos_from_pin(q, data.qpos)
    mujoco.mj_kinematics(mm.model, data)
    pdata = robot.model.createData()
    pin.framesForwardKinematics(robot.model, pdata, q)
    for role in (*FT_ROLES, "left_sole", "right_sole", "left_hand", "right_hand"):
        T = pdata.oMf[robot.frame_id(robot.frame(role))]
        assert np.linalg.norm(data.site_xpos[mm.frame_sites[role]] - T.translation) < 1e-6, role


def test_configuration_round_trip(built):
    robot, mm = built
    rng = np.random.default_rng(1)
    q = pin.randomConfiguration(robot.model)
    q[:3] = rng.normal(size=3)
    v = rng.normal(size=robot.model.nv)
    data = mujoco.MjData(mm.model)
    mm.qpos_from_pin(q, data.qpos)
    mm.qvel_from_pin(q, v, data.qvel)
    q_back = mm.q_from_qpos(data.qpos)
    assert np.allclose(q_back[7:], q[7:]) and np.allclose(q_back[:3], q[:3])
    assert abs(abs(float(q_back[3:7] @ q[3:7])) - 1.0) < 1e-12
    assert np.allclose(mm.v_from_qvel(data.qpos, data.qvel), v)


def test_base_velocity_convention(built):
    """A Pinocchio base twist moves the MuJoCo root body the same way."""
    robot, mm = built
    q = robot.q_nominal.copy()
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(0.3, -0.2, 1.0)).coeffs()
    v = np.zeros(robot.model.nv)
    v[:6] = [0.3, -0.1, 0.2, 0.5, 0.4, -0.6]
    data = mujoco.MjData(mm.model)
    mm.qpos_from_pin(q, data.qpos)
    mm.qvel_from_pin(q, v, data.qvel)
    dt = 1e-6
    mujoco.mj_integratePos(mm.model, data.qpos, data.qvel, dt)
    q_next = pin.integrate(robot.model, q, v * dt)
    assert np.allclose(mm.q_from_qpos(data.qpos)[:3], q_next[:3], atol=1e-12)


def test_actuators_have_gains_and_effort_limits(built):
    robot, mm = built
    m = mm.model
    assert m.nu == len(robot.joint_names)
    for i, name in enumerate(robot.joint_names):
        a = mm.actuator_index[i]
        assert m.actuator_trnid[a, 0] == mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name)
        assert m.actuator_biasprm[a, 1] == pytest.approx(-robot.pd_gains(name).kp)
        assert m.actuator_biasprm[a, 2] == pytest.approx(-robot.pd_gains(name).kd)
        assert m.actuator_forcerange[a, 1] == pytest.approx(robot.effort_limits[i])
        # the URDF's limits must not clamp the motor first (as joint force ranges)
        j = m.actuator_trnid[a, 0]
        if m.jnt_actfrclimited[j]:
            assert m.jnt_actfrcrange[j, 1] == pytest.approx(robot.effort_limits[i])


def test_no_self_collisions_and_sole_boxes(built):
    robot, mm = built
    m = mm.model
    robot_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] != 0]
    for g1 in robot_geoms:
        for g2 in robot_geoms:
            assert not (m.geom_contype[g1] & m.geom_conaffinity[g2]), (g1, g2)
    for side, geom in mm.sole_geoms.items():
        assert m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_BOX
        assert 2 * m.geom_size[geom, 0] == pytest.approx(robot.config.sole.length)
        # only the sole box of each foot touches the floor
        foot = set(mm.foot_bodies[side])
        colliding = [g for g in range(m.ngeom) if m.geom_bodyid[g] in foot and m.geom_contype[g]]
        assert colliding == [geom]


def test_world_objects():
    robot = load_robot("talos")
    world = WorldConfig.model_validate(
        {
            "floor_friction": 0.7,
            "stands": [{"name": "pick", "size": [0.4, 0.4, 0.5], "position": [0.6, 0, 0.25]}],
            "object": {"mass": 7.5, "com_offset": [0.02, -0.03, 0.01], "position": [0.6, 0, 0.65]},
        }
    )
    mm = build_mujoco(robot, world, visual=False)
    m = mm.model
    assert mm.object_body is not None
    assert m.body_mass[mm.object_body] == pytest.approx(7.5)
    assert np.allclose(m.body_ipos[mm.object_body], [0.02, -0.03, 0.01])
    assert m.geom_friction[mm.floor_geom, 0] == pytest.approx(0.7)
    assert np.allclose(2 * m.geom_size[mm.stand_geoms["pick"]], [0.4, 0.4, 0.5])
    assert abs(mm.mass - robot.mass) < 1e-6  # the object is not part of the robot


def test_hands_can_touch_the_object(built):
    """Each hand link has collision geometry (G1's rubber hands get their mesh hull)."""
    _, mm = built
    m = mm.model
    for role in ("left_hand", "right_hand"):
        body = m.site_bodyid[mm.frame_sites[role]]
        geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == body]
        # robot geoms collide with world geoms: contype 2 & world conaffinity 3
        assert any(m.geom_contype[g] == 2 and m.geom_conaffinity[g] == 1 for g in geoms), role
