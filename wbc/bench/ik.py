"""``wbc bench ik``: per-tick time of one stack, wbc's engine vs placo vs pink.

Every engine runs the same ``tasks/reach.yaml`` stack (hard contacts and limits, then three
strict levels: CoM; waist, torso and hands; posture and damping) on the same robot with the
same moving targets (CoM xy sinusoids, 2 cm on Talos and 1 cm on G1, see
:data:`COM_SWAY`; both hands moving up/down and forward),
from the nominal posture, integrating its own solution, all of them in lockstep (one tick
of each engine in turn), so that a machine whose load drifts slows them alike. The time of
one tick is
the engine's ``solve(q, dt)`` call (kinematics update included). wbc runs once
per installed QP backend with a QP on every level (``mode: qp``), plus its
default mode (``mode: shortcut``: exact least-squares / active-set shortcut,
QP backend only where inequalities need it). Tracking errors are reported so
the engines are seen to do the same job.

wbc's rows: ``hierarchical`` (the default, every level in one DAQP call, :mod:`wbc.ik.hqp`),
then the exact ``cascade`` per QP backend (``mode: cascade``: least-squares / active-set
shortcut, QP backend only where inequalities need it; ``mode: qp``: a QP on every level).
"""

from __future__ import annotations

import argparse
import json
import logging
import time
import warnings
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from wbc.errors import WbcError
from wbc.ik import TaskPrioritySolver, load_stack
from wbc.ik.pink_engine import PinkEngine
from wbc.ik.placo_engine import PlacoEngine
from wbc.ik.solvers import available_solvers
from wbc.ik.stack import Stack
from wbc.ik.tasks import CoMTask, PoseTask
from wbc.robot import Robot, load_robot

DT = 0.01  # [s] control period of the benchmark
#: [m] amplitude of the CoM sway per robot: 2 cm on G1 (legs 40 % shorter than Talos's)
#: stretches both knees to their limit with the pelvis height held, for every engine, and
#: the hand errors then measure how each handles that singularity, not tracking
COM_SWAY = {"talos": 0.02, "g1": 0.01}


@dataclass
class EngineResult:
    """One row of the table and of the JSON ``engines`` list (times in microseconds)."""

    name: str
    solver: str
    mode: str
    median_us: float | None = None
    p90_us: float | None = None
    p99_us: float | None = None
    ratio_to_placo: float | None = None
    median_cpu_us: float | None = None  # thread CPU time: robust to a loaded machine
    cpu_ratio_to_placo: float | None = None
    ticks: int = 0
    failures: int = 0
    qp_levels: float | None = None  # mean number of levels per tick solved by the QP backend
    com_rms_mm: float | None = None
    hands_rms_mm: float | None = None
    error: str = ""
    extra: dict[str, Any] = field(default_factory=dict)


class Targets:
    """Moving targets of the benchmark, applied to the stack's task objects."""

    def __init__(self, stack: Stack, robot: Robot, com_sway: float | None = None) -> None:
        self.com_sway = COM_SWAY.get(robot.name, 0.02) if com_sway is None else com_sway
        com = stack.task("com")
        hands = [stack.task("left_hand"), stack.task("right_hand")]
        if not isinstance(com, CoMTask) or not all(isinstance(h, PoseTask) for h in hands):
            raise WbcError("the ik benchmark needs com (com) and left/right_hand (pose) tasks")
        self.com: CoMTask = com
        self.hands: list[PoseTask] = [h for h in hands if isinstance(h, PoseTask)]
        solver = TaskPrioritySolver(robot, stack)  # initialises the targets from q_nominal
        solver.solve(robot.q_nominal, DT)
        assert self.com.target is not None
        self.com0 = self.com.target.copy()
        self.hands0 = [pin.SE3(h.target) for h in self.hands]

    def apply(self, t: float) -> None:
        """Set the targets for time ``t`` [s]."""
        w = 2 * np.pi * 0.5
        self.com.target = self.com0 + self.com_sway * np.array(
            [np.sin(w * t), np.sin(w * t / 2), 0.0]
        )
        for hand, T0 in zip(self.hands, self.hands0, strict=True):
            T = pin.SE3(T0)
            T.translation = T0.translation + 0.03 * np.array([np.sin(w * t), 0.0, np.sin(w * t)])
            hand.target = T

    def errors(self, robot: Robot, q: np.ndarray) -> tuple[float, float]:
        """CoM xy error and worst hand position error [m] at ``q``."""
        from wbc.ik import Configuration

        cfg = Configuration(robot, q)
        e_com = float(np.linalg.norm(self.com.compute_error(cfg)[:2]))
        e_hand = max(float(np.linalg.norm(h.compute_error(cfg)[:3])) for h in self.hands)
        return e_com, e_hand


