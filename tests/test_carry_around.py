"""Walking in every direction with the box (issue 17): Talos and the G1 lift their boxes,
walk backwards away from the pick stand, turn 90 degrees on the spot, walk forward to a
stand on their former left and place the box there (scenarios/carry_around*.yaml)."""

from __future__ import annotations

import json

import numpy as np
import pytest

from wbc.control.runner import run_scenario
from wbc.scenario import load_scenario


def _yaw(log, i: int) -> float:  # type: ignore[no-untyped-def]
    """Heading of the measured grasp (right -> left hand axis turned by -90 deg) [rad]."""
    axis = log["true_hand_left"][i] - log["true_hand_right"][i]
    return float(np.arctan2(axis[1], axis[0]) - 0.5 * np.pi)


@pytest.mark.parametrize(("name", "back", "margin"), [
    ("carry_around", 0.5, 0.015),
    ("carry_around_g1", 0.3, 0.012),
])  # fmt: skip
def test_back_turn_and_carry(tmp_path, name, back, margin):
    result = run_scenario(load_scenario(name), tmp_path, quiet=True)
    m = result.metrics
    assert m["success"] is True, m.get("failure_reason")
    assert m["place_error_m"] < 0.05 and m["object_slip_m"] < 0.01
    assert m["mass_error_pct"] < 3.0
    assert m["min_zmp_margin_m"] >= margin
    log = np.load(tmp_path / "log.npz")
    names = json.loads(str(log["_meta"]))["phases"]
    phase = log["phase"]
    feet = 0.5 * (log["left_foot"] + log["right_foot"])

    def span(p: str) -> tuple[int, int]:
        i = np.flatnonzero(phase == names.index(p))
        return int(i[0]), int(i[-1])

    a, b = span("back")  # backwards along the start heading (-x), no turn
    assert feet[a, 0] - feet[b, 0] == pytest.approx(back, abs=0.03)
    a, b = span("turn")  # a quarter turn on the spot, the box turning with the hands
    assert np.linalg.norm(feet[b, :2] - feet[a, :2]) < 0.03
    turned = (_yaw(log, b) - _yaw(log, a) + np.pi) % (2 * np.pi) - np.pi
    assert turned == pytest.approx(np.pi / 2, abs=0.1)
    a, b = span("walk")  # then forward, now along +y
    assert feet[b, 1] - feet[a, 1] > 0.7
