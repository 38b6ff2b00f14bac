"""``wbc bench NAME``: benchmarks that print and save tables."""

from __future__ import annotations

import argparse
import importlib
from typing import Any

from wbc.bench import BENCHMARKS


def add_parser(subparsers: Any) -> None:
    """Register ``wbc bench`` and one sub-parser per benchmark module that imports."""
    parser = subparsers.add_parser("bench", help="run a benchmark (ik, gait, solvers, scenario)")
    sub = parser.add_subparsers(dest="benchmark", metavar="BENCHMARK")
    for name, (module_name, help_text) in BENCHMARKS.items():
        try:
            module = importlib.import_module(module_name)
        except ModuleNotFoundError as exc:
            if exc.name == module_name:
                continue  # benchmark not written yet
            raise
        bench_parser = sub.add_parser(name, help=help_text)
        module.add_arguments(bench_parser)
        bench_parser.set_defaults(func=module.run)
    parser.set_defaults(func=lambda args: _no_benchmark(parser))


def _no_benchmark(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2
