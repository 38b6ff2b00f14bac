"""The carry controller on the real simulator: squat, walk, and grasp-lift of a box.

Ground truth (object pose) is read for the assertions only.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from wbc.control.runner import run_scenario
from wbc.control.walking import plan_walk
from wbc.scenario import load_scenario

FEET = {"left": np.array([0.0, 0.085, 0.0]), "right": np.array([0.0, -0.085, 0.0])}


@pytest.mark.parametrize("lateral", [0.1, -0.1])
@pytest.mark.parametrize("steps", [4, 5])
def test_sideways_plan_keeps_feet_apart_and_moves_the_body(lateral, steps):
    """The foot on the side of the motion leads, the feet never cross or come closer than
    at the start, and the body moves ``lateral`` every two steps."""
    plan = plan_walk(FEET, np.zeros(2), 0.8, steps, 0.0, 0.9, 0.3, 0.04, 0.005, lateral=lateral)
    lead = "left" if lateral > 0 else "right"
    assert plan.footsteps[0][0] == lead
    width = plan.feet["left"][:, 1] - plan.feet["right"][:, 1]
    assert width.min() >= 0.17 - 1e-9
    assert width.max() == pytest.approx(0.17 + abs(lateral), abs=1e-9)
    shift = lateral * (steps // 2)
    for side in FEET:
        assert plan.feet[side][-1][1] == pytest.approx(FEET[side][1] + shift, abs=1e-9)
        assert plan.feet[side][-1][0] == pytest.approx(0.0, abs=1e-12)
    assert np.linalg.norm(plan.com[-1] - np.array([0.0, shift])) < 0.01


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
    assert m["squeeze_force_n"] > 0.7 * scenario.controller.squeeze.force
    assert m["mass_error_pct"] is not None and m["mass_error_pct"] < 25.0
    import numpy as np

    log = np.load(tmp_path / "log.npz")
    z = log["true_object_position"][:, 2]
    assert z[-1] > z[0] + 0.05  # the box left its stand and was carried up
