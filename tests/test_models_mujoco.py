"""The ZMP models (eqs. 5/7, 6/8, ankle sensors) on logged MuJoCo data of Talos holding a box.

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

from wbc.models import cop_from_foot_wrenches, zmp_from_hand_wrenches, zmp_from_object_dynamics
from wbc.robot.world import ObjectConfig
from wbc.validation.dynamics import CentroidalSplit
from wbc.validation.held_box import ANKLES, WRISTS, HeldBoxBench

TOLERANCE = 0.005  # [m], the bound
STRIDE = 2  # evaluate every 2nd tick of the 1 kHz log


def _zmps(bench: HeldBoxBench, duration: float) -> dict[str, np.ndarray]:
    """ZMP per model over a logged motion, shape (n, 2) each."""
    log = bench.run_motion(duration)
    mm = bench.sim.mm
    split = CentroidalSplit(bench.robot, [mm.ft[r].frame for r in WRISTS])
    assert split.part_masses() == pytest.approx([mm.ft[r].mass_below for r in WRISTS], abs=1e-9)
    feet = [mm.ft[r].mass_below for r in ANKLES]
    assert bench.box is not None
    out: dict[str, list[np.ndarray]] = {}
    for k in range(0, len(log), STRIDE):
        whole, above, _ = split.compute(log.q[k], log.v[k], log.a[k])
        p_H, f_H, tau_H = log.wrist_p[k], log.wrist_f[k], log.wrist_tau[k]
        rows = {
            "eq5": zmp_from_hand_wrenches(
                above.mass, above.com, above.com_acc, p_H, f_H, tau_H, above.dL
            ),
            "eq6": zmp_from_object_dynamics(
                whole.mass,
                whole.com,
                whole.com_acc,
                bench.box.mass,
                log.object_com[k],
                log.object_com_acc[k],
                whole.dL,
                log.object_dL[k],
            ),
            "ankle": cop_from_foot_wrenches(
                log.ankle_p[k],
                log.ankle_f[k],
                log.ankle_tau[k],
                foot_masses=feet,
                foot_coms=log.foot_com[k],
            ),
            # what one gets with the wrong mass split or with the printed (static, no
            # torque) forms: these must be measurably worse, or the test proves nothing
            "eq5_whole_mass": zmp_from_hand_wrenches(
                whole.mass, whole.com, whole.com_acc, p_H, f_H, tau_H, whole.dL
            ),
            "eq5_no_torque": zmp_from_hand_wrenches(
                above.mass, above.com, above.com_acc, p_H, f_H, None, above.dL
            ),
            "eq5_static": zmp_from_hand_wrenches(
                above.mass, above.com, np.zeros(3), p_H, f_H, tau_H
            ),
            "com_acc": whole.com_acc,
            "dL": whole.dL,
        }
        for name, value in rows.items():
            out.setdefault(name, []).append(value)
    return {name: np.array(v)[:, :2] if name not in ("com_acc", "dL") else np.array(v)
            for name, v in out.items()}  # fmt: skip


@pytest.fixture(
    scope="module",
    params=[
        ObjectConfig(mass=8.0, size=(0.25, 0.35, 0.25), com_offset=(0.03, -0.02, 0.04)),
        ObjectConfig(mass=3.0, size=(0.2, 0.3, 0.2), com_offset=(-0.04, 0.03, -0.02)),
    ],
    ids=["talos-8kg", "talos-3kg"],
)
def held(request):
    return _zmps(HeldBoxBench("talos", request.param), duration=3.0)


def _worst(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.linalg.norm(a - b, axis=1).max())


def test_motion_is_dynamic(held):
    """The motion is general: CoM accelerations and momentum rates that matter for the ZMP."""
    assert np.abs(held["com_acc"]).max(axis=0).min() > 0.2  # [m/s^2] in x, y and z
    assert np.abs(held["dL"]).max(axis=0).min() > 2.0  # [N m] about x, y and z
    span = held["ankle"].max(axis=0) - held["ankle"].min(axis=0)
    assert span.min() > 0.05  # the ZMP travels > 5 cm in x and y


def test_hand_wrench_zmp_matches_ankle_sensors(held):
    assert _worst(held["eq5"], held["ankle"]) < TOLERANCE


def test_object_dynamics_zmp_matches_ankle_sensors(held):
    assert _worst(held["eq6"], held["ankle"]) < TOLERANCE


def test_hand_wrench_and_object_dynamics_zmps_agree(held):
    assert _worst(held["eq5"], held["eq6"]) < TOLERANCE


def test_wrong_forms_are_measurably_worse(held):
    """The mass split, the hand torques and the dynamic terms each matter here (> 2 mm)."""
    right = _worst(held["eq5"], held["ankle"])
    for name in ("eq5_whole_mass", "eq5_no_torque", "eq5_static"):
        assert _worst(held[name], held["ankle"]) > max(0.002, 5.0 * right), name
