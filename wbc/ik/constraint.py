"""The constraint interface: rows of ``lb <= v <= ub``, ``G v <= h`` or ``A v = b``.

A constraint is linearised at the current configuration for one time step
``dt`` [s]. Each row carries a name such as ``joint_limits[leg_left_4_joint upper]``
so that a failed QP can say which rows conflict.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from wbc.ik.configuration import Configuration


@dataclass
class Bounds:
    """Box rows on velocity coordinates: ``lower <= v[indices] <= upper``.

    Attributes:
        indices: velocity indices, shape (k,).
        lower: lower bounds [rad/s], shape (k,) (may be -inf).
        upper: upper bounds [rad/s], shape (k,) (may be +inf).
        labels: one name per index, e.g. the joint name.
        span: ``slice(indices[0], indices[-1] + 1)`` when the indices are that contiguous
            range (see :func:`span_of`), else None: the stacking then works on views.
    """

    indices: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    labels: list[str]
    span: slice | None = None


def span_of(indices: np.ndarray) -> slice | None:
    """The slice equal to ``indices`` (shape (k,)) if they are a contiguous ascending
    range, else None."""
    idx = np.asarray(indices)
    if idx.size and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)):
        return slice(int(idx[0]), int(idx[0]) + idx.size)
    return None


@dataclass
class Inequalities:
    """Rows ``G v <= h``: G shape (m, nv), h shape (m,), one label per row."""

    G: np.ndarray
    h: np.ndarray
    labels: list[str]


@dataclass
class Equalities:
    """Rows ``A v = b``: A shape (m, nv), b shape (m,), one label per row."""

    A: np.ndarray
    b: np.ndarray
    labels: list[str]


ConstraintRows = Bounds | Inequalities | Equalities


class Constraint(ABC):
    """A hard constraint of the stack; every priority level must satisfy it.

    Args:
        name: unique name in the stack, used in row names (``name[label]``).
    """

    def __init__(self, name: str) -> None:
        self.name = name

    def initialize(self, configuration: Configuration) -> None:  # noqa: B027 - optional hook
        """Capture references (e.g. contact placements) at the first tick."""

    @abstractmethod
    def compute(self, configuration: Configuration, dt: float) -> ConstraintRows | None:
        """Rows at this configuration for a step of ``dt`` [s]; None if inactive."""

    def row_names(self, rows: ConstraintRows) -> list[str]:
        """Full names of the rows, e.g. ``contact[left_sole z]`` (kept while a constraint
        returns the same labels list: reports ask for them every tick)."""
        cache = getattr(self, "_row_names", None)
        if cache is not None and cache[0] is rows.labels and len(cache[1]) == len(rows.labels):
            return cache[1]
        names = [f"{self.name}[{label}]" for label in rows.labels]
        self._row_names = (rows.labels, names)  # type: ignore[attr-defined]
        return names

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r})"
