"""Every task's Jacobian matches central finite differences of its error (both robots)."""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np
import pinocchio as pin
import pytest

from wbc.ik import Configuration, Payload, Task
from wbc.ik.constraints import Contact, SupportPolygon
from wbc.ik.naming import resolve_frame
from wbc.ik.tasks import (
    CoMTask,
    DampingTask,
    OrientationTask,
    PoseTask,
    PositionTask,
    PostureTask,
    RelativePoseTask,
    WaistTask,
)
from wbc.robot import Robot, load_robot

ROBOTS = ("talos", "g1")


@cache
def robot(name: str) -> Robot:
    return load_robot(name)


def random_q(r: Robot, rng: np.random.Generator) -> np.ndarray:
    v = np.zeros(r.model.nv)
    v[:6] = rng.normal(scale=0.2, size=6)
    v[6:] = rng.normal(scale=0.3, size=r.model.nv - 6)
    q = pin.integrate(r.model, r.q_nominal, v)
    q[7:] = np.clip(q[7:], r.model.lowerPositionLimit[7:], r.model.upperPositionLimit[7:])
    return q


def random_se3(rng: np.random.Generator) -> pin.SE3:
    return pin.SE3(pin.exp3(rng.normal(scale=0.8, size=3)), rng.normal(scale=0.5, size=3))


def make_tasks(r: Robot, rng: np.random.Generator) -> list[Task]:
    fid = {
        role: resolve_frame(r, role)[1] for role in ("left_hand", "right_hand", "torso", "pelvis")
    }
    payload = Payload(mass=12.0, point=rng.normal(scale=0.1, size=3), frame_id=fid["left_hand"])
    world_payload = Payload(mass=7.0, point=np.array([0.4, 0.0, 1.0]))
    n = len(r.joint_names)
    return [
        CoMTask("com", target=rng.normal(size=3)),
        CoMTask("com_aug", target=rng.normal(size=3), payload=payload, augmented=True),
        CoMTask("com_aug_world", target=np.zeros(3), payload=world_payload, augmented=True),
        PoseTask("pose", frame_id=fid["left_hand"], target=random_se3(rng)),
        PositionTask("position", frame_id=fid["right_hand"], target=rng.normal(size=3)),
        OrientationTask("orientation", frame_id=fid["torso"], target=pin.exp3(rng.normal(size=3))),
        RelativePoseTask(
            "relative",
            frame_a_id=fid["left_hand"],
            frame_b_id=fid["right_hand"],
            target=random_se3(rng),
        ),
        WaistTask("waist", frame_id=fid["pelvis"], target=rng.normal(size=3), offset=[0.05, 0, 0]),
        PostureTask(
            "posture",
            joints=list(range(n)),
            joint_names=r.joint_names,
            nv=r.model.nv,
            target=rng.normal(size=n),
        ),
    ]


def finite_difference(
    r: Robot, q: np.ndarray, f: Callable[[Configuration], np.ndarray], eps: float = 1e-6
) -> np.ndarray:
    cfg = Configuration(r, q)
    cols = []
    for i in range(r.model.nv):
        dv = np.zeros(r.model.nv)
        dv[i] = eps
        cfg.update(pin.integrate(r.model, q, dv))
        plus = f(cfg).copy()
        cfg.update(pin.integrate(r.model, q, -dv))
        minus = f(cfg).copy()
        cols.append((plus - minus) / (2 * eps))
    return np.array(cols).T


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize("seed", [0, 1])
def test_task_jacobians_match_finite_differences(robot_name: str, seed: int) -> None:
    r = robot(robot_name)
    rng = np.random.default_rng(seed)
    q = random_q(r, rng)
    cfg = Configuration(r, q)
    for task in make_tasks(r, rng):
        J = task.compute_jacobian(cfg)
        J_fd = finite_difference(r, q, task.compute_error)
        assert J.shape == (task.dim, r.model.nv), task.name
        np.testing.assert_allclose(J, J_fd, atol=2e-6, rtol=1e-5, err_msg=task.name)


def test_damping_rows_are_scaled_identity() -> None:
    r = robot("talos")
    task = DampingTask("damping", nv=r.model.nv, weight=4.0)
    rows = task.compute_qp_objective(Configuration(r), 0.01)
    np.testing.assert_array_equal(rows.A, 2.0 * np.eye(r.model.nv))
    np.testing.assert_array_equal(rows.b, np.zeros(r.model.nv))


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_contact_and_support_polygon_rows_match_finite_differences(robot_name: str) -> None:
    r = robot(robot_name)
    rng = np.random.default_rng(3)
    q = random_q(r, rng)
    frames = [(role, resolve_frame(r, role)[1]) for role in ("left_sole", "right_sole")]
    contact = Contact("contact", frames, gain=1.0)
    contact.initialize(Configuration(r, random_q(r, rng)))  # reference away from q
    dt = 1.0
    # with gain 1 and dt 1, b = -e: the rows are the error's Jacobian
    J = contact.compute(Configuration(r, q), dt).A
    J_fd = finite_difference(r, q, lambda c: -contact.compute(c, dt).b)
    np.testing.assert_allclose(J, J_fd, atol=2e-6, rtol=1e-5)
    # support polygon: G = dt n^T J_xy, and h = gain (d - margin - n^T c) moves by -G/dt
    payload = Payload(mass=5.0, point=np.array([0.1, 0.0, 0.0]), frame_id=frames[0][1])
    sp = SupportPolygon(
        "sp",
        [f for _, f in frames],
        np.zeros((1, 3)),
        payload=payload,
        augmented=True,
        gain=1.0,
        recovery=1e9,  # no clipping: h stays linear in the CoM
    )
    cfg = Configuration(r, q)
    rows = sp.compute(cfg, dt)
    # hold the polygon (feet) fixed: perturb only joints of the upper body
    upper = [
        6 + i
        for i, n in enumerate(r.joint_names)
        if not any(k in n for k in ("leg", "hip", "knee", "ankle"))
    ]
    H_fd = finite_difference(r, q, lambda c: sp.compute(c, dt).h)
    np.testing.assert_allclose(-rows.G[:, upper], H_fd[:, upper], atol=2e-6, rtol=1e-5)


@pytest.mark.parametrize("masked", [False, True], ids=["all rows", "masked"])
def test_rows_written_in_place_equal_the_objective(masked: bool) -> None:
    """``write_qp_objective`` (the engine's path) gives ``compute_qp_objective``'s rows."""
    r = robot("g1")
    rng = np.random.default_rng(11)
    cfg = Configuration(r, random_q(r, rng))
    for task in [*make_tasks(r, rng), DampingTask("damping", nv=r.model.nv)]:
        task.weight, task.gain = 2.5, 0.7
        if masked:
            mask = rng.uniform(size=task.dim) < 0.6
            mask[0] = True
            task.mask = mask
        rows = task.compute_qp_objective(cfg, 0.01)
        A = np.full((task.n_rows + 2, r.model.nv), np.nan)
        b = np.full(task.n_rows + 2, np.nan)
        task.write_qp_objective(cfg, 0.01, A[1:-1], b[1:-1])
        np.testing.assert_allclose(A[1:-1], rows.A, rtol=1e-14, atol=1e-15, err_msg=task.name)
        np.testing.assert_allclose(b[1:-1], rows.b, rtol=1e-14, atol=1e-15, err_msg=task.name)
        assert np.isnan(A[[0, -1]]).all() and np.isnan(b[[0, -1]]).all(), task.name
