"""The lift as the paper's Fig. 7 has it: the compensation leads the load.

carry_box cut after its stand-up (the grasp, the hand-over and the lift of the default
mission, 10 kg), once with ``controller.compensation: augmented_com`` (the default) and once
with ``none``: the measured ZMP's largest shift during the lift with the compensation is at
most half of the shift without it (docs/results.md, "The lift"), and the lift keeps 2 cm of
ZMP margin. Ground truth is not read.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.runner import run_scenario
from wbc.scenario import load_scenario


def _lift_margin(run_dir) -> float:
    """The least ZMP margin [m] over the lift phase of a run's log."""
    import json

    log = np.load(run_dir / "log.npz")
    phases = json.loads(str(log["_meta"]))["phases"]
    lift = log["phase"].astype(int) == phases.index("lift")
    return float(np.nanmin(log["zmp_margin"][lift]))


@pytest.fixture(scope="module")
def lifts(tmp_path_factory):
    """``{compensation: (metrics, run dir)}`` of the truncated carry."""
    out = {}
    for mode in ("augmented_com", "none"):
        scenario = load_scenario("carry_box", [f"controller.compensation={mode}"])
        names = [p.name for p in scenario.phases]
        scenario = scenario.model_copy(
            update={"phases": scenario.phases[: names.index("stand_up") + 1]}
        )
        run_dir = tmp_path_factory.mktemp(mode)
        out[mode] = (run_scenario(scenario, run_dir, quiet=True).metrics, run_dir)
    return out


def test_the_compensation_halves_the_lifts_zmp_shift(lifts) -> None:
    (aug, aug_dir), (none, _) = lifts["augmented_com"], lifts["none"]
    assert aug["success"] and none["success"]
    assert aug["max_zmp_shift_lift_m"] <= 0.5 * none["max_zmp_shift_lift_m"]
    assert _lift_margin(aug_dir) >= 0.02


def test_without_the_hand_over_the_compensation_does_not_halve_it(tmp_path) -> None:
    """The same lift with ``controller.handover: false`` (the load followed as measured, the
    box raised from the lift's start): the compensation lags the load and the shift is
    larger than half of none's (the test above fails without the hand-over)."""
    scenario = load_scenario("carry_box", ["controller.handover=false"])
    names = [p.name for p in scenario.phases]
    scenario = scenario.model_copy(
        update={"phases": scenario.phases[: names.index("stand_up") + 1]}
    )
    m = run_scenario(scenario, tmp_path, quiet=True).metrics
    assert m["max_zmp_shift_lift_m"] > 0.04
