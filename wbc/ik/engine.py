"""The task-priority IK solver: one call per control tick.

solver = TaskPrioritySolver(robot, load_stack("reach", robot))
v = solver.solve(q, dt)                  # joint velocity, shape (nv,)
q_next = pin.integrate(robot.model, q, v * dt)
print(solver.report())
"""

from __future__ import annotations

import itertools
import math
import time
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration
from wbc.ik.hard import HardConstraints
from wbc.ik.hierarchy import Cascade, Level, LevelResult, Recorder
from wbc.ik.hqp import HierarchicalQP
from wbc.ik.solvers import QPSolver
from wbc.ik.stack import Stack
from wbc.ik.task import Task
from wbc.robot import Robot

#: how a :class:`TaskPrioritySolver` solves its levels
METHODS = ("hierarchical", "cascade")


@dataclass
class TaskReport:
    """One task's state after a tick: priority level, weight, error with units."""

    name: str
    type: str
    level: int
    weight: float
    gain: float
    error: np.ndarray
    units: list[str]

    @property
    def norm(self) -> float:
        return float(np.linalg.norm(self.error))


@dataclass
class Report:
    """Per-task errors and per-level results of the last tick."""

    tasks: list[TaskReport]
    levels: list[LevelResult]
    solve_time: float  # [s] whole tick

    def __str__(self) -> str:
        lines = [f"{'level':>5} {'task':<18} {'type':<14} {'weight':>9} {'|error|':>11}  unit"]
        for t in self.tasks:
            unit = "/".join(dict.fromkeys(t.units))
            lines.append(
                f"{t.level:>5} {t.name:<18} {t.type:<14} {t.weight:>9.3g} {t.norm:>11.3e}  {unit}"
            )
        lines.append(
            f"{'level':>5} {'method':<10} {'free':>5} {'rank':>5} {'residual':>11} {'time':>9}"
        )
        for lv in self.levels:
            lines.append(
                f"{lv.level:>5} {lv.method:<10} {lv.n_free:>5} {lv.rank:>5} {lv.residual:>11.3e} "
                f"{lv.solve_time * 1e6:>7.0f}us  active: {', '.join(lv.active) or '-'}"
            )
        return "\n".join(lines)


#: keys of levels' ``A`` (:attr:`Level.a_key`), unique in the process
_A_KEYS = itertools.count()


class _LevelRows:
    """One level's preallocated rows ``A`` (shape (m, nv)) and ``b`` (shape (m,)), the views
    each task writes into, and, for the tasks with a constant Jacobian, the weight their rows
    were last written with (NaN: not yet)."""

    def __init__(self, tasks: list[Task], nv: int) -> None:
        self.epoch = Task.layout_epoch
        self.tasks = list(tasks)
        sizes = [t.n_rows for t in tasks]
        stops = np.cumsum((0, *sizes)).tolist()
        m = stops[-1]
        self.A = np.zeros((m, nv))
        self.b = np.zeros(m)
        self.spans = [(t.name, stops[i], stops[i + 1]) for i, t in enumerate(tasks)]
        self.views = [
            (t, self.A[start:stop], self.b[start:stop])
            for t, (_, start, stop) in zip(tasks, self.spans, strict=True)
        ]
        self.written = [math.nan] * len(tasks)
        #: every task's A is constant: the level's A changes only when a weight does
        self.constant = bool(tasks) and all(t.constant_jacobian for t in tasks)
        self.key: int | None = None


