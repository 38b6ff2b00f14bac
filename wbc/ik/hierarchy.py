"""The strict lexicographic cascade, by null-space elimination.

Hard equalities (contacts) are solved first: ``v = x_0 + N_0 z`` with ``N_0`` an
orthonormal basis of their kernel. Level ``k`` then solves, in the reduced
variable ``z`` (shape (r_k,)),

    min ||M_k z - r_k||^2 + eps ||z||^2   s.t.  G (x_k + N_k z) <= h,  lb <= x_k + N_k z <= ub

with ``M_k = A_k N_k`` and ``r_k = b_k - A_k x_k``. Its optimal ``A_k v`` is unique
(the cost is strictly convex in ``A_k v``), so the set of level-k optima is the
feasible set intersected with ``M_k z = M_k z*``: the next level moves only in
``ker(M_k)``, ``N_{k+1} = N_k ker(M_k)``, and can never change level k's residual.

Rows active with a positive multiplier at level k are active at every optimum
of level k (complementary slackness), so they are fixed as equalities too.

Shortcut (exact, :mod:`wbc.ik.active_set`): a level first tries its
unconstrained minimum-norm step, then a least-squares repair, a warm active-set
guess and a primal active-set method; an answer is used only if it passes the
KKT test. Otherwise the QP backend solves the level (``eps = 1e-9``), and its
answer is polished to the exact KKT point on the backend's active set.
"""

from __future__ import annotations

import math
import time
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from wbc.errors import InfeasibleQP, QPError
from wbc.ik.active_set import ActiveSetMixin
from wbc.ik.hard import HardConstraints, find_conflicts
from wbc.ik.least_distance import LeastDistance
from wbc.ik.linalg import lstsq_nullspace, lstsq_step
from wbc.ik.qp_record import QPRecord
from wbc.ik.solvers import QPSolver


@dataclass
class Level:
    """Stacked weighted rows of one priority level: minimise ``||A v - b||^2``.

    Attributes:
        A: shape (m, nv). b: shape (m,).
        tasks: ``(name, start_row, stop_row)`` of each task, for reports.
        a_key: equal for two levels only if their ``A`` are equal (None: unknown), so that a
            solver may reuse what it derived from ``A`` (the engine gives one to a level of
            constant rows, posture and damping, while their weights stay).
    """

    A: np.ndarray
    b: np.ndarray
    tasks: list[tuple[str, int, int]] = field(default_factory=list)
    a_key: int | None = None


class LevelResult:
    """What one level did this tick.

    Attributes:
        level: index, 0 = highest.
        n_free: dimension of the free space it optimised over.
        rank: rank of its rows in that space (what it fixed for lower levels).
        residual: weighted residual ``||A v - b||`` at its own optimum.
        method: ``"ls"`` (the shortcut sufficed) or the QP backend name.
        active_rows: indices of its active rows in ``hard.inequality_rows()``; ``active``
            gives their names. A solver may pass a function instead: it is called once,
            when the rows are first read (reports only need them now and then).
        solve_time: wall time of the level [s].
    """

    def __init__(
        self,
        level: int,
        n_free: int,
        rank: int,
        residual: float,
        method: str,
        active_rows: np.ndarray | Callable[[], np.ndarray],
        solve_time: float,
        hard: HardConstraints | None = None,
    ) -> None:
        self.level = level
        self.n_free = n_free
        self.rank = rank
        self.residual = residual
        self.method = method
        self._rows = active_rows
        self.solve_time = solve_time
        self.hard = hard

    @property
    def active_rows(self) -> np.ndarray:
        if callable(self._rows):
            self._rows = self._rows()
        return self._rows

    @property
    def active(self) -> list[str]:
        """Names of the active rows (built on demand: names cost more than the solve)."""
        rows = self.active_rows
        if self.hard is None or rows.size == 0:
            return []
        return self.hard.inequality_names_at(rows)

    def __repr__(self) -> str:
        return (
            f"LevelResult(level={self.level}, n_free={self.n_free}, rank={self.rank}, "
            f"residual={self.residual:.3e}, method={self.method!r})"
        )


Recorder = Callable[[Any], None]
_NONE = np.zeros(0, dtype=int)


