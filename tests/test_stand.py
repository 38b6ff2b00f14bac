"""Standing in MuJoCo: Talos and G1 hold the nominal posture for 10 s (one ``stand`` phase)."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.runner import run_scenario
from wbc.scenario.load import load_scenario


@pytest.mark.slow
@pytest.mark.parametrize(
    ("robot", "min_margin"),
    # the margins of the plain runner that held q_nominal before (9.34 cm, 8.60 cm): kept;
    # Talos 9.17 cm since its legs' servos are kp 8000 (robots/talos.yaml; 9.34 at 3000)
    [("talos", 0.0916), ("g1", 0.0859)],
)
def test_robot_stands_10_s(robot, min_margin, tmp_path):
    scenario = load_scenario("stand", [f"robot={robot}"])
    assert [p.duration for p in scenario.phases] == [10.0]
    result = run_scenario(scenario, tmp_path, quiet=True)
    m = result.metrics
    assert m["success"] and not m["fell"]
    assert m["sim_time_s"] == pytest.approx(10.0, abs=0.011)
    assert m["min_zmp_margin_m"] > min_margin
    assert m["zmp_true_cop_error_max_m"] < 0.003
    # the pelvis stays put: no drift, no sinking
    q = result.log["q"]
    assert np.abs(q[-1, :3] - q[0, :3]).max() < 0.03
    assert {"metrics.json", "log.npz", "scenario.yaml"} <= {p.name for p in tmp_path.iterdir()}


def test_stand_on_slippery_floor_and_with_a_box_on_a_stand(tmp_path):
    """World objects do not disturb standing: a box resting on a stand stays there."""
    scenario = load_scenario(
        "stand",
        [
            "phases.stand.duration=1.0",
            "world.floor_friction=0.3",
            "world.stands=[{name: pick, size: [0.3, 0.3, 0.5], position: [0.7, 0.0, 0.25]}]",
            "world.object={mass: 6.0, size: [0.2, 0.2, 0.2], position: [0.7, 0.0, 0.6]}",
        ],
    )
    result = run_scenario(scenario, None, quiet=True)
    assert result.success
