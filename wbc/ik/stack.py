"""A task stack: priority levels of tasks, hard constraints, and the shared payload.

Built in code, or loaded from ``tasks/*.yaml`` with :func:`load_stack` (file
format in :mod:`wbc.ik.stack_file` and ``docs/tasks.md``).
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from wbc.config.loader import validate
from wbc.errors import ConfigError
from wbc.ik import constraints as _constraints  # noqa: F401 - registers constraint types
from wbc.ik import tasks as _tasks  # noqa: F401 - registers task types
from wbc.ik.constraint import Constraint
from wbc.ik.naming import resolve_frame
from wbc.ik.params import BuildContext
from wbc.ik.payload import Payload
from wbc.ik.registry import CONSTRAINTS, TASKS
from wbc.ik.solvers import available_solvers
from wbc.ik.stack_file import Entry, MergedStack, apply_changes, read_stack
from wbc.ik.task import Task
from wbc.paths import resolve
from wbc.registry import Registry
from wbc.robot import Robot


class Stack:
    """Priority levels (level 0 highest) of tasks, plus hard constraints.

    Args:
        levels: tasks per level; weights trade tasks off inside a level.
        constraints: hard constraints every level satisfies.
        payload: held-object model shared by augmented CoM tasks and constraints.
        name: stack name (the YAML file stem).
        solver: default QP backend name for this stack (the cascade's levels).
        method: ``"hierarchical"`` (every level in one DAQP call, :mod:`wbc.ik.hqp`) or
            ``"cascade"`` (the exact level-by-level cascade, :mod:`wbc.ik.hierarchy`).
        source: the YAML file, if loaded from one.
    """

    def __init__(
        self,
        levels: Sequence[Sequence[Task]],
        constraints: Sequence[Constraint] = (),
        *,
        payload: Payload | None = None,
        name: str = "stack",
        solver: str = "proxqp",
        method: str = "hierarchical",
        source: str | Path | None = None,
    ) -> None:
        self.levels = [list(level) for level in levels]
        self.constraints = list(constraints)
        self.payload = payload if payload is not None else Payload()
        self.name = name
        self.solver = solver
        self.method = method
        self.source = None if source is None else str(source)
        seen: set[str] = set()
        items: list[Task | Constraint] = [*self.tasks, *self.constraints]
        for item in items:
            if item.name in seen:
                raise ConfigError(f"duplicate task/constraint name '{item.name}'", file=self.source)
            seen.add(item.name)

    @property
    def tasks(self) -> list[Task]:
        """All tasks, highest level first."""
        return [t for level in self.levels for t in level]

    def __iter__(self) -> Iterator[Task]:
        return iter(self.tasks)

    def task(self, name: str) -> Task:
        """The task called ``name``; ConfigError lists the task names."""
        for t in self.tasks:
            if t.name == name:
                return t
        raise ConfigError(
            f"no task '{name}' in stack '{self.name}'", choices=[t.name for t in self.tasks]
        )

    def constraint(self, name: str) -> Constraint:
        """The constraint called ``name``; ConfigError lists the constraint names."""
        for c in self.constraints:
            if c.name == name:
                return c
        raise ConfigError(
            f"no constraint '{name}' in stack '{self.name}'",
            choices=[c.name for c in self.constraints],
        )

    def level_of(self, name: str) -> int:
        """Priority level (0 = highest) of a task."""
        for k, level in enumerate(self.levels):
            if any(t.name == name for t in level):
                return k
        raise ConfigError(
            f"no task '{name}' in stack '{self.name}'", choices=[t.name for t in self.tasks]
        )

    def __repr__(self) -> str:
        sizes = "/".join(str(len(level)) for level in self.levels)
        return f"Stack({self.name!r}, levels={sizes}, constraints={len(self.constraints)})"


#: the file name errors of ``load_stack(..., overrides=...)`` carry for an override's entry
OVERRIDES = "<overrides>"


def load_stack(
    name_or_path: str | Path,
    robot: Robot,
    *,
    overrides: dict[str, dict[str, Any]] | None = None,
    compensation: str | None = None,
) -> Stack:
    """Load a stack file (``"carry"`` or a path), resolve ``extends:``, build its tasks.

    Args:
        name_or_path: stack name in ``tasks/`` or path of a YAML file.
        robot: the robot whose frames and joints the stack names.
        overrides: ``{entry_name: {key: value}}`` merged like the file's ``override:``
            (``level`` moves a task), after the compensation mode's.
        compensation: a mode of the file's ``compensation:`` section, whose overrides are
            applied (None: none).

    Raises:
        ConfigError: (or FrameNotFound, JointNotFound, UnknownTypeError) naming the file,
            the dotted key and the valid choices.
    """
    path = resolve("tasks", name_or_path)
    merged = read_stack(path)
    if compensation is not None:
        if compensation not in merged.compensation:
            raise ConfigError(
                f"stack '{merged.name}' does not pose compensation '{compensation}'",
                file=merged.file,
                key="compensation",
                choices=sorted(merged.compensation),
            )
        apply_changes(merged, merged.compensation[compensation], [], [], merged.file)
    if overrides:
        apply_changes(merged, overrides, [], [], OVERRIDES)
    solver = merged.solver
    if solver not in available_solvers():
        raise ConfigError(
            f"QP solver '{solver}' is not installed",
            file=merged.file,
            key="solver",
            choices=available_solvers(),
        )
    context = BuildContext(payload=_payload(merged, robot))
    constraints = [_build(CONSTRAINTS, e, robot, context) for e in merged.constraints]
    levels = [[_build(TASKS, e, robot, context) for e in level] for level in merged.levels]
    return Stack(
        levels,
        constraints,
        payload=context.payload,
        name=merged.name,
        solver=solver,
        method=merged.method,
        source=merged.file,
    )


def _payload(merged: MergedStack, robot: Robot) -> Payload:
    p = merged.payload
    frame_id = None
    if p.frame is not None:
        try:
            frame_id = resolve_frame(robot, p.frame)[1]
        except ConfigError as exc:
            raise _located(exc, merged.file, "payload.frame") from None
    return Payload(mass=p.mass, point=np.array(p.point, dtype=float), frame_id=frame_id)


def _build(registry: Registry[Any], entry: Entry, robot: Robot, context: BuildContext) -> Any:
    data = entry.data
    kind = data.get("type")
    if not isinstance(kind, str):
        raise ConfigError(
            "every entry needs a 'type'",
            file=entry.file,
            key=f"{entry.key}.type",
            choices=registry.names(),
        )
    cls = registry.get(kind, file=entry.file, key=f"{entry.key}.type")
    params = validate(cls.Params, data, file=entry.file, prefix=entry.key)
    try:
        return cls.from_params(robot, params, context)
    except ConfigError as exc:
        raise _located(exc, entry.file, entry.key) from None


def _located(exc: ConfigError, file: str, prefix: str) -> ConfigError:
    """The same error, with the file and the entry's key prefixed."""
    key = f"{prefix}.{exc.key}" if exc.key else prefix
    return type(exc)(exc.reason, file=file, key=key, choices=exc.choices)