class TaskPrioritySolver:
    """Strict task-priority differential IK over a :class:`Stack`.

    Args:
        robot: the robot.
        stack: levels of tasks and hard constraints.
        solver: QP backend name of the cascade (default: the stack's, usually ``"proxqp"``).
        method: ``"hierarchical"`` (all levels in one DAQP call, :class:`HierarchicalQP`)
            or ``"cascade"`` (exact, level by level, :class:`Cascade`); default the stack's.
            A recorder always uses the cascade (it records one QP per level).
        shortcut: skip the QP of levels whose least-squares optimum is feasible (exact).
        recorder: optional callback receiving each level's QP every tick.
        settings: backend settings passed to qpsolvers.
    """

    def __init__(
        self,
        robot: Robot,
        stack: Stack,
        solver: str | None = None,
        *,
        method: str | None = None,
        shortcut: bool = True,
        recorder: Recorder | None = None,
        **settings: Any,
    ) -> None:
        self.robot = robot
        self.stack = stack
        self.qp = QPSolver(solver or stack.solver, **settings)
        self.cascade = Cascade(self.qp, shortcut=shortcut, recorder=recorder)
        self.cascade.tags = {"robot": robot.name}
        self.method = method or stack.method
        if self.method not in METHODS:
            raise ConfigError(
                f"unknown IK method '{self.method}'",
                file=stack.source,
                key="method",
                choices=METHODS,
            )
        self.hqp = HierarchicalQP(self.qp) if self.method == "hierarchical" else None
        self.configuration = Configuration(robot)
        self.tick = 0
        self._initialized = False
        self._last: Report | None = None
        self._last_levels: list[LevelResult] = []
        self._last_rows: tuple[list[Level], float] | None = None
        self._last_time = 0.0
        # per level: its preallocated rows, reused while the tasks and their masks stay
        self._rows: dict[int, _LevelRows] = {}

    @property
    def tags(self) -> dict[str, Any]:
        """Tags given to recorded QPs (``robot``, ``scenario``, ``phase``); assign freely."""
        return self.cascade.tags

    @property
    def recorder(self) -> Recorder | None:
        return self.cascade.recorder

    @recorder.setter
    def recorder(self, value: Recorder | None) -> None:
        self.cascade.recorder = value

    def solve(self, q: np.ndarray, dt: float) -> np.ndarray:
        """Joint velocity for this tick [m/s, rad/s], shape (nv,).

        Args:
            q: current configuration, shape (nq,).
            dt: time step [s], > 0.

        Raises:
            InfeasibleQP: the hard constraints conflict (names the rows).
            QPError: the backend failed.
        """
        if dt <= 0.0:
            raise ValueError(f"dt must be > 0, got {dt}")
        t0 = time.perf_counter()
        cfg = self.configuration
        cfg.update(q)
        if not self._initialized:
            items: list[Any] = [*self.stack.tasks, *self.stack.constraints]
            for item in items:
                item.initialize(cfg)
            self._initialized = True
        hard = HardConstraints.assemble(self.stack.constraints, cfg, dt)
        levels = [self._stack_level(k, level, cfg, dt) for k, level in enumerate(self.stack.levels)]
        solver = self.hqp if self.hqp is not None and self.recorder is None else self.cascade
        v, self._last_levels = solver.solve(levels, hard, tick=self.tick)
        self._last_rows = (levels, dt)
        self.tick += 1
        self._last_time = time.perf_counter() - t0
        return v

    def _stack_level(self, k: int, tasks: list[Any], cfg: Configuration, dt: float) -> Level:
        """Level ``k``'s rows, written by each task into this solver's preallocated arrays.

        The arrays are overwritten next tick: a :class:`Level` is valid for one tick. The
        rows of a task with a constant Jacobian (posture, damping) are written only when its
        weight changes; then the level's ``a_key`` says whether its ``A`` changed.
        """
        rows = self._rows.get(k)
        if (
            rows is None
            or rows.epoch != Task.layout_epoch
            or rows.tasks != tasks  # (tasks compare by identity)
        ):
            rows = self._rows[k] = _LevelRows(tasks, cfg.nv)
        written = rows.written
        changed = False
        for i, (t, A, b) in enumerate(rows.views):
            w = t.weight
            if t.constant_jacobian and written[i] == w:  # A as the last tick left it
                if w != 0.0:
                    t.write_qp_vector(cfg, dt, b)
                continue
            if w == 0.0:  # a task switched off: zero rows, no kinematics
                A[:] = 0.0
                b[:] = 0.0
            else:
                t.write_qp_objective(cfg, dt, A, b)
            if t.constant_jacobian:
                written[i] = w
                changed = True
        if changed or rows.key is None:
            rows.key = next(_A_KEYS) if rows.constant else None
        return Level(rows.A, rows.b, rows.spans, rows.key)

    def step(self, q: np.ndarray, dt: float) -> np.ndarray:
        """Configuration after one tick: ``integrate(q, solve(q, dt) dt)``, shape (nq,)."""
        return pin.integrate(self.robot.model, q, self.solve(q, dt) * dt)

    @property
    def levels(self) -> list[LevelResult]:
        """The last tick's level results (cheap: :meth:`report` also evaluates every task)."""
        return list(self._last_levels)

    def task_errors(self) -> dict[str, float]:
        """Norm of each task's error at the start of the last tick [the task's units], read
        back from its rows (``b = -sqrt(weight) gain e / dt``): no kinematics, so it is
        cheap enough to log every tick. Tasks with a zero weight or gain are left out."""
        if self._last_rows is None:
            return {}
        levels, dt = self._last_rows
        out: dict[str, float] = {}
        for tasks, level in zip(self.stack.levels, levels, strict=False):
            # a level's spans list its tasks in order (_stack_level)
            for t, (name, start, stop) in zip(tasks, level.tasks, strict=True):
                scale = math.sqrt(t.weight) * t.gain
                if scale > 0.0:
                    b = level.b[start:stop]
                    out[name] = math.sqrt(float(b.dot(b))) * dt / scale
        return out

    def report(self) -> Report:
        """Task errors at the current configuration and the last tick's level results."""
        cfg = self.configuration
        tasks = [
            TaskReport(
                t.name,
                type(t).__name__,
                k,
                t.weight,
                t.gain,
                t.masked_error(cfg),
                t.masked_units(),
            )
            for k, level in enumerate(self.stack.levels)
            for t in level
        ]
        return Report(tasks, list(self._last_levels), self._last_time)
