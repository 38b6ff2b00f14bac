"""The carry controller on the real simulator: squat, walk, and grasp-lift of a box.

Ground truth (object pose) is read for the assertions only.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from wbc.control.runner import run_scenario
from wbc.control.squeeze import SqueezeGains
from wbc.robot.config import load_robot_config
from wbc.scenario import load_scenario


def test_squat_succeeds_with_margin(tmp_path):
    result = run_scenario(load_scenario("squat"), tmp_path, quiet=True)
    m = result.metrics
    assert m["success"] and not m["fell"]
    assert m["phases_completed"] == ["stand", "squat", "hold", "stand_up"]
    assert m["min_zmp_margin_m"] > 0.03
    saved = json.loads((tmp_path / "metrics.json").read_text())
    assert saved["success"] is True
    for fig in ("fig6_wrist_forces", "fig7_zmp_support", "fig9_walk", "fig10_identification"):
        assert (tmp_path / "plots" / f"{fig}.png").stat().st_size > 1000


def test_walk_one_meter_without_falling(tmp_path):
    result = run_scenario(load_scenario("walk"), tmp_path, quiet=True)
    m = result.metrics
    assert not m["fell"]
    assert m["walked_distance_m"] > 1.0


@pytest.mark.slow
def test_lift_box_squeezes_lifts_and_identifies(tmp_path):
    """A 4 kg box is squeezed off its stand (no weld) and weighed by the wrist sensors."""
    scenario = load_scenario("lift_box", ["world.object.mass=4", "phases.hold.duration=0.5"])
    result = run_scenario(scenario, tmp_path, quiet=True)
    m = result.metrics
    assert not m["fell"] and not m["object_dropped"]
    assert "lift" in m["phases_completed"] and "stand_up" in m["phases_completed"]
    squeeze = SqueezeGains.of(
        scenario.controller.squeeze, load_robot_config(scenario.robot).squeeze
    )
    assert m["squeeze_force_n"] > 0.7 * squeeze.force
    assert m["mass_error_pct"] is not None and m["mass_error_pct"] < 25.0

    log = np.load(tmp_path / "log.npz")
    z = log["true_object_position"][:, 2]
    assert z[-1] > z[0] + 0.05  # the box left its stand and was carried up
