"""``wbc bench gait``: walking pattern generators on the same footsteps.

For 10 and 100 steps (``--steps``) it times the planning (footsteps in, CoM
trajectory out) of the analytic generator (eqs. 16-20), Kajita's preview
control and placo's WalkPatternGenerator, and the sampling of the result at
``--dt``; then, on that sampling, the ZMP of each generated CoM by eq. 16 is
compared with our ZMP reference (tracking error) and with the generator's own
support polygon (worst excursion outside it, and the time spent outside).
Times are medians over ``--repeats``; nothing is asserted on them.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from wbc.gait import CarriedObject, GaitPlanner, GaitTiming, Generator, plan_footsteps
from wbc.gait.plan import GaitPlan

TALOS_MASS = 90.27  # [kg], example-robot-data talos_reduced


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--json", type=Path, help="save the results to this JSON file")
    parser.add_argument("--steps", type=int, nargs="+", default=[10, 100], help="walk lengths")
    parser.add_argument("--repeats", type=int, default=20, help="timed repeats per planner")
    parser.add_argument("--dt", type=float, default=0.001, help="evaluation sampling [s]")
    parser.add_argument("--com-height", type=float, default=0.85, help="CoM height [m]")
    parser.add_argument("--step-length", type=float, default=0.2, help="[m]")
    parser.add_argument("--turn", type=float, default=0.0, help="yaw per step [rad]")
    parser.add_argument(
        "--object-mass", type=float, default=0.0, help="carried mass [kg] (ours only)"
    )
    parser.add_argument(
        "--object-offset",
        type=float,
        nargs=3,
        default=[0.35, 0.0, 0.2],
        help="object CoG - CoM [m]",
    )
    parser.add_argument(
        "--generators", nargs="+", default=["analytic", "preview", "placo"],
        choices=["analytic", "preview", "placo"],
    )  # fmt: skip
    parser.add_argument(
        "--skip-slow", action="store_true", help="run placo only on walks of <= 10 steps"
    )
    parser.add_argument(
        "--placo-max-steps", type=int, default=100, help="longest walk placo is asked to plan"
    )
    parser.add_argument(
        "--placo-repeats", type=int, default=3, help="timed repeats of placo above 10 steps"
    )


def _version(package: str) -> str:
    try:
        return importlib.metadata.version(package)
    except importlib.metadata.PackageNotFoundError:
        return "not installed"


def _median_time(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    result = fn()  # warm-up (caches, imports)
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - start)
    return statistics.median(times), result


def _metrics(zmp: np.ndarray, ref: np.ndarray, margin: np.ndarray, dt: float) -> dict[str, float]:
    err = np.linalg.norm(zmp[:, :2] - ref[:, :2], axis=1)
    return {
        "zmp_error_max_mm": float(err.max() * 1e3),
        "zmp_error_rms_mm": float(np.sqrt(np.mean(err**2)) * 1e3),
        "excursion_max_mm": float(max(0.0, -margin.min()) * 1e3),
        "time_outside_ms": float(np.count_nonzero(margin < -1e-9) * dt * 1e3),
        "min_margin_mm": float(margin.min() * 1e3),
    }


def _ours(args: argparse.Namespace, name: str, n: int, timing: GaitTiming) -> dict[str, Any]:
    carried = CarriedObject(args.object_mass, np.array(args.object_offset))
    setup_start = time.perf_counter()
    planner = GaitPlanner(TALOS_MASS, args.com_height, timing, carried, Generator(name))
    setup = time.perf_counter() - setup_start
    steps = plan_footsteps(n, args.step_length, turn=args.turn, foot_length=0.2, foot_width=0.12)
    plan_s, result = _median_time(lambda: planner.plan(steps, [0.0, 0.0]), args.repeats)
    plan: GaitPlan = result
    sample_s, _ = _median_time(lambda: plan.sample(args.dt), max(3, args.repeats // 5))
    t = np.arange(0.0, plan.duration, args.dt)
    zmp = plan.zmp_of_com(t)
    row = {"generator": name, "steps": n, "status": "ok", "plan_ms": plan_s * 1e3}
    row["sample_ms"] = sample_s * 1e3
    row["setup_ms"] = setup * 1e3
    row.update(_metrics(zmp, plan.reference.evaluate(t), plan.zmp_margin(t, zmp), args.dt))
    return row


def _placo(args: argparse.Namespace, n: int, timing: GaitTiming) -> dict[str, Any]:
    row: dict[str, Any] = {"generator": "placo", "steps": n}
    limit = 10 if args.skip_slow else args.placo_max_steps
    if n > limit:
        return {**row, "status": f"skipped (> {limit} steps; --skip-slow/--placo-max-steps)"}
    try:
        from wbc.gait.placo_peer import PlacoWalkPeer
    except ImportError as exc:  # placo missing
        return {**row, "status": f"unavailable: {exc}"}
    setup_start = time.perf_counter()
    peer = PlacoWalkPeer(timing, args.com_height)
    setup = time.perf_counter() - setup_start
    steps = plan_footsteps(n, args.step_length, turn=args.turn, foot_length=0.2, foot_width=0.12)
    repeats = args.repeats if n <= 10 else args.placo_repeats
    plan_s, gait = _median_time(lambda: peer.plan(steps, [0.0, 0.0]), repeats)
    t = np.arange(0.0, gait.duration, args.dt)
    sample_start = time.perf_counter()
    zmp = gait.zmp_of_com(t)
    sample = time.perf_counter() - sample_start
    # Same footsteps and phase durations; our plan starts with a hold of timing.hold.
    ours = GaitPlanner(TALOS_MASS, args.com_height, timing).plan(steps, [0.0, 0.0])
    ref = ours.reference.evaluate(t + timing.hold)
    row.update({"status": "ok", "plan_ms": plan_s * 1e3, "sample_ms": sample * 1e3})
    row["setup_ms"] = setup * 1e3
    row.update(_metrics(zmp, ref, gait.zmp_margin(t, zmp), args.dt))
    return row


def _print_table(rows: list[dict[str, Any]]) -> None:
    head = (
        f"{'generator':<10}{'steps':>6}{'plan [ms]':>12}{'sample [ms]':>13}"
        f"{'ZMP err max/rms [mm]':>23}{'outside max [mm]':>18}{'outside [ms]':>14}"
    )
    print(head)
    print("-" * len(head))
    for r in rows:
        if r.get("status") != "ok":
            print(f"{r['generator']:<10}{r['steps']:>6}  {r['status']}")
            continue
        err = f"{r['zmp_error_max_mm']:.3g} / {r['zmp_error_rms_mm']:.3g}"
        print(
            f"{r['generator']:<10}{r['steps']:>6}{r['plan_ms']:>12.3f}{r['sample_ms']:>13.2f}"
            f"{err:>23}{r['excursion_max_mm']:>18.2f}{r['time_outside_ms']:>14.0f}"
        )


def run(args: argparse.Namespace) -> int:
    timing = GaitTiming(
        step_duration=0.8, double_support_ratio=0.25, initial_shift=0.8, final_shift=0.8
    )
    rows: list[dict[str, Any]] = []
    for n in args.steps:
        for name in args.generators:
            row = _placo(args, n, timing) if name == "placo" else _ours(args, name, n, timing)
            rows.append(row)
            print(f"  {name} {n} steps: {row.get('status')}", file=sys.stderr, flush=True)
    _print_table(rows)
    print(
        "\nplan: footsteps -> CoM trajectory (median); sample: evaluation at --dt; ZMP by eq. 16 "
        "from each CoM; error vs our reference (placo: same footsteps, time-aligned); outside: "
        "vs each generator's own support polygon, sampled at --dt."
    )
    if args.json:
        payload = {
            "benchmark": "gait",
            "config": {
                k: (str(v) if isinstance(v, Path) else v)
                for k, v in vars(args).items()
                if k != "func"
            },
            "timing": timing.__dict__,
            "robot_mass_kg": TALOS_MASS,
            "environment": {"python": platform.python_version(), "machine": platform.machine(),
                            "numpy": np.__version__, "placo": _version("placo"),
                            "scipy": _version("scipy")},
            "results": rows,
        }  # fmt: skip
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(payload, indent=2))
        print(f"saved {args.json}")
    return 0
