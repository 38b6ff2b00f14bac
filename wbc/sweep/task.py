"""One sweep point, run as a ``wbc run`` subprocess so that a crash cannot kill the sweep.

A :class:`RunTask` is plain data (picklable: a Dask worker receives it), and
:func:`execute` runs it and returns a :class:`RunResult`. A run folder that
already holds ``metrics.json`` is a finished run and is not run again.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from wbc.sweep.grid import Value, format_value

METRICS_FILE = "metrics.json"
PARAMS_FILE = "sweep_params.json"

#: Status of a run: the task succeeded / failed (both wrote metrics.json), the
#: process crashed or exited without metrics, it hit the time limit, its input
#: was refused (exit code 2), or it was found finished on disk.
STATUSES = ("succeeded", "failed", "crashed", "timeout", "bad_input")


@dataclass(frozen=True)
class RunTask:
    """Everything needed to run one point.

    Attributes:
        index: position of the point in the sweep.
        run_id: the run folder's name.
        scenario: scenario name or path, as ``wbc run`` takes it.
        overrides: ``--set`` values, swept keys and fixed ones.
        out_dir: the run folder.
        timeout_s: wall-time limit of the run [s].
        command: the command prefix; the scenario, ``--set`` pairs, ``--out`` and
            ``--quiet`` are appended. None: ``wbc run`` of the interpreter that runs
            the task (on a Dask worker, the worker's own).
    """

    index: int
    run_id: str
    scenario: str
    overrides: dict[str, Value]
    out_dir: str
    timeout_s: float = 900.0
    command: tuple[str, ...] | None = None

    def argv(self) -> list[str]:
        prefix = self.command or (sys.executable, "-m", "wbc.cli.main", "run")
        args = [*prefix, self.scenario]
        for key, value in self.overrides.items():
            args += ["--set", f"{key}={format_value(value)}"]
        # only a point without metrics.json runs: what a killed run left is written over
        return [*args, "--out", self.out_dir, "--overwrite", "--quiet"]


@dataclass
class RunResult:
    """Outcome of one point: status, exit code, wall time [s] and the run's metrics."""

    index: int
    run_id: str
    status: str
    returncode: int | None
    wall_time_s: float
    metrics: dict[str, Any] = field(default_factory=dict)
    message: str = ""
    resumed: bool = False

    @property
    def success(self) -> bool | None:
        value = self.metrics.get("success")
        return bool(value) if value is not None else None


def read_metrics(run_dir: Path) -> dict[str, Any] | None:
    """The run's ``metrics.json`` as a dict, or None when absent or unreadable."""
    path = run_dir / METRICS_FILE
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def finished_result(task: RunTask) -> RunResult | None:
    """The result of a run already on disk (resume), or None if it must run."""
    metrics = read_metrics(Path(task.out_dir))
    if metrics is None:
        return None
    status = "succeeded" if metrics.get("success") else "failed"
    return RunResult(task.index, task.run_id, status, None, 0.0, metrics, resumed=True)


def _tail(path: Path, n_chars: int = 400) -> str:
    try:
        text = path.read_text(errors="replace")
    except OSError:
        return ""
    return " ".join(text[-n_chars:].split())


def execute(task: RunTask) -> RunResult:
    """Run one point (or pick up its finished result) and classify the outcome."""
    done = finished_result(task)
    if done is not None:
        return done
    run_dir = Path(task.out_dir)
    run_dir.mkdir(parents=True, exist_ok=True)
    (run_dir / PARAMS_FILE).write_text(json.dumps(task.overrides, indent=2, sort_keys=True))
    stdout_path = run_dir / "sweep_stdout.log"
    stderr_path = run_dir / "sweep_stderr.log"
    # One thread per run: the sweep's parallelism is the process count.
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    start = time.monotonic()
    returncode: int | None
    with stdout_path.open("wb") as out, stderr_path.open("wb") as err:
        try:
            proc = subprocess.run(
                task.argv(),
                stdout=out,
                stderr=err,
                stdin=subprocess.DEVNULL,
                timeout=task.timeout_s,
                env=env,
                check=False,
            )
            returncode = proc.returncode
        except subprocess.TimeoutExpired:
            returncode = None
        except OSError as exc:
            return RunResult(
                task.index, task.run_id, "crashed", None, time.monotonic() - start, {}, str(exc)
            )
    wall = time.monotonic() - start
    metrics = read_metrics(run_dir) or {}
    if returncode is None:
        status, message = "timeout", f"killed after the {task.timeout_s:g} s limit"
    elif returncode == 2:
        status, message = "bad_input", _tail(stderr_path)
    elif returncode in (0, 1) and metrics:
        status, message = ("succeeded" if metrics.get("success") else "failed"), ""
    else:
        status = "crashed"
        message = f"exit code {returncode}, no metrics.json: {_tail(stderr_path)}"
    return RunResult(task.index, task.run_id, status, returncode, wall, metrics, message)
