"""The fall detector: pelvis height and the tilt of the body it is given, named in the reason."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.sim.fall import FallConfig, FallDetector


def _tilted(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])  # pitch about y


def test_upright_and_high_enough_is_standing():
    f = FallDetector(0.7, FallConfig())
    assert not f.update(1.0, np.array([0.0, 0.0, 0.69]), _tilted(0.5))
    assert f.reason is None and f.time is None


@pytest.mark.parametrize("body", ["pelvis", "torso"])
def test_a_tilt_beyond_the_bound_latches_and_names_the_body(body):
    f = FallDetector(0.7, FallConfig(max_tilt=0.8), tilt_body=body)
    assert f.update(2.5, np.array([0.0, 0.0, 0.7]), _tilted(0.9))
    assert f.reason == f"{body} tilt 0.90 rad" and f.time == 2.5
    assert f.update(3.0, np.array([0.0, 0.0, 0.7]), np.eye(3))  # latched
    assert f.time == 2.5


def test_a_low_pelvis_is_a_fall():
    f = FallDetector(0.7, FallConfig())
    assert f.update(0.1, np.array([0.0, 0.0, 0.2]), np.eye(3))
    assert f.reason is not None and f.reason.startswith("pelvis height")
