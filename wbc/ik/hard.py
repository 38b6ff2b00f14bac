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
        bound_src: list[tuple[Constraint, Bounds, np.ndarray, np.ndarray]] = []
        lb, ub = np.full(nv, -np.inf), np.full(nv, np.inf)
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
                idx = rows.indices
                tighter_lo = rows.lower > lb[idx]
                tighter_up = rows.upper < ub[idx]
                lb[idx] = np.where(tighter_lo, rows.lower, lb[idx])
                ub[idx] = np.where(tighter_up, rows.upper, ub[idx])
                bound_src.append((c, rows, tighter_lo, tighter_up))
        hard = cls(
            nv,
            np.vstack(A) if A else np.zeros((0, nv)),
            np.concatenate(b) if b else np.zeros(0),
            [],
            np.vstack(G) if G else np.zeros((0, nv)),
            np.concatenate(h) if h else np.zeros(0),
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
        for c, rows, lo, up in bound_src:  # later (tighter) bounds overwrite earlier ones
            for j in np.flatnonzero(lo):
                lb_names[rows.indices[j]] = f"{c.name}[{rows.labels[j]} lower]"
            for j in np.flatnonzero(up):
                ub_names[rows.indices[j]] = f"{c.name}[{rows.labels[j]} upper]"
        self.lb_names, self.ub_names = lb_names, ub_names
        self._sources = None

    def inequality_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """Inequalities and finite bounds as one ``G v <= h`` (cached)."""
        if self._rows is None:
            up = np.flatnonzero(np.isfinite(self.ub))
            lo = np.flatnonzero(np.isfinite(self.lb))
            eye = _eye(self.nv)
            G = np.vstack((self.G, eye[up], -eye[lo]))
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

    def active_rows(self, v: np.ndarray, tol: float) -> list[str]:
        """Names of the inequality rows (bounds included) active at ``v`` [shape (nv,)]."""
        G, h = self.inequality_rows()
        if G.shape[0] == 0:
            return []
        active = np.flatnonzero(G @ v >= h - tol * (1.0 + np.abs(h)))
        names = self.inequality_names()
        return [names[i] for i in active]


_EYES: dict[int, np.ndarray] = {}


def _eye(n: int) -> np.ndarray:
    """A shared identity matrix (read only)."""
    eye = _EYES.get(n)
    if eye is None:
        eye = _EYES[n] = np.eye(n)
        eye.setflags(write=False)
    return eye


def find_conflicts(hard: HardConstraints, solver: QPSolver, tol: float = 1e-6) -> list[str]:
    """Names of the constraint rows that cannot all hold (slack analysis).

    Solves, over ``y = [v; s_eq; s_in]``, ``min ||s||^2 + 1e-8 ||v||^2`` with
    ``A v - s_eq = b`` and ``G v - s_in <= h``, ``s_in >= 0``, and returns the rows
    whose slack exceeds ``tol``. Returns [] if the slack problem itself fails.
    """
    nv = hard.nv
    G, h = hard.inequality_rows()
    hard.ensure_names()
    names = hard.eq_names + hard.inequality_names()
    m_eq, m_in = hard.n_eq, G.shape[0]
    n = nv + m_eq + m_in
    P = np.eye(n)
    P[:nv, :nv] *= 1e-8
    q = np.zeros(n)
    A = np.hstack((hard.A, -np.eye(m_eq), np.zeros((m_eq, m_in)))) if m_eq else None
    b = hard.b if m_eq else None
    Gs = np.vstack(
        (
            np.hstack((G, np.zeros((m_in, m_eq)), -np.eye(m_in))),
            np.hstack((np.zeros((m_in, nv + m_eq)), -np.eye(m_in))),
        )
    )
    hs = np.concatenate((h, np.zeros(m_in)))
    # accurate backends first: loose ones leave small slacks everywhere
    for backend in dict.fromkeys(("clarabel", "proxqp", solver.name)):
        try:
            y = QPSolver(backend).solve(P, q, Gs, hs, A, b)
        except Exception:  # try the next backend; analysis is best effort
            continue
        slack = np.abs(y[nv:])
        if slack.max(initial=0.0) <= tol:
            return []  # the hard constraints are feasible: the level QP failed for another reason
        return [names[i] for i in np.flatnonzero(slack > max(tol, 1e-3 * slack.max()))]
    return []


__all__ = ["HardConstraints", "QPError", "find_conflicts"]
