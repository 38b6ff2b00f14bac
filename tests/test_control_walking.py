"""The carry controller's walking pattern (preview control on a piecewise-linear ZMP)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from wbc.control.walking import plan_walk

G = 9.81
FEET = {"left": np.array([0.0, 0.085, 0.0]), "right": np.array([0.0, -0.085, 0.0])}


@pytest.mark.parametrize("step_length", [0.1, 0.15, -0.15])
@pytest.mark.parametrize("height", [0.8, 0.6])
def test_plan_tracks_zmp_and_lands_feet(step_length, height):
    dt, steps = 0.005, 6
    plan = plan_walk(FEET, np.zeros(2), height, steps, step_length, 0.9, 0.3, 0.04, dt)
    # The cart-table ZMP of the planned CoM follows the reference (after the first samples).
    acc = np.gradient(np.gradient(plan.com, dt, axis=0), dt, axis=0)
    zmp = plan.com - height / G * acc
    err = np.linalg.norm(zmp - plan.zmp, axis=1)[40:-5]
    assert err.max() < 0.01
    # Feet end side by side, advanced by half a step plus (steps - 2) full steps.
    advance = step_length / 2 + (steps - 2) * step_length
    for side in FEET:
        assert plan.feet[side][-1][0] == pytest.approx(FEET[side][0] + advance, abs=1e-9)
        assert plan.feet[side][-1][2] == pytest.approx(0.0, abs=1e-12)
    # The CoM ends over the feet and the swing apex is the step height.
    assert np.linalg.norm(plan.com[-1] - np.array([advance, 0.0])) < 0.01
    apex = max(plan.feet[s][:, 2].max() for s in FEET)
    assert apex == pytest.approx(0.04, abs=1e-3)


def test_support_alternates_and_stance_foot_stays():
    plan = plan_walk(FEET, np.zeros(2), 0.8, 4, 0.15, 0.8, 0.25, 0.03, 0.005)
    singles = [s for s in plan.support if s != "double"]
    changes = [a for a, b in itertools.pairwise(singles) if a != b]
    assert len(changes) == 3  # right swings first: stance left, right, left, right
    assert singles[0] == "left"
    for i, s in enumerate(plan.support):
        if s != "double":  # the stance foot is on the ground while the other swings
            assert plan.feet[s][i][2] == 0.0
            assert np.allclose(plan.zmp[i], plan.feet[s][i][:2])
