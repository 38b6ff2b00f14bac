"""Task-priority whole-body inverse kinematics.

Tasks (``wbc.ik.tasks``) sit in strict priority levels of a :class:`Stack`,
weighted inside a level, under hard constraints (``wbc.ik.constraints``);
:class:`TaskPrioritySolver` solves the lexicographic cascade each tick with any
qpsolvers backend. Stacks load from ``tasks/*.yaml`` with :func:`load_stack`.
"""

from wbc.ik import constraints, tasks
from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Constraint
from wbc.ik.engine import Report, TaskPrioritySolver, TaskReport
from wbc.ik.hierarchy import Cascade, Level, LevelResult
from wbc.ik.payload import Payload
from wbc.ik.solvers import QPSolver, available_solvers
from wbc.ik.stack import Stack, load_stack
from wbc.ik.task import Task

__all__ = [
    "Cascade",
    "Configuration",
    "Constraint",
    "Level",
    "LevelResult",
    "Payload",
    "QPSolver",
    "Report",
    "Stack",
    "Task",
    "TaskPrioritySolver",
    "TaskReport",
    "available_solvers",
    "constraints",
    "load_stack",
    "tasks",
]
