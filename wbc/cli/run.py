"""``wbc run [SCENARIO] [--set key=value ...] [--out DIR] [--overwrite] [--quiet]``.

Runs :func:`wbc.control.runner.run` (the one runner, also the Python call).
Exit code: 0 when the scenario succeeded, 1 when it failed (fell, ZMP left the
support polygon, ...), 2 for bad input (unknown scenario, invalid key or value, a
combination that cannot run, an ``--out`` folder that already holds a run), reported
before the output folder is created or touched.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

from wbc.cli import viewer
from wbc.cli.options import add_set_option
from wbc.errors import ConfigError

#: The scenario ``wbc run`` runs without argument.
DEFAULT_SCENARIO = "carry_box"

#: Where outputs go without ``--out``: a new timestamped folder in here.
RUNS_DIR = Path("runs")

#: Metrics printed at the end of a run.
SUMMARY_KEYS = (
    "success", "fell", "failed_phase", "identified_object_mass_kg", "mass_error_pct",
    "min_zmp_margin_m", "walked_distance_m", "place_error_m", "object_slip_m",
    "realtime_factor", "sim_time_s",
)  # fmt: skip


def add_parser(subparsers: Any) -> None:
    """Register the ``run`` sub-command."""
    p = subparsers.add_parser(
        "run",
        help="run a scenario in MuJoCo",
        description=(
            "Run a scenario in MuJoCo and write metrics.json, log.npz and the resolved "
            "scenario.yaml into the output folder. Exit code 0: success, 1: failure, "
            "2: bad input."
        ),
    )
    p.add_argument(
        "scenario",
        nargs="?",
        default=DEFAULT_SCENARIO,
        help=f"scenario name (scenarios/<name>.yaml) or path (default: {DEFAULT_SCENARIO})",
    )
    add_set_option(p)
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="DIR",
        help=f"output folder (default: a new timestamped folder under {RUNS_DIR}/)",
    )
    p.add_argument(
        "--overwrite",
        action="store_true",
        help="write over the outputs of an earlier run in --out (refused without)",
    )
    p.add_argument("--quiet", action="store_true", help="no progress line and no summary")
    p.add_argument(
        "--record-qp",
        type=Path,
        default=None,
        metavar="FILE",
        help="save every QP the task-priority IK poses (each level of each tick, with its warm "
        "start) to FILE (.npz, docs/benchmarks.md); task scenarios with controller.engine=wbc",
    )
    p.add_argument(
        "--record-every",
        type=int,
        default=1,
        metavar="N",
        help="with --record-qp, keep the QPs of every N-th tick only (default: 1)",
    )
    viewer.add_arguments(p)  # --viewer meshcat, --video FILE.mp4 (wbc.cli.viewer)
    p.set_defaults(func=run)


def _default_out(name: str) -> Path:
    stamp = time.strftime("%Y%m%d-%H%M%S")
    out = RUNS_DIR / f"{stamp}-{name}"
    i = 1
    while out.exists():
        i += 1
        out = RUNS_DIR / f"{stamp}-{name}-{i}"
    return out


def run(args: argparse.Namespace) -> int:
    """Load the scenario (with overrides), check it and the output folder, run it, write
    the outputs; the exit code."""
    from wbc.control.runner import run_scenario
    from wbc.scenario.load import check_output_dir, load_scenario

    if args.record_every < 1:
        raise ConfigError(f"--record-every must be at least 1, not {args.record_every}")
    scenario = load_scenario(args.scenario, args.overrides)
    out = args.out if args.out is not None else _default_out(scenario.name)
    check_output_dir(out, overwrite=args.overwrite)
    if args.record_qp is not None and scenario.controller.engine != "wbc":
        raise ConfigError(
            f"--record-qp records wbc's own IK, not engine '{scenario.controller.engine}'",
            file=scenario.source,
            key="controller.engine",
            choices=["wbc"],
        )
    recorder = None
    if args.record_qp is not None:
        from wbc.qpbench.record import QPRecorder

        recorder = QPRecorder(args.record_qp, every=args.record_every)
    observers = viewer.build_observers(args, scenario.robot, scenario.world)
    try:
        result = run_scenario(
            scenario, out, quiet=args.quiet, observers=observers, recorder=recorder
        )
    finally:
        viewer.close_observers(args, observers)
        if recorder is not None:
            recorder.close()
    if not args.quiet:
        print(json.dumps({k: result.metrics.get(k) for k in SUMMARY_KEYS}))
        print(f"outputs in {out}/")
    return 0 if result.success else 1
