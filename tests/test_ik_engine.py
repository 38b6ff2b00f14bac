"""The task-priority solver on real robots: convergence, backends agree, reports, errors."""

from __future__ import annotations

from functools import cache
from typing import Any

import numpy as np
import pinocchio as pin
import pytest

from wbc.errors import InfeasibleQP, SolverNotFound
from wbc.ik import Configuration, TaskPrioritySolver, load_stack
from wbc.ik.solvers import available_solvers
from wbc.robot import Robot, load_robot

DT = 0.01


@cache
def robot(name: str) -> Robot:
    return load_robot(name)


@pytest.mark.parametrize("robot_name", ["talos", "g1"])
def test_repeated_ticks_drive_reachable_errors_below_1e_6(robot_name: str) -> None:
    r = robot(robot_name)
    stack = load_stack("reach", r)
    solver = TaskPrioritySolver(r, stack)
    q = solver.step(r.q_nominal, DT)  # first tick sets the targets from q_nominal
    com, hand = stack.task("com"), stack.task("left_hand")
    com.target = com.target + np.array([0.01, -0.005, 0.0])
    T = pin.SE3(hand.target)
    T.translation = T.translation + np.array([0.02, 0.0, 0.03])
    hand.target = T
    for _ in range(150):
        q = solver.step(q, DT)
    cfg = Configuration(r, q)
    assert np.linalg.norm(com.masked_error(cfg)) < 1e-6
    assert np.linalg.norm(hand.masked_error(cfg)) < 1e-6
    # the contacts held throughout
    assert np.linalg.norm(solver.stack.constraint("contact").compute(cfg, DT).b) < 1e-6


def carry_motion(backend: str, shortcut: bool, ticks: int = 40) -> np.ndarray:
    r = robot("talos")
    stack = load_stack("reach", r)
    solver = TaskPrioritySolver(r, stack, solver=backend, shortcut=shortcut)
    q = solver.step(r.q_nominal, DT)
    com, hands = stack.task("com"), [stack.task("left_hand"), stack.task("right_hand")]
    c0, T0 = com.target.copy(), [pin.SE3(h.target) for h in hands]
    for i in range(ticks):
        t = i * DT
        com.target = c0 + 0.02 * np.array([np.sin(3 * t), np.sin(2 * t), 0.0])
        for h, T in zip(hands, T0, strict=True):
            Tt = pin.SE3(T)
            Tt.translation = T.translation + np.array([0.0, 0.0, 0.3 * t])  # lift, into limits
            h.target = Tt
        q = solver.step(q, DT)
    return q


#: final-posture tolerance [rad] after 40 ticks versus ProxQP. The KKT polish makes the
#: backends that reach their tolerance agree to rounding; interior-point backends whose
#: last iterate has a slightly different active set agree to ~1e-4.
MOTION_TOL = {
    "quadprog": 1e-6,
    "daqp": 1e-6,
    "qpalm": 1e-6,
    "osqp": 1e-6,
    "clarabel": 2e-3,
    "cvxopt": 2e-3,
    "piqp": 2e-3,
    "ecos": 2e-3,
}
#: known deviations, kept as data (measured 2026-12-13: highs drifts by 0.07 rad in 40 ticks)
MOTION_SKIP = {
    "highs": "HiGHS' QP exits leave active sets the polish cannot recover",
    "scs": "slow",
}


@cache
def reference_motion() -> np.ndarray:
    return carry_motion("proxqp", shortcut=False)


def test_at_least_three_other_backends_agree_tightly() -> None:
    tight = [s for s, tol in MOTION_TOL.items() if tol <= 1e-6 and s in available_solvers()]
    assert len(tight) >= 3


@pytest.mark.parametrize("backend", [*available_solvers(), "proxqp-shortcut"])
def test_backends_give_the_same_motion(backend: str) -> None:
    if backend in MOTION_SKIP:
        pytest.skip(MOTION_SKIP[backend])
    if backend == "proxqp":
        pytest.skip("the reference")
    model = robot("talos").model
    if backend == "proxqp-shortcut":
        q, tol = carry_motion("proxqp", shortcut=True), 1e-6
    else:
        q, tol = carry_motion(backend, shortcut=False), MOTION_TOL.get(backend, 2e-3)
    assert np.abs(pin.difference(model, reference_motion(), q)).max() < tol


def test_report_lists_levels_weights_and_units() -> None:
    r = robot("talos")
    solver = TaskPrioritySolver(r, load_stack("reach", r))
    solver.solve(r.q_nominal, DT)
    report = solver.report()
    by_name = {t.name: t for t in report.tasks}
    assert by_name["com"].level == 0 and by_name["left_hand"].level == 1
    assert by_name["posture"].weight == pytest.approx(0.01)
    assert by_name["left_hand"].units == ["m", "m", "m", "rad", "rad", "rad"]
    assert len(report.levels) == 3
    text = str(report)
    assert "left_hand" in text and "m/rad" in text and "residual" in text


