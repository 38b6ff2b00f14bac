"""The whole priority hierarchy in one call of compiled code (DAQP's hierarchical QP).

DAQP (>= 0.11) solves a lexicographic sequence of constraint groups natively: the rows of
``blower <= A x <= bupper`` are split by ``break_points``; the rows before the first break
point are hard, and each later group is solved with a slack on every row, its optimal
slacks then frozen for the groups below.

How a task level ``min ||A_k v - b_k||^2`` becomes such a group, exactly:

- **Residual variables.** DAQP measures a soft row's slack in its normalised (least
  distance) form, so a group of rows ``A_k v = b_k`` would minimise the distances to the
  rows' hyperplanes, not ``||A_k v - b_k||``: the task weights inside a level would be lost
  (scaling a row changes nothing). Each level gets its residual as variables instead,
  ``x = (v, w_0, w_1, ...)``: the hard rows ``A_k v - w_k = b_k`` define them, and the
  level's soft group is ``w_k = 0``, unit rows whose slack is the residual itself.
- **The lowest level as the cost.** A lowest level whose rows have full column rank (the
  posture and damping regularisers) leaves no freedom below it: it is the cost,
  ``c ||A v - b||^2 + eps ||x||^2``, scaled by :data:`COST_SCALE` so that it never trades
  against the soft groups' slacks (weighted by ``1 / rho_soft``). Solved as a group of its
  own it would need one residual variable per row (70 on Talos): 20 times slower.

Measured against the exact cascade (:class:`wbc.ik.hierarchy.Cascade`) on the carry stack
and on random conflicting problems: level residuals equal to 1e-4 or better
(``tests/test_ik_hqp.py``). Reports are the cascade's: per level its residual and the hard
inequality rows active at the solution; an infeasible hard set
raises :class:`~wbc.errors.InfeasibleQP` naming the conflicting rows.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np

from wbc.errors import InfeasibleQP, QPError
from wbc.ik.hard import HardConstraints, find_conflicts
from wbc.ik.hierarchy import Level, LevelResult
from wbc.ik.solvers import QPSolver

#: slack weight of DAQP's soft groups [1] (measured on the carry stack: 1e-6 left 2e-5 on
#: level 0, 1e-9 leaves 2e-8; 1e-12 ends in DAQP's exit flag 3 on random problems)
RHO_SOFT = 1e-9
#: scale of the lowest level when it is the cost [1]: 1e-2 let it pull level 1 by 4 %
COST_SCALE = 1e-6
#: DAQP's "infinite" bound
_BIG = 1e30
#: regularisation of the cost [1]: keeps H definite when no level is moved into it
EPS = 1e-9
#: exit flags of DAQP that mean solved (2: some soft rows could not all hold, as expected)
_SOLVED = (1, 2)
#: a hard row within this of its bound (relative, DAQP's primal tolerance) is active
ACTIVE_TOL = 1e-6


def daqp_available() -> bool:
    """DAQP >= 0.11 (the hierarchical call) is installed."""
    try:
        import daqp  # noqa: F401
    except ImportError:
        return False
    return True


class HierarchicalQP:
    """Strict priority levels under hard constraints, solved in one DAQP call per tick.

    Args:
        solver: the QP backend used only for the conflict analysis of an infeasible tick.
        cost_level: move a lowest level of full column rank into the cost (see module doc).
        rho_soft: DAQP's slack weight of the soft groups.
    """

    name = "daqp-hqp"

    def __init__(
        self,
        solver: QPSolver,
        *,
        cost_level: bool = True,
        rho_soft: float = RHO_SOFT,
    ) -> None:
        import daqp

        self._daqp = daqp
        self.solver = solver
        self.cost_level = cost_level
        self.rho_soft = rho_soft
        self.recorder = None  # recordings go through the cascade (per-level QPs)
        self.tags: dict[str, object] = {}
        self.iterations = 0
        self._cache: dict[tuple[int, int, int, tuple[int, ...]], _Buffers] = {}

    def solve(
        self, levels: Sequence[Level], hard: HardConstraints, tick: int = -1
    ) -> tuple[np.ndarray, list[LevelResult]]:
        """Velocity ``v`` (shape (nv,)) and one :class:`LevelResult` per level.

        Raises:
            InfeasibleQP: the hard constraints conflict; ``conflicts`` names the rows.
            QPError: DAQP failed for another reason.
        """
        t0 = time.perf_counter()
        nv = hard.nv
        n_soft = len(levels)
        if self.cost_level and levels and levels[-1].A.shape[0] >= nv:
            n_soft -= 1
        m_eq, m_in = hard.A.shape[0], hard.G.shape[0]
        sizes = tuple(lv.A.shape[0] for lv in levels[:n_soft])
        buf = self._buffers(nv, m_eq, m_in, sizes)
        A, upper, lower, n = buf.A, buf.upper, buf.lower, buf.n
        # variable bounds: v's from the hard constraints, the residuals' free
        np.minimum(hard.ub, _BIG, out=upper[:nv])
        np.maximum(hard.lb, -_BIG, out=lower[:nv])
        A[:m_eq, :nv] = hard.A
        upper[n : n + m_eq] = hard.b
        lower[n : n + m_eq] = hard.b
        for lv, start, stop in zip(levels, buf.stops[:-1], buf.stops[1:], strict=False):
            A[start:stop, :nv] = lv.A  # A_k v - w_k = b_k (the -I block is fixed)
            upper[n + start : n + stop] = lv.b
            lower[n + start : n + stop] = lv.b
        row = buf.stops[-1]
        A[row : row + m_in, :nv] = hard.G
        upper[n + row : n + row + m_in] = hard.h
        H, f = buf.H, buf.f
        if n_soft < len(levels):
            last = levels[-1]
            np.matmul(COST_SCALE * last.A.T, last.A, out=H[:nv, :nv])
            H.flat[:: n + 1] += EPS
            np.matmul(last.A.T, last.b, out=f[:nv])
            f[:nv] *= -COST_SCALE
        x, _, flag, info = self._daqp.solve(
            H,
            f if n_soft < len(levels) else None,
            A,
            upper,
            lower.copy(),  # DAQP moves the soft rows' bounds by their slacks, in place
            buf.sense,
            break_points=buf.breaks,
            rho_soft=self.rho_soft,
        )
        self.iterations = int(info["iterations"])
        if flag not in _SOLVED or not np.all(np.isfinite(x)):
            conflicts = find_conflicts(hard, self.solver)
            if conflicts or flag == -1:
                raise InfeasibleQP(
                    f"hard constraints are infeasible (DAQP exit flag {flag})",
                    problem=hard,
                    conflicts=conflicts,
                )
            raise QPError(f"DAQP's hierarchical solve failed (exit flag {flag})")
        v = np.array(x[:nv], dtype=float)
        elapsed = (time.perf_counter() - t0) / max(len(levels), 1)
        active = _ActiveRows(v, hard)
        results = []
        for k, lv in enumerate(levels):
            e = lv.A @ v - lv.b
            results.append(
                LevelResult(k, nv, 0, math.sqrt(float(e @ e)), self.name, active, elapsed, hard)
            )
        return v, results

    def _buffers(self, nv: int, m_eq: int, m_in: int, sizes: tuple[int, ...]) -> _Buffers:
        key = (nv, m_eq, m_in, sizes)
        buffers = self._cache.get(key)
        if buffers is None:
            if len(self._cache) > 16:  # row counts change only with the stack's masks
                self._cache.clear()
            buffers = self._cache[key] = _Buffers(nv, m_eq, m_in, sizes)
        return buffers


class _Buffers:
    """The arrays of one problem shape, reused from tick to tick.

    Variables ``x = (v, w_0, ..., w_K)``; rows (after the simple bounds of ``x``): the hard
    equalities, each soft level's ``A_k v - w_k = b_k``, the hard inequalities, then each
    level's soft group ``w_k = 0``.
    """

    def __init__(self, nv: int, m_eq: int, m_in: int, sizes: tuple[int, ...]) -> None:
        m_w = sum(sizes)
        self.n = n = nv + m_w
        m = m_eq + m_w + m_in + m_w
        self.A = np.zeros((m, n))
        self.upper = np.full(n + m, _BIG)
        self.lower = np.full(n + m, -_BIG)
        self.sense = np.zeros(n + m, dtype=np.int32)
        #: first row of each level's definition ``A_k v - w_k = b_k``, and the end of the last
        self.stops = np.cumsum((m_eq, *sizes)).tolist()
        self.sense[n : n + self.stops[-1]] = 5  # equalities
        eye = np.eye(m_w)
        self.A[m_eq : m_eq + m_w, nv:] = -eye
        first = m_eq + m_w + m_in
        self.A[first:, nv:] = eye
        self.upper[n + first :] = 0.0
        self.lower[n + first :] = 0.0
        self.sense[n + first :] = 5
        self.breaks = np.asarray(
            [n + first + s for s in np.cumsum((0, *sizes)).tolist()], dtype=np.int32
        )
        self.H = EPS * np.eye(n)
        self.f = np.zeros(n)


class _ActiveRows:
    """Active hard inequality rows at the solution (called once, when needed): the rows of
    ``hard.inequality_rows()`` that hold with equality, to DAQP's primal tolerance. (DAQP's
    multipliers after a hierarchical solve are the last level's only.)"""

    def __init__(self, v: np.ndarray, hard: HardConstraints) -> None:
        self.v = v
        self.hard = hard
        self._rows: np.ndarray | None = None

    def __call__(self) -> np.ndarray:
        if self._rows is None:
            G, h = self.hard.inequality_rows()
            gap = h - G @ self.v if G.shape[0] else np.zeros(0)
            self._rows = np.flatnonzero(gap <= ACTIVE_TOL * (1.0 + np.abs(h)))
        return self._rows
