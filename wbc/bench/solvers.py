"""``wbc bench solvers``: QP backends on whole-body control problems.

Runs every installed qpsolvers backend (or ``--solvers``) on test sets, cold and
warm started, under named settings groups, writes one row per solve to a
results file (``--resume`` skips rows already there), prints the summary, and
writes a Markdown report (``--report``) and a JSON summary (``--json``).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import qpsolvers

from wbc.errors import ConfigError
from wbc.qpbench.harness import check_solvers, run_benchmark
from wbc.qpbench.record import save_records
from wbc.qpbench.report import markdown_report, write_report
from wbc.qpbench.results import ResultRow, ResultsWriter
from wbc.qpbench.settings import load_settings
from wbc.qpbench.stats import summarize
from wbc.qpbench.summary import penalty_of, summary_json, write_json
from wbc.qpbench.testsets import (
    RECORDED_SCENARIOS,
    TESTSET_DIR,
    build_recorded,
    builtin_testsets,
    get_testset,
)

DEFAULT_RESULTS = Path("runs/qpbench/results.csv")


def _csv(text: str) -> list[str]:
    return [t.strip() for t in text.split(",") if t.strip()]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--testset",
        action="append",
        default=None,
        metavar="NAME|PATH",
        help="test set name or record file (repeatable; default: builtin). "
        f"Names: {', '.join([*builtin_testsets(), *RECORDED_SCENARIOS])}",
    )
    parser.add_argument(
        "--solvers",
        type=_csv,
        default=None,
        metavar="A,B,...",
        help="qpsolvers backends (default: every installed one)",
    )
    parser.add_argument(
        "--settings",
        type=_csv,
        default=None,
        metavar="G1,G2",
        help="settings groups of wbc/qpbench/settings.yaml (default: all)",
    )
    parser.add_argument(
        "--start",
        type=_csv,
        default=["cold", "warm"],
        metavar="cold,warm",
        help="cold and/or warm start (warm: the record's x0)",
    )
    parser.add_argument("--results", type=Path, default=DEFAULT_RESULTS, help="results CSV file")
    parser.add_argument("--resume", action="store_true", help="keep rows already in --results")
    parser.add_argument("--json", type=Path, default=None, metavar="FILE", help="JSON summary")
    parser.add_argument("--report", type=Path, default=None, metavar="FILE", help="Markdown report")
    parser.add_argument(
        "--report-block",
        default="",
        metavar="NAME",
        help="with --report: replace only the block between <!-- qpbench-report:NAME:begin/end "
        "--> (default: the unnamed block), keeping the rest of the file",
    )
    parser.add_argument(
        "--repeat", type=int, default=1, help="calls per solve; the minimum runtime is kept"
    )
    parser.add_argument(
        "--build",
        nargs="+",
        default=None,
        metavar="SCENARIO",
        help="(re)build test sets and exit: recorded scenarios "
        f"({', '.join(RECORDED_SCENARIOS)}) through 'wbc run --record-qp', or built-in "
        f"sets saved to {TESTSET_DIR}",
    )
    parser.add_argument("--record-every", type=int, default=1, help="with --build: every Nth tick")
    parser.add_argument("--list", action="store_true", help="list test sets, solvers, settings")
    parser.add_argument("--no-progress", action="store_true", help="no progress line on stderr")
    parser.add_argument(
        "--no-isolate",
        dest="isolate",
        action="store_false",
        help="solve in this process (default: in a child process that is killed and "
        "restarted when a backend hangs or crashes)",
    )
    parser.add_argument(
        "--hard-timeout",
        type=float,
        default=10.0,
        metavar="S",
        help="with isolation: kill a solve after S seconds (default 10); groups also pass "
        "their time limit to backends that accept one",
    )


def _command(
    args: argparse.Namespace, testsets: list[str], solvers: list[str], groups: list[str]
) -> str:
    parts = ["wbc bench solvers"]
    parts += [f"--testset {t}" for t in testsets]
    parts += [f"--solvers {','.join(solvers)}", f"--settings {','.join(groups)}"]
    parts += [f"--start {','.join(args.start)}", f"--results {args.results}"]
    if args.repeat != 1:
        parts.append(f"--repeat {args.repeat}")
    if not args.isolate:
        parts.append("--no-isolate")
    if args.resume:
        parts.append("--resume")
    if args.json:
        parts.append(f"--json {args.json}")
    if args.report:
        parts.append(f"--report {args.report}")
    if args.report_block:
        parts.append(f"--report-block {args.report_block}")
    return " ".join(parts)


def _build(names: list[str], every: int) -> int:
    builtin = builtin_testsets()
    for name in names:
        if name in builtin:
            path = save_records(TESTSET_DIR / f"{name}.npz", builtin[name].records)
        elif name in RECORDED_SCENARIOS:
            path = build_recorded(name, every)
        else:
            raise ConfigError(
                f"cannot build test set '{name}'", choices=[*builtin, *RECORDED_SCENARIOS]
            )
        print(f"built {name}: {path}")
    return 0


def _list() -> int:
    print("test sets:", ", ".join([*builtin_testsets(), *RECORDED_SCENARIOS]))
    print("solvers:  ", ", ".join(qpsolvers.available_solvers))
    for name, group in load_settings().groups.items():
        print(f"settings: {name}: {group.description}")
    return 0


def run(args: argparse.Namespace) -> int:
    if args.list:
        return _list()
    if args.build:
        return _build(args.build, args.record_every)
    starts = {"cold": False, "warm": True}
    for s in args.start:
        if s not in starts:
            raise ConfigError(f"unknown start '{s}'", key="--start", choices=starts)
    if args.repeat < 1:
        raise ConfigError("--repeat must be >= 1", key="--repeat")
    names = args.testset or ["builtin"]
    testsets = [get_testset(n) for n in names]
    solvers = check_solvers(args.solvers or list(qpsolvers.available_solvers))
    groups = args.settings or list(load_settings().groups)
    with ResultsWriter(args.results, resume=args.resume) as writer:
        rows = run_benchmark(
            testsets,
            solvers,
            groups,
            writer,
            warm_starts=[starts[s] for s in args.start],
            repeat=args.repeat,
            progress=not args.no_progress,
            isolate=args.isolate,
            hard_timeout=args.hard_timeout,
        )
    wanted = {t.name for t in testsets}
    rows = [r for r in rows if r.testset in wanted and r.solver in solvers and r.settings in groups]
    command = _command(args, names, solvers, groups)
    _print_summary(rows)
    if args.json:
        write_json(args.json, summary_json(rows, testsets, command))
        print(f"JSON summary: {args.json}")
    if args.report:
        write_report(args.report, markdown_report(rows, testsets, command), args.report_block)
        print(f"report: {args.report}")
    print(f"results: {args.results} ({len(rows)} rows)")
    return 0


def _print_summary(rows: list[ResultRow]) -> None:
    print(
        f"{'solver':<10} {'settings':<14} {'start':<5} {'success':>8} {'shgeom[us]':>11} "
        f"{'ratio':>7} {'p50[us]':>9} {'p99[us]':>9} {'max primal':>10}"
    )
    for s in summarize(rows, penalty_of):
        print(
            f"{s.name:<10} {s.settings:<14} {'warm' if s.warm_start else 'cold':<5} "
            f"{100 * s.success_rate:7.1f}% {s.shgeom_runtime_us:11.1f} {s.shgeom_ratio:7.1f} "
            f"{s.p50_runtime_us:9.1f} {s.p99_runtime_us:9.1f} {s.max_primal_residual:10.1e}",
            file=sys.stdout,
        )
