"""The task interface: an error to drive to zero and its Jacobian.

A task ``i`` of a priority level asks for the joint velocity ``v`` [shape (nv,)]
to satisfy, over one time step ``dt`` [s],

    J_i v = -gain_i * e_i / dt

on the rows its mask keeps. Inside a level, tasks are traded off by their
weights: the level minimises ``sum_i weight_i * ||J_i v + gain_i e_i / dt||^2``.
``gain`` is dimensionless: the fraction of the error removed per tick (1 removes
a linear error in one tick).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from typing import Any, ClassVar, NamedTuple

import numpy as np

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration


class TaskRows(NamedTuple):
    """Weighted, masked rows of one task for the least-squares objective ``||A v - b||^2``.

    Attributes:
        A: ``sqrt(weight) * J[mask]``, shape (m, nv).
        b: ``-sqrt(weight) * gain * e[mask] / dt``, shape (m,).
    """

    A: np.ndarray
    b: np.ndarray


class ArrayAttribute:
    """A task attribute stored as a float array of fixed shape (or None): lists are converted.

    ``task.target = [0.1, 0.0, 0.8]`` then holds ``np.array([...])``; a wrong shape is
    a ValueError that says the shape expected and the shape received.
    """

    def __init__(self, shape: tuple[int, ...]) -> None:
        self.shape = shape
        self.attr = ""

    def __set_name__(self, owner: type, name: str) -> None:
        self.attr = f"_{name}_value"
        self.public = name

    def __get__(self, obj: Any, objtype: type | None = None) -> Any:
        if obj is None:
            return self
        return getattr(obj, self.attr, None)

    def __set__(self, obj: Any, value: Any) -> None:
        if value is None:
            setattr(obj, self.attr, None)
            return
        arr = np.array(value, dtype=float)
        if arr.shape != self.shape:
            if arr.size != int(np.prod(self.shape)):
                raise ValueError(
                    f"{type(obj).__name__}.{self.public} must have shape {self.shape}, "
                    f"got shape {arr.shape}"
                )
            arr = arr.reshape(self.shape)
        setattr(obj, self.attr, arr)


class Task(ABC):
    """A task: error ``e(q)`` [shape (m,)], Jacobian ``de/dq`` [shape (m, nv)], gain, weight, mask.

    Args:
        name: unique name of the task in its stack, e.g. ``"com"``.
        gain: fraction of the error removed per tick, >= 0 (dimensionless).
        weight: relative weight inside the priority level, >= 0.
        mask: which error rows are controlled, shape (m,), or None for all.

    Subclasses set :attr:`error_units` (one unit string per error row) and
    implement :meth:`compute_error` and :meth:`compute_jacobian`.
    """

    #: unit of each error row, e.g. ``("m", "m", "m")``
    error_units: tuple[str, ...] = ()
    #: label of each error row, e.g. ``("x", "y", "z")``
    row_labels: tuple[str, ...] = ()
    #: the rows' ``A`` depends on the weight and the mask only, not on the configuration
    #: (posture, damping): the engine writes it when one of them changes and otherwise asks
    #: only for ``b`` (:meth:`write_qp_vector`)
    constant_jacobian: ClassVar[bool] = False
    #: bumped by every mask change of any task: the engine rebuilds its row layouts when it
    #: changed, instead of asking every task for its row count every tick
    layout_epoch: ClassVar[int] = 0

    def __init__(
        self,
        name: str,
        *,
        gain: float = 1.0,
        weight: float = 1.0,
        mask: Sequence[bool] | np.ndarray | None = None,
    ) -> None:
        self.name = name
        if gain < 0.0:
            raise ConfigError(f"task '{name}': gain must be >= 0, got {gain}", key="gain")
        if weight < 0.0:
            raise ConfigError(f"task '{name}': weight must be >= 0, got {weight}", key="weight")
        self.gain = float(gain)
        self.weight = float(weight)
        self._mask: np.ndarray | None = None
        self._rows: np.ndarray | None = None  # indices of the masked rows (take: 4x faster)
        self.mask = mask

    @property
    def dim(self) -> int:
        """Number of error rows before masking."""
        return len(self.error_units)

    @property
    def mask(self) -> np.ndarray | None:
        """Boolean mask of the controlled rows, shape (m,), or None (all rows)."""
        return self._mask

    @mask.setter
    def mask(self, mask: Sequence[bool] | np.ndarray | None) -> None:
        Task.layout_epoch += 1
        if mask is None:
            self._mask = self._rows = None
            return
        arr = np.asarray(mask, dtype=bool).reshape(-1)
        if arr.shape != (self.dim,):
            raise ConfigError(
                f"task '{self.name}': mask must have {self.dim} entries "
                f"({', '.join(self.row_labels)}), got {arr.size}",
                key="mask",
            )
        self._mask = None if bool(arr.all()) else arr
        self._rows = None if self._mask is None else np.flatnonzero(arr)

    def initialize(self, configuration: Configuration) -> None:  # noqa: B027 - optional hook
        """Set targets left unset (None) from the current state; called before the first tick."""

    @abstractmethod
    def compute_error(self, configuration: Configuration) -> np.ndarray:
        """Task error ``e(q)``, shape (m,), in :attr:`error_units`."""

    @abstractmethod
    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        """Jacobian ``de/dq`` (derivative along the velocity), shape (m, nv)."""

    def compute_error_and_jacobian(
        self, configuration: Configuration
    ) -> tuple[np.ndarray, np.ndarray]:
        """Both at once; tasks override it when they share intermediate results."""
        return self.compute_error(configuration), self.compute_jacobian(configuration)

    def compute_qp_objective(self, configuration: Configuration, dt: float) -> TaskRows:
        """Weighted masked rows ``(A, b)`` of this task's least-squares objective.

        Args:
            configuration: kinematic state of this tick.
            dt: time step [s], > 0.
        """
        e, J = self.compute_error_and_jacobian(configuration)
        scale = np.sqrt(self.weight)
        if self._mask is not None:
            e, J = e[self._mask], J[self._mask]
        return TaskRows(scale * J, (-scale * self.gain / dt) * e)

    @property
    def n_rows(self) -> int:
        """Number of error rows after masking."""
        return self.dim if self._rows is None else len(self._rows)

    def write_qp_objective(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> None:
        """:meth:`compute_qp_objective` written into ``A`` (shape (n_rows, nv)) and ``b``.

        ``A`` and ``b`` are views into the level's preallocated rows, so a tick stacks
        no arrays; tasks override :meth:`_write_unmasked` to skip intermediate arrays.
        """
        if self._rows is None and self._write_unmasked(configuration, dt, A, b):
            return
        e, J = self.compute_error_and_jacobian(configuration)
        self._write_rows(e, J, dt, A, b)

    def _write_rows(
        self, e: np.ndarray, J: np.ndarray, dt: float, A: np.ndarray, b: np.ndarray
    ) -> None:
        """The task's error ``e`` and Jacobian ``J`` (all rows), masked and weighted, into
        ``A`` and ``b`` (:meth:`write_qp_objective`'s last step)."""
        scale = math.sqrt(self.weight)
        if self._rows is not None:
            e, J = e.take(self._rows), J.take(self._rows, axis=0)
        np.multiply(J, scale, out=A)
        np.multiply(e, -scale * self.gain / dt, out=b)

    def write_qp_vector(self, configuration: Configuration, dt: float, b: np.ndarray) -> None:
        """Only the ``b`` (shape (n_rows,)) of :meth:`write_qp_objective`, the same bits, for a
        task with a :attr:`constant_jacobian` whose ``A`` the engine already holds."""
        e = self.compute_error(configuration)
        if self._rows is not None:
            e = e.take(self._rows)
        np.multiply(e, -math.sqrt(self.weight) * self.gain / dt, out=b)

    def _write_unmasked(
        self, configuration: Configuration, dt: float, A: np.ndarray, b: np.ndarray
    ) -> bool:
        """Write an unmasked task's rows in place, with :meth:`write_qp_objective`'s
        arithmetic (the same bits), for the tasks the carry calls most; False: not written,
        the generic path runs (no target yet, or a task without a fast path)."""
        return False

    def masked_error(self, configuration: Configuration) -> np.ndarray:
        """Error on the controlled rows only, shape (m_masked,)."""
        e = self.compute_error(configuration)
        return e if self._mask is None else e[self._mask]

    def masked_units(self) -> list[str]:
        """Units of the controlled rows."""
        units = list(self.error_units)
        return (
            units
            if self._mask is None
            else [u for u, k in zip(units, self._mask, strict=True) if k]
        )

    def __repr__(self) -> str:
        return f"{type(self).__name__}(name={self.name!r}, gain={self.gain}, weight={self.weight})"


class PairedTask(Task):
    """A task whose error and Jacobian come from the same kinematics (a frame placement and
    its Jacobian): it computes both at once, and either alone is half of that pair."""

    @abstractmethod
    def compute_error_and_jacobian(
        self, configuration: Configuration
    ) -> tuple[np.ndarray, np.ndarray]:
        """Error ``e(q)``, shape (m,), and Jacobian ``de/dq``, shape (m, nv)."""

    def compute_error(self, configuration: Configuration) -> np.ndarray:
        return self.compute_error_and_jacobian(configuration)[0]

    def compute_jacobian(self, configuration: Configuration) -> np.ndarray:
        return self.compute_error_and_jacobian(configuration)[1]
