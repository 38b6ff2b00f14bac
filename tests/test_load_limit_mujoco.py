"""Eq. 11 against a quasi-static MuJoCo simulation: a hand load ramped until the ZMP is at the toe.

Talos keeps fixed joint targets (hands in front) while a downward force at the grasp points
rises slowly (:mod:`wbc.validation.tipping`). The measured ZMP (ankle sensors) reaches the
toe edge at a load that eq. 11 (:func:`wbc.models.load_limit`) predicts from the posture the
robot has under that load. The PD joints give under the load (the CoM leans forward), so
the posture measured before loading predicts about 40 % more: a pre-lift check
(:func:`wbc.models.check_lift`) needs its safety factor.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.validation.tipping import TippingBench, TipResult

# Hands closer than ~0.33 m: the torso pitch actuator (78 N m) gives way before the toe.
POSTURES = {
    "hands-0.35m": (0.35, 0.19, 0.88),
    "hands-0.40m": (0.40, 0.19, 0.90),
    "hands-0.45m": (0.45, 0.19, 0.92),
}


@pytest.fixture(scope="module", params=list(POSTURES), ids=list(POSTURES))
def ramp(request) -> TipResult:
    return TippingBench("talos", grasp_point=POSTURES[request.param]).run()


def test_zmp_reaches_the_toe_before_an_actuator_gives_way(ramp):
    assert ramp.tipped
    assert ramp.saturated == []
    assert ramp.zmp[:, 0].max() > ramp.toe_x - 0.005


def test_eq11_predicts_the_load_at_the_toe(ramp):
    assert abs(ramp.f_predicted_at_limit / ramp.f_measured - 1.0) < 0.10


def test_ramp_is_quasi_static(ramp):
    """The static model (eq. 9, current posture) tracks the measured ZMP along the ramp."""
    loaded = (ramp.load > 20.0) & (ramp.load < 0.95 * ramp.f_stop)
    assert np.abs(ramp.zmp_static[loaded] - ramp.zmp[loaded, 0]).max() < 0.002


def test_unloaded_posture_is_optimistic_within_the_check_safety_factor(ramp):
    """Joint compliance: the unloaded posture overestimates the limit, by less than 1.5x."""
    assert ramp.f_measured < ramp.f_predicted < 1.5 * ramp.f_measured
