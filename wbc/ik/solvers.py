"""QP backends through qpsolvers: name validation, tolerances, warm starts, errors.

Every backend solves ``min 1/2 x^T P x + q^T x  s.t.  G x <= h, A x = b, lb <= x <= ub``.
Adding a backend needs nothing here when qpsolvers knows it; tighter default
tolerances for a backend are one entry of :data:`SETTINGS`.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import qpsolvers
from scipy import sparse

from wbc.errors import QPError, SolverNotFound

#: settings that make each backend accurate enough for the strict cascade (1e-8 or better)
SETTINGS: dict[str, dict[str, Any]] = {
    # ProxQP declares the tiny feasible sets of low levels infeasible with its default 1e-4
    "proxqp": {"eps_abs": 1e-9, "eps_rel": 0.0, "eps_primal_inf": 1e-12, "eps_dual_inf": 1e-12},
    "osqp": {"eps_abs": 1e-9, "eps_rel": 1e-9, "polish": True, "max_iter": 20000},
    "scs": {"eps_abs": 1e-9, "eps_rel": 1e-9, "max_iters": 50000},
    "piqp": {"eps_abs": 1e-10, "eps_rel": 1e-10},
    "qpalm": {"eps_abs": 1e-10, "eps_rel": 1e-10, "max_iter": 50000},
    "clarabel": {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10},
    "ecos": {"abstol": 1e-9, "reltol": 1e-9, "feastol": 1e-9},
    "cvxopt": {"abstol": 1e-10, "reltol": 1e-10, "feastol": 1e-10},
}

#: backends whose problems must be strictly convex (P positive definite)
NEEDS_DEFINITE = frozenset({"quadprog", "daqp"})

#: backends that use an initial guess (others ignore ``initvals``)
WARM_STARTABLE = frozenset({"proxqp", "osqp", "qpalm", "piqp", "scs", "cvxopt", "daqp"})


def available_solvers() -> list[str]:
    """Names of the QP backends installed here, sorted."""
    return sorted(qpsolvers.available_solvers)


def check_solver(name: str) -> str:
    """Return ``name`` if it is an installed qpsolvers backend.

    Raises:
        SolverNotFound: unknown or not installed; the message lists the installed ones.
    """
    if name not in qpsolvers.available_solvers:
        raise SolverNotFound(name, available_solvers())
    return name


class QPSolver:
    """One qpsolvers backend with its settings.

    Args:
        name: qpsolvers backend name, e.g. ``"proxqp"``.
        settings: extra backend settings, overriding :data:`SETTINGS`.
    """

    def __init__(self, name: str = "proxqp", **settings: Any) -> None:
        self.name = check_solver(name)
        self.settings = {**SETTINGS.get(name, {}), **settings}
        self.needs_definite = name in NEEDS_DEFINITE
        self.warm_start = name in WARM_STARTABLE
        self._sparse = name not in qpsolvers.dense_solvers
        # qpsolvers calls ProxQP's functional API, which allocates per call and ignores the
        # infeasibility tolerances; the dense QP object is reused across ticks instead.
        self._native = _ProxQPDense(self.settings) if name == "proxqp" else None

    def solve(
        self,
        P: np.ndarray,
        q: np.ndarray,
        G: np.ndarray | None = None,
        h: np.ndarray | None = None,
        A: np.ndarray | None = None,
        b: np.ndarray | None = None,
        lb: np.ndarray | None = None,
        ub: np.ndarray | None = None,
        initvals: np.ndarray | None = None,
        level: int | None = None,
    ) -> np.ndarray:
        """Solve the QP; returns the primal solution, shape (n,).

        Raises:
            QPError: the backend failed or found no solution (carries the problem).
        """
        if self._native is not None:
            return self._native.solve(P, q, G, h, A, b, lb, ub, initvals, level)
        mats: list[Any] = [P, G, A]
        if self._sparse:  # these backends take CSC matrices; converting here avoids a warning
            mats = [None if m is None else sparse.csc_matrix(m) for m in mats]
        problem = qpsolvers.Problem(mats[0], q, mats[1], h, mats[2], b, lb, ub)
        init = initvals if self.warm_start else None
        try:
            solution = qpsolvers.solve_problem(
                problem, solver=self.name, initvals=init, verbose=False, **self.settings
            )
        except Exception as exc:  # backends raise their own types (ValueError, ArithmeticError...)
            raise QPError(
                f"{self.name} failed: {type(exc).__name__}: {exc}", problem=problem, level=level
            ) from exc
        x = solution.x
        if x is None or not np.all(np.isfinite(x)):
            raise QPError(f"{self.name} found no solution", problem=problem, level=level)
        x = np.asarray(x, dtype=float)
        # "inaccurate" exits still give a usable point when it is feasible: the cascade only
        # needs feasibility to stay strict, and its KKT polish recovers the exact optimum
        if not solution.found and not _feasible(x, G, h, A, b, lb, ub, 1e-7):
            raise QPError(f"{self.name} found no solution", problem=problem, level=level)
        return x

    def __repr__(self) -> str:
        return f"QPSolver({self.name!r})"


def _feasible(
    x: np.ndarray,
    G: np.ndarray | None,
    h: np.ndarray | None,
    A: np.ndarray | None,
    b: np.ndarray | None,
    lb: np.ndarray | None,
    ub: np.ndarray | None,
    tol: float,
) -> bool:
    """``x`` satisfies every constraint of the QP within ``tol``."""
    if G is not None and h is not None and np.any(G @ x > h + tol):
        return False
    if A is not None and b is not None and np.any(np.abs(A @ x - b) > tol):
        return False
    if lb is not None and np.any(x < lb - tol):
        return False
    return not (ub is not None and np.any(x > ub + tol))


class _ProxQPDense:
    """ProxQP's dense solver object, kept while the problem dimensions stay the same."""

    def __init__(self, settings: dict[str, Any]) -> None:
        import proxsuite

        self._proxqp = proxsuite.proxqp
        self.settings = settings
        self._qp: Any = None
        self._dims: tuple[int, int, int] | None = None

    def solve(
        self,
        P: np.ndarray,
        q: np.ndarray,
        G: np.ndarray | None,
        h: np.ndarray | None,
        A: np.ndarray | None,
        b: np.ndarray | None,
        lb: np.ndarray | None,
        ub: np.ndarray | None,
        initvals: np.ndarray | None,
        level: int | None,
    ) -> np.ndarray:
        n = q.size
        C, u = G, h
        if lb is not None or ub is not None:
            eye = np.eye(n)
            rows = [] if C is None else [C]
            vals = [] if u is None else [u]
            if ub is not None:
                rows.append(eye)
                vals.append(ub)
            if lb is not None:
                rows.append(-eye)
                vals.append(-lb)
            C, u = np.vstack(rows), np.concatenate(vals)
        n_eq = 0 if A is None else A.shape[0]
        n_in = 0 if C is None else C.shape[0]
        low = None if C is None else np.full(n_in, -1e20)
        dims = (n, n_eq, n_in)
        if self._dims != dims:
            qp = self._proxqp.dense.QP(n, n_eq, n_in)
            for key, value in self.settings.items():
                setattr(qp.settings, key, value)
            qp.settings.initial_guess = self._proxqp.InitialGuess.WARM_START
            self._qp, self._dims = qp, dims
        qp = self._qp
        qp.init(P, q, A, b, C, low, u)
        if initvals is not None and initvals.shape == (n,):
            qp.solve(initvals, None, None)
        else:
            qp.solve(np.zeros(n), None, None)
        info = qp.results.info
        status = info.status
        x = np.array(qp.results.x)
        out = self._proxqp.QPSolverOutput
        # at the iteration limit a primal-feasible point is still usable: the cascade fixes
        # what a level achieved, so only feasibility matters for the levels below
        usable = status == out.PROXQP_SOLVED or (
            status == out.PROXQP_MAX_ITER_REACHED and info.pri_res <= 1e-7
        )
        if not usable or not np.all(np.isfinite(x)):
            problem = qpsolvers.Problem(P, q, G, h, A, b, lb, ub)
            raise QPError(f"proxqp found no solution ({status.name})", problem=problem, level=level)
        return x