@dataclass
class _Bench:
    """One engine under test: its stack's targets, its solve, its state and its samples."""

    targets: Targets
    solve: Callable[[np.ndarray, float], np.ndarray]
    result: EngineResult
    q: np.ndarray
    qp_levels: Callable[[], int] | None = None
    times: list[float] = field(default_factory=list)
    cpu: list[float] = field(default_factory=list)
    e_com: list[float] = field(default_factory=list)
    e_hand: list[float] = field(default_factory=list)
    n_qp: int = 0


def _tick(robot: Robot, b: _Bench, i: int, ticks: int) -> None:
    b.targets.apply(i * DT)
    t0, c0 = time.perf_counter(), time.thread_time()
    try:
        v = b.solve(b.q, DT)
    except (WbcError, RuntimeError, ValueError) as exc:
        b.result.failures += 1
        b.result.error = f"{type(exc).__name__}: {exc}"[:200]
        return
    b.times.append(time.perf_counter() - t0)
    b.cpu.append(time.thread_time() - c0)
    if b.qp_levels is not None:
        b.n_qp += b.qp_levels()
    b.q = pin.integrate(robot.model, b.q, v * DT)
    if i >= ticks // 5:  # after the start-up transient
        ec, eh = b.targets.errors(robot, b.q)
        b.e_com.append(ec)
        b.e_hand.append(eh)


def _finish(b: _Bench, ticks: int) -> EngineResult:
    result = b.result
    result.ticks = len(b.times)
    if b.times and result.failures <= ticks // 10:
        us = np.array(b.times) * 1e6
        result.median_us = float(np.median(us))
        result.p90_us = float(np.percentile(us, 90))
        result.p99_us = float(np.percentile(us, 99))
        result.median_cpu_us = float(np.median(b.cpu) * 1e6)
        e_com, e_hand = b.e_com, b.e_hand
        result.com_rms_mm = float(np.sqrt(np.mean(np.square(e_com))) * 1e3) if e_com else None
        result.hands_rms_mm = float(np.sqrt(np.mean(np.square(e_hand))) * 1e3) if e_hand else None
        if b.qp_levels is not None:
            result.qp_levels = b.n_qp / len(b.times)
    return result


def run_lockstep(robot: Robot, benches: list[_Bench], ticks: int) -> list[EngineResult]:
    """Every engine one tick in turn, ``ticks`` times: a machine whose load drifts during the
    run slows them all alike, so their ratios hold (run one after the other, they did not)."""
    for i in range(ticks):
        for b in benches:
            _tick(robot, b, i, ticks)
    return [_finish(b, ticks) for b in benches]


def bench_wbc(
    robot: Robot,
    solver: str,
    shortcut: bool,
    com_sway: float | None = None,
    method: str = "cascade",
) -> _Bench:
    stack = load_stack("reach", robot)
    targets = Targets(stack, robot, com_sway)
    engine = TaskPrioritySolver(robot, stack, solver=solver, shortcut=shortcut, method=method)
    if method == "hierarchical":
        result = EngineResult("wbc", "daqp-hqp", "hierarchical")
        result.extra["levels"] = len(stack.levels)
    else:
        result = EngineResult("wbc", solver, "cascade" if shortcut else "qp")

    def qp_levels() -> int:
        return sum(lv.method == solver for lv in engine.levels)

    return _Bench(targets, engine.solve, result, robot.q_nominal.copy(), qp_levels)


def bench_placo(robot: Robot, com_sway: float | None = None) -> _Bench:
    stack = load_stack("reach", robot)
    targets = Targets(stack, robot, com_sway)
    engine = PlacoEngine(robot, stack)
    result = EngineResult("placo", "placo", "hard+soft")
    return _Bench(targets, engine.solve, result, robot.q_nominal.copy())


