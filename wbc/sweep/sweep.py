"""A sweep: the runs of one scenario over many ``--set`` values, with its table and plot.

Layout of the output folder::

    OUT/
      sweep.csv          one row per run (see wbc.sweep.table)
      success_map.png    success over two keys (see wbc.sweep.plot)
      sweep.json         the sweep's definition and a summary of outcomes
      <run-id>/          one ``wbc run --out`` folder per point (metrics.json, log, ...)
"""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TextIO

from wbc.errors import ConfigError
from wbc.sweep.backends import BACKENDS, run_dask, run_local
from wbc.sweep.grid import Axis, Value, format_value, grid_points, random_points, run_id
from wbc.sweep.plot import plot_success_map, varying_keys
from wbc.sweep.progress import Progress
from wbc.sweep.table import write_csv
from wbc.sweep.task import RunResult, RunTask, finished_result


@dataclass
class SweepSpec:
    """What to sweep and how.

    Attributes:
        scenario: scenario name or path.
        axes: the swept keys.
        out_dir: output folder.
        fixed: ``--set`` values shared by every run.
        samples: None for the full grid, else the number of random draws.
        seed: seed of the random draws.
        jobs: runs at a time (local) or workers of the local Dask cluster.
        timeout_s: wall-time limit of one run [s].
        backend: ``local`` or ``dask``.
        scheduler: Dask scheduler address (None: a loopback LocalCluster).
        plot_keys: the two keys of the success map (None: first two varying keys).
        command: command prefix of one run (None: ``wbc run`` of the running interpreter).
    """

    scenario: str
    axes: list[Axis]
    out_dir: Path
    fixed: dict[str, Value] = field(default_factory=dict)
    samples: int | None = None
    seed: int = 0
    jobs: int = 1
    timeout_s: float = 900.0
    backend: str = "local"
    scheduler: str | None = None
    plot_keys: list[str] | None = None
    command: tuple[str, ...] | None = None

    def points(self) -> list[dict[str, Value]]:
        if self.samples is None:
            return grid_points(self.axes)
        return random_points(self.axes, self.samples, self.seed)

    def tasks(self) -> tuple[list[dict[str, Value]], list[RunTask]]:
        """The swept points and one task per point (fixed values first, swept ones win)."""
        for key in self.fixed:
            if any(a.key == key for a in self.axes):
                raise ConfigError(f"key '{key}' is both swept and fixed with --set", key=key)
        points = self.points()
        tasks = []
        seen: set[str] = set()
        for index, point in enumerate(points):
            rid = run_id(point)
            if rid in seen:  # random draws of listed values can repeat
                rid = f"{rid}_{index}"
            seen.add(rid)
            tasks.append(
                RunTask(
                    index=index,
                    run_id=rid,
                    scenario=self.scenario,
                    overrides={**self.fixed, **point},
                    out_dir=str(self.out_dir / rid),
                    timeout_s=self.timeout_s,
                    command=self.command,
                )
            )
        return points, tasks


@dataclass
class SweepOutcome:
    """Results of a sweep, in index order, and the files written."""

    results: list[RunResult]
    csv_path: Path
    plot_path: Path | None
    counts: Mapping[str, int]

    @property
    def complete(self) -> bool:
        """Every run reached its end (succeeded or failed), none crashed or timed out."""
        return all(r.status in ("succeeded", "failed") for r in self.results)


