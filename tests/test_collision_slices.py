"""Slab hulls of the leg meshes: inside the full hull, tighter where the mesh is not convex."""

from __future__ import annotations

import itertools

import mujoco
import numpy as np
import pytest

from wbc.errors import ConfigError
from wbc.robot.model import load_robot
from wbc.robot.mujoco_model import build_mujoco
from wbc.robot.mujoco_slices import MIN_VERTICES, slab_vertex_sets, slice_collisions


def _world_vertices(model, data, g):
    mid = model.geom_dataid[g]
    a, n = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
    R = data.geom_xmat[g].reshape(3, 3)
    return data.geom_xpos[g] + model.mesh_vert[a : a + n] @ R.T


def test_slabs_cover_every_vertex_and_overlap():
    rng = np.random.default_rng(0)
    v = rng.uniform(-1, 1, (500, 3)) * [0.05, 0.1, 0.3]
    sets = slab_vertex_sets(v, 4)
    assert len(sets) == 4
    assert all(len(s) >= MIN_VERTICES for s in sets)
    covered = {tuple(p) for s in sets for p in s}
    assert covered == {tuple(p) for p in v}
    zs = [(s[:, 2].min(), s[:, 2].max()) for s in sets]
    for (_, hi), (lo, _) in itertools.pairwise(zs):
        assert lo < hi  # consecutive slabs overlap


def test_sparse_slab_joins_its_neighbour():
    outliers = np.tile([0.0, 0.0, -5.0], (3, 1))  # 3 vertices alone in the lowest slab
    v = np.vstack([outliers, np.random.default_rng(1).normal(size=(40, 3))])
    sets = slab_vertex_sets(v, 8)
    assert all(len(s) >= MIN_VERTICES for s in sets)
    assert sum(len(s) for s in sets) >= len(v)


@pytest.fixture(scope="module")
def talos_model():
    robot = load_robot("talos")
    mm = build_mujoco(robot, visual=False)
    data = mujoco.MjData(mm.model)
    mm.qpos_from_pin(robot.q_nominal, data.qpos)
    mujoco.mj_kinematics(mm.model, data)
    return robot, mm.model, data


def test_talos_thigh_slabs_are_tighter_at_the_knee(talos_model):
    robot, model, data = talos_model
    assert robot.config.collision_slices["leg_left_3_link"] == 5
    bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, "leg_left_3_link")
    colliding = [
        g for g in range(model.ngeom)
        if model.geom_bodyid[g] == bid and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]  # fmt: skip
    assert len(colliding) == 5  # the full hull no longer collides
    slabs = [_world_vertices(model, data, g) for g in colliding]
    lowest = min(slabs, key=lambda s: s[:, 2].min())
    # The full hull reaches 0.28 m out (y) at every height; the knee slab about 0.22 m.
    assert lowest[:, 1].max() < 0.23
    assert max(s[:, 1].max() for s in slabs) > 0.27  # the hip actuator is still there


def test_unknown_body_names_the_key():
    spec = mujoco.MjSpec.from_string("<mujoco><worldbody><body name='a'/></worldbody></mujoco>")
    with pytest.raises(ConfigError) as err:
        slice_collisions(spec, {"thigh": 3}, 1, 1, source="robots/x.yaml")
    assert "collision_slices.thigh" in str(err.value)
    assert "robots/x.yaml" in str(err.value)
