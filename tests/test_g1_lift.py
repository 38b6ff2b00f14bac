"""The Unitree G1 lifts a light box (scenarios/lift_box_g1.yaml) in MuJoCo.

It squats, squeezes the box off its stand by friction alone, identifies its mass from
the wrist sensors, stands up and holds it. Ground truth (fell, the box's pose) is read
for the assertions only.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.runner import run_scenario
from wbc.control.squeeze import SqueezeGains
from wbc.robot.config import load_robot_config
from wbc.scenario import load_scenario

#: [m] box motion relative to the hands from stand-up on; 0.03-0.3 cm measured over 0-3 kg,
#: friction 1.0-1.2 (docs/results.md, ## G1); the issue's bar is 1 cm.
SLIP_BOUND = 0.01


@pytest.mark.slow
@pytest.mark.parametrize("mass", [1.5, 3.0])
def test_g1_lifts_box_and_identifies_its_mass(tmp_path, mass):
    scenario = load_scenario("lift_box_g1", [f"world.object.mass={mass}"])
    m = run_scenario(scenario, tmp_path, quiet=True).metrics
    assert m["success"] and not m["fell"] and not m["object_dropped"]
    assert m["phases_completed"][-1] == "hold"
    assert m["mass_error_pct"] is not None and m["mass_error_pct"] < 5.0
    assert m["object_slip_m"] is not None and m["object_slip_m"] < SLIP_BOUND
    squeeze = SqueezeGains.of(
        scenario.controller.squeeze, load_robot_config(scenario.robot).squeeze
    )
    assert m["squeeze_force_n"] > 0.8 * squeeze.force
    log = np.load(tmp_path / "log.npz")
    z = log["true_object_position"][:, 2]
    assert z[-1] > z[0] + 0.08  # off the stand and carried up, not left behind
    assert m["object_lifted"] and m["object_max_rise_m"] > 0.08


@pytest.mark.slow
def test_a_box_that_never_rises_is_no_success(tmp_path):
    """Too slippery to hold: whatever phases complete, a lift scenario without a lift fails."""
    scenario = load_scenario("lift_box_g1", ["world.object.friction=0.05"])
    m = run_scenario(scenario, tmp_path, quiet=True).metrics
    assert m["object_max_rise_m"] < 0.02
    assert not m["object_lifted"] and not m["success"] and m["failed_phase"] is not None
