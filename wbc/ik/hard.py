"""The hard constraints of one tick, stacked, and the slack analysis of a failure.

:func:`find_conflicts` re-solves with a slack on every constraint row,
``min ||s||^2`` with ``A v - b = s_eq``, ``G v - h <= s_in``, ``s_in >= 0`` (bounds
alike); the rows whose slack stays nonzero are the ones that conflict.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wbc.errors import QPError
from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Bounds, Constraint, Equalities, Inequalities
from wbc.ik.solvers import QPSolver


@dataclass
class HardConstraints:
    """Stacked rows of all hard constraints: ``A v = b``, ``G v <= h``, ``lb <= v <= ub``.

    Attributes:
        nv: number of velocity variables.
        A, b: equality rows, shapes (m_eq, nv), (m_eq,); eq_names one per row.
        G, h: inequality rows, shapes (m_in, nv), (m_in,); in_names one per row.
        lb, ub: bounds, shape (nv,), +-inf where unbounded; lb_names / ub_names the
            constraint row that sets each finite bound (the tightest).
    """

    nv: int
    A: np.ndarray
    b: np.ndarray
    eq_names: list[str]
    G: np.ndarray
    h: np.ndarray
    in_names: list[str]
    lb: np.ndarray
    ub: np.ndarray
    lb_names: list[str] = field(default_factory=list)
    ub_names: list[str] = field(default_factory=list)
    _rows: tuple[np.ndarray, np.ndarray, list[str] | None] | None = field(default=None, repr=False)
    _sources: tuple[list[Any], list[Any], list[Any]] | None = field(default=None, repr=False)
    #: the last :meth:`inequality_names_at` (its rows, their names): the levels of one solve
    #: share one array of active rows, the log asks each level for its names
    _names_at: tuple[np.ndarray, list[str]] | None = field(default=None, repr=False)

    @property
    def n_eq(self) -> int:
        return int(self.A.shape[0])

    @classmethod
    def assemble(
        cls, constraints: Sequence[Constraint], configuration: Configuration, dt: float
    ) -> HardConstraints:
        """Compute and stack every constraint at this configuration for step ``dt`` [s]."""
        nv = configuration.nv
        A, b, G, h = [], [], [], []
        eq_src: list[tuple[Constraint, Any]] = []
        in_src: list[tuple[Constraint, Any]] = []
        bound_src: list[tuple[Constraint, Bounds]] = []
        lb, ub = _unbounded(nv)
        for c in constraints:
            rows = c.compute(configuration, dt)
            if rows is None:
                continue
            if isinstance(rows, Equalities):
                A.append(rows.A)
                b.append(rows.b)
                eq_src.append((c, rows))
            elif isinstance(rows, Inequalities):
                G.append(rows.G)
                h.append(rows.h)
                in_src.append((c, rows))
            elif isinstance(rows, Bounds):
                # the tightest bound wins; which row set it is replayed in ensure_names
                span = rows.span
                if span is not None:  # in place on views
                    lb_span, ub_span = lb[span], ub[span]
                    np.maximum(lb_span, rows.lower, out=lb_span)
                    np.minimum(ub_span, rows.upper, out=ub_span)
                else:
                    idx = rows.indices
                    lb[idx] = np.maximum(lb[idx], rows.lower)
                    ub[idx] = np.minimum(ub[idx], rows.upper)
                bound_src.append((c, rows))
        hard = cls(
            nv,
            _stack(A, (0, nv)),
            _stack(b, (0,)),
            [],
            _stack(G, (0, nv)),
            _stack(h, (0,)),
            [],
            lb,
            ub,
        )
        # row names are built on demand only (reports and errors): they cost more than a solve
        hard._sources = (eq_src, in_src, bound_src)
        return hard

    def ensure_names(self) -> None:
        """Fill eq_names, in_names, lb_names, ub_names from the constraints that made the rows."""
        if self._sources is None:
            return
        eq_src, in_src, bound_src = self._sources
        self.eq_names = [n for c, rows in eq_src for n in c.row_names(rows)]
        self.in_names = [n for c, rows in in_src for n in c.row_names(rows)]
        lb_names, ub_names = [""] * self.nv, [""] * self.nv
        lb, ub = np.full(self.nv, -np.inf), np.full(self.nv, np.inf)
        for c, rows in bound_src:  # later strictly tighter bounds overwrite earlier ones
            idx = rows.indices
            lo, up = rows.lower > lb[idx], rows.upper < ub[idx]
            lb[idx] = np.where(lo, rows.lower, lb[idx])
            ub[idx] = np.where(up, rows.upper, ub[idx])
            lower_names, upper_names = _bound_names(c, rows)
            for j in np.flatnonzero(lo):
                lb_names[rows.indices[j]] = lower_names[j]
            for j in np.flatnonzero(up):
                ub_names[rows.indices[j]] = upper_names[j]
        self.lb_names, self.ub_names = lb_names, ub_names
        self._sources = None

    def inequality_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """Inequalities and finite bounds as one ``G v <= h`` (cached)."""
        if self._rows is None:
            up, lo, G = _bound_rows(self.ub, self.lb, self.G.shape[0])
            G[: self.G.shape[0]] = self.G
            h = np.concatenate((self.h, self.ub[up], -self.lb[lo]))
            self._rows = (G, h, None)
        return self._rows[0], self._rows[1]

    def inequality_names(self) -> list[str]:
        """Names of the rows of :meth:`inequality_rows`, e.g. ``joint_limits[j upper]``."""
        G, h = self.inequality_rows()
        assert self._rows is not None
        if self._rows[2] is None:
            self.ensure_names()
            up = np.flatnonzero(np.isfinite(self.ub))
            lo = np.flatnonzero(np.isfinite(self.lb))
            names = self.in_names + [self.ub_names[i] for i in up] + [self.lb_names[i] for i in lo]
            self._rows = (G, h, names)
            return names
        return self._rows[2]

    def inequality_names_at(self, rows: np.ndarray) -> list[str]:
        """Names of some rows of :meth:`inequality_rows` (indices, shape (k,)), the same as
        ``[inequality_names()[i] for i in rows]`` but building only those: the log asks
        for the few active rows every tick, and all the names cost more than the solve."""
        last = self._names_at
        if last is not None and last[0] is rows:
            return list(last[1])
        names_at = self._names_at_uncached(rows)
        self._names_at = (rows, names_at)
        return list(names_at)

    def _names_at_uncached(self, rows: np.ndarray) -> list[str]:
        if self._sources is None or (self._rows is not None and self._rows[2] is not None):
            names = self.inequality_names()
            return [names[i] for i in rows]
        _, in_src, bound_src = self._sources
        m_in = self.G.shape[0]
        up = np.flatnonzero(np.isfinite(self.ub))
        lo = np.flatnonzero(np.isfinite(self.lb))
        in_names: list[str] | None = None
        out = []
        for i in np.asarray(rows).tolist():
            if i < m_in:
                if in_names is None:
                    in_names = [n for c, r in in_src for n in c.row_names(r)]
                out.append(in_names[i])
            elif i < m_in + up.size:
                out.append(_tightest_name(bound_src, int(up[i - m_in]), upper=True))
            else:
                out.append(_tightest_name(bound_src, int(lo[i - m_in - up.size]), upper=False))
        return out

    def active_rows(self, v: np.ndarray, tol: float) -> list[str]:
        """Names of the inequality rows (bounds included) active at ``v`` [shape (nv,)]."""
        G, h = self.inequality_rows()
        if G.shape[0] == 0:
            return []
        active = np.flatnonzero(G @ v >= h - tol * (1.0 + np.abs(h)))
        names = self.inequality_names()
        return [names[i] for i in active]


def _tightest_name(bound_src: list[tuple[Constraint, Bounds]], j: int, *, upper: bool) -> str:
    """Name of the bound row that sets ``v[j]``'s upper (lower) bound: the replay of
    :meth:`HardConstraints.ensure_names` for one velocity index."""
    value, name = (np.inf, "") if upper else (-np.inf, "")
    for c, rows in bound_src:
        positions = np.flatnonzero(rows.indices == j)
        if positions.size == 0:
            continue
        bounds = rows.upper if upper else rows.lower
        before = value  # every duplicate index compares with the bound before this constraint
        for p in positions.tolist():
            tighter = bounds[p] < before if upper else bounds[p] > before
            if tighter:
                name = _bound_names(c, rows)[1 if upper else 0][p]
            value = bounds[p] if tighter else before
    return name


def _bound_names(c: Constraint, rows: Bounds) -> tuple[list[str], list[str]]:
    """``name[label lower]`` and ``name[label upper]`` of a constraint's bounds, kept while it
    returns the same labels list (reports ask for them every tick)."""
    cache = getattr(c, "_bound_names", None)
    if cache is not None and cache[0] is rows.labels and len(cache[1]) == len(rows.labels):
        return cache[1], cache[2]
    lower = [f"{c.name}[{label} lower]" for label in rows.labels]
    upper = [f"{c.name}[{label} upper]" for label in rows.labels]
    c._bound_names = (rows.labels, lower, upper)  # type: ignore[attr-defined]
    return lower, upper


def _stack(parts: list[np.ndarray], empty: tuple[int, ...]) -> np.ndarray:
    """Rows of all parts (one part is used as is: usually one constraint of each kind)."""
    if not parts:
        return np.zeros(empty)
    if len(parts) == 1:
        return parts[0]
    return np.concatenate(parts)


_UNBOUNDED: dict[int, tuple[np.ndarray, np.ndarray]] = {}


def _unbounded(nv: int) -> tuple[np.ndarray, np.ndarray]:
    """Fresh bounds ``-inf`` and ``+inf``, shape (nv,) each (copies of cached arrays: a
    third of the time of ``np.full``)."""
    cached = _UNBOUNDED.get(nv)
    if cached is None:
        cached = _UNBOUNDED[nv] = (np.full(nv, -np.inf), np.full(nv, np.inf))
    return cached[0].copy(), cached[1].copy()


_EYES: dict[int, np.ndarray] = {}
_BOUND_ROWS: dict[tuple[bytes, int], tuple[np.ndarray, np.ndarray, np.ndarray]] = {}


def _bound_rows(
    ub: np.ndarray, lb: np.ndarray, m_in: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Indices of the finite upper and lower bounds and a fresh ``G`` (shape (m_in + k, nv)).

    The bound rows (``+-e_j``) depend only on which bounds are finite, which stays the
    same from tick to tick: they are built once per pattern and copied, and the first
    ``m_in`` rows are left for the inequalities.
    """
    finite = np.concatenate((np.isfinite(ub), np.isfinite(lb)))
    key = (finite.tobytes(), m_in)
    cached = _BOUND_ROWS.get(key)
    if cached is None:
        nv = ub.size
        up, lo = np.flatnonzero(finite[:nv]), np.flatnonzero(finite[nv:])
        eye = _eye(nv)
        template = np.vstack((np.zeros((m_in, nv)), eye[up], -eye[lo]))
        if len(_BOUND_ROWS) > 64:  # patterns change only with the stack; bound the cache
            _BOUND_ROWS.clear()
        cached = _BOUND_ROWS[key] = (up, lo, template)
    up, lo, template = cached
    return up, lo, template.copy()


