"""``wbc sweep SCENARIO --grid key=start:stop:step ...``: a scenario over many parameter values.

Examples::

    wbc sweep carry_box --grid world.object.mass=0:20:5 \\
        --grid controller.compensation=augmented_com,none --jobs 2 --out runs/mass
    wbc sweep stand --grid faults.pushes.0.force=0:400:50 --samples 20 --seed 1
    wbc sweep carry_box --grid world.object.mass=0:20:5 --backend dask --scheduler tcp://host:8786

Runs whose folder already holds ``metrics.json`` are not run again, so an
interrupted sweep resumes by repeating the same command.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from wbc.errors import ConfigError
from wbc.sweep.backends import BACKENDS
from wbc.sweep.grid import Value, parse_axis, parse_scalar
from wbc.sweep.summary import format_thresholds, read_rows, thresholds
from wbc.sweep.sweep import SweepSpec, run_sweep


def _parse_set(items: list[str]) -> dict[str, Value]:
    fixed: dict[str, Value] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"--set '{item}' must be dotted.key=value", key="--set")
        fixed[key.strip()] = parse_scalar(value)
    return fixed


def add_parser(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "sweep",
        help="run a scenario over a grid or random draws of --set keys, in parallel",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("scenario", help="scenario name (scenarios/NAME.yaml) or path")
    parser.add_argument(
        "--grid",
        action="append",
        default=[],
        metavar="KEY=SPEC",
        help="swept key: start:stop:step (inclusive), a,b,c, or low:high with --samples",
    )
    parser.add_argument(
        "--set", action="append", default=[], metavar="KEY=VALUE", help="value fixed for all runs"
    )
    parser.add_argument("--samples", type=int, default=None, help="random draws instead of a grid")
    parser.add_argument("--seed", type=int, default=0, help="seed of the random draws")
    parser.add_argument("--jobs", "-j", type=int, default=1, help="runs at a time")
    parser.add_argument("--out", type=Path, default=None, help="output folder (runs/sweep_NAME)")
    parser.add_argument("--timeout", type=float, default=900.0, help="time limit of one run [s]")
    parser.add_argument("--backend", choices=BACKENDS, default="local")
    parser.add_argument("--scheduler", default=None, help="Dask scheduler address (dask backend)")
    parser.add_argument(
        "--plot-keys",
        default=None,
        metavar="X,Y",
        help="keys of the success map (default: first two)",
    )
    parser.add_argument(
        "--report",
        default=None,
        metavar="KEY",
        help="print the largest KEY that succeeded, per value of the other swept keys",
    )
    parser.add_argument(
        "--report-ok",
        default="success",
        metavar="COLUMN",
        help="boolean column a run must have true to pass in --report, or not:COLUMN "
        "(e.g. not:fell: survived); default success",
    )
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Exit code 0 when every run reached its end, 1 when some crashed or timed out."""
    if not args.grid:
        raise ConfigError("give at least one --grid KEY=SPEC", key="--grid")
    if args.scheduler and args.backend != "dask":
        raise ConfigError("--scheduler needs --backend dask", key="--scheduler")
    axes = [parse_axis(spec) for spec in args.grid]
    if args.report and args.report not in [a.key for a in axes]:
        raise ConfigError(
            f"--report key '{args.report}' is not swept",
            key="--report",
            choices=[a.key for a in axes],
        )
    name = Path(args.scenario).stem
    spec = SweepSpec(
        scenario=args.scenario,
        axes=axes,
        out_dir=args.out if args.out is not None else Path("runs") / f"sweep_{name}",
        fixed=_parse_set(args.set),
        samples=args.samples,
        seed=args.seed,
        jobs=args.jobs,
        timeout_s=args.timeout,
        backend=args.backend,
        scheduler=args.scheduler,
        plot_keys=[k.strip() for k in args.plot_keys.split(",")] if args.plot_keys else None,
    )
    outcome = run_sweep(spec, quiet=args.quiet)
    counts = ", ".join(f"{v} {k}" for k, v in sorted(outcome.counts.items()))
    print(f"{len(outcome.results)} runs ({counts}); table: {outcome.csv_path}", file=sys.stdout)
    if outcome.plot_path is not None:
        print(f"success map: {outcome.plot_path}", file=sys.stdout)
    if args.report:
        others = [a.key for a in axes if a.key != args.report and len(set(a.values)) != 1]
        rows = read_rows(outcome.csv_path)
        edges = thresholds(rows, args.report, others, ok=args.report_ok)
        print(format_thresholds(args.report, edges, ok=args.report_ok))
    for result in outcome.results:
        if result.status not in ("succeeded", "failed"):
            print(f"  {result.run_id}: {result.status}: {result.message}", file=sys.stderr)
    return 0 if outcome.complete else 1
