"""The same stack solved by placo's ``KinematicsSolver``, for comparison and benchmarks.

placo has two priorities, hard and soft: contacts become hard equality tasks, level 0
tasks hard too (or soft with weight ``top_weight * task.weight`` when ``top_weight`` is
given), level ``k >= 1`` tasks soft with weight ``task.weight * level_scale ** (k - 1)``.
Targets and weights are read from the wbc task objects every tick, so one script drives
both engines with the same targets; held joints (``held_joints``) are masked out.

Differences (by construction, not by bug): placo has no augmented CoM, so an
augmented CoM target is converted to a robot-CoM target each tick with the
current object point, ``c* = ((M + m) c~* - m p_o) / M``; placo's support-polygon
constraint acts on the robot CoM; frames that wbc adds to the model (e.g. the
grasp frames) are written into a copy of the URDF as massless fixed links (placo cannot
add frames after loading).
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration
from wbc.ik.constraints import Contact, HeldJoints, JointLimits, SupportPolygon, VelocityLimits
from wbc.ik.payload import Payload
from wbc.ik.stack import Stack
from wbc.ik.task import Task
from wbc.ik.tasks import (
    AxisAlignTask,
    CoMTask,
    DampingTask,
    OrientationTask,
    PoseTask,
    PositionTask,
    PostureTask,
    RelativePoseTask,
    WaistTask,
)
from wbc.robot import Robot

_AXES = "xyz"


def _axes(mask: np.ndarray | None, start: int = 0) -> str:
    if mask is None:
        return _AXES
    return "".join(a for a, keep in zip(_AXES, mask[start : start + 3], strict=True) if keep)


def urdf_with_extra_frames(robot: Robot) -> Path:
    """A copy of the robot's URDF, next to it, with its extra frames as fixed links."""
    text = robot.urdf_path.read_text()
    links = []
    for name, extra in robot.config.extra_frames.items():
        if f'link name="{name}"' in text:
            continue
        xyz = " ".join(f"{v:.9g}" for v in extra.xyz)
        rpy = " ".join(f"{v:.9g}" for v in extra.rpy)
        links.append(
            f'<link name="{name}"/><joint name="{name}_fixed" type="fixed">'
            f'<parent link="{extra.parent}"/><child link="{name}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/></joint>'
        )
    text = text.replace("</robot>", "\n".join(links) + "\n</robot>")
    # Next to the original so relative mesh paths still resolve.
    with tempfile.NamedTemporaryFile(
        "w", suffix=".urdf", prefix=".wbc_", dir=robot.urdf_path.parent, delete=False
    ) as f:
        f.write(text)
    return Path(f.name)


