"""Collision meshes cut into slabs: a tighter hull for links whose shape is far from convex.

MuJoCo collides with the convex hull of a mesh. Talos's thigh mesh (``hip_y``) carries the
hip actuator at its top, 0.28 m wide; its hull spans that width down to the knee, so a
stand the knee clears by 10 cm is "hit" by the thigh, and a box held in front of the legs
rests on a hull face the real thigh is far from. Cutting the mesh's vertices into
``n`` slabs along the link's longest axis and giving each slab its own hull follows the
shape (the union of slab hulls lies inside the full hull). Neighbouring slabs overlap by
a tenth of a slab so that the union has no gaps.

The robot file lists the bodies to slice: ``collision_slices: {leg_left_3_link: 4}``.
"""

from __future__ import annotations

import itertools

import mujoco
import numpy as np

from wbc.errors import ConfigError

MIN_VERTICES = 8  # a slab with fewer vertices joins its neighbour


def slab_vertex_sets(vertices: np.ndarray, n: int) -> list[np.ndarray]:
    """Split mesh vertices [m], shape (k, 3), into up to ``n`` overlapping slabs along their
    longest axis; each returned set has at least :data:`MIN_VERTICES` vertices."""
    axis = int(np.argmax(np.ptp(vertices, axis=0)))
    lo, hi = float(vertices[:, axis].min()), float(vertices[:, axis].max())
    edges = np.linspace(lo, hi, n + 1)
    overlap = 0.1 * (hi - lo) / n
    sets: list[np.ndarray] = []
    pending: np.ndarray | None = None
    for a, b in itertools.pairwise(edges):
        s = vertices[(vertices[:, axis] >= a - overlap) & (vertices[:, axis] <= b + overlap)]
        if pending is not None:
            s = np.vstack([pending, s])
            pending = None
        if len(s) < MIN_VERTICES:
            pending = s
            continue
        sets.append(s)
    if pending is not None:
        if sets:
            sets[-1] = np.vstack([sets[-1], pending])
        else:
            sets.append(pending)
    return sets


def slice_collisions(
    spec: mujoco.MjSpec,
    slices: dict[str, int],
    contype: int,
    conaffinity: int,
    source: str | None = None,
) -> None:
    """Replace each listed body's collision meshes by ``n`` slab hulls (in place).

    Args:
        spec: the model being built (URDF imported, collision flags set).
        slices: body name -> number of slabs (>= 1).
        contype, conaffinity: collision bits of the new geoms.
        source: the robot file, for errors.

    Raises:
        ConfigError: a listed body does not exist or has no collision mesh.
    """
    if not slices:
        return
    model = spec.compile()  # the vertices as MuJoCo holds them (in the geom frame)
    bodies = {b.name: b for b in spec.bodies if b.name}
    for name, n in slices.items():
        if name not in bodies:
            raise ConfigError(
                f"body '{name}' is not in the model",
                file=source, key=f"collision_slices.{name}", choices=sorted(bodies),
            )  # fmt: skip
        bid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_BODY, name)
        geoms = [
            g for g in range(model.ngeom)
            if model.geom_bodyid[g] == bid and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_MESH
            and (model.geom_contype[g] or model.geom_conaffinity[g])
        ]  # fmt: skip
        if not geoms:
            raise ConfigError(
                f"body '{name}' has no collision mesh to slice", file=source,
                key=f"collision_slices.{name}",
            )  # fmt: skip
        for spec_geom in bodies[name].geoms:
            if spec_geom.type == mujoco.mjtGeom.mjGEOM_MESH and (
                spec_geom.contype or spec_geom.conaffinity
            ):
                spec_geom.contype = spec_geom.conaffinity = 0
                spec_geom.group = 4  # kept (visible in debugging), no longer colliding
        for g in geoms:
            mid = model.geom_dataid[g]
            start, count = model.mesh_vertadr[mid], model.mesh_vertnum[mid]
            vertices = np.array(model.mesh_vert[start : start + count], dtype=float)
            for k, part in enumerate(slab_vertex_sets(vertices, n)):
                mesh_name = f"{name}_slab_{g}_{k}"
                spec.add_mesh(name=mesh_name, uservert=part.ravel().tolist())
                geom = bodies[name].add_geom(
                    name=mesh_name,
                    type=mujoco.mjtGeom.mjGEOM_MESH,
                    meshname=mesh_name,
                    pos=model.geom_pos[g].copy(),
                    quat=model.geom_quat[g].copy(),
                    contype=contype,
                    conaffinity=conaffinity,
                    group=3,
                    rgba=[0.8, 0.4, 0.1, 0.4],
                )
                geom.mass = 0.0