def bench_pink(robot: Robot, solver: str = "proxqp", com_sway: float | None = None) -> _Bench:
    stack = load_stack("reach", robot)
    targets = Targets(stack, robot, com_sway)
    engine = PinkEngine(robot, stack, solver=solver)
    result = EngineResult("pink", solver, "weighted")
    return _Bench(targets, engine.solve, result, robot.q_nominal.copy())


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--robot", default="talos", choices=["talos", "g1"])
    parser.add_argument("--ticks", type=int, default=500, help="control ticks per engine")
    parser.add_argument("--json", type=Path, default=None, help="save the results as JSON")
    parser.add_argument(
        "--solvers", nargs="*", default=None, help="QP backends for wbc (default: all installed)"
    )
    parser.add_argument("--no-qp-mode", action="store_true", help="skip wbc's QP-every-level rows")
    parser.add_argument(
        "--com-sway",
        type=float,
        default=None,
        help="CoM sway amplitude [m] (default: 0.02 on Talos, 0.01 on G1)",
    )


def run(args: argparse.Namespace) -> int:
    logging.getLogger().setLevel(logging.ERROR)  # pink logs every limit violation
    warnings.filterwarnings("ignore")  # qpsolvers' dense-to-sparse conversion notes
    robot = load_robot(args.robot)
    solvers = args.solvers if args.solvers else available_solvers()
    sway = args.com_sway if args.com_sway is not None else COM_SWAY.get(robot.name, 0.02)
    benches = [
        bench_placo(robot, sway),
        bench_wbc(robot, "proxqp", True, sway, method="hierarchical"),
        bench_wbc(robot, "proxqp", True, sway),
    ]
    if "daqp" in available_solvers():
        benches.append(bench_wbc(robot, "daqp", True, sway))
    if not args.no_qp_mode:
        benches += [bench_wbc(robot, s, False, sway) for s in solvers]
    benches.append(bench_pink(robot, com_sway=sway))
    results = run_lockstep(robot, benches, args.ticks)
    placo, placo_cpu = results[0].median_us, results[0].median_cpu_us
    for r in results:
        if r.median_us is not None and placo:
            r.ratio_to_placo = r.median_us / placo
        if r.median_cpu_us is not None and placo_cpu:
            r.cpu_ratio_to_placo = r.median_cpu_us / placo_cpu
    print(_table(results, robot.name, args.ticks, sway))
    if args.json is not None:
        payload = {
            "benchmark": "ik",
            "robot": robot.name,
            "stack": "carry",
            "ticks": args.ticks,
            "dt": DT,
            "com_sway_m": sway,
            "engines": [asdict(r) for r in results],
        }
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(payload, indent=2))
        print(f"saved {args.json}")
    return 0


def _fmt(x: float | None, spec: str = ".0f") -> str:
    return "-" if x is None else format(x, spec)


def _table(results: list[EngineResult], robot: str, ticks: int, sway: float) -> str:
    head = (
        f"carry stack on {robot}, {ticks} ticks, dt = {DT} s, CoM sway {sway * 100:g} cm; "
        "times per tick [us] "
        "(wall clock; cpu = thread CPU time)\n"
        f"{'engine':<7} {'solver':<9} {'mode':<12} {'median':>7} {'p90':>7} {'p99':>7} "
        f"{'/placo':>7} {'cpu':>6} {'/placo':>6} {'QP lv':>6} {'CoM mm':>7} {'hand mm':>8}  notes"
    )
    rows = [head]
    for r in results:
        note = f"{r.failures} failed: {r.error}" if r.failures else ""
        rows.append(
            f"{r.name:<7} {r.solver:<9} {r.mode:<12} {_fmt(r.median_us):>7} {_fmt(r.p90_us):>7} "
            f"{_fmt(r.p99_us):>7} {_fmt(r.ratio_to_placo, '.2f'):>7} {_fmt(r.median_cpu_us):>6} "
            f"{_fmt(r.cpu_ratio_to_placo, '.2f'):>6} {_fmt(r.qp_levels, '.2f'):>6} "
            f"{_fmt(r.com_rms_mm, '.2f'):>7} {_fmt(r.hands_rms_mm, '.2f'):>8}  {note}"
        )
    return "\n".join(rows)
