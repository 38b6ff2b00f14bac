"""The Unitree G1 carries a light box to a second stand (scenarios/carry_box_g1.yaml) in MuJoCo.

It squeezes the box off a narrow post, lifts it identifying its mass, stands up, walks on
over the post to the place stand, sets the box down and lets go. Ground truth (fell, the
box's pose) is read for the assertions only. The walk is fragile (docs/results.md, ## G1):
this checks the scenario as committed, not its neighbours (about 12 s of wall time).
"""

from __future__ import annotations

import numpy as np

from wbc.control.runner import run_carry
from wbc.scenario import load_scenario

#: [m] forward walk the G1 must manage with the box (the scenario's 0.57 m)
MIN_WALK = 0.5


def test_g1_carries_box_to_the_place_stand(tmp_path):
    scenario = load_scenario("carry_box_g1")
    m = run_carry(scenario, tmp_path, quiet=True).metrics
    assert m["success"] and not m["fell"] and not m["object_dropped"]
    assert m["phases_completed"][-1] == "step_back"
    assert m["walked_distance_m"] is not None and m["walked_distance_m"] >= MIN_WALK
    assert m["place_error_m"] is not None and m["place_error_m"] < scenario.place_tolerance
    assert m["mass_error_pct"] is not None and m["mass_error_pct"] < 5.0
    log = np.load(tmp_path / "log.npz")
    box = log["true_object_position"][-1]
    assert box[0] > 0.8  # on the place stand, not left on the post at x = 0.3
