"""The carry controller survives failed IK solves: it holds its last reference and logs them,
and ends the run as a failure (metrics still written) when they do not stop."""

from __future__ import annotations

import json

import pytest

from wbc.control.carry_ik import CarryIK
from wbc.control.runner import run_scenario
from wbc.errors import InfeasibleQP
from wbc.scenario.load import load_scenario


def _failing_solve(fail_from: float, fail_until: float):
    original = CarryIK.solve

    def solve(self, now=None):
        if now is not None and fail_from <= now < fail_until:
            raise InfeasibleQP("injected: contact[left_sole z] vs joint_limits[leg_left_4 upper]")
        return original(self, now)

    return solve


def test_a_few_failed_solves_are_held_and_logged(tmp_path, monkeypatch):
    monkeypatch.setattr(CarryIK, "solve", _failing_solve(0.9975, 1.0975))  # 20 ticks
    scenario = load_scenario("squat", ["phases.squat.duration=1.5", "phases.stand_up.duration=1.5"])
    result = run_scenario(scenario, tmp_path, quiet=True)
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert result.metrics["success"] is True
    assert m["qp_failures"] == 20 and m["qp_held"] == 20 and m["qp_relaxed"] == 0
    first = m["qp_first_failure"]
    assert first["phase"] == "squat" and first["time_s"] == pytest.approx(1.0, abs=0.02)
    assert "contact[left_sole z]" in first["message"]


def test_failures_that_do_not_stop_end_the_run_with_metrics(tmp_path, monkeypatch):
    monkeypatch.setattr(CarryIK, "solve", _failing_solve(0.9975, 99.0))
    scenario = load_scenario("squat")
    result = run_scenario(scenario, tmp_path, quiet=True)
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert result.metrics["success"] is False
    assert m["error"].startswith("SimulationError") and "held the last command" in m["error"]
    assert m["qp_held"] == 51  # 50 ticks held, the 51st gives up
    assert (tmp_path / "log.npz").is_file()
