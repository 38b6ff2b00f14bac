"""Object identification (eqs. 21-24) on simulated lifts in MuJoCo: several masses and CoG offsets.

Talos lifts a box off a stand with welded hands (:mod:`wbc.validation.lift`), then tilts
it by 20 deg about the line through the grasp points. The identifier is tared on the
free hands, removes the grippers' weight with hand models from the robot model, and
excludes samples before its lift-off detector fires. Truth from the simulator only scores.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.robot.world import ObjectConfig
from wbc.sim.sensors import SensorNoise
from wbc.validation.lift import LiftBench, LiftResult

CASES = [  # mass [kg], CoG offset in the box frame [m]
    (3.0, (0.04, 0.03, -0.03)),
    (8.0, (0.03, -0.02, 0.04)),
    (12.0, (-0.04, -0.04, 0.04)),
    (12.0, (0.04, 0.04, -0.04)),
]
NOISE = SensorNoise(force_std=2.0, torque_std=0.2, seed=3)


def _lift(mass: float, offset: tuple[float, float, float], **kwargs) -> LiftResult:
    box = ObjectConfig(mass=mass, size=(0.25, 0.35, 0.25), com_offset=offset)
    return LiftBench(box, **kwargs).run()


@pytest.mark.parametrize(("mass", "offset"), CASES, ids=[f"{m:g}kg-{o}" for m, o in CASES])
def test_identifies_mass_and_cog(mass, offset):
    result = _lift(mass, offset)
    assert result.left_stand and result.estimate.lifted
    assert abs(result.mass_error) < 0.02
    assert np.linalg.norm(result.com_error[:2]) < 0.01  # horizontal CoG [m]
    assert result.estimate.vertical_observable
    assert abs(result.com_error[2]) < 0.02  # vertical CoG [m], thanks to the tilt


@pytest.mark.parametrize(("mass", "offset"), [CASES[0], CASES[2]], ids=["3kg", "12kg"])
def test_mass_with_sensor_noise(mass, offset):
    """F/T noise of 2 N / 0.2 N m on every wrist and ankle sensor component."""
    result = _lift(mass, offset, noise=NOISE)
    assert result.estimate.lifted
    assert abs(result.mass_error) < 0.03


def test_tilt_conditions_the_vertical_cog():
    """Without the tilt only the wrists' incidental rotation (~2 deg as the arms take the load)
    informs the vertical CoG; the 20 deg tilt makes its standard deviation several times smaller."""
    case = (8.0, (0.03, -0.02, 0.04))
    flat = _lift(*case, noise=NOISE, tilt_deg=0.0)
    tilted = _lift(*case, noise=NOISE)
    assert abs(flat.mass_error) < 0.02
    assert np.linalg.norm(flat.com_error[:2]) < 0.01
    assert tilted.estimate.com_std[2] < flat.estimate.com_std[2] / 3.0
    assert abs(tilted.com_error[2]) < 0.02
