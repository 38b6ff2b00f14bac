"""A task stack: priority levels of tasks, hard constraints, and the shared payload.

Built in code or loaded from YAML with :func:`wbc.ik.stack_yaml.load_stack`.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from pathlib import Path

from wbc.errors import ConfigError
from wbc.ik.constraint import Constraint
from wbc.ik.payload import Payload
from wbc.ik.task import Task


class Stack:
    """Priority levels (level 0 highest) of tasks, plus hard constraints.

    Args:
        levels: tasks per level; weights trade tasks off inside a level.
        constraints: hard constraints every level satisfies.
        payload: held-object model shared by augmented CoM tasks and constraints.
        name: stack name (the YAML file stem).
        solver: default QP backend name for this stack.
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
        source: str | Path | None = None,
    ) -> None:
        self.levels = [list(level) for level in levels]
        self.constraints = list(constraints)
        self.payload = payload if payload is not None else Payload()
        self.name = name
        self.solver = solver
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
