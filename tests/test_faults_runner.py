"""Faults in a real run (the ``stand`` scenario): pushes, NaN readings, controller failures.

Every run, failed or not, must write ``metrics.json`` and its log.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from wbc.control.controller import CarryController
from wbc.control.runner import run_scenario
from wbc.errors import InfeasibleQP
from wbc.scenario.load import load_scenario
from wbc.sim.sensors import SensorReadings


def _stand(*overrides: str):
    return load_scenario("stand", ["phases.stand.duration=1.5", *overrides])


def _outputs(out: Path) -> dict:
    assert (out / "log.npz").is_file() and (out / "scenario.yaml").is_file()
    return json.loads((out / "metrics.json").read_text())


def test_a_strong_push_makes_it_fall_and_the_fall_is_reported(tmp_path: Path) -> None:
    scenario = _stand(
        "faults.push.force=900", "faults.push.start=0.3", "faults.push.direction=backward"
    )
    metrics = _outputs(run_scenario(scenario, tmp_path, quiet=True).out_dir or tmp_path)
    assert metrics["fell"] and not metrics["success"]
    assert metrics["fall_time_s"] > 0.3
    (push,) = metrics["faults"]["pushes"]
    assert push["applied_at_s"] == pytest.approx(0.3, abs=1e-6) and push["impulse_ns"] == 90.0


def test_a_light_push_is_survived(tmp_path: Path) -> None:
    scenario = _stand("faults.push.force=50", "faults.push.start=0.3")
    assert run_scenario(scenario, tmp_path, quiet=True).success


def test_nan_and_inf_readings_never_reach_the_controller(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    seen_bad: list[float] = []
    tick = CarryController.tick

    def recording_tick(self: CarryController, readings: SensorReadings):  # type: ignore[no-untyped-def]
        for w in readings.wrenches.values():
            if not (np.all(np.isfinite(w.force)) and np.all(np.isfinite(w.torque))):
                seen_bad.append(readings.time)
        return tick(self, readings)

    monkeypatch.setattr(CarryController, "tick", recording_tick)
    scenario = _stand("faults.ft.nan_probability=0.05", "faults.ft.inf_probability=0.05")
    result = run_scenario(scenario, tmp_path, quiet=True)
    metrics = _outputs(tmp_path)
    assert not seen_bad
    injected = metrics["faults"]["ft_faults_injected"]
    assert injected["nan"] > 20 and injected["inf"] > 20
    assert sum(metrics["sensor_rejections"].values()) == injected["nan"] + injected["inf"]
    assert result.success
    # the faulty forces the sensors delivered are logged next to the true ones
    assert not np.all(np.isfinite(result.log["sensed_f_left_ankle"]))
    assert np.all(np.isfinite(result.log["f_left_ankle"]))


def test_a_controller_failure_still_writes_metrics_and_log(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    tick = CarryController.tick

    def failing_tick(self: CarryController, readings: SensorReadings):  # type: ignore[no-untyped-def]
        if readings.time > 0.2:
            raise InfeasibleQP("test failure", level=2, conflicts=["com_x"])
        return tick(self, readings)

    monkeypatch.setattr(CarryController, "tick", failing_tick)
    result = run_scenario(_stand(), tmp_path, quiet=True)
    metrics = _outputs(tmp_path)
    assert not result.success and not metrics["success"]
    assert "InfeasibleQP" in metrics["error"] and "com_x" in metrics["error"]
    assert metrics["sim_time_s"] == pytest.approx(0.2, abs=0.01)


def test_the_runner_writes_metrics_when_the_loop_fails(tmp_path: Path) -> None:
    """A WbcError in the loop (here: a sensor that only reads NaN) ends the run cleanly:
    metrics.json says why, and the log is written."""
    scenario = load_scenario(
        "carry_box", ["faults.ft.nan_probability=1.0", "sensor_guard.max_consecutive=5"]
    )
    result = run_scenario(scenario, tmp_path, quiet=True)
    metrics = _outputs(tmp_path)
    assert not result.success and not metrics["success"]
    assert "SimulationError" in metrics["error"] and "in a row" in metrics["error"]
    assert metrics["failed_phase"] is not None
    assert metrics["faults"]["ft_faults_injected"]["nan"] >= 5


def test_a_run_stopped_at_its_first_tick_exits_1_and_says_why(tmp_path: Path) -> None:
    """The sensor guard stops the run before any tick is logged (the ankles carry far more
    than 100 N): metrics.json, with no tick to summarise, still says why, and wbc run exits
    with 1 (it once raised an IndexError on the empty log)."""
    from wbc.cli.main import main

    guard = ("sensor_guard.max_consecutive=1", "sensor_guard.max_force=100")
    argv = ["run", "stand", *(a for o in guard for a in ("--set", o)), "--out", str(tmp_path)]
    assert main([*argv, "--quiet"]) == 1
    metrics = _outputs(tmp_path)
    assert not metrics["success"] and metrics["ticks"] == 0 and metrics["sim_time_s"] == 0.0
    assert "SimulationError" in metrics["error"] and "1 bad readings in a row" in metrics["error"]
    assert metrics["error"] in metrics["failure_reason"]
    assert metrics["failed_phase"] == "stand" and metrics["phases_completed"] == []
    assert metrics["solve_time_us"] == {"median": None, "p99": None}
    assert metrics["min_zmp_margin_m"] is None


def test_sensor_latency_is_applied_logged_and_seeded(tmp_path: Path) -> None:
    """faults.ft: 20 ms latency plus noise; the delivered forces are logged, and the same
    faults.seed gives the same run."""
    overrides = ("faults.ft.latency=0.02", "faults.ft.force_std=1.0", "faults.seed=4")
    runs = [run_scenario(_stand(*overrides), None, quiet=True) for _ in range(2)]
    log = runs[0].log
    assert runs[0].success
    sensed, true = log["sensed_f_left_ankle"], log["f_left_ankle"]
    assert np.all(np.isfinite(sensed)) and not np.allclose(sensed, true)
    assert np.array_equal(sensed, runs[1].log["sensed_f_left_ankle"])
    assert not np.array_equal(
        sensed, run_scenario(_stand(*overrides[:2]), None, quiet=True).log["sensed_f_left_ankle"]
    )
