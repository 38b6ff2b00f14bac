"""The whole priority hierarchy in one call of compiled code (DAQP's hierarchical QP).

DAQP (>= 0.11) solves a lexicographic sequence of constraint groups natively: the rows of
``blower <= A x <= bupper`` are split by ``break_points``; the rows before the first break
point are hard, and each later group is solved with a slack on every row, its optimal
slacks then frozen for the groups below.

How a task level ``min ||A_k v - b_k||^2`` becomes such a group, exactly:

- **Rows of equal norm.** DAQP works on the least-distance form of the QP (``u = R v``,
  ``H = R^T R``) and measures a soft row's slack per *normalised* row, i.e. as the distance
  of ``v`` to the row's hyperplane in the metric of ``H``: a group ``A_k v = b_k`` would
  minimise ``sum_i (a_i v - b_i)^2 / (a_i H^-1 a_i^T)``, not ``||A_k v - b_k||^2``, and the
  weights inside a level would be lost (measured: levels 3-30 % above the exact optimum on
  random conflicting problems). The level is therefore given to DAQP as the equivalent rows
  ``Q^T [A_k; 0] v = Q^T [b_k; 0]``, ``Q`` orthogonal (the same least-squares problem, the
  same optimal set) chosen so that every row has the same norm in that metric: with
  ``A_k H^-1 A_k^T = U L U^T`` and a normalised Hadamard matrix ``F`` (entries
  ``+-1/sqrt(p)``, ``p`` the level's row count rounded up to a power of two, the rows
  padded with zeros), ``Q = U F`` gives each row the norm ``trace(L) / p``. Then DAQP's
  objective is ``||A_k v - b_k||^2`` up to a constant: the hierarchy is exact, with no
  variable added.
- **Plain rows first.** The normalisation changes the solution only where a level cannot
  be met: a level whose rows all hold at the optimum has the same solution set whatever
  its rows' norms. Each tick is therefore solved first with the levels' rows as they are
  (no eigendecomposition, no metric); only when a soft level is left with a residual above
  :data:`FEASIBLE_TOL` is the tick solved again with every soft level's rows normalised.
  Measured: on the default carry's stack (one soft level, the CoM) the second solve never
  ran; on `wbc bench ik`'s reach stack it ran on a quarter of the Talos ticks and 5 % of the
  G1's.
- **The lowest level as the cost.** A lowest level whose rows have full column rank (the
  posture and damping regularisers) leaves no freedom below it: it is the cost
  ``c/2 ||A v - b||^2 + eps ||v||^2``, scaled by :data:`COST_SCALE` so that it never trades
  against the soft groups' slacks (weighted by ``1 / rho_soft``).

Measured against the exact cascade (:class:`wbc.ik.hierarchy.Cascade`) on the carry stack
and on random conflicting problems: level residuals equal to 1e-4 or better
(``tests/test_ik_hqp.py``). Reports are the cascade's: per level its residual and the hard
inequality rows active at the solution; an infeasible hard set raises
:class:`~wbc.errors.InfeasibleQP` naming the conflicting rows.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np
from scipy.linalg import LinAlgError
from scipy.linalg.lapack import dpotrf, dpotrs, dsyevd

from wbc.errors import InfeasibleQP, QPError
from wbc.ik.hard import HardConstraints, find_conflicts
from wbc.ik.hierarchy import Level, LevelResult
from wbc.ik.solvers import QPSolver

#: slack weight of DAQP's soft groups [1] (measured on random problems: 1e-6 left levels
#: up to 1.6e-2 off, 1e-9 within 1e-4)
RHO_SOFT = 1e-9
#: scale of the lowest level when it is the cost [1] (unscaled it left 1e-5 on level 0)
COST_SCALE = 1e-6
#: DAQP's "infinite" bound
_BIG = 1e30
#: regularisation of the cost [1]: keeps H definite when no level is moved into it
EPS = 1e-9
#: exit flags of DAQP that mean solved (2: some soft rows could not all hold, as expected)
_SOLVED = (1, 2)
#: a hard row within this of its bound (relative, DAQP's primal tolerance) is active
ACTIVE_TOL = 1e-6
#: a soft level whose residual [its rows' units] is at most this times ``1 + ||b_k||`` is
#: met: its rows' norms did not matter (see "Plain rows first" above). DAQP leaves a met
#: level at about 2e-6 (its slacks' regularisation; measured on the reach stack, Talos and
#: G1, where the exact cascade leaves 1e-15): the threshold is 50 times that
FEASIBLE_TOL = 1e-4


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
        self.iterations = 0
        #: whether the last tick needed the normalised rows (a soft level was left unmet)
        self.normalised = False
        self._cache: dict[tuple[int, int, int, tuple[int, ...]], _Buffers] = {}
        self._last: tuple[tuple[int, int, int, tuple[int, ...]], _Buffers] | None = None
        #: the cost's rows (their level's ``a_key``, or as bytes), its ``H`` and metric: the
        #: posture and damping rows change only when their weights do, so ``H`` and its metric
        #: are reused while they stay
        self._cost: tuple[int | bytes, np.ndarray, _LazyMetric] | None = None

    def _buffers(self, nv: int, m_eq: int, m_in: int, sizes: tuple[int, ...]) -> _Buffers:
        key = (nv, m_eq, m_in, sizes)
        last = self._last
        if last is not None and last[0] == key:  # the shape of the last tick, usually
            return last[1]
        buf = self._cache.get(key)
        if buf is None:
            if len(self._cache) > 32:  # shapes change only with masks and held joints
                self._cache.clear()
            buf = self._cache[key] = _Buffers(nv, m_eq, m_in, sizes)
        self._last = (key, buf)
        return buf

    def _cost_matrix(self, level: Level) -> tuple[np.ndarray, _LazyMetric]:
        """``H = COST_SCALE A^T A + EPS I`` (shape (nv, nv)) of the cost level's rows ``A``
        and its metric, recomputed only when ``A`` changed since the last tick (known from the
        level's ``a_key``, else compared as bytes)."""
        cost = self._cost
        A = level.A
        key: int | bytes = A.tobytes() if level.a_key is None else level.a_key
        if cost is not None and cost[0] == key and cost[1].shape[0] == A.shape[1]:
            return cost[1], cost[2]
        H = (COST_SCALE * A.T).dot(A)
        H.flat[:: A.shape[1] + 1] += EPS
        # DAQP takes H as a writable buffer but leaves it unchanged (checked): one H serves
        # every tick until A changes
        metric = _LazyMetric(H)
        self._cost = (key, H, metric)
        return H, metric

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
        f: np.ndarray | None = None
        if self.cost_level and levels and levels[-1].A.shape[0] >= nv:
            n_soft -= 1
            last = levels[-1]
            H, metric = self._cost_matrix(last)
            f = -COST_SCALE * last.A.T.dot(last.b)
        else:
            H = EPS * np.eye(nv)
            metric = _LazyMetric(H)
        soft = levels[:n_soft]
        v = self._call(H, f, hard, [(lv.A, lv.b) for lv in soft])
        residuals = [_residual(lv, v) for lv in soft]
        self.normalised = not all(
            r <= FEASIBLE_TOL * (1.0 + math.sqrt(float(lv.b.dot(lv.b))))
            for lv, r in zip(soft, residuals, strict=True)
        )
        if self.normalised:
            v = self._call(H, f, hard, [_equal_rows(lv.A, lv.b, metric()) for lv in soft])
            residuals = [_residual(lv, v) for lv in soft]
        residuals += [_residual(lv, v) for lv in levels[n_soft:]]
        elapsed = (time.perf_counter() - t0) / max(len(levels), 1)
        active = _ActiveRows(v, hard)
        results = [
            LevelResult(k, nv, 0, r, self.name, active, elapsed, hard)
            for k, r in enumerate(residuals)
        ]
        return v, results

    def _call(
        self,
        H: np.ndarray,
        f: np.ndarray | None,
        hard: HardConstraints,
        soft: list[tuple[np.ndarray, np.ndarray]],
    ) -> np.ndarray:
        """DAQP's solution ``x`` (shape (nv,)) of the hard rows and the soft groups ``soft``."""
        nv = hard.nv
        m_eq, m_in = hard.A.shape[0], hard.G.shape[0]
        buf = self._buffers(nv, m_eq, m_in, tuple([A_k.shape[0] for A_k, _ in soft]))
        A, upper, lower = buf.A, buf.upper, buf.lower
        np.minimum(hard.ub, _BIG, out=buf.upper_bounds)
        np.maximum(hard.lb, -_BIG, out=buf.lower_bounds)
        if m_eq:
            buf.A_eq[...] = hard.A
            buf.upper_eq[...] = hard.b
            buf.lower_eq[...] = hard.b
        if m_in:
            buf.A_in[...] = hard.G
            buf.upper_in[...] = hard.h
        for (A_k, b_k), (A_v, upper_v, lower_v) in zip(soft, buf.levels, strict=True):
            A_v[...] = A_k
            upper_v[...] = b_k
            lower_v[...] = b_k
        x, _, flag, info = self._daqp.solve(
            H,
            f,
            A,
            upper,
            lower,
            buf.sense,
            break_points=buf.breaks,
            rho_soft=self.rho_soft,
        )
        self.iterations = int(info["iterations"])
        x = np.array(x, dtype=float)  # summed as an array: np.sum of DAQP's buffer costs 10 us
        # (np.add.reduce is x.sum() without its Python wrapper)
        if flag not in _SOLVED or not math.isfinite(np.add.reduce(x)):
            conflicts = find_conflicts(hard, self.solver)
            if conflicts or flag == -1:
                raise InfeasibleQP(
                    f"hard constraints are infeasible (DAQP exit flag {flag})",
                    problem=hard,
                    conflicts=conflicts,
                )
            raise QPError(f"DAQP's hierarchical solve failed (exit flag {flag})")
        return x


def _residual(level: Level, v: np.ndarray) -> float:
    """``||A v - b||`` of ``level`` at ``v`` [its rows' units]."""
    e = level.A.dot(v)
    e -= level.b
    return math.sqrt(e.dot(e))


class _Buffers:
    """DAQP's arrays for one problem shape, reused from tick to tick: rows (after the simple
    bounds of ``v``) the hard equalities, the hard inequalities, then each soft level's."""

    def __init__(self, nv: int, m_eq: int, m_in: int, sizes: tuple[int, ...]) -> None:
        m = m_eq + m_in + sum(sizes)
        self.A = np.zeros((m, nv))
        self.upper = np.zeros(nv + m)
        self.lower = np.full(nv + m, -_BIG)  # the inequalities' lower bounds stay -inf
        self.sense = np.zeros(nv + m, dtype=np.int32)
        self.sense[nv : nv + m_eq] = 5  # equalities
        self.sense[nv + m_eq + m_in :] = 5  # the soft levels' rows (equalities with slacks)
        #: first row of each soft level in A, and the end of the last
        self.stops = np.cumsum((m_eq + m_in, *sizes)).tolist()
        self.breaks = np.asarray([nv + s for s in self.stops], dtype=np.int32)
        # views of each block, made once: a tick only copies into them
        self.upper_bounds, self.lower_bounds = self.upper[:nv], self.lower[:nv]
        self.A_eq, self.A_in = self.A[:m_eq], self.A[m_eq : m_eq + m_in]
        self.upper_eq, self.lower_eq = self.upper[nv : nv + m_eq], self.lower[nv : nv + m_eq]
        self.upper_in = self.upper[nv + m_eq : nv + m_eq + m_in]
        self.levels = [
            (
                self.A[start:stop],
                self.upper[nv + start : nv + stop],
                self.lower[nv + start : nv + stop],
            )
            for start, stop in zip(self.stops[:-1], self.stops[1:], strict=True)
        ]


class _LazyMetric:
    """The :class:`_Metric` of ``H``, factorised on first use (only a tick whose plain rows
    left a level unmet needs it)."""

    def __init__(self, H: np.ndarray) -> None:
        self.H = H
        self._metric: _Metric | None = None

    def __call__(self) -> _Metric:
        if self._metric is None:
            self._metric = _Metric(self.H)
        return self._metric


class _Metric:
    """``H^-1`` applied to row vectors: a diagonal ``H`` (posture and damping) directly,
    else through its Cholesky factor (LAPACK's potrf and potrs called directly: what
    scipy's cho_factor and cho_solve call, without their checks, which cost as much)."""

    def __init__(self, H: np.ndarray) -> None:
        d = np.diag(H)
        # the diagonal is nonzero (EPS is added to it): H is diagonal iff nothing else is
        if np.count_nonzero(H) == np.count_nonzero(d):
            self.inv_diag: np.ndarray | None = 1.0 / d
            self.factor = None
        else:
            self.inv_diag = None
            factor, info = dpotrf(H, lower=0, clean=0)
            if info != 0:
                raise LinAlgError(f"Cholesky factorisation of the cost failed (LAPACK info {info})")
            self.factor = factor

    def gram(self, A: np.ndarray) -> np.ndarray:
        """``A H^-1 A^T``, shape (m, m)."""
        if self.inv_diag is not None:
            return (A * self.inv_diag).dot(A.T)
        assert self.factor is not None
        x, info = dpotrs(self.factor, A.T, lower=0)
        if info != 0:
            raise LinAlgError(f"Cholesky solve with the cost failed (LAPACK info {info})")
        return A.dot(x)


def _equal_rows(A: np.ndarray, b: np.ndarray, metric: _Metric) -> tuple[np.ndarray, np.ndarray]:
    """Rows ``Q^T [A; 0]``, ``Q^T [b; 0]`` equivalent to ``A v = b`` in least squares whose
    rows all have the same norm in the metric of ``H`` (see the module doc)."""
    m = A.shape[0]
    if m <= 1:  # one row: its normalisation is a constant factor
        return A, b
    p = 1 << (m - 1).bit_length()  # a power of two >= m
    _, U, info = dsyevd(metric.gram(A))  # LAPACK directly: numpy's wrapper costs more
    if info != 0:
        raise QPError(f"eigendecomposition of a level's rows failed (LAPACK info {info})")
    # Q = blockdiag(U, I) F, F symmetric: Q^T [A; 0] = F[:, :m] U^T A (p rows)
    W = _hadamard(p)[:, :m].dot(U.T)
    return W.dot(A), W.dot(b)


_HADAMARD: dict[int, np.ndarray] = {}


def _hadamard(p: int) -> np.ndarray:
    """The normalised Sylvester-Hadamard matrix of order ``p`` (a power of two): orthogonal,
    every entry ``+-1/sqrt(p)``."""
    H = _HADAMARD.get(p)
    if H is None:
        H = np.ones((1, 1))
        while H.shape[0] < p:
            H = np.block([[H, H], [H, -H]])
        H = H / math.sqrt(p)
        H.setflags(write=False)
        _HADAMARD[p] = H
    return H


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
