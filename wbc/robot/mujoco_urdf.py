"""From a URDF to an ``MjSpec``: the compiler settings, mesh paths, frames and bodies.

Helpers of :func:`wbc.robot.mujoco_model.build_mujoco`.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pinocchio as pin

from wbc.errors import SimulationError
from wbc.robot.assets import package_dirs, resolve_package_uri
from wbc.robot.model import Robot

#: Collision bit masks. Robot geoms have ``contype=2, conaffinity=1`` and world geoms
#: ``contype=1, conaffinity=3`` (:mod:`wbc.robot.mujoco_world`): robot-world and world-world
#: pairs collide (``contype_a & conaffinity_b``), robot-robot pairs do not (``2 & 1 == 0``).
ROBOT_CONTYPE, ROBOT_CONAFFINITY = 2, 1

_COMPILER = (
    '<mujoco><compiler fusestatic="false" discardvisual="{discard}" balanceinertia="false" '
    'inertiafromgeom="false" boundmass="0" boundinertia="0" strippath="false" '
    'autolimits="true" angle="radian"/></mujoco>'
)


def urdf_text(robot: Robot, visual: bool) -> str:
    """The URDF with absolute mesh paths and the MuJoCo compiler settings inserted."""
    text = robot.urdf_path.read_text()
    package_dirs()

    def absolute(match: re.Match[str]) -> str:
        path = resolve_package_uri(match.group(1))
        if not path.is_file():
            raise SimulationError(f"mesh not found: {match.group(1)} -> {path}")
        return f'filename="{path}"'

    text = re.sub(r'filename="(package://[^"]+)"', absolute, text)
    text = re.sub(r"<mujoco>.*?</mujoco>", "", text, flags=re.DOTALL)
    compiler = _COMPILER.format(discard="false" if visual else "true")
    text, count = re.subn(r"(<robot\b[^>]*>)", r"\1" + compiler, text, count=1)
    if count != 1:
        raise SimulationError(f"{robot.urdf_path}: no <robot> element")
    return text


def hand_collisions(robot: Robot, spec: mujoco.MjSpec, bodies: dict[str, mujoco.MjsBody]) -> None:
    """Give a hand link without collision geometry its visual mesh (convex hull) to grasp with.

    The G1 URDF's rubber hands have none; a box could not be squeezed by friction.
    """
    root = ET.fromstring(robot.urdf_path.read_text())
    links = {link.get("name"): link for link in root.iter("link")}
    for role in ("left_hand", "right_hand"):
        name, _ = body_of_frame(robot, set(bodies), robot.frame(role))
        body = bodies[name]
        if any(g.contype or g.conaffinity for g in body.geoms) or name not in links:
            continue
        for i, visual in enumerate(links[name].iter("visual")):
            mesh = visual.find("geometry/mesh")
            if mesh is None or not mesh.get("filename"):
                continue
            origin = visual.find("origin")
            xyz = [0.0, 0.0, 0.0] if origin is None else origin.get("xyz", "0 0 0").split()
            rpy = [0.0, 0.0, 0.0] if origin is None else origin.get("rpy", "0 0 0").split()
            R = pin.rpy.rpyToMatrix(*(float(a) for a in rpy))
            mesh_name = f"{name}_grasp_hull_{i}"
            spec.add_mesh(name=mesh_name, file=str(resolve_package_uri(mesh.get("filename", ""))))
            geom = body.add_geom(
                name=mesh_name,
                type=mujoco.mjtGeom.mjGEOM_MESH,
                meshname=mesh_name,
                pos=[float(a) for a in xyz],
                quat=quat_wxyz(R),
                contype=ROBOT_CONTYPE,
                conaffinity=ROBOT_CONAFFINITY,
                group=3,
            )
            geom.mass = 0.0


def body_of_frame(robot: Robot, body_names: set[str], frame: str) -> tuple[str, pin.SE3]:
    """The MuJoCo body holding a Pinocchio frame, and the frame's pose in that body."""
    model = robot.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, robot.q_nominal)
    fid = robot.frame_id(frame)
    owner = fid
    while model.frames[owner].name not in body_names:
        if owner == 0:
            raise SimulationError(f"frame '{frame}' has no MuJoCo body among its parents")
        owner = model.frames[owner].parentFrame
    T_body_frame = data.oMf[owner].actInv(data.oMf[fid])
    return model.frames[owner].name, T_body_frame


def quat_wxyz(R: np.ndarray) -> list[float]:
    """MuJoCo quaternion (w, x, y, z) of a rotation matrix, shape (3, 3)."""
    q = pin.Quaternion(R)
    return [q.w, q.x, q.y, q.z]
