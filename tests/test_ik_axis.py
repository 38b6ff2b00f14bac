"""The axis_align task: Jacobian against finite differences, YAML loading, convergence."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from wbc.errors import ConfigError
from wbc.ik import Configuration, Stack, TaskPrioritySolver, load_stack
from wbc.ik.constraints import Contact
from wbc.ik.naming import resolve_frame
from wbc.ik.tasks import AxisAlignTask, DampingTask
from wbc.robot import Robot, load_robot

ROBOTS = ("talos", "g1")


@cache
def robot(name: str) -> Robot:
    return load_robot(name)


def random_q(r: Robot, rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(scale=0.3, size=r.model.nv)
    q = pin.integrate(r.model, r.q_nominal, v)
    q[7:] = np.clip(q[7:], r.model.lowerPositionLimit[7:], r.model.upperPositionLimit[7:])
    return q


def finite_difference(
    r: Robot, q: np.ndarray, task: AxisAlignTask, eps: float = 1e-6
) -> np.ndarray:
    cfg = Configuration(r, q)
    cols = []
    for i in range(r.model.nv):
        dv = np.zeros(r.model.nv)
        dv[i] = eps
        cfg.update(pin.integrate(r.model, q, dv))
        plus = task.compute_error(cfg).copy()
        cfg.update(pin.integrate(r.model, q, -dv))
        cols.append((plus - task.compute_error(cfg)) / (2 * eps))
    return np.array(cols).T


@pytest.mark.parametrize("robot_name", ROBOTS)
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_axis_align_jacobian_matches_finite_differences(robot_name: str, seed: int) -> None:
    r = robot(robot_name)
    rng = np.random.default_rng(seed)
    _, fid = resolve_frame(r, "left_hand")
    task = AxisAlignTask("palm", frame_id=fid, axis=rng.normal(size=3), target=rng.normal(size=3))
    q = random_q(r, rng)
    cfg = Configuration(r, q)
    e, J = task.compute_error_and_jacobian(cfg)
    assert J.shape == (3, r.model.nv)
    np.testing.assert_allclose(J, finite_difference(r, q, task), atol=2e-6, rtol=1e-5)
    # rotating about the axis itself does not change the error: a_world^T J = 0
    a_world = e + task.target
    assert np.linalg.norm(a_world @ J) < 1e-9
    assert np.linalg.matrix_rank(J, tol=1e-8) == 2


def test_axis_and_target_are_normalised_and_checked() -> None:
    task = AxisAlignTask("palm", frame_id=0, axis=[2.0, 0.0, 0.0], target=[0.0, 0.0, -5.0])
    np.testing.assert_allclose(task.axis, [1.0, 0.0, 0.0])
    np.testing.assert_allclose(task.target, [0.0, 0.0, -1.0])
    with pytest.raises(ValueError, match="non-zero"):
        task.target = [0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match="shape"):
        task.axis = [1.0, 0.0]


def test_axis_align_from_yaml(tmp_path: Path) -> None:

    r = robot("talos")
    path = tmp_path / "axis.yaml"
    path.write_text(
        "constraints:\n"
        "  - {name: contact, type: contact, frames: [left_sole, right_sole]}\n"
        "levels:\n"
        "  - - {name: palm, type: axis_align, frame: left_hand, axis: [1, 0, 0],"
        " target: [0, 1, 0]}\n"
    )
    stack = load_stack(path, r)
    task = stack.task("palm")
    assert isinstance(task, AxisAlignTask)
    np.testing.assert_allclose(task.target, [0.0, 1.0, 0.0])
    path.write_text(
        "levels:\n  - - {name: palm, type: axis_align, frame: left_hand, axis: [0, 0, 0]}\n"
    )
    with pytest.raises(ConfigError, match="axis"):
        load_stack(path, r)


@pytest.mark.parametrize("robot_name", ROBOTS)
def test_axis_align_converges_with_feet_fixed(robot_name: str) -> None:
    """A palm normal turned by ~40 deg is aligned in a few dozen ticks; the soles stay."""
    r = robot(robot_name)
    soles = [(s, resolve_frame(r, s)[1]) for s in ("left_sole", "right_sole")]
    _, fid = resolve_frame(r, "right_hand")
    cfg = Configuration(r)
    a0 = cfg.T_world_frame(fid).rotation[:, 0]
    target = pin.exp3(np.array([0.0, 0.0, 0.7])) @ a0
    task = AxisAlignTask("palm", frame_id=fid, axis=[1.0, 0.0, 0.0], target=target, gain=0.5)
    stack = Stack(
        [[task], [DampingTask("damping", nv=r.model.nv, weight=1e-6)]],
        [Contact("contact", soles, gain=1.0)],
    )
    solver = TaskPrioritySolver(r, stack)
    q = r.q_nominal.copy()
    for _ in range(40):
        q = solver.step(q, 0.01)
    cfg.update(q)
    assert np.linalg.norm(task.compute_error(cfg)) < 1e-3
    start = Configuration(r)
    for _, sole in soles:
        moved = cfg.T_world_frame(sole).translation - start.T_world_frame(sole).translation
        assert np.linalg.norm(moved) < 1e-6
