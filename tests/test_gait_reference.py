"""Footsteps, ZMP reference inside the support polygon, swing-foot trajectories."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from wbc.gait import (
    GaitPlanner,
    GaitTiming,
    Phase,
    Side,
    build_zmp_reference,
    feet_trajectories,
    plan_footsteps,
)
from wbc.models import ModelError
from wbc.models.polygon import distance_outside

WALKS = {
    "forward": dict(n_steps=8, step_length=0.25),
    "lateral_left": dict(n_steps=6, step_length=0.0, lateral=0.08, first_swing=Side.LEFT),
    "lateral_right": dict(n_steps=6, step_length=0.05, lateral=-0.08, first_swing=Side.RIGHT),
    "turning": dict(n_steps=12, step_length=0.1, turn=0.25),
    "one_step": dict(n_steps=1, step_length=0.2),
}


def test_forward_footsteps() -> None:
    fp = plan_footsteps(5, step_length=0.2, step_width=0.2, first_swing=Side.LEFT)
    assert fp.n_steps == 5
    # landings alternate and advance by one step length each (closing step: beside the other)
    np.testing.assert_allclose(fp.positions[:, 0], [0, 0, 0.2, 0.4, 0.6, 0.8, 0.8])
    np.testing.assert_allclose(fp.positions[:, 1], [0.1, -0.1, 0.1, -0.1, 0.1, -0.1, 0.1])
    assert fp.side(2) is Side.LEFT and fp.side(3) is Side.RIGHT


def test_turning_footsteps_keep_the_width() -> None:
    fp = plan_footsteps(9, step_length=0.0, turn=0.2, step_width=0.2)
    np.testing.assert_allclose(fp.yaws[-1], 0.2 * 8)
    gap = np.linalg.norm(fp.positions[-1] - fp.positions[-2])
    assert gap == pytest.approx(0.2)  # the closing step puts the feet side by side


@pytest.mark.parametrize("walk", WALKS)
@pytest.mark.parametrize("ratio", [0.1, 0.3])
def test_reference_and_planned_zmp_stay_inside_the_support(walk: str, ratio: float) -> None:
    timing = GaitTiming(step_duration=0.7, double_support_ratio=ratio)
    plan = GaitPlanner(90.0, 0.85, timing=timing).plan(plan_footsteps(**WALKS[walk]), [0.0, 0.0])
    ref = plan.reference
    # Every millisecond plus both sides of every phase switch.
    switches = np.concatenate([ref.t_start, ref.t_start[1:] - 1e-9, ref.t_start + 1e-9])
    t = np.sort(np.concatenate([np.arange(0.0, ref.duration, 1e-3), switches]))
    s = plan.at(t)
    for points in (s.zmp_ref, s.zmp):
        margin = plan.zmp_margin(t, points)
        assert margin.min() > -1e-9
    # In single support the support polygon is only the stance sole.
    single = s.phase != Phase.DOUBLE
    stance = np.where(s.phase == Phase.LEFT, 0, 1)
    feet = [s.left_foot, s.right_foot]
    for k in np.flatnonzero(single)[::25]:
        from wbc.models.polygon import rectangle

        foot = feet[stance[k]][k]
        yaw = [s.left_yaw, s.right_yaw][stance[k]][k]
        assert foot[2] == 0.0
        assert distance_outside(s.zmp_ref[k, :2], rectangle(foot, yaw, 0.2, 0.1)) < 1e-12


@pytest.mark.parametrize("transfer", ["linear", "smooth"])
def test_reference_is_continuous_and_smooth_has_continuous_velocity(transfer: str) -> None:
    timing = GaitTiming(transfer=transfer)
    ref = build_zmp_reference(plan_footsteps(6, 0.2, turn=0.1), timing)
    j = np.arange(len(ref.durations) - 1)
    from wbc.gait.zmp_reference import polyval

    if transfer == "linear":  # constant speed in each transfer
        double = ref.phase == 0
        speed = np.linalg.norm(polyval(ref.coeffs, ref.durations / 2, 1), axis=1)
        start = np.linalg.norm(polyval(ref.coeffs, np.zeros(len(ref.durations)), 1), axis=1)
        np.testing.assert_allclose(speed[double], start[double], atol=1e-12)
    for derivative in (0, 1) if transfer == "smooth" else (0,):
        left = polyval(ref.coeffs[j], ref.durations[j], derivative)
        right = polyval(ref.coeffs[j + 1], np.zeros(len(j)), derivative)
        np.testing.assert_allclose(left, right, atol=1e-12)


@pytest.mark.parametrize("walk", ["forward", "turning", "lateral_right"])
def test_swing_feet(walk: str) -> None:
    fp = plan_footsteps(**WALKS[walk])
    ref = build_zmp_reference(fp, GaitTiming())
    dt = 1e-4
    t = np.arange(0.0, ref.duration, dt)
    feet = feet_trajectories(ref, t, step_height=0.06)
    # Velocities match finite differences (inside segments).
    for pos, vel in ((feet.left, feet.left_vel), (feet.right, feet.right_vel)):
        fd = np.gradient(pos, dt, axis=0)
        interior = np.ones(len(t), bool)
        for ts in ref.t_start:
            interior &= np.abs(t - ts) > 3 * dt
        np.testing.assert_allclose(fd[interior], vel[interior], atol=1e-3)
    # Zero velocity at lift-off and touch-down, feet flat in double support, apex height.
    ss = np.flatnonzero(ref.phase != Phase.DOUBLE)
    edges = np.concatenate([ref.t_start[ss], ref.t_start[ss] + ref.durations[ss]])
    at_edges = feet_trajectories(ref, edges, step_height=0.06)
    np.testing.assert_allclose(at_edges.left_vel, 0.0, atol=1e-12)
    np.testing.assert_allclose(at_edges.right_vel, 0.0, atol=1e-12)
    mid = feet_trajectories(ref, ref.t_start[ss] + ref.durations[ss] / 2, step_height=0.06)
    np.testing.assert_allclose(np.maximum(mid.left[:, 2], mid.right[:, 2]), 0.06)
    double = ref.phase[ref.segment(t)[0]] == Phase.DOUBLE
    assert np.all(feet.left[double, 2] == 0) and np.all(feet.right[double, 2] == 0)
    # The walk ends on the planned final footsteps.
    end = feet_trajectories(ref, [ref.duration])
    final = {fp.side(fp.n_steps): fp.positions[-2], fp.side(fp.n_steps + 1): fp.positions[-1]}
    np.testing.assert_allclose(end.left[0, :2], final[Side.LEFT], atol=1e-12)
    np.testing.assert_allclose(end.right[0, :2], final[Side.RIGHT], atol=1e-12)


def test_invalid_inputs() -> None:
    with pytest.raises(ModelError):
        plan_footsteps(0)
    with pytest.raises(ModelError):
        GaitTiming(double_support_ratio=1.2)
    with pytest.raises(ModelError, match="outside the initial support"):
        GaitPlanner(90.0, 0.85).plan(plan_footsteps(3), [0.5, 0.0])


@settings(max_examples=25, deadline=None)
@given(
    step_length=st.floats(-0.15, 0.3),
    lateral=st.floats(-0.1, 0.1),
    turn=st.floats(-0.3, 0.3),
    ratio=st.floats(0.05, 0.5),
    n_steps=st.integers(1, 6),
)
def test_property_planned_zmp_inside_support(
    step_length: float, lateral: float, turn: float, ratio: float, n_steps: int
) -> None:
    """Any walk: the ZMP of the analytic CoM never leaves the support polygon."""
    first = Side.LEFT if lateral >= 0 else Side.RIGHT
    steps = plan_footsteps(n_steps, step_length, lateral, turn, first_swing=first)
    timing = GaitTiming(step_duration=0.8, double_support_ratio=ratio)
    plan = GaitPlanner(90.0, 0.85, timing=timing).plan(steps, [0.0, 0.0])
    t = np.arange(0.0, plan.duration, 5e-3)
    assert plan.zmp_margin(t, plan.zmp_of_com(t)).min() > -1e-9


@pytest.mark.parametrize("walk", ["forward", "turning", "lateral_right"])
def test_the_single_support_zmp_is_inset_towards_the_other_foot(walk: str) -> None:
    fp = plan_footsteps(**WALKS[walk])
    plain = build_zmp_reference(fp, GaitTiming())
    inset = build_zmp_reference(fp, GaitTiming(), inset=0.02)
    for j in np.flatnonzero(plain.phase != 0):
        stance = int(plain.feet[j, 0])
        yaw = fp.yaws[stance]
        towards_right = np.array([np.sin(yaw), -np.cos(yaw)])  # the body's -y
        sign = 1.0 if fp.side(stance) is Side.LEFT else -1.0
        delta = inset.coeffs[j, 0] - plain.coeffs[j, 0]
        np.testing.assert_allclose(delta, 0.02 * sign * towards_right, atol=1e-12)
    # the holds at both ends stay between the feet
    np.testing.assert_allclose(inset.coeffs[-1, 0], plain.coeffs[-1, 0], atol=1e-12)
    with pytest.raises(ModelError):
        build_zmp_reference(fp, GaitTiming(), inset=0.06)
