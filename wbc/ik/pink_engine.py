"""The same stack solved by pink (``pink.solve_ik``), for benchmarks.

pink has one weighted level plus equality constraints: contacts become pink
equality constraints, every task a weighted pink task with cost
``sqrt(weight * level_scale ** k)`` (pink squares costs), masks become zero
costs on the masked axes. Like the placo engine, an augmented CoM target is
converted to a robot-CoM target with the current object point. Joint and
velocity limits map to ``ConfigurationLimit`` and ``VelocityLimit``; pink has no
support-polygon limit (the constraint is skipped).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pinocchio as pin

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration
from wbc.ik.constraints import Contact, JointLimits, SupportPolygon, VelocityLimits
from wbc.ik.payload import augmented_com
from wbc.ik.stack import Stack
from wbc.ik.task import Task
from wbc.ik.tasks import (
    CoMTask,
    DampingTask,
    OrientationTask,
    PoseTask,
    PositionTask,
    PostureTask,
    WaistTask,
)
from wbc.robot import Robot


def _costs(cost: float, mask: np.ndarray | None, start: int) -> np.ndarray:
    if mask is None:
        return np.full(3, cost)
    return cost * mask[start : start + 3].astype(float)


class PinkEngine:
    """Solve a :class:`Stack` with pink; ``solve(q, dt)`` like :class:`TaskPrioritySolver`.

    Args:
        robot: the robot (wbc's Pinocchio model, extra frames included).
        stack: the stack; task targets are read every tick.
        solver: qpsolvers backend pink uses.
        level_scale: weight factor between consecutive levels.
    """

    def __init__(
        self, robot: Robot, stack: Stack, *, solver: str = "proxqp", level_scale: float = 1e-3
    ) -> None:
        import pink
        from pink import limits, tasks

        self._pink, self._tasks_mod, self._limits_mod = pink, tasks, limits
        self.robot = robot
        self.stack = stack
        self.solver = solver
        self.level_scale = level_scale
        self.tasks: list[Any] = []
        self.constraints: list[Any] = []
        self.limits: list[Any] = []
        self._sync: list[Callable[[Configuration], None]] = []
        self._cfg = Configuration(robot)
        self._built = False

    def _build(self) -> None:
        T, L = self._tasks_mod, self._limits_mod
        model = self.robot.model
        for c in self.stack.constraints:
            if isinstance(c, Contact):
                for _, fid in c.frames:
                    task = T.FrameTask(model.frames[fid].name, 1.0, 1.0)
                    task.set_target(pin.SE3(c.placements[fid]))
                    self.constraints.append(task)
            elif isinstance(c, JointLimits):
                self.limits.append(L.ConfigurationLimit(model, config_limit_gain=c.gain))
            elif isinstance(c, VelocityLimits):
                vmax = np.array(model.velocityLimit, dtype=float)
                vmax[6 + c.joints] = c.vmax
                self.limits.append(L.VelocityLimit(model, vmax))
            elif not isinstance(c, SupportPolygon):
                raise ConfigError(f"pink engine has no equivalent of constraint '{c.name}'")
        for k, level in enumerate(self.stack.levels):
            for t in level:
                self._add_task(t, float(np.sqrt(t.weight * self.level_scale**k)))

    def _add_task(self, t: Task, cost: float) -> None:
        T = self._tasks_mod
        model = self.robot.model
        if isinstance(t, CoMTask):
            task = T.ComTask(_costs(cost, t.mask, 0), gain=t.gain)
            self._sync.append(lambda cfg: task.set_target(self._com_target(t, cfg)))
        elif isinstance(t, PoseTask):
            name = model.frames[t.frame_id].name
            task = T.FrameTask(name, _costs(cost, t.mask, 0), _costs(cost, t.mask, 3), gain=t.gain)
            self._sync.append(lambda cfg: task.set_target(t.target))
        elif isinstance(t, PositionTask | WaistTask):
            name = model.frames[t.frame_id].name
            task = T.FrameTask(name, _costs(cost, t.mask, 0), 0.0, gain=t.gain)

            def sync_position(cfg: Configuration, t: Any = t, task: Any = task) -> None:
                target = pin.SE3(cfg.T_world_frame(t.frame_id))
                target.translation = t.target + t.offset if isinstance(t, WaistTask) else t.target
                task.set_target(target)

            self._sync.append(sync_position)
        elif isinstance(t, OrientationTask):
            name = model.frames[t.frame_id].name
            task = T.FrameTask(name, 0.0, _costs(cost, t.mask, 0), gain=t.gain)

            def sync_orientation(cfg: Configuration, t: Any = t, task: Any = task) -> None:
                task.set_target(pin.SE3(t.target, cfg.T_world_frame(t.frame_id).translation))

            self._sync.append(sync_orientation)
        elif isinstance(t, PostureTask):
            task = T.PostureTask(cost, gain=t.gain)

            def sync_posture(cfg: Configuration, t: Any = t, task: Any = task) -> None:
                q = np.array(self.robot.q_nominal)
                q[7 + t.joints] = t.target
                task.set_target(q)

            self._sync.append(sync_posture)
        elif isinstance(t, DampingTask):
            task = T.DampingTask(cost)
        else:
            raise ConfigError(f"pink engine has no equivalent of task '{t.name}'")
        self.tasks.append(task)

    def _com_target(self, t: CoMTask, cfg: Configuration) -> np.ndarray:
        assert t.target is not None
        target = t.target + t.offset
        if not t.augmented or t.payload.mass <= 0.0:
            return target
        c_aug, _ = augmented_com(cfg, t.payload)
        # shift the robot-CoM target by the current offset between both CoMs
        return target - (c_aug - cfg.com())

    def solve(self, q: np.ndarray, dt: float) -> np.ndarray:
        """Joint velocity [shape (nv,)] pink computes for this tick from ``q`` [shape (nq,)]."""
        if not self._built:
            self._build()
            self._built = True
        configuration = self._pink.Configuration(
            self.robot.model, self._cfg.data, q, copy_data=False
        )
        if self._sync:
            self._cfg.update(q)
            for sync in self._sync:
                sync(self._cfg)
        return np.asarray(
            self._pink.solve_ik(
                configuration,
                self.tasks,
                dt,
                solver=self.solver,
                limits=self.limits,
                constraints=self.constraints or None,
                safety_break=False,
            )
        )
