"""Sweeps: run a scenario over a grid or random draws of ``--set`` keys, locally or on Dask."""

from wbc.sweep.grid import Axis, grid_points, parse_axis, random_points, run_id
from wbc.sweep.sweep import SweepOutcome, SweepSpec, run_sweep
from wbc.sweep.task import RunResult, RunTask, execute

__all__ = [
    "Axis",
    "RunResult",
    "RunTask",
    "SweepOutcome",
    "SweepSpec",
    "execute",
    "grid_points",
    "parse_axis",
    "random_points",
    "run_id",
    "run_sweep",
]