def _eye(n: int) -> np.ndarray:
    """A shared identity matrix (read only)."""
    eye = _EYES.get(n)
    if eye is None:
        eye = _EYES[n] = np.eye(n)
        eye.setflags(write=False)
    return eye


def find_conflicts(hard: HardConstraints, solver: QPSolver, tol: float = 1e-6) -> list[str]:
    """Names of the constraint rows that cannot all hold (slack analysis).

    Re-solves with a nonnegative slack on every hard row, minimising the weighted sum
    of slacks (an L1 cost, so the slack concentrates on a few rows instead of
    spreading over all of them): ``A v - s+ + s- = b``, ``G v - s <= h``, ``s >= 0``.
    The rows that needed a slack are one side of the conflict; a second solve that
    makes them expensive to relax finds the other side (e.g. the contact rows, then
    the velocity limits that keep the contact from being met). Returns both sides,
    [] if the rows are feasible or the analysis fails.
    """
    G, h = hard.inequality_rows()
    hard.ensure_names()
    names = hard.eq_names + hard.inequality_names()
    weights = np.ones(len(names))
    first = _slacks(hard, G, h, weights, solver)
    if first is None:
        return []
    side_a = np.flatnonzero(first > tol)
    if side_a.size == 0:
        return []
    weights[side_a] = 1e4
    second = _slacks(hard, G, h, weights, solver)
    side_b = np.zeros(0, dtype=int) if second is None else np.flatnonzero(second > tol)
    rows = list(dict.fromkeys([*side_a.tolist(), *side_b.tolist()]))
    return [names[i] for i in rows]


