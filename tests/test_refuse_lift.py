"""The controller refuses a box heavier than eq. 11 lets the lift posture resist.

Ground truth (``fell``, the box's rise) is read for the assertions only; the
refusal itself comes from the wrist sensors, the encoders and the ankle contacts.
"""

from __future__ import annotations

import json

from wbc.control.runner import run_scenario
from wbc.scenario import load_scenario


def test_overload_is_refused_without_falling(tmp_path):
    overrides = ["world.object.mass=30", "controller.compensation=none", "phases.hold.duration=1.0"]
    metrics = run_scenario(load_scenario("lift_box_far", overrides), tmp_path, quiet=True).metrics
    assert metrics["lift_refused"] is True
    assert metrics["fell"] is False
    assert metrics["success"] is False
    assert metrics["failed_phase"] == "lift"
    # 30 kg is beyond the limit divided by check_lift's safety factor (1.5), not below it.
    assert 30.0 * 9.81 > metrics["lift_limit_n"] / 1.5
    assert metrics["object_max_rise_m"] < 0.06  # lowered back, never carried up
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["lift_refused"] is True and saved["lift_limit_n"] == metrics["lift_limit_n"]


def test_light_box_is_not_refused(tmp_path):
    scenario = load_scenario("lift_box", ["world.object.mass=10", "phases.hold.duration=0.5"])
    metrics = run_scenario(scenario, tmp_path, quiet=True).metrics
    assert metrics["lift_refused"] is False
    assert metrics["lift_limit_n"] is None
    assert metrics["success"] is True


def test_refusal_can_be_switched_off():
    scenario = load_scenario("lift_box", ["controller.refuse_overload=false"])
    assert scenario.controller.refuse_overload is False
    assert load_scenario("lift_box").controller.refuse_overload is True