def run_sweep(
    spec: SweepSpec, *, progress_stream: TextIO | None = None, quiet: bool = False
) -> SweepOutcome:
    """Run (or resume) a sweep and write ``sweep.csv``, ``success_map.png`` and ``sweep.json``.

    Raises:
        ConfigError: bad axes, backend or plot keys.
        WbcError: the Dask backend is unavailable or unreachable.
    """
    if spec.backend not in BACKENDS:
        raise ConfigError(f"unknown backend '{spec.backend}'", key="--backend", choices=BACKENDS)
    if spec.jobs < 1:
        raise ConfigError(f"--jobs must be at least 1, got {spec.jobs}", key="--jobs")
    if spec.timeout_s <= 0:
        raise ConfigError(f"--timeout must be positive, got {spec.timeout_s:g}", key="--timeout")
    points, tasks = spec.tasks()
    if tasks and spec.command is None and not all(finished_result(t) for t in tasks):
        preflight(tasks[0])
    if spec.plot_keys:
        swept = {k for p in points for k in p}
        for key in spec.plot_keys:
            if key not in swept:
                raise ConfigError(
                    f"plot key '{key}' is not swept", key="--plot-keys", choices=sorted(swept)
                )
    spec.out_dir.mkdir(parents=True, exist_ok=True)
    progress = Progress(len(tasks), stream=progress_stream, enabled=not quiet)
    results: list[RunResult] = []
    csv_path = spec.out_dir / "sweep.csv"

    def on_result(result: RunResult) -> None:
        results.append(result)
        progress.update(result)

    try:
        if spec.backend == "dask":
            run_dask(tasks, spec.jobs, on_result, scheduler=spec.scheduler)
        else:
            run_local(tasks, spec.jobs, on_result)
    finally:
        progress.close()
        results.sort(key=lambda r: r.index)
        # Written even when interrupted, so a partial sweep still has its table.
        write_csv(csv_path, points, results)
    plot_path = None
    if points and varying_keys(points):
        plot_path = plot_success_map(
            spec.out_dir / "success_map.png",
            points,
            results,
            keys=spec.plot_keys,
            title=f"{spec.scenario}: {sum(r.status == 'succeeded' for r in results)}"
            f"/{len(points)} succeeded",
        )
    counts = Counter(r.status for r in results)
    _write_summary(spec, points, results, counts)
    return SweepOutcome(results, csv_path, plot_path, counts)


def preflight(task: RunTask, timeout_s: float = 300.0) -> None:
    """Check the first point with ``wbc validate`` before starting every run.

    A misspelt ``--grid`` or ``--set`` key would otherwise fail every run the same
    way; here it fails the sweep at once with the loader's message. Skipped when
    there is no ``wbc validate``.

    Raises:
        ConfigError: ``wbc validate`` refuses the point (exit code 2).
    """
    if importlib.util.find_spec("wbc.cli.validate") is None:
        return
    args = [sys.executable, "-m", "wbc.cli.main", "validate", task.scenario]
    for key, value in task.overrides.items():
        args += ["--set", f"{key}={format_value(value)}"]
    try:
        proc = subprocess.run(args, capture_output=True, text=True, timeout=timeout_s, check=False)
    except (OSError, subprocess.TimeoutExpired):
        return  # the runs themselves will tell
    if proc.returncode == 2:
        message = " ".join(proc.stderr.strip().removeprefix("wbc: error: ").split())
        raise ConfigError(f"the first point is refused by wbc validate: {message}")


def _write_summary(
    spec: SweepSpec,
    points: Sequence[Mapping[str, Value]],
    results: Sequence[RunResult],
    counts: Mapping[str, int],
) -> None:
    summary = {
        "scenario": spec.scenario,
        "axes": [
            {"key": a.key, "values": [format_value(v) for v in a.values], "interval": a.interval}
            for a in spec.axes
        ],
        "fixed": {k: format_value(v) for k, v in spec.fixed.items()},
        "samples": spec.samples,
        "seed": spec.seed,
        "backend": spec.backend,
        "runs": len(points),
        "counts": dict(counts),
        "resumed": sum(r.resumed for r in results),
        "failures": [
            {"run_id": r.run_id, "status": r.status, "message": r.message}
            for r in results
            if r.status not in ("succeeded", "failed")
        ],
    }
    (spec.out_dir / "sweep.json").write_text(json.dumps(summary, indent=2))