def _slacks(
    hard: HardConstraints, G: np.ndarray, h: np.ndarray, weights: np.ndarray, solver: QPSolver
) -> np.ndarray | None:
    """Slack per hard row (equalities first) of the weighted L1 relaxation; None on failure."""
    nv = hard.nv
    m_eq, m_in = hard.n_eq, G.shape[0]
    n_s = 2 * m_eq + m_in
    P = 1e-8 * np.eye(nv + n_s)  # keeps the QP definite
    w_eq, w_in = weights[:m_eq], weights[m_eq:]
    q = np.concatenate((np.zeros(nv), w_eq, w_eq, w_in))
    eye_eq = np.eye(m_eq)
    A = np.hstack((hard.A, -eye_eq, eye_eq, np.zeros((m_eq, m_in)))) if m_eq else None
    b = hard.b if m_eq else None
    Gs = np.vstack(
        (
            np.hstack((G, np.zeros((m_in, 2 * m_eq)), -np.eye(m_in))),
            np.hstack((np.zeros((n_s, nv)), -np.eye(n_s))),
        )
    )
    hs = np.concatenate((h, np.zeros(n_s)))
    # accurate backends first: loose ones leave small slacks everywhere
    for backend in dict.fromkeys(("clarabel", "proxqp", solver.name)):
        try:
            y = QPSolver(backend).solve(P, q, Gs, hs, A, b)
        except Exception:  # try the next backend; analysis is best effort
            continue
        s = y[nv:]
        return np.concatenate((s[:m_eq] + s[m_eq : 2 * m_eq], s[2 * m_eq :]))
    return None


__all__ = ["HardConstraints", "QPError", "find_conflicts"]
