"""Aggregates of result rows: success rate, shifted geometric mean of runtime, percentiles.

The shifted geometric mean (shift 10 us, as in qpbenchmark) counts a failed
solve at the settings group's time limit, so that a fast solver that fails
often does not rank first; percentiles are over the measured runtimes of the
calls that returned. Rows with status ``no_warm_start`` are not counted.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from wbc.qpbench.results import ResultRow

SHIFT_US = 10.0  # [us] shift of the geometric mean
DEFAULT_PENALTY_US = 1e6  # [us] runtime of a failure when a group has no time limit


def shifted_geometric_mean(values_us: Sequence[float], shift: float = SHIFT_US) -> float:
    """``exp(mean(log(t + shift))) - shift`` over runtimes [us]; nan for no value."""
    if not values_us:
        return math.nan
    t = np.asarray(values_us, dtype=float)
    return float(np.exp(np.mean(np.log(t + shift))) - shift)


@dataclass
class SolverSummary:
    """Aggregate of one solver in one settings group, cold or warm started."""

    name: str
    settings: str
    warm_start: bool
    n_problems: int
    n_success: int
    success_rate: float  # in [0, 1]
    shgeom_runtime_us: float
    shgeom_ratio: float  # to the best shgeom of the same settings and warm start
    p50_runtime_us: float
    p99_runtime_us: float
    max_primal_residual: float  # over solves where the solver reported a solution
    max_dual_residual: float
    max_duality_gap: float
    n_inaccurate: int
    n_not_found: int
    n_timeout: int
    n_exception: int
    n_known_issue: int


def counted(rows: Iterable[ResultRow]) -> list[ResultRow]:
    return [r for r in rows if r.status != "no_warm_start"]


def penalised_runtimes(rows: Iterable[ResultRow], penalty_us: float) -> list[float]:
    """Runtimes [us] with every unsuccessful solve at ``penalty_us``."""
    return [r.runtime_us if r.success else penalty_us for r in rows]


def _max(values: list[float]) -> float:
    return max(values) if values else math.inf


def summarize(rows: Iterable[ResultRow], penalty_us: Callable[[str], float]) -> list[SolverSummary]:
    """One summary per (solver, settings, warm start), sorted by settings, warm, shgeom."""
    groups: dict[tuple[str, str, bool], list[ResultRow]] = defaultdict(list)
    for r in counted(rows):
        groups[(r.solver, r.settings, r.warm_start)].append(r)
    out = []
    for (solver, settings, warm), rs in groups.items():
        measured = [r.runtime_us for r in rs if math.isfinite(r.runtime_us)]
        found = [r for r in rs if r.found]
        n_success = sum(r.success for r in rs)
        status = [r.status for r in rs]
        out.append(
            SolverSummary(
                name=solver,
                settings=settings,
                warm_start=warm,
                n_problems=len(rs),
                n_success=n_success,
                success_rate=n_success / len(rs),
                shgeom_runtime_us=shifted_geometric_mean(
                    penalised_runtimes(rs, penalty_us(settings))
                ),
                shgeom_ratio=math.nan,
                p50_runtime_us=float(np.percentile(measured, 50)) if measured else math.nan,
                p99_runtime_us=float(np.percentile(measured, 99)) if measured else math.nan,
                max_primal_residual=_max([r.primal_residual for r in found]),
                max_dual_residual=_max([r.dual_residual for r in found]),
                max_duality_gap=_max([r.duality_gap for r in found]),
                n_inaccurate=status.count("inaccurate"),
                n_not_found=status.count("not_found"),
                n_timeout=status.count("timeout"),
                n_exception=status.count("exception"),
                n_known_issue=status.count("known_issue"),
            )
        )
    best: dict[tuple[str, bool], float] = {}
    for s in out:
        key = (s.settings, s.warm_start)
        best[key] = min(best.get(key, math.inf), s.shgeom_runtime_us)
    for s in out:
        s.shgeom_ratio = s.shgeom_runtime_us / best[(s.settings, s.warm_start)]
    out.sort(key=lambda s: (s.settings, s.warm_start, s.shgeom_runtime_us))
    return out


@dataclass
class FastestEntry:
    """Fastest solver on one (robot, phase) slice, and every solver's ratio to it."""

    robot: str
    phase: str
    settings: str
    warm_start: bool
    n_problems: int
    fastest: str
    shgeom_runtime_us: dict[str, float]
    ratios: dict[str, float]


def fastest_by_slice(
    rows: Iterable[ResultRow], penalty_us: Callable[[str], float]
) -> list[FastestEntry]:
    """Per (settings, warm start, robot, phase): shgeom of each solver and ratio to the fastest."""
    slices: dict[tuple[str, bool, str, str], dict[str, list[ResultRow]]] = defaultdict(
        lambda: defaultdict(list)
    )
    for r in counted(rows):
        slices[(r.settings, r.warm_start, r.robot, r.phase)][r.solver].append(r)
    out = []
    for (settings, warm, robot, phase), by_solver in sorted(slices.items()):
        sh = {
            s: shifted_geometric_mean(penalised_runtimes(rs, penalty_us(settings)))
            for s, rs in by_solver.items()
        }
        fastest = min(sh, key=lambda s: sh[s])
        out.append(
            FastestEntry(
                robot=robot,
                phase=phase,
                settings=settings,
                warm_start=warm,
                n_problems=max(len(rs) for rs in by_solver.values()),
                fastest=fastest,
                shgeom_runtime_us=sh,
                ratios={s: v / sh[fastest] for s, v in sh.items()},
            )
        )
    return out


def worst_problems(rows: Iterable[ResultRow], per_solver: int = 3) -> list[ResultRow]:
    """Per (solver, settings, warm start): failures first (largest residual), then slowest."""
    groups: dict[tuple[str, str, bool], list[ResultRow]] = defaultdict(list)
    for r in counted(rows):
        groups[(r.solver, r.settings, r.warm_start)].append(r)

    def badness(r: ResultRow) -> tuple[int, float]:
        runtime = r.runtime_us if math.isfinite(r.runtime_us) else math.inf
        return (0 if r.success else 1, runtime)

    out = []
    for key in sorted(groups):
        out.extend(sorted(groups[key], key=badness, reverse=True)[:per_solver])
    return out
