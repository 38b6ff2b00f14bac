"""The one error tree of wbc.

Every error that wbc raises on purpose derives from :class:`WbcError`, so a
caller (the CLI, a sweep, a user script) can catch the whole family at once.
Configuration errors name the file, the key and the valid choices.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any


class WbcError(Exception):
    """Root of every error raised by wbc."""


def _format_choices(choices: Iterable[str], limit: int = 40) -> str:
    items = sorted(str(c) for c in choices)
    if len(items) > limit:
        return ", ".join(items[:limit]) + f", ... ({len(items) - limit} more)"
    return ", ".join(items)


class ConfigError(WbcError):
    """A configuration file (robot, stack, scenario) is invalid.

    Args:
        message: what is wrong.
        file: the file that holds the faulty value, if any.
        key: dotted path of the faulty key inside the file, e.g. ``frames.left_sole``.
        choices: the valid choices, listed in the message when given.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | Path | None = None,
        key: str | None = None,
        choices: Iterable[str] | None = None,
    ) -> None:
        self.file = str(file) if file is not None else None
        self.key = key
        self.choices = sorted(str(c) for c in choices) if choices is not None else None
        self.reason = message
        parts = []
        if self.file:
            parts.append(f"{self.file}")
        if key:
            parts.append(f"key '{key}'")
        where = ": ".join(parts)
        text = f"{where}: {message}" if where else message
        if self.choices is not None:
            text += f" (valid choices: {_format_choices(self.choices)})"
        super().__init__(text)


class FrameNotFound(ConfigError):
    """A frame name is not in the robot model; lists the frames that exist."""


class JointNotFound(ConfigError):
    """A joint name is not in the robot model; lists the joints that exist."""


class UnknownTypeError(ConfigError):
    """A YAML ``type:`` is not registered; lists the registered types."""


class SolverNotFound(WbcError):
    """A QP solver is unknown to qpsolvers or not installed here."""

    def __init__(self, name: str, available: Sequence[str]) -> None:
        self.name = name
        self.available = list(available)
        super().__init__(
            f"QP solver '{name}' is not available (installed: {', '.join(sorted(available))}); "
            "install more backends with: pip install 'wbc[solvers]'"
        )


class QPError(WbcError):
    """A quadratic program failed. Carries the problem for inspection.

    Attributes:
        problem: the ``qpsolvers.Problem`` (or a dict of its matrices) that failed.
        level: priority level index at which it failed, if known.
        conflicts: names of the constraint rows found to conflict (slack analysis).
    """

    def __init__(
        self,
        message: str,
        *,
        problem: Any = None,
        level: int | None = None,
        conflicts: Sequence[str] = (),
    ) -> None:
        self.problem = problem
        self.level = level
        self.conflicts = list(conflicts)
        text = message
        if level is not None:
            text = f"level {level}: {text}"
        if self.conflicts:
            text += f"; conflicting constraint rows: {', '.join(self.conflicts)}"
        super().__init__(text)


class InfeasibleQP(QPError):
    """The hard constraints (or a higher level's optimum) cannot be satisfied."""


class SimulationError(WbcError):
    """The simulation diverged or reached an invalid state."""
