"""What the controller does when its QP fails at some tick, instead of ending the process.

Policy, in order: solve the full stack; on a :class:`~wbc.errors.QPError`,
solve again without the lowest priority level, then the next lowest, up to
``max_relaxed_levels``; if every attempt fails, hold the last command. Each
failure is logged with its time, phase, level and the conflicting constraint
rows the solver named. Holding for too long ends the run with a
:class:`~wbc.errors.SimulationError`, which the runner reports as a failure
(metrics and log still written).

With placo (one weighted QP: nothing to relax, so the last command is held)::

    policy = QPFailurePolicy(QPFailureConfig(max_relaxed_levels=0))
    q_ref = policy.solve(lambda n: qp_errors_from(ik.solve), t=t, phase=phase)

With a :class:`wbc.ik.engine.TaskPrioritySolver` (strict levels)::

    policy = QPFailurePolicy(QPFailureConfig())
    v = policy.solve(
        lambda n: without_lowest_levels(ik.stack, n, lambda: ik.solve(q, dt)),
        t=t, phase=phase.name,
    )
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Annotated, Any, Generic, Protocol, TypeVar

from pydantic import Field

from wbc.config.loader import StrictModel
from wbc.errors import QPError, SimulationError

log = logging.getLogger(__name__)

T = TypeVar("T")


def qp_errors_from(solve: Callable[[], T], *, solver: str = "placo") -> T:
    """``solve()``, with a backend's QP failure (placo raises ``RuntimeError("QPError: ...")``)
    turned into a :class:`~wbc.errors.QPError` that :class:`QPFailurePolicy` handles.

    Other exceptions pass through unchanged: they are bugs, not QP failures.
    """
    try:
        return solve()
    except RuntimeError as exc:
        text = str(exc)
        if "QP" in text or "infeasible" in text.lower():
            raise QPError(f"{solver}: {text}") from exc
        raise


class _HasLevels(Protocol):
    levels: list[Any]


def without_lowest_levels(stack: _HasLevels, n_dropped: int, solve: Callable[[], T]) -> T:
    """``solve()`` with the ``n_dropped`` lowest priority levels of ``stack`` removed.

    The levels are put back afterwards, whatever ``solve`` raises. At least the
    highest level is always kept.
    """
    if n_dropped <= 0:
        return solve()
    levels = stack.levels
    stack.levels = levels[: max(1, len(levels) - n_dropped)]
    try:
        return solve()
    finally:
        stack.levels = levels


class QPFailureConfig(StrictModel):
    """Attributes:
    max_relaxed_levels: lowest priority levels that may be dropped, one at a time.
    max_held_ticks: consecutive ticks the last command may be held before giving up.
    """

    max_relaxed_levels: Annotated[int, Field(ge=0)] = 2
    max_held_ticks: Annotated[int, Field(ge=1)] = 50


@dataclass(frozen=True)
class QPFailureEvent:
    """One failed solve: when, where, and what the solver said."""

    time: float
    phase: str
    level: int | None
    conflicts: tuple[str, ...]
    message: str
    resolution: str  # "relaxed:<n>" (n lowest levels dropped) or "held"


@dataclass
class QPFailurePolicy(Generic[T]):
    """Relax, then hold, then give up; every failure recorded in :attr:`events`.

    Attributes:
        config: the limits.
        events: the failures, in time order.
        last_command: the last command successfully solved (held on failure).
        held_ticks: current run of ticks holding the last command.
    """

    config: QPFailureConfig = field(default_factory=QPFailureConfig)
    events: list[QPFailureEvent] = field(default_factory=list)
    last_command: T | None = None
    held_ticks: int = 0

    def solve(self, solve_fn: Callable[[int], T], *, t: float, phase: str) -> T:
        """Solve with ``solve_fn(n_dropped)``, dropping lowest levels on failure.

        Args:
            solve_fn: solves the stack without its ``n_dropped`` lowest levels; raises
                :class:`QPError` (or a subclass such as ``InfeasibleQP``) on failure.
            t: time [s], for the log.
            phase: the scenario phase, for the log.

        Raises:
            SimulationError: the QP failed with nothing to hold, or for more than
                ``max_held_ticks`` ticks in a row.
        """
        first: QPError | None = None
        for n_dropped in range(self.config.max_relaxed_levels + 1):
            try:
                command = solve_fn(n_dropped)
            except QPError as exc:
                first = first or exc
                continue
            if first is not None:
                self._record(first, t, phase, f"relaxed:{n_dropped}")
            self.last_command = command
            self.held_ticks = 0
            return command
        assert first is not None  # the loop ran at least once and every attempt failed
        self._record(first, t, phase, "held")
        self.held_ticks += 1
        if self.last_command is None or self.held_ticks > self.config.max_held_ticks:
            why = (
                "no previous command"
                if self.last_command is None
                else (f"held the last command for {self.held_ticks - 1} ticks")
            )
            raise SimulationError(f"QP failed at t = {t:.3f} s in phase '{phase}' ({why}): {first}")
        return self.last_command

    def _record(self, exc: QPError, t: float, phase: str, resolution: str) -> None:
        event = QPFailureEvent(t, phase, exc.level, tuple(exc.conflicts), str(exc), resolution)
        self.events.append(event)
        log.warning("t=%.3f s phase %s: QP failed (%s) -> %s", t, phase, exc, resolution)

    def summary(self) -> dict[str, object]:
        """Counts and the first failure, for ``metrics.json``."""
        first = self.events[0] if self.events else None
        return {
            "qp_failures": len(self.events),
            "qp_relaxed": sum(e.resolution.startswith("relaxed") for e in self.events),
            "qp_held": sum(e.resolution == "held" for e in self.events),
            "qp_first_failure": None
            if first is None
            else {
                "time_s": first.time,
                "phase": first.phase,
                "level": first.level,
                "conflicts": list(first.conflicts),
                "message": first.message,
            },
        }
