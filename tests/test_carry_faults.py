"""The whole carry task under sensor faults: F/T noise (2 N, 0.2 N m), 1 % dropout, NaN
and Inf readings at once. The default scenario still succeeds, nothing crashes, and the
guard reports what it rejected (issue 8)."""

from __future__ import annotations

import json

from wbc.control.runner import run_scenario
from wbc.scenario.load import load_scenario


def test_default_carry_succeeds_with_noisy_dropping_and_nan_sensors(tmp_path):
    faults = [
        "faults.ft.force_std=2.0", "faults.ft.torque_std=0.2", "faults.ft.dropout=0.01",
        "faults.ft.nan_probability=0.005", "faults.ft.inf_probability=0.001",
    ]  # fmt: skip
    result = run_scenario(load_scenario("carry_box", faults), tmp_path, quiet=True)
    m = json.loads((tmp_path / "metrics.json").read_text())
    assert result.metrics["success"] is True and m["error"] is None
    injected = m["faults"]["ft_faults_injected"]
    assert injected["dropout"] > 100 and injected["nan"] > 50 and injected["inf"] > 5
    assert sum(m["sensor_rejections"].values()) >= injected["nan"] + injected["inf"]
    assert m["mass_error_pct"] < 3.0 and m["place_error_m"] < 0.05