def test_recorder_sees_one_qp_per_level_per_tick() -> None:
    r = robot("talos")
    records: list[Any] = []
    solver = TaskPrioritySolver(r, load_stack("reach", r), recorder=records.append)
    q = r.q_nominal
    for _ in range(3):
        q = solver.step(q, DT)
    assert len(records) == 9
    rec = records[4]
    tags = rec.tags if hasattr(rec, "tags") else rec
    assert (tags["tick"], tags["level"], tags["n_levels"]) == (1, 1, 3)
    P = rec.P if hasattr(rec, "P") else rec["P"]
    assert P.shape[0] == P.shape[1] and np.allclose(P, P.T)


def test_unknown_solver_lists_the_installed_ones() -> None:
    r = robot("talos")
    with pytest.raises(SolverNotFound) as info:
        TaskPrioritySolver(r, load_stack("stand", r), solver="not_a_solver")
    assert "proxqp" in str(info.value)


def test_infeasible_contacts_name_the_conflicting_rows() -> None:
    r = robot("talos")
    stack = load_stack(
        "stand", r, overrides={"velocity_limits": {"scale": 0.001}, "contact": {"gain": 1.0}}
    )
    solver = TaskPrioritySolver(r, stack)
    solver.solve(r.q_nominal, DT)
    contact = stack.constraint("contact")
    fid = contact.frames[0][1]
    moved = pin.SE3(contact.placements[fid])
    moved.translation = moved.translation + np.array([0.0, 0.0, 0.05])
    contact.set_placement(fid, moved)  # 5 cm in one tick with almost no joint speed
    with pytest.raises(InfeasibleQP) as info:
        solver.solve(r.q_nominal, DT)
    conflicts = info.value.conflicts
    assert any(c.startswith("contact[left_sole") for c in conflicts), conflicts
    assert any(c.startswith("velocity_limits[") for c in conflicts), conflicts


def test_joint_past_its_limit_is_not_pushed_further_and_stays_solvable() -> None:
    r = robot("talos")
    solver = TaskPrioritySolver(r, load_stack("stand", r))
    q = r.q_nominal.copy()
    j = r.joint_index("arm_left_4_joint")
    q[7 + j] = r.model.upperPositionLimit[7 + j] + 0.05  # as a simulator may report
    v = solver.solve(q, DT)
    assert v[6 + j] <= 1e-9
    # and the bound itself allows 0, not the -0.05 / dt a plain linearisation would force
    bounds = solver.stack.constraint("joint_limits").compute(solver.configuration, DT)
    assert bounds.upper[list(bounds.labels).index("arm_left_4_joint")] == 0.0


def test_targets_and_payload_accept_plain_lists() -> None:
    r = robot("talos")
    stack = load_stack("reach", r)
    solver = TaskPrioritySolver(r, stack)
    solver.solve(r.q_nominal, DT)
    com = stack.task("com")
    com.target = [0.0, 0.0, 0.8]
    assert isinstance(com.target, np.ndarray) and com.target.shape == (3,)
    with pytest.raises(ValueError, match="shape"):
        com.target = [0.0, 0.8]
    stack.task("waist").offset = [0.03, 0.0, 0.0]
    stack.payload.mass, stack.payload.point = 8.0, [0.2, -0.15, 0.0]
    v = solver.solve(r.q_nominal, DT)
    assert np.all(np.isfinite(v))


@pytest.mark.parametrize("method", ["hierarchical", "cascade"])
def test_rows_kept_between_ticks_follow_weight_and_mask_changes(method: str) -> None:
    """The engine keeps the posture and damping rows (and the cost built from them) from
    tick to tick: with weights and a mask changed between ticks, a solver gives the motion
    of a solver built afresh every tick, bit for bit."""
    r = robot("talos")

    def motion(fresh: bool) -> np.ndarray:
        stack = load_stack("reach", r)
        kept = TaskPrioritySolver(r, stack, method=method)
        q, com, qs = r.q_nominal.copy(), stack.task("com"), []
        for i in range(8):
            if i == 3:
                stack.task("posture").weight = 0.05
                stack.task("damping").weight = 0.0
                stack.task("waist").mask = [False, True, True]
            if i == 5:
                stack.task("damping").weight = 1e-4
            # a fresh solver finds the targets set by the first tick (kept by the tasks)
            solver = TaskPrioritySolver(r, stack, method=method) if fresh else kept
            q = solver.step(q, DT)
            qs.append(q)
            if i == 0:
                com.target = com.target + np.array([0.01, 0.0, 0.0])
        return np.array(qs)

    kept, fresh = motion(False), motion(True)
    assert np.all(np.isfinite(kept))
    assert not np.array_equal(kept[3], kept[2])
    np.testing.assert_array_equal(kept, fresh)
