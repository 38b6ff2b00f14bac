"""``wbc bench scenario``: one whole task scenario per IK engine and QP backend.

Each configuration is a separate ``wbc run`` subprocess (a crash or a hang is a
row, not the end of the benchmark), run one after the other so that they share
the machine equally: wbc's engine with every requested qpsolvers backend
(``controller.engine=wbc``, ``controller.solver=NAME``) and placo's engine
(``controller.engine=placo``). pink has no engine in the carry controller (it
lacks the controller's hard contact and support-polygon rows), so it is not a
row here; ``wbc bench ik`` compares it on the same stack.

Per row: task success, the phase it failed in, realtime factor, the IK's solve
time per control tick (median, p99 [us]) and its ratio to placo's median
measured in the same invocation. Nothing is asserted on times.
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
from pathlib import Path
from typing import Any

from wbc.errors import ConfigError
from wbc.ik.solvers import available_solvers
from wbc.sweep.task import RunResult, RunTask, execute


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "scenario", nargs="?", default="carry_box", help="task scenario (default: carry_box)"
    )
    parser.add_argument(
        "--solvers",
        default=None,
        metavar="A,B,...",
        help="qpsolvers backends for wbc's engine (default: every installed one)",
    )
    parser.add_argument("--no-placo", action="store_true", help="skip placo's engine")
    parser.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="extra scenario override for every run (repeatable)",
    )
    parser.add_argument(
        "--out", type=Path, default=Path("runs/bench-scenario"), help="run folders go here"
    )
    parser.add_argument("--timeout", type=float, default=900.0, help="per-run limit [s]")
    parser.add_argument("--json", type=Path, help="save the summary to this JSON file")


def configurations(solvers: list[str], placo: bool) -> list[tuple[str, str]]:
    """``(engine, solver)`` pairs to run, placo first (the reference of the ratios)."""
    rows = [("placo", "placo")] if placo else []
    return rows + [("wbc", s) for s in solvers]


def _solvers(arg: str | None) -> list[str]:
    installed = available_solvers()
    if arg is None:
        return list(installed)
    names = [s.strip() for s in arg.split(",") if s.strip()]
    for name in names:
        if name not in installed:
            raise ConfigError(f"unknown QP solver '{name}'", key="--solvers", choices=installed)
    return names


def summarise(engine: str, solver: str, result: RunResult) -> dict[str, Any]:
    """One row of the table from a run's result."""
    m = result.metrics
    solve = m.get("solve_time_us") or {}
    return {
        "engine": engine,
        "solver": solver,
        "status": result.status,
        "success": m.get("success"),
        "failed_phase": m.get("failed_phase"),
        "phases_completed": len(m.get("phases_completed") or []),
        "realtime_factor": m.get("realtime_factor"),
        "solve_median_us": solve.get("median"),
        "solve_p99_us": solve.get("p99"),
        "wall_time_s": round(result.wall_time_s, 2),
    }


def add_ratios(rows: list[dict[str, Any]]) -> None:
    """``ratio_to_placo``: each row's median solve time over placo's, same invocation."""
    ref = next((r["solve_median_us"] for r in rows if r["engine"] == "placo"), None)
    for r in rows:
        med = r["solve_median_us"]
        r["ratio_to_placo"] = round(med / ref, 3) if ref and med is not None else None


def format_table(rows: list[dict[str, Any]]) -> str:
    cols = ["engine", "solver", "success", "failed_phase", "realtime_factor",
            "solve_median_us", "solve_p99_us", "ratio_to_placo", "wall_time_s"]  # fmt: skip

    def cell(v: Any) -> str:
        if isinstance(v, float):
            return f"{v:.3g}" if abs(v) < 1000 else f"{v:.0f}"
        return "-" if v is None else str(v)

    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(cell(r.get(c)) for c in cols) + " |" for r in rows]
    return "\n".join(lines)


def run(args: argparse.Namespace) -> int:
    solvers = _solvers(args.solvers)
    fixed: dict[str, Any] = {}
    for item in args.overrides:
        key, sep, value = item.partition("=")
        if not sep:
            raise ConfigError(f"--set needs KEY=VALUE, got '{item}'", key="--set")
        fixed[key] = value
    rows = []
    configs = configurations(solvers, not args.no_placo)
    for i, (engine, solver) in enumerate(configs):
        overrides = {**fixed, "controller.engine": engine}
        if engine == "wbc":
            overrides["controller.solver"] = solver
        run_dir = args.out / f"{args.scenario}-{engine}-{solver}"
        task = RunTask(i, run_dir.name, args.scenario, overrides, str(run_dir), args.timeout)
        print(f"[{i + 1}/{len(configs)}] {engine} {solver} ...", file=sys.stderr, flush=True)
        rows.append(summarise(engine, solver, execute(task)))
    add_ratios(rows)
    print(format_table(rows))
    if args.json is not None:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        summary = {
            "scenario": args.scenario,
            "overrides": fixed,
            "machine": {"python": platform.python_version(), "cpu": platform.processor()},
            "runs": rows,
        }
        args.json.write_text(json.dumps(summary, indent=2))
    return 0
