"""Analytic walking pattern (eqs. 16-20): exactness, continuity, LIPM limit, object augmentation."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import solve_banded

from wbc.gait import (
    CarriedObject,
    GaitPlanner,
    GaitTiming,
    build_zmp_reference,
    plan_footsteps,
    solve_analytic_com,
)
from wbc.models import GRAVITY, zmp_from_object_dynamics

WALKS = {
    "forward": dict(n_steps=8, step_length=0.25),
    "lateral": dict(n_steps=6, step_length=0.0, lateral=0.08),
    "turning": dict(n_steps=10, step_length=0.15, turn=0.2),
    "backward_turn_right": dict(n_steps=7, step_length=-0.1, turn=-0.15),
}
OBJECTS = {"none": CarriedObject(), "box": CarriedObject(12.0, np.array([0.35, 0.02, 0.25]))}
MASS, HEIGHT = 90.0, 0.85


def _plan(walk: str, obj: str = "none", timing: GaitTiming | None = None):  # type: ignore[no-untyped-def]
    planner = GaitPlanner(MASS, HEIGHT, timing=timing, carried=OBJECTS[obj])
    return planner.plan(plan_footsteps(**WALKS[walk]), [0.0, 0.0])


@pytest.mark.parametrize("obj", OBJECTS)
@pytest.mark.parametrize("walk", WALKS)
def test_eq16_holds_on_every_segment(walk: str, obj: str) -> None:
    plan = _plan(walk, obj)
    com = plan.com_trajectory
    ref = plan.reference
    u = np.linspace(0.0, 1.0, 41)
    seg = np.repeat(np.arange(len(ref.durations)), len(u))
    tau = np.tile(u, len(ref.durations)) * ref.durations[seg]
    pos, _, acc = com.evaluate_local(seg, tau)
    zmp = pos - plan.height / GRAVITY * acc  # eq. 16 with exact derivatives
    from wbc.gait.zmp_reference import polyval

    np.testing.assert_allclose(zmp, polyval(ref.coeffs[seg], tau), rtol=0, atol=1e-9)


@pytest.mark.parametrize("walk", WALKS)
def test_com_position_and_velocity_are_continuous(walk: str) -> None:
    plan = _plan(walk, "box")
    com, ref = plan.com_trajectory, plan.reference
    j = np.arange(len(ref.durations) - 1)
    left = com.evaluate_local(j, ref.durations[j])
    right = com.evaluate_local(j + 1, np.zeros(len(j)))
    np.testing.assert_allclose(left[0], right[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(left[1], right[1], rtol=0, atol=1e-9)
    np.testing.assert_allclose(left[2], right[2], rtol=0, atol=1e-7)  # the ZMP is continuous too


def test_paper_form_matches_the_stable_basis() -> None:
    plan = _plan("turning")
    com, ref = plan.com_trajectory, plan.reference
    seg = np.repeat(np.arange(len(ref.durations)), 5)
    tau = np.tile(np.linspace(0, 1, 5), len(ref.durations)) * ref.durations[seg]
    from wbc.gait.zmp_reference import polyval

    w = com.omega
    paper = (
        com.V[seg] * np.cosh(w * tau)[:, None]
        + com.W[seg] * np.sinh(w * tau)[:, None]
        + polyval(com.A[seg], tau)
    )  # eq. 18 with m_o = 0
    np.testing.assert_allclose(paper, com.evaluate_local(seg, tau)[0], atol=1e-9)


def _finite_difference_lipm(plan, dt: float = 1e-3) -> tuple[np.ndarray, np.ndarray]:  # type: ignore[no-untyped-def]
    """Independent LIPM solution: x'' = w^2 (x - p) by central differences, same end positions."""
    t = np.linspace(0.0, plan.duration, round(plan.duration / dt) + 1)
    h = t[1] - t[0]
    w2 = GRAVITY / plan.height
    p = plan.reference.evaluate(t)
    n = len(t) - 2
    ab = np.zeros((3, n))
    ab[0, 1:], ab[1, :], ab[2, :-1] = 1.0, -2.0 - w2 * h * h, 1.0
    x0, x1 = plan.com_trajectory.evaluate([0.0, plan.duration])[0]
    rhs = -w2 * h * h * p[1:-1]
    rhs[0] -= x0
    rhs[-1] -= x1
    inner = solve_banded((1, 1), ab, rhs)
    return t, np.vstack([x0, inner, x1])


@pytest.mark.parametrize("walk", ["forward", "turning"])
def test_zero_object_mass_is_the_plain_lipm(walk: str) -> None:
    plan = _plan(walk, "none")
    t, x_fd = _finite_difference_lipm(plan)
    x = plan.com_trajectory.evaluate(t)[0]
    np.testing.assert_allclose(x, x_fd, atol=2e-6)
    samples = plan.at(t)
    np.testing.assert_allclose(samples.com[:, :2], x, atol=1e-15)  # eq. 18 with m_o = 0
    # Kajita's preview control on the same footsteps lands within a few mm.
    preview = GaitPlanner(MASS, HEIGHT, generator="preview").plan(plan.reference.plan, [0, 0])
    np.testing.assert_allclose(preview.at(t).com[:, :2], x, atol=3e-3)


@pytest.mark.parametrize("walk", ["forward", "lateral"])
def test_robot_plus_object_zmp_equals_the_reference(walk: str) -> None:
    """Eq. 6/8 on the sampled robot CoM and object (straight walks: the object translates)."""
    plan = _plan(walk, "box")
    s = plan.sample(0.01)
    obj = OBJECTS["box"]
    zmp = np.array(
        [
            zmp_from_object_dynamics(
                MASS, s.com[k], s.com_acc[k], obj.mass, s.object_com[k], s.com_acc[k]
            )
            for k in range(0, len(s.t), 7)
        ]
    )
    np.testing.assert_allclose(zmp, s.zmp_ref[::7], atol=1e-9)
    # Planning as if the hands were empty would put the real ZMP centimetres off.
    naive = GaitPlanner(MASS, HEIGHT).plan(plan.reference.plan, s.com[0])
    n = naive.at(s.t)
    off = [
        zmp_from_object_dynamics(
            MASS, n.com[k], n.com_acc[k], obj.mass, n.com[k] + obj.offset, n.com_acc[k]
        )
        for k in range(0, len(s.t), 7)
    ]
    assert np.max(np.abs(np.array(off)[:, 0] - n.zmp_ref[::7, 0])) > 0.02


def test_turning_with_object_uses_the_rotating_offset() -> None:
    """Turning swings the object around the robot CoM: eq. 6/8 then differs from eq. 16 by
    the two-mass height term ``-sum_i m_i (z_i - z~)(x_i'' - x~'') / (sum_i m_i g)``, no more."""
    plan = _plan("turning", "box", GaitTiming(transfer="smooth"))  # finite differences: C2
    dt = 1e-3
    s = plan.sample(dt)
    acc_o = np.gradient(np.gradient(s.object_com, dt, axis=0), dt, axis=0)
    acc_g = np.gradient(np.gradient(s.com, dt, axis=0), dt, axis=0)
    np.testing.assert_allclose(acc_g[5:-5, :2], s.com_acc[5:-5, :2], atol=2e-3)
    k = np.arange(5, len(s.t) - 5, 11)
    zmp = np.array(
        [
            zmp_from_object_dynamics(MASS, s.com[i], s.com_acc[i], 12.0, s.object_com[i], acc_o[i])
            for i in k
        ]
    )
    z_aug = s.com_augmented[k, 2:3]
    acc_aug = (MASS * s.com_acc[k] + 12.0 * acc_o[k]) / (MASS + 12.0)
    height_term = -(
        MASS * (s.com[k, 2:3] - z_aug) * (s.com_acc[k] - acc_aug)
        + 12.0 * (s.object_com[k, 2:3] - z_aug) * (acc_o[k] - acc_aug)
    ) / ((MASS + 12.0) * GRAVITY)
    assert np.abs(height_term).max() > 1e-3  # the effect is real (mm)
    np.testing.assert_allclose(zmp[:, :2], s.zmp_ref[k, :2] + height_term[:, :2], atol=5e-5)


def test_carried_object_from_world() -> None:
    obj = CarriedObject.from_world(5.0, [1.0, 2.35, 1.1], [1.0, 2.0, 0.9], torso_yaw=np.pi / 2)
    np.testing.assert_allclose(obj.offset, [0.35, 0.0, 0.2], atol=1e-12)


def test_end_conditions_and_rest() -> None:
    plan = _plan("forward", "box")
    pos, vel, _ = plan.com_trajectory.evaluate([0.0, plan.duration])
    aug0 = np.zeros(2) + 12.0 / 102.0 * np.array([0.35, 0.02])
    np.testing.assert_allclose(pos[0], aug0, atol=1e-12)
    np.testing.assert_allclose(pos[1], plan.reference.evaluate([plan.duration])[0], atol=1e-12)
    assert np.all(
        np.abs(vel) < 2e-3
    )  # 1.5 s holds make the two-point BVP start and end nearly at rest


def test_banded_solution_matches_a_dense_solve() -> None:
    ref = build_zmp_reference(plan_footsteps(5, 0.2), GaitTiming())
    com = solve_analytic_com(ref, [0.01, -0.02], [0.9, 0.0], height=0.8)
    # Re-impose every condition densely in the paper's V, W form.
    w, T, A, V, W = com.omega, ref.durations, com.A, com.V, com.W
    from wbc.gait.zmp_reference import polyval

    end = V * np.cosh(w * T)[:, None] + W * np.sinh(w * T)[:, None] + polyval(A, T)
    end_v = w * (V * np.sinh(w * T)[:, None] + W * np.cosh(w * T)[:, None]) + polyval(A, T, 1)
    np.testing.assert_allclose(V[0] + A[0, 0], [0.01, -0.02], atol=1e-12)
    np.testing.assert_allclose(end[-1], [0.9, 0.0], atol=1e-12)
    np.testing.assert_allclose(end[:-1], V[1:] + A[1:, 0], atol=1e-10)
    np.testing.assert_allclose(end_v[:-1], w * W[1:] + A[1:, 1], atol=1e-10)
