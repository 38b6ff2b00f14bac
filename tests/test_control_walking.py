"""The carry's walks: wbc.gait's footsteps to a goal pose, in every direction, sampled for
the controller (wbc.control.walking)."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.walking import body_pose, plan_carry_walk
from wbc.gait import Phase, Side, plan_footsteps_to, steps_needed
from wbc.scenario.model import PhaseTargets

G = 9.81
HALF = 0.085  # [m] half the distance of the soles


def _feet(yaw: float = 0.0) -> dict[str, np.ndarray]:
    feet = {}
    for side, sign in (("left", 1.0), ("right", -1.0)):
        T = np.eye(4)
        c, s = np.cos(yaw), np.sin(yaw)
        T[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
        T[:2, 3] = [-sign * HALF * s, sign * HALF * c]
        feet[side] = T
    return feet


GOALS = {
    "forward": (0.6, 0.0, 0.0),
    "backward": (-0.5, 0.0, 0.0),
    "left": (0.0, 0.3, 0.0),
    "right": (0.0, -0.3, 0.0),
    "turn_left": (0.0, 0.0, np.pi / 2),
    "turn_right": (0.0, 0.0, -np.pi / 2),
    "diagonal": (0.3, 0.2, 0.4),
}


@pytest.mark.parametrize("name", list(GOALS))
def test_a_walk_ends_side_by_side_at_its_goal_and_the_feet_never_cross(name):
    goal = GOALS[name]
    n = steps_needed((0.0, 0.0, 0.0), goal, 0.2, 0.2, 0.05, 0.3)
    plan = plan_footsteps_to([0.0, HALF, 0.0], [0.0, -HALF, 0.0], goal, n)
    left = plan.first_swing is Side.LEFT
    pos, yaw = plan.positions, plan.yaws
    last_l, last_r = (pos[-2], pos[-1]) if (plan.n_steps % 2 == 0) == left else (pos[-1], pos[-2])
    mid = 0.5 * (last_l + last_r)
    assert mid == pytest.approx(goal[:2], abs=1e-9)
    assert yaw[-1] == pytest.approx(goal[2]) and yaw[-2] == pytest.approx(goal[2])
    # in each foot's own frame the other one is on its side, never closer than the start
    for k in range(2, len(pos)):
        side = plan.side(k)
        other = pos[k - 1]
        c, s = np.cos(yaw[k]), np.sin(yaw[k])
        across = -s * (other[0] - pos[k][0]) + c * (other[1] - pos[k][1])
        sign = -1.0 if side is Side.LEFT else 1.0  # the right foot is to the left's right
        assert sign * across >= 2 * HALF * np.cos(0.3) - 1e-9
    # the steps stay within their bounds: a swing covers two advances at most
    for k in range(2, len(pos)):
        assert np.hypot(*(pos[k] - pos[k - 2])) <= 2 * 0.2 + 2 * 0.05 + 1e-9
        assert abs(yaw[k] - yaw[k - 2]) <= 2 * 0.3 + 1e-9


def test_a_sideways_walk_opens_with_the_leading_foot_and_closes_to_the_width():
    plan = plan_footsteps_to([0.0, HALF, 0.0], [0.0, -HALF, 0.0], (0.0, 0.5, 0.0), 10)
    assert plan.first_swing is Side.LEFT
    y = plan.positions[:, 1]
    width = [abs(y[k] - y[k - 1]) for k in range(2, len(y))]
    assert min(width) == pytest.approx(2 * HALF)
    assert max(width) == pytest.approx(2 * HALF + 2 * 0.05)  # the leading foot: two advances
    assert plan.n_steps == 10


def test_steps_needed_honours_every_bound():
    assert steps_needed((0, 0, 0), (1.0, 0, 0), 0.2, 0.1, 0.05, 0.3) == 6
    assert steps_needed((0, 0, 0), (-1.0, 0, 0), 0.2, 0.1, 0.05, 0.3) == 11
    assert steps_needed((0, 0, 0), (0, 0.5, 0), 0.2, 0.1, 0.05, 0.3) == 11
    assert steps_needed((0, 0, 0), (0, 0, np.pi / 2), 0.2, 0.1, 0.05, 0.3) == 7
    # the bounds are in the start's body frame: facing +y, +y is forward
    assert steps_needed((0, 0, np.pi / 2), (0, 1.0, np.pi / 2), 0.2, 0.1, 0.05, 0.3) == 6


@pytest.mark.parametrize("name", ["forward", "backward", "left", "turn_left"])
@pytest.mark.parametrize("yaw0", [0.0, 0.7])
def test_the_sampled_walk_is_a_pendulum_on_its_zmp_inside_the_support(name, yaw0):
    dt, height = 0.005, 0.8
    feet = _feet(yaw0)
    x0, y0, _ = body_pose(feet)
    dx, dy, dyaw = GOALS[name]
    c, s = np.cos(yaw0), np.sin(yaw0)
    goal = (x0 + c * dx - s * dy, y0 + s * dx + c * dy, yaw0 + dyaw)
    tg = PhaseTargets(step_duration=0.8, double_support_ratio=0.3, step_height=0.04)
    walk = plan_carry_walk(feet, np.array([x0, y0]), height, goal, tg, dt, 90.0)
    assert walk is not None
    smp = walk.samples
    # eq. 16 of the planned CoM is the ZMP reference, and the reference is in the support
    acc = np.gradient(np.gradient(smp.com[:, :2], dt, axis=0), dt, axis=0)
    zmp = smp.com[:, :2] - height / G * acc
    assert np.abs(zmp - smp.zmp_ref[:, :2])[5:-5].max() < 2e-3
    plan = walk.samples  # the stance foot is on the ground, the other one swings
    single = smp.phase != Phase.DOUBLE
    assert single.any()
    stance_left = smp.phase == Phase.LEFT
    assert np.allclose(smp.left_foot[stance_left, 2], 0.0)
    assert smp.right_foot[stance_left, 2].max() == pytest.approx(0.04, abs=2e-3)
    # it ends at rest at the goal, both feet down
    mid, heading = walk.body(walk.n - 1)
    assert mid == pytest.approx(goal[:2], abs=1e-9)
    assert heading == pytest.approx(goal[2], abs=1e-9)
    assert np.linalg.norm(plan.com[-1, :2] - mid) < 5e-3
    assert plan.com_vel[-1, :2] == pytest.approx(0.0, abs=2e-2)


def test_no_walk_within_the_goal_tolerance():
    feet = _feet()
    tg = PhaseTargets()
    assert plan_carry_walk(feet, np.zeros(2), 0.8, (0.005, 0.0, 0.0), tg, 0.005, 90.0) is None


def test_the_zmp_reference_stays_in_the_soles_of_the_plan():
    feet = _feet()
    tg = PhaseTargets(step_duration=0.8, double_support_ratio=0.3)
    walk = plan_carry_walk(feet, np.zeros(2), 0.8, (0.0, 0.0, np.pi / 2), tg, 0.01, 90.0)
    assert walk is not None
    smp = walk.samples
    margin = walk.plan.zmp_margin(smp.t, smp.zmp_ref)
    assert margin.min() >= -1e-9
    assert walk.n_steps == 7


def test_the_preview_generator_plans_the_same_walk_closely():
    """``controller.gait_generator: preview``: Kajita's preview control on the same
    reference; its CoM stays within a few millimetres of the analytic one."""
    from wbc.gait import Generator

    feet = _feet()
    tg = PhaseTargets(step_duration=0.8, double_support_ratio=0.3)
    args = (feet, np.zeros(2), 0.8, (0.6, 0.0, 0.0), tg, 0.005, 90.0)
    analytic = plan_carry_walk(*args)
    preview = plan_carry_walk(*args, Generator.PREVIEW)
    assert analytic is not None and preview is not None
    gap = np.linalg.norm(analytic.samples.com[:, :2] - preview.samples.com[:, :2], axis=1)
    assert 0.0 < gap.max() < 0.01
