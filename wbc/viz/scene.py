"""The meshcat scene: the robot's meshes, the floor, the stands and the box.

:class:`RobotScene` loads the robot's *visual* geometry (Pinocchio's geometry
model of the URDF, meshes from ``example-robot-data``) under ``robot/`` and
poses one node per geometry from a configuration. :class:`WorldScene` draws the
floor, the stands and the box of a scenario's ``world:`` section under
``world/``. Mesh scale and primitive axes are baked into a static child node
``.../shape`` so that the per-frame pose of a node is always rigid (meshcat
animations interpolate position and quaternion).
"""

from __future__ import annotations

from pathlib import Path

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin

from wbc.robot.assets import package_dirs
from wbc.robot.model import Robot
from wbc.robot.world import WorldConfig
from wbc.viz.markers import R_Y_TO_Z
from wbc.viz.sink import Sink


def rgb(color: np.ndarray | tuple[float, float, float]) -> int:
    """Colour as the 0xRRGGBB integer meshcat wants, from RGB in [0, 1]."""
    r, gr, b = (round(255 * float(c)) for c in list(color)[:3])
    return (r << 16) | (gr << 8) | b


def _shape(geometry_object: pin.GeometryObject) -> tuple[g.Geometry, np.ndarray] | None:
    """Meshcat geometry and the static transform of its ``shape`` node, or None if unknown."""
    path = geometry_object.meshPath
    scale = np.diag([*np.asarray(geometry_object.meshScale, dtype=float), 1.0])
    suffix = Path(path).suffix.lower()
    if suffix == ".stl":
        return g.StlMeshGeometry.from_file(path), scale
    if suffix == ".dae":
        return g.DaeMeshGeometry.from_file(path), scale
    if suffix == ".obj":
        return g.ObjMeshGeometry.from_file(path), scale
    shape = geometry_object.geometry
    kind = type(shape).__name__
    if kind == "Box":
        return g.Box(2.0 * np.asarray(shape.halfSide)), np.eye(4)
    if kind == "Sphere":
        return g.Sphere(shape.radius), np.eye(4)
    if kind in ("Cylinder", "Capsule"):
        return g.Cylinder(2.0 * shape.halfLength, shape.radius), R_Y_TO_Z
    return None


class RobotScene:
    """The robot's visual meshes under ``<root>/``, posed from a configuration.

    Attributes:
        robot: the robot.
        root: meshcat path of the robot's folder.
        nodes: meshcat paths of the posed geometry nodes, one per drawn geometry.
    """

    def __init__(self, robot: Robot, root: str = "robot") -> None:
        self.robot = robot
        self.root = root
        self.geometry_model = pin.buildGeomFromUrdf(
            robot.model, str(robot.urdf_path), pin.GeometryType.VISUAL, package_dirs=package_dirs()
        )
        self.geometry_data = self.geometry_model.createData()
        self.data = robot.new_data()
        self._drawn: list[tuple[int, str]] = []

    @property
    def nodes(self) -> list[str]:
        return [path for _, path in self._drawn]

    def load(self, vis: meshcat.Visualizer) -> None:
        """Send the meshes (once; they are large)."""
        self._drawn = []
        for i, obj in enumerate(self.geometry_model.geometryObjects):
            shape = _shape(obj)
            if shape is None:
                continue
            geometry, T_shape = shape
            path = f"{self.root}/{obj.name}"
            color = np.asarray(obj.meshColor, dtype=float)
            material = g.MeshPhongMaterial(color=rgb(color), opacity=float(color[3]))
            vis[f"{path}/shape"].set_object(geometry, material)
            vis[f"{path}/shape"].set_transform(T_shape)
            self._drawn.append((i, path))

    def update(self, sink: Sink, q: np.ndarray) -> pin.Data:
        """Pose every geometry node from configuration ``q`` shape (nq,); returns the FK data."""
        model = self.robot.model
        pin.framesForwardKinematics(model, self.data, q)
        pin.updateGeometryPlacements(model, self.data, self.geometry_model, self.geometry_data)
        for i, path in self._drawn:
            sink.pose(path, self.geometry_data.oMg[i].homogeneous)
        return self.data


class WorldScene:
    """Floor tile, stands and the box under ``<root>/``; the box is posed per frame."""

    BOX_COLOR = 0xC8924B  # cardboard
    STAND_COLOR = 0x8C8C8C
    FLOOR_COLOR = 0xE6E6E6

    def __init__(self, world: WorldConfig | None, root: str = "world") -> None:
        self.world = world if world is not None else WorldConfig()
        self.root = root

    @property
    def box_node(self) -> str | None:
        return f"{self.root}/box" if self.world.object is not None else None

    def load(self, vis: meshcat.Visualizer) -> None:
        floor = vis[f"{self.root}/floor"]
        floor.set_object(g.Box([6.0, 6.0, 0.01]), g.MeshLambertMaterial(color=self.FLOOR_COLOR))
        floor.set_transform(_translation([0.0, 0.0, -0.005]))
        for stand in self.world.stands:
            node = vis[f"{self.root}/stands/{stand.name}"]
            node.set_object(g.Box(list(stand.size)), g.MeshLambertMaterial(color=self.STAND_COLOR))
            T = _translation(stand.position)
            T[:3, :3] = pin.rpy.rpyToMatrix(0.0, 0.0, stand.yaw)
            node.set_transform(T)
        obj = self.world.object
        if obj is not None:
            box = vis[f"{self.root}/box"]
            box.set_object(g.Box(list(obj.size)), g.MeshLambertMaterial(color=self.BOX_COLOR))
            T = _translation(obj.position)
            T[:3, :3] = pin.rpy.rpyToMatrix(0.0, 0.0, obj.yaw)
            box.set_transform(T)

    def update(self, sink: Sink, box_pose: np.ndarray | None) -> None:
        """Pose the box, shape (4, 4) (ignored when the world has no box)."""
        if self.box_node is not None and box_pose is not None:
            sink.pose(self.box_node, box_pose)


def _translation(p: tuple[float, float, float] | np.ndarray | list[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = np.asarray(p, dtype=float)
    return T