class PlacoEngine:
    """Solve a :class:`Stack` with placo; ``solve(q, dt)`` like :class:`TaskPrioritySolver`.

    Args:
        robot: the robot (its URDF is loaded into placo).
        stack: the stack; its task targets are read every tick.
        level_scale: weight factor between consecutive soft levels.
        top_weight: None: level 0 is hard; else its tasks are soft with this factor.
    """

    def __init__(
        self,
        robot: Robot,
        stack: Stack,
        *,
        level_scale: float = 1e-3,
        top_weight: float | None = None,
    ) -> None:
        import placo

        self.robot = robot
        self.stack = stack
        path = urdf_with_extra_frames(robot)  # placo cannot add frames after loading
        try:
            self.placo = placo.RobotWrapper(str(path), placo.Flags.ignore_collisions)
        finally:
            path.unlink(missing_ok=True)
        if list(self.placo.model.names) != list(robot.model.names):
            raise ConfigError(
                "placo's model has other joints than wbc's", file=str(robot.urdf_path)
            )
        self.solver = placo.KinematicsSolver(self.placo)
        self.solver.mask_fbase(False)
        self.solver.enable_joint_limits(False)
        self.solver.enable_velocity_limits(False)
        self._names = set(self.placo.frame_names())
        self._sync: list[Callable[[], None]] = []
        self._polygons: list[tuple[Any, SupportPolygon]] = []
        self._initialized = False
        self.level_scale = level_scale
        self.top_weight = top_weight
        #: (wbc task, placo task, priority, level factor, frame task?, last weight)
        self._weights: list[list[Any]] = []
        self._held: HeldJoints | None = None
        self._masked: set[str] = set()

    def _build(self) -> None:
        self.placo.state.q = self.robot.q_nominal.copy()
        for c in self.stack.constraints:
            self._add_constraint(c)
        for k, level in enumerate(self.stack.levels):
            factor = self.level_scale ** max(k - 1, 0)
            hard = k == 0 and self.top_weight is None
            if k == 0 and self.top_weight is not None:
                factor = self.top_weight
            for task in level:
                self._add_task(task, "hard" if hard else "soft", task.weight * factor, factor)

    def _frame(self, frame_id: int) -> tuple[str, pin.SE3]:
        """placo frame name for a wbc frame, and ``T_frame_placoframe`` (identity if the same)."""
        frame = self.robot.model.frames[frame_id]
        if frame.name in self._names:
            return frame.name, pin.SE3.Identity()
        parent = self.robot.model.frames[frame.parentFrame]
        T_parent_frame = parent.placement.actInv(frame.placement)
        return parent.name, T_parent_frame.inverse()

    def _add_constraint(self, c: Any) -> None:
        if isinstance(c, Contact):
            for label, fid in c.frames:
                name, T_f_p = self._frame(fid)
                ref = c.placements[fid] * T_f_p
                task = self.solver.add_frame_task(name, ref.homogeneous)
                task.configure(f"{c.name}_{label}", "hard", 1.0, 1.0)
        elif isinstance(c, JointLimits):
            self.solver.enable_joint_limits(True)
        elif isinstance(c, VelocityLimits):
            self.solver.enable_velocity_limits(True)
            for j, vmax in zip(c.joints, c.vmax, strict=True):
                self.placo.set_velocity_limit(self.robot.joint_names[j], float(vmax))
        elif isinstance(c, HeldJoints):
            self._held = c
        elif isinstance(c, SupportPolygon):
            cons = self.solver.add_com_polygon_constraint([np.zeros(2)] * 3, c.margin)
            cons.configure(c.name, "hard", 1.0)
            self._polygons.append((cons, c))
        else:
            raise ConfigError(f"placo engine has no equivalent of constraint '{c.name}'")

    def _add_task(self, t: Task, priority: str, weight: float, factor: float = 1.0) -> None:
        task = self._placo_task(t, priority, weight)
        if task is not None:
            frame = isinstance(t, PoseTask | RelativePoseTask)
            self._weights.append([t, task, priority, factor, frame, weight])

    def _placo_task(self, t: Task, priority: str, weight: float) -> Any:
        s = self.solver
        if isinstance(t, CoMTask):
            task = s.add_com_task(np.zeros(3))
            task.configure(t.name, priority, weight)
            task.mask.set_axises(_axes(t.mask))
            self._sync.append(lambda: setattr(task, "target_world", self._com_target(t)))
        elif isinstance(t, PoseTask):
            name, T_f_p = self._frame(t.frame_id)
            task = s.add_frame_task(name, np.eye(4))
            task.configure(t.name, priority, weight, weight)
            task.position().mask.set_axises(_axes(t.mask, 0))
            task.orientation().mask.set_axises(_axes(t.mask, 3), "world")
            self._sync.append(
                lambda: setattr(task, "T_world_frame", (t.target * T_f_p).homogeneous)
            )
        elif isinstance(t, PositionTask | WaistTask):
            name, T_f_p = self._frame(t.frame_id)
            task = s.add_position_task(name, np.zeros(3))
            task.configure(t.name, priority, weight)
            task.mask.set_axises(_axes(t.mask))
            offset = T_f_p.translation

            def sync_position(
                t: Any = t, task: Any = task, offset: np.ndarray = offset, name: str = name
            ) -> None:
                target = t.target + t.offset if isinstance(t, WaistTask) else t.target
                R = self.placo.get_T_world_frame(name)[:3, :3]
                task.target_world = target + R @ offset

            self._sync.append(sync_position)
        elif isinstance(t, OrientationTask):
            name, T_f_p = self._frame(t.frame_id)
            task = s.add_orientation_task(name, np.eye(3))
            task.configure(t.name, priority, weight)
            task.mask.set_axises(_axes(t.mask), "world")
            self._sync.append(lambda: setattr(task, "R_world_frame", t.target @ T_f_p.rotation))
        elif isinstance(t, RelativePoseTask):
            a, T_a = self._frame(t.frame_a_id)
            b, T_b = self._frame(t.frame_b_id)
            task = s.add_relative_frame_task(a, b, np.eye(4))
            task.configure(t.name, priority, weight, weight)
            self._sync.append(
                lambda: setattr(task, "T_a_b", (T_a.inverse() * t.target * T_b).homogeneous)
            )
        elif isinstance(t, PostureTask):
            task = s.add_joints_task()
            task.configure(t.name, priority, weight)
            names = t.joint_names
            self._sync.append(
                lambda: task.set_joints(dict(zip(names, map(float, t.target), strict=True)))
            )
        elif isinstance(t, AxisAlignTask):
            name, T_f_p = self._frame(t.frame_id)
            axis = T_f_p.rotation.T @ t.axis  # the axis in the placo frame's coordinates
            task = s.add_axisalign_task(name, axis, np.array([0.0, 0.0, 1.0]))
            task.configure(t.name, priority, weight)

            def sync_axis(t: Any = t, task: Any = task, name: str = name) -> None:
                if t.target is not None:
                    task.targetAxis_world = t.target
                task.axis_frame = self._frame(t.frame_id)[1].rotation.T @ t.axis

            self._sync.append(sync_axis)
        elif isinstance(t, DampingTask):
            s.add_regularization_task(t.weight)
            return None
        else:
            raise ConfigError(f"placo engine has no equivalent of task '{t.name}'")
        return task

    def _com_target(self, t: CoMTask) -> np.ndarray:
        assert t.target is not None
        p: Payload = t.payload
        target = t.target + t.offset
        if not t.augmented or p.mass <= 0.0:
            return target
        M = self.robot.mass
        if p.frame_id is None:
            p_o = np.asarray(p.point, dtype=float)
        else:
            name, T_f_p = self._frame(p.frame_id)
            T = pin.SE3(self.placo.get_T_world_frame(name)) * T_f_p.inverse()
            p_o = T.act(np.asarray(p.point, dtype=float))
        return ((M + p.mass) * target - p.mass * p_o) / M

    def solve(self, q: np.ndarray, dt: float) -> np.ndarray:
        """Joint velocity [shape (nv,)] placo computes for this tick from ``q`` [shape (nq,)]."""
        if not self._initialized:
            cfg = Configuration(self.robot, q)  # targets left unset: the first tick's
            for task in self.stack.tasks:
                task.initialize(cfg)
            for constraint in self.stack.constraints:
                constraint.initialize(cfg)
            self._build()
            self._initialized = True
        self.solver.dt = dt
        self.placo.state.q = np.array(q, dtype=float)
        self.placo.update_kinematics()
        for sync in self._sync:
            sync()
        for entry in self._weights:  # weights changed by the caller since the last tick
            t, task, priority, factor, frame, last = entry
            weight = t.weight * factor
            if weight != last:
                args = (weight, weight) if frame else (weight,)
                task.configure(t.name, priority, *args)
                entry[5] = weight
        if self._held is not None:
            held = {self.robot.joint_names[j] for j in self._held.joints}
            for name in held - self._masked:
                self.solver.mask_dof(name)
            for name in self._masked - held:
                self.solver.unmask_dof(name)
            self._masked = held
        for cons, c in self._polygons:
            # placo wants the polygon clockwise; wbc builds it counter-clockwise
            hull = c.polygon(_Placed(self))  # type: ignore[arg-type]
            if len(c.soles) == 1 < len(c.frames) and c.single_support == "off":
                hull = np.array([[-1e3, -1e3], [1e3, -1e3], [1e3, 1e3], [-1e3, 1e3]])
            cons.polygon = [np.array(p) for p in hull[::-1]]
        return np.array(self.solver.solve(False)) / dt


class _Placed:
    """Adapter giving :meth:`SupportPolygon.polygon` the placements of wbc frames from placo."""

    def __init__(self, engine: PlacoEngine) -> None:
        self._engine = engine

    def T_world_frame(self, frame_id: int) -> pin.SE3:
        name, T_f_p = self._engine._frame(frame_id)
        return pin.SE3(self._engine.placo.get_T_world_frame(name)) * T_f_p.inverse()
