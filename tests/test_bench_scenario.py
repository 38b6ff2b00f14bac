"""``wbc bench scenario``: rows per engine and solver, ratios to placo, bad solver names."""

from __future__ import annotations

import json

import pytest

from wbc.bench.scenario import add_ratios, configurations, format_table, summarise
from wbc.cli.main import main
from wbc.sweep.task import RunResult


def _result(success: bool, median: float | None) -> RunResult:
    metrics = {"success": success, "solve_time_us": {"median": median, "p99": 2 * (median or 0)}}
    return RunResult(0, "r", "succeeded" if success else "failed", 0, 1.0, metrics)


def test_ratios_are_against_placo_of_the_same_invocation():
    rows = [summarise("placo", "placo", _result(True, 100.0)),
            summarise("wbc", "daqp", _result(True, 250.0)),
            summarise("wbc", "osqp", _result(False, None))]  # fmt: skip
    add_ratios(rows)
    assert [r["ratio_to_placo"] for r in rows] == [1.0, 2.5, None]
    table = format_table(rows)
    assert table.count("\n") == len(rows) + 1 and "daqp" in table


def test_placo_first_then_every_solver():
    assert configurations(["daqp", "proxqp"], True) == [
        ("placo", "placo"), ("wbc", "daqp"), ("wbc", "proxqp")]  # fmt: skip
    assert configurations(["daqp"], False) == [("wbc", "daqp")]


def test_unknown_solver_is_bad_input(capsys):
    assert main(["bench", "scenario", "squat", "--solvers", "nosuch"]) == 2
    assert "nosuch" in capsys.readouterr().err


@pytest.mark.slow
def test_short_squat_per_engine(tmp_path):
    short = ["--set", "phases.squat.duration=0.3", "--set", "phases.hold.duration=0.1",
             "--set", "phases.stand_up.duration=0.3", "--set", "settle_time=0.1"]  # fmt: skip
    out = tmp_path / "summary.json"
    argv = ["bench", "scenario", "squat", "--solvers", "daqp", *short]
    assert main([*argv, "--out", str(tmp_path / "runs"), "--json", str(out)]) == 0
    rows = json.loads(out.read_text())["runs"]
    assert [(r["engine"], r["solver"]) for r in rows] == [("placo", "placo"), ("wbc", "daqp")]
    assert all(r["status"] in ("succeeded", "failed") for r in rows)
    assert all(r["solve_median_us"] and r["solve_median_us"] > 0 for r in rows)
