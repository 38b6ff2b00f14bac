"""ObjectIdentifier never writes into its caller's arrays (issue 18, item 5).

The hand models' weight used to be subtracted in place from ``f_hands`` and
``tau_hands`` (``points`` returns a float (k, 3) input as is), so feeding the
same arrays twice removed the hands twice.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.models import GRAVITY, HandModel, LiftOffDetector, ObjectIdentifier, WristSample

HAND_MASS = 1.2  # [kg]
HAND_COM = np.array([0.0, 0.0, -0.05])  # [m], sensor frame
R_TILT = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])  # 90 deg about y


def _sample() -> WristSample:
    """Two hands, each weighing its hand only, as float (2, 3) arrays; one hand tilted."""
    weight = HAND_MASS * np.array([0.0, 0.0, -GRAVITY])
    R_hands = np.stack([np.eye(3), R_TILT])
    p_H = np.array([[0.45, 0.2, 1.0], [0.45, -0.2, 1.0]])
    f_H = np.tile(weight, (2, 1)) + np.array([[1.0, -2.0, 3.0], [-1.0, 0.5, -2.5]])
    tau_H = np.stack([np.cross(R @ HAND_COM, weight) for R in R_hands]) + 0.1
    return WristSample(p_H, f_H, tau_H, R_world_hands=R_hands)


def _identifier() -> ObjectIdentifier:
    return ObjectIdentifier(
        lift_detector=LiftOffDetector(10, 3.0, 5.0),
        hand_models=[HandModel(HAND_MASS, HAND_COM)] * 2,
    )


@pytest.mark.parametrize("method", ["tare", "update", "push"])
def test_caller_arrays_are_not_modified(method: str) -> None:
    sample = _sample()
    before = [np.array(a, copy=True) for a in (sample.p_hands, sample.f_hands, sample.tau_hands)]
    ident = _identifier()
    for _ in range(2):
        getattr(ident, method)(sample)
    after = [sample.p_hands, sample.f_hands, sample.tau_hands]
    for name, old, new in zip(("p_hands", "f_hands", "tau_hands"), before, after, strict=True):
        np.testing.assert_array_equal(new, old, err_msg=f"{method} modified {name}")


def test_tare_twice_on_the_same_arrays_removes_the_hands_once() -> None:
    sample = _sample()
    once = _identifier()
    once.tare(_sample())
    twice = _identifier()
    twice.tare(sample)
    twice.tare(sample)
    # The offsets left after the hand models: the same for one tare or the mean of two.
    np.testing.assert_allclose(twice.tare_wrench, once.tare_wrench, atol=1e-12)
    np.testing.assert_allclose(
        once.tare_wrench,
        [[1.0, -2.0, 3.0, 0.1, 0.1, 0.1], [-1.0, 0.5, -2.5, 0.1, 0.1, 0.1]],
        atol=1e-12,
    )
