"""The machine a benchmark ran on: CPU, cores, load, OS, Python and package versions."""

from __future__ import annotations

import os
import platform
from collections.abc import Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import numpy as np
import qpsolvers

from wbc.qpbench.settings import load_settings


def cpu_model() -> str:
    """CPU model name from /proc/cpuinfo (Linux), else ``platform.processor()``."""
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def _version(dist: str | None) -> str:
    if not dist:
        return "?"
    try:
        return metadata.version(dist)
    except metadata.PackageNotFoundError:
        return "not installed"


def load_average() -> str:
    """1, 5 and 15 min load averages: other processes on the machine skew runtimes."""
    try:
        return " / ".join(f"{v:.2f}" for v in os.getloadavg())
    except OSError:
        return "?"


def machine_info(solvers: Sequence[str]) -> dict[str, Any]:
    """CPU, cores, OS, Python and package versions (solvers as named in settings.yaml)."""
    table = load_settings().solvers
    return {
        "cpu": cpu_model(),
        "cores": os.cpu_count(),
        "os": f"{platform.system()} {platform.release()}",
        "load_average": load_average(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "qpsolvers": qpsolvers.__version__,
        "solvers": {s: _version(table[s].package if s in table else s) for s in solvers},
    }
