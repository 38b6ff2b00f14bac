"""The ZMP models (eqs. 5/7, 6/8, ankle sensors) on logged MuJoCo data of Talos/G1 holding a box.

The box is welded to both hands (:mod:`wbc.validation.held_box`) and the robot moves
(squat, sway, torso yaw and pitch, elbows): the CoM accelerates in 3-D and the angular
momentum changes. Eq. 5/7 is fed the wrist sensor readings and the centroidal dynamics
(pinocchio, from the logged q, v, a) of the robot ABOVE the wrist sensors (the grippers
below them are inside the measured wrenches); eq. 6/8 the whole robot plus the box's true
CoG motion; the ankle sensors' CoP adds the feet's weight below the sensors.
"""

from __future__ import annotations

import numpy as np
import pytest

from wbc.robot.world import ObjectConfig
from wbc.validation.held_box import WRISTS, HeldBoxBench
from wbc.validation.zmp_check import worst, zmp_models

TOLERANCE = 0.005  # [m], the bound


CASES = {  # robot, box mass [kg], size [m], CoG offset [m]
    "talos-8kg": ("talos", 8.0, (0.25, 0.35, 0.25), (0.03, -0.02, 0.04)),
    "talos-3kg": ("talos", 3.0, (0.2, 0.3, 0.2), (-0.04, 0.03, -0.02)),
    "g1-2kg": ("g1", 2.0, (0.15, 0.25, 0.15), (0.02, -0.01, 0.02)),
}


@pytest.fixture(scope="module", params=list(CASES), ids=list(CASES))
def held(request):
    robot, mass, size, offset = CASES[request.param]
    bench = HeldBoxBench(robot, ObjectConfig(mass=mass, size=size, com_offset=offset))
    out = zmp_models(bench, duration=3.0)
    masses = [bench.sim.mm.ft[r].mass_below for r in WRISTS]
    assert out["part_masses"] == pytest.approx(masses, abs=1e-9)  # pinocchio = MuJoCo
    return out


def test_motion_is_dynamic(held):
    """The motion is general: CoM accelerations and momentum rates that matter for the ZMP."""
    assert np.abs(held["com_acc"]).max(axis=0).min() > 0.2  # [m/s^2] in x, y and z
    assert np.abs(held["dL"]).max(axis=0).min() > 1.0  # [N m] about x, y and z
    span = held["ankle"].max(axis=0) - held["ankle"].min(axis=0)
    assert span.min() > 0.05  # the ZMP travels > 5 cm in x and y


def test_hand_wrench_zmp_matches_ankle_sensors(held):
    assert worst(held["eq5"], held["ankle"]) < TOLERANCE


def test_object_dynamics_zmp_matches_ankle_sensors(held):
    assert worst(held["eq6"], held["ankle"]) < TOLERANCE


def test_hand_wrench_and_object_dynamics_zmps_agree(held):
    assert worst(held["eq5"], held["eq6"]) < TOLERANCE


def test_wrong_forms_are_measurably_worse(held):
    """The mass split, the hand torques and the dynamic terms each matter here (> 2 mm)."""
    right = worst(held["eq5"], held["ankle"])
    for name in ("eq5_whole_mass", "eq5_no_torque", "eq5_static"):
        assert worst(held[name], held["ankle"]) > max(0.002, 3.0 * right), name