class Cascade(ActiveSetMixin):
    """Solves a list of levels lexicographically under hard constraints.

    Args:
        solver: the QP backend for levels where inequalities are active.
        shortcut: try the least-squares solution and a few active-set guesses before the QP
            backend; a guess is used only if it passes the KKT test (exact, see module doc).
        regularization: ``eps`` of the level QPs [1], tiny; makes P definite.
        rank_tol: relative rank threshold of the null-space updates.
        feas_tol: tolerance on constraint rows when checking a solution [same units as rows].
        recorder: called once per level per tick with the level's QP
            (a :class:`~wbc.ik.qp_record.QPRecord`).
    """

    def __init__(
        self,
        solver: QPSolver,
        *,
        shortcut: bool = True,
        regularization: float = 1e-9,
        rank_tol: float = 1e-9,
        feas_tol: float = 1e-9,
        recorder: Recorder | None = None,
    ) -> None:
        self.solver = solver
        self.shortcut = shortcut
        self.polish = True
        self.regularization = regularization
        self.rank_tol = rank_tol
        self.feas_tol = feas_tol
        self.recorder = recorder
        self.active_tol = 1e-7
        self.relax_tol = 1e-6  # violations below this are backend tolerance, not infeasibility
        self.active_set_iterations = 30
        self.tags: dict[str, Any] = {}
        self._warm: dict[int, np.ndarray] = {}
        #: how levels were solved (shortcut, active set, why the QP backend was needed)
        self.stats: Counter[str] = Counter()
        self._active: dict[int, np.ndarray] = {}  # per level, rows of hard.inequality_rows()
        self._local_active = np.zeros(0, dtype=int)
        self._local_fixed = np.zeros(0, dtype=int)
        self._repair_rows = np.zeros(0, dtype=int)

    def solve(
        self, levels: Sequence[Level], hard: HardConstraints, tick: int = -1
    ) -> tuple[np.ndarray, list[LevelResult]]:
        """Velocity ``v`` (shape (nv,)) and one :class:`LevelResult` per level.

        Raises:
            InfeasibleQP: hard constraints conflict; ``conflicts`` names the rows.
            QPError: a backend failed for another reason.
        """
        nv = hard.nv
        x, N, eq_rank = (
            lstsq_nullspace(hard.A, hard.b, self.rank_tol)
            if hard.n_eq
            else (
                np.zeros(nv),
                np.eye(nv),
                0,
            )
        )
        if hard.n_eq and eq_rank < hard.n_eq:  # independent rows are always consistent
            bad = np.abs(hard.A @ x - hard.b) > 1e-7 * (1.0 + np.abs(hard.b))
            if bad.any():
                hard.ensure_names()
                raise InfeasibleQP(
                    "contact equalities are inconsistent (rank-deficient contact Jacobian)",
                    problem=hard,
                    conflicts=[n for n, k in zip(hard.eq_names, bad, strict=True) if k],
                )
        results: list[LevelResult] = []
        n_levels = len(levels)
        Gf, hf = hard.inequality_rows()
        for k, level in enumerate(levels):
            t0 = time.perf_counter()
            n_free = N.shape[1]
            if n_free == 0 or level.A.shape[0] == 0:
                res = _residual(level, x)
                results.append(
                    LevelResult(k, n_free, 0, res, "none", _NONE, time.perf_counter() - t0, hard)
                )
                continue
            M = level.A @ N
            r = level.b - level.A @ x
            gap_all = hf - Gf @ x
            # rows that x already violates (backend tolerance of a higher level) may not get worse
            if gap_all.min(initial=0.0) > -self.relax_tol:  # no row violated beyond tolerance
                dz_all = np.maximum(gap_all, 0.0)
            else:
                dz_all = np.where(gap_all > -self.relax_tol, np.maximum(gap_all, 0.0), gap_all)
            dz_all += self.feas_tol
            if self.shortcut and self.recorder is None and M.shape[0] >= M.shape[1]:
                # rows of full column rank (the damped lowest level): one QR serves the
                # unconstrained step, its check and the active set (wbc.ik.least_distance)
                full = self._full_rank_level(M, r, N, Gf, dz_all, k, hard)
                if full is not None:
                    x = x + N @ full
                    N = N[:, :0]
                    res = _residual(level, x)
                    results.append(
                        LevelResult(
                            k,
                            n_free,
                            n_free,
                            res,
                            "ls",
                            self._active[k],
                            time.perf_counter() - t0,
                            hard,
                        )
                    )
                    continue
            if self.shortcut and self.recorder is None:
                # hot path, in velocity space: unconstrained min-norm step, then one check
                Nz_ls, N_next, rank = lstsq_step(M, r, N, self.rank_tol)
                Nz = self._zero_cost_repair(level.A, r, N, Nz_ls, Gf, dz_all, k)
                if Nz is not None:
                    x = x + Nz
                    N = N_next
                    self._active[k] = self._repair_rows
                    self._repair_rows = _NONE
                    self.stats["least squares"] += 1
                    res = _residual(level, x)
                    results.append(
                        LevelResult(
                            k, n_free, rank, res, "ls", _NONE, time.perf_counter() - t0, hard
                        )
                    )
                    continue
            if self.shortcut and self.recorder is None:
                # same step in z coordinates (N has orthonormal columns): no second QR
                z, ker = N.T @ Nz_ls, N.T @ N_next
            else:
                z, ker, rank = lstsq_nullspace(M, r, self.rank_tol)
            Cz = Gf @ N
            # rows constant on this subspace hold already (checked at the level that fixed them)
            rows = (
                np.flatnonzero(np.abs(Cz).max(axis=1) > 1e-10) if Cz.shape[0] else np.zeros(0, int)
            )
            if rows.size < Cz.shape[0]:
                self._check_constant_rows(dz_all, rows, hard, k)
            Cz = Cz[rows]
            dz = dz_all[rows]
            method = "ls"
            qp_z_used = None
            # last tick's active rows of this level, as local row indices
            was = np.zeros(Gf.shape[0], dtype=bool)
            last = self._active.get(k, np.zeros(0, dtype=int))
            was[last[last < was.size]] = True  # the polygon's edge count may change
            prev = np.flatnonzero(was[rows])
            z_acc = self._active_set(M, r, z, Cz, dz, prev) if self.shortcut else None
            if self.recorder is not None:
                P, q = self._level_cost(M, r)
                self._record(P, q, Cz, dz, k, n_levels, tick, "ls" if z_acc is not None else "qp")
            if z_acc is None:
                P, q = self._level_cost(M, r)
                z_qp = self._solve_level(P, q, Cz, dz, k, hard)
                method = self.solver.name
                qp_active = np.flatnonzero(Cz @ z_qp >= dz - self.active_tol)
                # polish: the exact KKT point on the backend's active set, free of the
                # regularisation and of the backend's tolerance (same answer for every backend)
                z_pol = self._active_set(M, r, z, Cz, dz, qp_active) if self.polish else None
                if z_pol is None:
                    z = z_qp
                    self._local_active = qp_active
                else:
                    z = z_pol
                qp_z_used = z_qp
            else:
                z = z_acc
            self._warm[k] = z
            active_local = self._local_active
            # rows to fix: known from the KKT test when a guess passed it, else estimated
            fixed = (
                self._local_fixed
                if method == "ls" or z is not qp_z_used
                else self._strictly_active(M, r, z, Cz, active_local)
            )
            if fixed.size and ker.shape[1]:  # (no kernel left: fixing rows changes nothing)
                # a row with a positive multiplier is active at every optimum of this level
                # (complementary slackness holds for any primal-dual optimal pair): fix it
                _, ker, _ = lstsq_nullspace(
                    np.vstack((M, Cz[fixed])), np.zeros(M.shape[0] + fixed.size), self.rank_tol
                )
            # the level's optimal set is {M z = M z*}: lower levels move in ker(M) only
            x = x + N @ z
            N = N @ ker
            self._active[k] = rows[active_local]
            res = _residual(level, x)
            results.append(
                LevelResult(
                    k, n_free, rank, res, method, self._active[k], time.perf_counter() - t0, hard
                )
            )
        if n_levels == 0 and not _feasible(Gf, hf, x, 1e-6):
            conflicts = find_conflicts(hard, self.solver)
            raise InfeasibleQP("hard constraints are infeasible", problem=hard, conflicts=conflicts)
        return x, results

    def _full_rank_level(
        self,
        M: np.ndarray,
        r: np.ndarray,
        N: np.ndarray,
        G: np.ndarray,
        d_all: np.ndarray,
        k: int,
        hard: HardConstraints,
    ) -> np.ndarray | None:
        """Optimal ``z`` of a level whose ``M`` has full column rank, or None (general path).

        Its optimum is unique, so nothing is left for lower levels. The unconstrained
        optimum is used if every row holds; otherwise the least-distance active set, whose
        answer must pass the KKT test (:meth:`_least_distance`).
        """
        Cz = G @ N
        rows = np.flatnonzero(np.abs(Cz).max(axis=1) > 1e-10) if Cz.shape[0] else _NONE
        if rows.size < Cz.shape[0]:
            if d_all.min() < 0.0:  # only a violated row can make the problem infeasible
                self._check_constant_rows(d_all, rows, hard, k)
            Cz = Cz[rows]
        d = d_all[rows]
        ld = LeastDistance(M, r, Cz, d)
        if not ld.ok:
            return None
        z = ld.z(ld.y0)
        excess = Cz @ z - d
        if excess.max(initial=0.0) <= 0.0 or not (excess > 1e-12 * (1.0 + np.abs(d))).any():
            self.stats["least squares"] += 1
            self._active[k] = _NONE
            return z
        # last tick's active rows of this level, as local row indices
        was = np.zeros(G.shape[0], dtype=bool)
        last = self._active.get(k, _NONE)
        was[last[last < was.size]] = True
        z_opt = self._least_distance(M, r, Cz, d, np.flatnonzero(was[rows]), ld)
        if z_opt is None:
            return None
        self._warm[k] = z_opt
        self._active[k] = rows[self._local_active]
        return z_opt

    def _check_constant_rows(
        self, d: np.ndarray, kept: np.ndarray, hard: HardConstraints, k: int
    ) -> None:
        """Rows no free direction can change must already hold; else the problem is infeasible.

        ``d`` is the relaxed room of every row: negative exactly where ``x`` violates a
        row by more than the backend tolerance.
        """
        const = np.ones(d.size, dtype=bool)
        const[kept] = False
        if (d[const] < 0.0).any():
            conflicts = find_conflicts(hard, self.solver)
            raise InfeasibleQP(
                "hard constraints are infeasible", problem=hard, level=k, conflicts=conflicts
            )

    def _level_cost(self, M: np.ndarray, r: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cost of the level QP in ``z``: ``1/2 z^T P z + q^T z``."""
        P = M.T @ M
        P[np.diag_indices_from(P)] += self.regularization
        return P, -(M.T @ r)

    def _solve_level(
        self,
        P: np.ndarray,
        q: np.ndarray,
        Gz: np.ndarray,
        hz: np.ndarray,
        k: int,
        hard: HardConstraints,
    ) -> np.ndarray:
        warm = self._warm.get(k)
        init = warm if warm is not None and warm.shape == q.shape else None
        G = Gz if Gz.shape[0] else None
        h = hz if Gz.shape[0] else None
        try:
            return self.solver.solve(P, q, G, h, initvals=init, level=k)
        except QPError as exc:
            conflicts = find_conflicts(hard, self.solver)
            if conflicts:
                raise InfeasibleQP(
                    "hard constraints are infeasible",
                    problem=exc.problem,
                    level=k,
                    conflicts=conflicts,
                ) from exc
            raise

    def _record(
        self,
        P: np.ndarray,
        q: np.ndarray,
        G: np.ndarray,
        h: np.ndarray,
        level: int,
        n_levels: int,
        tick: int,
        method: str,
    ) -> None:
        assert self.recorder is not None
        warm = self._warm.get(level)
        x0 = warm if warm is not None and warm.shape == q.shape else None
        Gr, hr = (G, h) if G.shape[0] else (None, None)
        tags = {k: v for k, v in self.tags.items() if k in ("robot", "scenario", "phase")}
        meta: dict[str, str | int | float | bool] = {"method": method, "solver": self.solver.name}
        rec = QPRecord(
            P=P.copy(),
            q=q.copy(),
            G=None if Gr is None else Gr.copy(),
            h=None if hr is None else hr.copy(),
            x0=None if x0 is None else x0.copy(),
            tick=tick,
            level=level,
            n_levels=n_levels,
            meta=meta,
            **tags,
        )
        self.recorder(rec)


def _residual(level: Level, x: np.ndarray) -> float:
    """``||A v - b||`` of a level at ``v = x``."""
    e = level.A @ x - level.b
    return math.sqrt(float(e @ e))


def _feasible(G: np.ndarray, h: np.ndarray, x: np.ndarray, tol: float) -> bool:
    return bool(G.shape[0] == 0 or (G @ x <= h + tol).all())
