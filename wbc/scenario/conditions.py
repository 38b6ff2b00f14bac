"""Composable exit conditions of a phase (``exit:`` in a scenario).

A condition is a mapping with exactly one key::

    exit: {timeout: 2.0}                        # phase time >= 2 s
    exit: {force_above: 80.0}                   # squeeze force (min of both hands) [N]
    exit: {force_below: 5.0}
    exit: {task_error: {task: left_hand, below: 0.01}}   # [m]
    exit: {lifted: true}                        # lift-off detected
    exit: {done: true}                          # the action's own end (e.g. last step)
    exit: {all: [{lifted: true}, {timeout: 1.0}]}
    exit: {any: [{force_above: 80.0}, {timeout: 3.0}]}
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pydantic import Field, model_validator

from wbc.config.loader import StrictModel


class TaskErrorCondition(StrictModel):
    task: str
    below: float = Field(gt=0.0)


class ExitCondition(StrictModel):
    """One condition (exactly one key set), or an ``all:`` / ``any:`` of conditions."""

    timeout: float | None = Field(default=None, gt=0.0)
    force_above: float | None = None
    force_below: float | None = None
    task_error: TaskErrorCondition | None = None
    lifted: bool | None = None
    done: bool | None = None
    all: list[ExitCondition] | None = None
    any: list[ExitCondition] | None = None

    def reads_task_errors(self) -> bool:
        """Whether this condition (or one it combines) looks at a task error."""
        if self.task_error is not None:
            return True
        return any(c.reads_task_errors() for c in (self.all or self.any or ()))

    @model_validator(mode="after")
    def _one_key(self) -> ExitCondition:
        keys = [k for k, v in self.__dict__.items() if v is not None]
        if len(keys) != 1:
            raise ValueError(
                "an exit condition has exactly one of: " + ", ".join(type(self).model_fields)
            )
        return self


@dataclass
class PhaseStatus:
    """What exit conditions can look at, updated by the controller each tick."""

    time: float = 0.0  # [s] since the phase started
    squeeze_force: float = 0.0  # [N] smaller inward force of the two hands
    task_errors: dict[str, float] = field(default_factory=dict)  # [m] or [rad]
    lifted: bool = False
    done: bool = False


def evaluate(cond: ExitCondition, status: PhaseStatus) -> bool:
    """Whether ``cond`` holds for ``status``."""
    if cond.timeout is not None:
        return status.time >= cond.timeout
    if cond.force_above is not None:
        return status.squeeze_force >= cond.force_above
    if cond.force_below is not None:
        return status.squeeze_force <= cond.force_below
    if cond.task_error is not None:
        err = status.task_errors.get(cond.task_error.task)
        return err is not None and err < cond.task_error.below
    if cond.lifted is not None:
        return status.lifted == cond.lifted
    if cond.done is not None:
        return status.done == cond.done
    if cond.all is not None:
        return all(evaluate(c, status) for c in cond.all)
    if cond.any is not None:
        return any(evaluate(c, status) for c in cond.any)
    return False  # pragma: no cover - the validator forbids it
