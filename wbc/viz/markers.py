"""Meshcat marker shapes for the overlays, and the small transforms they need.

A marker is a node ``<path>/shape`` (or a few children) whose static transform
holds the shape's own axes; the overlay poses ``<path>``. Markers are drawn
through the robot: no depth test, and transparent, so three.js draws them after
the opaque meshes.
"""

from __future__ import annotations

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin

#: Cylinders in meshcat (three.js) run along y; URDF / coal cylinders along z.
R_Y_TO_Z = np.array([[1, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=float)


def transform(p: np.ndarray | list[float], R: np.ndarray | None = None) -> np.ndarray:
    """Homogeneous transform, shape (4, 4), from a position [m] (3,) and a rotation (3, 3)."""
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=float)[:3]
    if R is not None:
        T[:3, :3] = R
    return T


def rot_z_to(d: np.ndarray) -> np.ndarray:
    """A rotation, shape (3, 3), taking +z to the unit vector ``d`` shape (3,)."""
    z = np.array([0.0, 0.0, 1.0])
    v, c = np.cross(z, d), float(np.dot(z, d))
    if c < -1.0 + 1e-9:
        return np.diag([1.0, -1.0, -1.0])
    vx = pin.skew(v)
    return np.eye(3) + vx + vx @ vx / (1.0 + c)


def yaw_matrix(yaw: float) -> np.ndarray:
    """Rotation about the world z axis by ``yaw`` [rad], shape (3, 3)."""
    c, s = np.cos(yaw), np.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def marker(
    vis: meshcat.Visualizer,
    path: str,
    geometry: g.Geometry,
    color: int,
    T_shape: np.ndarray | None = None,
    opacity: float = 1.0,
) -> None:
    """A shape at ``path/shape`` in colour 0xRRGGBB, its own axes in ``T_shape`` (4, 4)."""
    node = vis[f"{path}/shape"]
    material = g.MeshLambertMaterial(
        color=color, opacity=opacity, transparent=True, depthTest=False
    )
    node.set_object(geometry, material)
    if T_shape is not None:
        node.set_transform(T_shape)


def triad(vis: meshcat.Visualizer, path: str, length: float = 0.12) -> None:
    """Three bars along x, y, z (red, green, blue) of ``length`` [m] from the origin."""
    for axis, color in enumerate((0xFF0000, 0x00C000, 0x0000FF)):
        size = [0.006, 0.006, 0.006]
        size[axis] = length
        offset = np.zeros(3)
        offset[axis] = 0.5 * length
        node = vis[f"{path}/{'xyz'[axis]}"]
        material = g.MeshBasicMaterial(color=color, transparent=True, depthTest=False)
        node.set_object(g.Box(size), material)
        node.set_transform(transform(offset))


def label(vis: meshcat.Visualizer, path: str, text: str, size: float = 0.6) -> None:
    """``text`` on two vertical boards of ``size`` [m], readable from +x and from -x."""
    texture = g.GenericTexture(
        {"type": "_text", "text": text, "font_size": 64, "font_face": "sans-serif"}
    )
    material = g.MeshBasicMaterial(map=texture, transparent=True, side=0, depthTest=False)
    # single-sided boards facing +x and -x; three.js draws the texture upright along
    # the box's local y, which the rotations turn to world z
    upright = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)
    turn = np.diag([-1.0, -1.0, 1.0])  # half a turn about z
    for face, R in (("front", upright), ("back", turn @ upright)):
        node = vis[f"{path}/{face}"]
        node.set_object(g.Box([0.002, size, size]), material)
        node.set_transform(transform(np.zeros(3), R))
