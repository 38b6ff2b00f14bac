"""Adding the world (floor, stands, the object) to an ``MjSpec``.

Helper of :func:`wbc.robot.mujoco_model.build_mujoco`; the values come from
:class:`wbc.robot.world.WorldConfig`.
"""

from __future__ import annotations

import mujoco
import numpy as np

from wbc.robot.world import WorldConfig

#: World geoms collide with the robot (``contype=2, conaffinity=1``) and each other.
WORLD_CONTYPE, WORLD_CONAFFINITY = 1, 3

OBJECT_BODY = "object"

#: Contact stiffness of world geoms (time constant [s], damping ratio): MuJoCo's default
#: (0.02, 1) lets a standing Talos sink 5 mm into the floor; 0.005 s keeps it below 1 mm
#: and is still 5 physics steps at 1 kHz. World geoms have priority 1, so theirs is used.
CONTACT_SOLREF = (0.005, 1.0)

#: Minimum object mass [kg] in MuJoCo (a free body needs a positive mass).
MIN_OBJECT_MASS = 0.05


def add_world(spec: mujoco.MjSpec, world: WorldConfig) -> None:
    """Floor, light, stands (static boxes) and the object (a free box) into ``spec``."""
    wb = spec.worldbody
    spec.add_texture(
        name="grid",
        type=mujoco.mjtTexture.mjTEXTURE_2D,
        builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
        rgb1=[0.3, 0.35, 0.4],
        rgb2=[0.2, 0.25, 0.3],
        width=300,
        height=300,
    )
    spec.add_material(name="grid", texrepeat=[5, 5], textures=["", "grid"])
    directional = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL
    wb.add_light(name="sun", pos=[0, 0, 4], dir=[0, 0, -1], type=directional)
    # World geoms get priority 1, so their friction (not the robot's) sets each contact's.
    wb.add_geom(
        name="floor",
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0, 0, 0.05],
        friction=[world.floor_friction, 0.005, 0.0001],
        contype=WORLD_CONTYPE,
        conaffinity=WORLD_CONAFFINITY,
        priority=1,
        solref=CONTACT_SOLREF,
        material="grid",
    )
    for stand in world.stands:
        body = wb.add_body(
            name=f"stand_{stand.name}",
            pos=stand.position,
            quat=[np.cos(stand.yaw / 2), 0, 0, np.sin(stand.yaw / 2)],
        )
        body.add_geom(
            name=f"stand_{stand.name}",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * s for s in stand.size],
            friction=[stand.friction, 0.005, 0.0001],
            contype=WORLD_CONTYPE,
            conaffinity=WORLD_CONAFFINITY,
            priority=1,
            solref=CONTACT_SOLREF,
            rgba=[0.55, 0.45, 0.35, 1.0],
        )
    obj = world.object
    if obj is not None:
        mass = max(obj.mass, MIN_OBJECT_MASS)
        sx, sy, sz = obj.size
        body = wb.add_body(
            name=OBJECT_BODY,
            pos=obj.position,
            quat=[np.cos(obj.yaw / 2), 0, 0, np.sin(obj.yaw / 2)],
        )
        body.add_freejoint(name="object_root")
        body.explicitinertial = True
        body.mass = mass
        body.ipos = obj.com_offset
        # Solid-box inertia about the CoG: a fair guess that keeps the mass exact.
        body.inertia = [
            mass * (sy**2 + sz**2) / 12,
            mass * (sx**2 + sz**2) / 12,
            mass * (sx**2 + sy**2) / 12,
        ]
        body.add_geom(
            name=OBJECT_BODY,
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * sx, 0.5 * sy, 0.5 * sz],
            friction=[obj.friction, 0.005, 0.0001],
            condim=4,  # torsional friction too, so a squeezed box does not spin in the grip
            contype=WORLD_CONTYPE,
            conaffinity=WORLD_CONAFFINITY,
            priority=1,
            solref=CONTACT_SOLREF,
            mass=0.0,
            rgba=[0.8, 0.6, 0.3, 1.0],
        )
