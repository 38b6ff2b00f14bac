"""Debugging overlays: meshcat nodes under ``overlays/``, each toggleable in the tree.

=============================  ==================================================
node                           what it shows
=============================  ==================================================
``overlays/com``               robot CoM (red sphere) and ``com_floor``, its floor
                               projection (red disc)
``overlays/com_augmented``     CoM of robot + object (green sphere), ``..._floor``
``overlays/zmp_measured``      ZMP from the ankle sensors (magenta disc)
``overlays/zmp_reference``     ZMP the controller aims at (yellow ring-sized disc)
``overlays/support_polygon``   support polygon edges on the floor (green)
``overlays/wrenches/<sensor>`` force the robot receives at the sensor: arrow,
                               length ``|f| * scale``, one colour per sensor
``overlays/footsteps/<k>``     planned sole rectangles (blue left, red right)
``overlays/targets/<task>``    target pose of each frame task (RGB triad)
``overlays/phase/<name>``      current phase name, above the robot
``overlays/ik``                the IK's debugging panel (text in the top-left
                               corner of the page: :mod:`wbc.viz.ik_panel`)
=============================  ==================================================

Every per-frame change is a pose, a scale, a visibility or a text, so the same code
drives a live session (:class:`~wbc.viz.sink.LiveSink`) and a replay animation
(:class:`~wbc.viz.sink.AnimationSink`). Sets that vary (footsteps, support
polygon edges, targets, phase labels) are pools of nodes created once;
unused members shrink to nothing.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import meshcat
import meshcat.geometry as g
import numpy as np
import pinocchio as pin

from wbc.robot.model import Robot
from wbc.viz.frame import SENSORS, VizFrame
from wbc.viz.ik_panel import NODE as IK_NODE
from wbc.viz.ik_panel import PROPERTY, panel_text
from wbc.viz.markers import R_Y_TO_Z, label, marker, rot_z_to, transform, triad, yaw_matrix
from wbc.viz.sink import Sink

_T, _yaw = transform, yaw_matrix

#: Scalar "hidden" scale: three.js cannot invert a zero scale.
TINY = 1e-6
HIDDEN = np.full(3, TINY)
ONES = np.ones(3)
ROOT = "overlays"
#: Colour of each sensor's arrow (0xRRGGBB).
SENSOR_COLORS = {
    "left_wrist": 0xFF7F0E,
    "right_wrist": 0xD62728,
    "left_ankle": 0x1F77B4,
    "right_ankle": 0x17BECF,
}
#: Arrow length per newton [m/N]: hands carry tens of N, feet hundreds.
SENSOR_SCALES = {
    "left_wrist": 0.004,
    "right_wrist": 0.004,
    "left_ankle": 0.001,
    "right_ankle": 0.001,
}
POLYGON_EDGES = 12  # the hull of two rectangles has at most 8 vertices
ARROW_RADIUS = 0.008  # [m]
HEAD_LENGTH = 0.04  # [m]
LABEL_HEIGHT = 0.1  # [m] label centre above twice the CoM height
FLOOR_Z = 0.002  # [m] floor marks sit just above the floor tile


#: Every overlay of the issue, as meshcat paths under the visualizer root (tests check them).
OVERLAY_NODES = (
    "com",
    "com_floor",
    "com_augmented",
    "com_augmented_floor",
    "zmp_measured",
    "zmp_reference",
    "support_polygon",
    "wrenches/left_wrist",
    "wrenches/right_wrist",
    "wrenches/left_ankle",
    "wrenches/right_ankle",
    "footsteps",
    "targets",
    "phase",
)


@dataclass
class Overlays:
    """The overlay nodes of one robot; :meth:`load` creates them, :meth:`update` poses them.

    Attributes:
        robot: the robot (sensor frames, sole size).
        phases: phase names that have a label node.
        targets: frame-task names that have a triad node.
        n_footsteps: size of the footstep pool.
    """

    robot: Robot
    phases: list[str] = field(default_factory=list)
    targets: list[str] = field(default_factory=list)
    n_footsteps: int = 0
    _vis: meshcat.Visualizer | None = None

    def load(self, vis: meshcat.Visualizer, frames: Sequence[VizFrame] = ()) -> None:
        """Create the fixed nodes, and pool members for what ``frames`` use."""
        self._vis = vis
        self._marker("com", g.Sphere(0.035), 0xE41A1C)
        self._marker("com_floor", g.Cylinder(0.004, 0.035), 0xE41A1C, R_Y_TO_Z)
        self._marker("com_augmented", g.Sphere(0.035), 0x33A02C)
        self._marker("com_augmented_floor", g.Cylinder(0.004, 0.035), 0x33A02C, R_Y_TO_Z)
        self._marker("zmp_measured", g.Cylinder(0.006, 0.025), 0xD01CDB, R_Y_TO_Z)
        self._marker("zmp_reference", g.Cylinder(0.003, 0.045), 0xFFD700, R_Y_TO_Z, opacity=0.8)
        for k in range(POLYGON_EDGES):
            self._marker(f"support_polygon/{k}", g.Box([1.0, 0.008, 0.004]), 0x2CA02C)
        for sensor in SENSORS:
            base = f"wrenches/{sensor}"
            color = SENSOR_COLORS[sensor]
            self._marker(f"{base}/shaft", g.Cylinder(1.0, ARROW_RADIUS), color)
            cone = g.Cylinder(HEAD_LENGTH, radiusTop=0.0, radiusBottom=2.5 * ARROW_RADIUS)
            self._marker(f"{base}/head", cone, color)
        for folder in ("footsteps", "targets", "phase"):
            # the folders exist (and can be toggled) even before they hold anything
            vis[f"{ROOT}/{folder}"].set_property("visible", True)
        # the panel's text property exists before an animation's string track binds to it
        vis[IK_NODE].set_property(PROPERTY, "")
        for frame in frames:
            self.ensure(frame)

    def ensure(self, frame: VizFrame) -> None:
        """Create pool members that ``frame`` needs and that do not exist yet."""
        for name in frame.targets:
            if name not in self.targets:
                self.targets.append(name)
                triad(self._vis, f"{ROOT}/targets/{name}")
        if frame.phase and frame.phase not in self.phases:
            self.phases.append(frame.phase)
            label(self._vis, f"{ROOT}/phase/{frame.phase}", frame.phase)
        sole = self.robot.config.sole
        while self.n_footsteps < len(frame.footsteps):
            # one rectangle per side; visibility picks the side of the step
            for side, color in (("left", 0x1F77B4), ("right", 0xD62728)):
                box = g.Box([sole.length, sole.width, 0.003])
                self._marker(f"footsteps/{self.n_footsteps}/{side}", box, color, opacity=0.5)
            self.n_footsteps += 1

    def update(self, sink: Sink, frame: VizFrame, data: pin.Data) -> None:
        """Pose every overlay for ``frame``; ``data`` holds the frame placements of ``frame.q``."""
        if self._vis is not None:
            self.ensure(frame)
        self._point(sink, "com", frame.com)
        self._point(sink, "com_floor", _floor(frame.com))
        self._point(sink, "com_augmented", frame.com_augmented)
        self._point(sink, "com_augmented_floor", _floor(frame.com_augmented))
        self._point(sink, "zmp_measured", _floor(frame.zmp_measured))
        self._point(sink, "zmp_reference", _floor(frame.zmp_reference))
        self._polygon(sink, frame.support_polygon)
        for sensor, role in SENSORS.items():
            T = data.oMf[self.robot.frame_id(self.robot.frame(role))]
            self._arrow(sink, sensor, T.translation, frame.wrenches.get(sensor))
        for k in range(self.n_footsteps):
            path = f"{ROOT}/footsteps/{k}"
            if k < len(frame.footsteps):
                step = frame.footsteps[k]
                p = np.array([step.position[0], step.position[1], FLOOR_Z])
                sink.pose(path, _T(p, _yaw(step.yaw)), ONES)
                sink.visible(f"{path}/left", step.side == "left")
                sink.visible(f"{path}/right", step.side != "left")
            else:
                sink.pose(path, np.eye(4), HIDDEN)
        for name in self.targets:
            T_target = frame.targets.get(name)
            path = f"{ROOT}/targets/{name}"
            if T_target is None:
                sink.pose(path, np.eye(4), HIDDEN)
            else:
                sink.pose(path, np.asarray(T_target, dtype=float), ONES)
        # above the head: the CoM sits at roughly half the standing height
        top = np.array([frame.q[0], frame.q[1], 2.0 * frame.com[2] + LABEL_HEIGHT])
        for name in self.phases:
            sink.pose(f"{ROOT}/phase/{name}", _T(top), ONES if name == frame.phase else HIDDEN)
        sink.text(IK_NODE, panel_text(frame.ik, frame.t, frame.phase))

    def _marker(
        self,
        name: str,
        geometry: g.Geometry,
        color: int,
        T_shape: np.ndarray | None = None,
        opacity: float = 1.0,
    ) -> None:
        assert self._vis is not None  # load() sets it; internal invariant
        marker(self._vis, f"{ROOT}/{name}", geometry, color, T_shape, opacity)

    # --- per-frame poses -----------------------------------------------------------------

    def _point(self, sink: Sink, name: str, p: np.ndarray | None) -> None:
        path = f"{ROOT}/{name}"
        if p is None:
            sink.pose(path, np.eye(4), HIDDEN)
        else:
            sink.pose(path, _T(p), ONES)

    def _polygon(self, sink: Sink, vertices: np.ndarray) -> None:
        v = np.asarray(vertices, dtype=float).reshape(-1, 2)
        n = len(v) if len(v) >= 2 else 0
        for k in range(POLYGON_EDGES):
            path = f"{ROOT}/support_polygon/{k}"
            if k >= n:
                sink.pose(path, np.eye(4), HIDDEN)
                continue
            a, b = v[k], v[(k + 1) % n]
            d = b - a
            length = float(np.hypot(*d))
            mid = np.array([*(0.5 * (a + b)), FLOOR_Z])
            sink.pose(
                path,
                _T(mid, _yaw(float(np.arctan2(d[1], d[0])))),
                np.array([max(length, TINY), 1, 1]),
            )

    def _arrow(
        self, sink: Sink, sensor: str, origin: np.ndarray, wrench: np.ndarray | None
    ) -> None:
        base = f"{ROOT}/wrenches/{sensor}"
        force = None if wrench is None else np.asarray(wrench, dtype=float)[:3]
        norm = 0.0 if force is None else float(np.linalg.norm(force))
        if force is None or norm < 1e-6:
            sink.pose(base, _T(origin), HIDDEN)
            return
        length = norm * SENSOR_SCALES[sensor]
        sink.pose(base, _T(origin, rot_z_to(force / norm)), ONES)
        sink.pose(f"{base}/shaft", _T([0, 0, 0.5 * length]) @ R_Y_TO_Z, np.array([1, length, 1]))
        sink.pose(f"{base}/head", _T([0, 0, length + 0.5 * HEAD_LENGTH]) @ R_Y_TO_Z)


def _floor(p: np.ndarray | None) -> np.ndarray | None:
    if p is None:
        return None
    return np.array([float(p[0]), float(p[1]), FLOOR_Z])
