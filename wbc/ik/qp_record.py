"""One recorded quadratic program, with the tags that say where it came from.

The QP is written in the form of qpsolvers:

    minimize    1/2 x^T P x + q^T x
    subject to  G x <= h,   A x = b,   lb <= x <= ub

with ``x`` of size ``n`` (e.g. the joint-velocity vector, n = nv). Tags name the
robot, scenario, phase, control tick and priority level that posed it, so a
benchmark can aggregate solver results per robot and phase.

It lives in :mod:`wbc.ik`, whose cascade records its QPs, so that the IK does not
import the benchmark (:mod:`wbc.layers`); :mod:`wbc.qpbench.problem` re-exports it.
"""

from __future__ import annotations

from dataclasses import dataclass, field, fields
from typing import Any

import numpy as np
import qpsolvers

from wbc.errors import WbcError

#: Tag fields of :class:`QPRecord`, in the order they are written to files.
TAG_FIELDS = ("robot", "scenario", "phase", "tick", "level", "n_levels")

Meta = dict[str, str | int | float | bool]


class InvalidQPRecord(WbcError, ValueError):
    """A QP record has inconsistent array shapes or a missing half of a constraint pair."""


def _vector(name: str, value: Any, size: int | None) -> np.ndarray | None:
    if value is None:
        return None
    arr = np.array(value, dtype=np.float64).reshape(-1) if np.ndim(value) <= 1 else None
    if arr is None:
        raise InvalidQPRecord(f"{name} must be a vector, got shape {np.shape(value)}")
    if size is not None and arr.shape != (size,):
        raise InvalidQPRecord(f"{name} must have shape ({size},), got shape {arr.shape}")
    return arr


def _matrix(name: str, value: Any, cols: int) -> np.ndarray | None:
    if value is None:
        return None
    if hasattr(value, "toarray"):  # scipy.sparse: recorded dense, see docs/benchmarks.md
        value = value.toarray()
    arr = np.array(value, dtype=np.float64)
    if arr.ndim == 1 and arr.size == cols:
        arr = arr.reshape(1, cols)  # one constraint row given as a vector
    if arr.ndim != 2 or arr.shape[1] != cols:
        raise InvalidQPRecord(f"{name} must have shape (m, {cols}), got shape {arr.shape}")
    return arr


@dataclass
class QPRecord:
    """A quadratic program posed by the controller, with its origin tags.

    Attributes:
        P: cost Hessian, shape (n, n), symmetric positive semi-definite.
        q: cost gradient, shape (n,).
        G: inequality matrix of ``G x <= h``, shape (m_in, n), or None.
        h: inequality bound, shape (m_in,), or None.
        A: equality matrix of ``A x = b``, shape (m_eq, n), or None.
        b: equality target, shape (m_eq,), or None.
        lb: lower box bound on x, shape (n,), or None (entries may be -inf).
        ub: upper box bound on x, shape (n,), or None (entries may be +inf).
        x0: warm start the controller had for this QP (e.g. previous tick's
            solution at this level), shape (n,), or None.
        robot: robot name, e.g. ``"talos"``.
        scenario: scenario name, e.g. ``"carry_box"``.
        phase: phase of the scenario, e.g. ``"lift"``.
        tick: control tick index (-1 if unknown).
        level: priority level of this QP in the hierarchy, 0 = highest.
        n_levels: number of levels in the hierarchy of this tick.
        meta: free extra tags (str, int, float or bool values), e.g. task names.
    """

    P: np.ndarray
    q: np.ndarray
    G: np.ndarray | None = None
    h: np.ndarray | None = None
    A: np.ndarray | None = None
    b: np.ndarray | None = None
    lb: np.ndarray | None = None
    ub: np.ndarray | None = None
    x0: np.ndarray | None = None
    robot: str = ""
    scenario: str = ""
    phase: str = ""
    tick: int = -1
    level: int = 0
    n_levels: int = 1
    meta: Meta = field(default_factory=dict)

    def __post_init__(self) -> None:
        q = _vector("q", self.q, None)
        if q is None:
            raise InvalidQPRecord("q is required")
        n = q.size
        P = np.array(self.P, dtype=np.float64)
        if P.shape != (n, n):
            raise InvalidQPRecord(f"P must have shape ({n}, {n}) to match q, got {P.shape}")
        self.P, self.q = P, q
        self.G, self.A = _matrix("G", self.G, n), _matrix("A", self.A, n)
        self.h = _vector("h", self.h, None if self.G is None else self.G.shape[0])
        self.b = _vector("b", self.b, None if self.A is None else self.A.shape[0])
        if (self.G is None) != (self.h is None):
            raise InvalidQPRecord("G and h must be given together")
        if (self.A is None) != (self.b is None):
            raise InvalidQPRecord("A and b must be given together")
        self.lb, self.ub = _vector("lb", self.lb, n), _vector("ub", self.ub, n)
        self.x0 = _vector("x0", self.x0, n)
        self.tick, self.level, self.n_levels = int(self.tick), int(self.level), int(self.n_levels)

    @property
    def n(self) -> int:
        """Number of variables."""
        return int(self.q.size)

    @property
    def n_ineq(self) -> int:
        """Number of rows of ``G x <= h`` (0 if None)."""
        return 0 if self.G is None else int(self.G.shape[0])

    @property
    def n_eq(self) -> int:
        """Number of rows of ``A x = b`` (0 if None)."""
        return 0 if self.A is None else int(self.A.shape[0])

    @property
    def tags(self) -> dict[str, str | int]:
        """The origin tags as a dict (robot, scenario, phase, tick, level, n_levels)."""
        return {name: getattr(self, name) for name in TAG_FIELDS}

    def to_problem(self) -> qpsolvers.Problem:
        """The QP as a ``qpsolvers.Problem`` (arrays are shared, not copied)."""
        return qpsolvers.Problem(self.P, self.q, self.G, self.h, self.A, self.b, self.lb, self.ub)

    @classmethod
    def from_problem(
        cls, problem: qpsolvers.Problem, x0: np.ndarray | None = None, **tags: Any
    ) -> QPRecord:
        """A record of a ``qpsolvers.Problem`` (sparse matrices are made dense)."""
        P, q, G, h, A, b, lb, ub = problem.unpack()
        return cls(P=P, q=q, G=G, h=h, A=A, b=b, lb=lb, ub=ub, x0=x0, **tags)

    def equals(self, other: QPRecord) -> bool:
        """True if both records hold bit-identical arrays and equal tags."""
        for f in fields(self):
            a, b = getattr(self, f.name), getattr(other, f.name)
            if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
                if a is None or b is None or a.shape != b.shape:
                    return False
                if not np.array_equal(a, b, equal_nan=True):
                    return False
            elif a != b:
                return False
        return True
