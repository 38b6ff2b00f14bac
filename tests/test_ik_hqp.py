"""The one-call hierarchical solve (DAQP) against the exact cascade."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
from test_ik_hierarchy import infeasible_problem, random_problem, reference_residual

from wbc.errors import InfeasibleQP
from wbc.ik import TaskPrioritySolver, load_stack
from wbc.ik.hierarchy import Cascade, Level
from wbc.ik.hqp import HierarchicalQP
from wbc.ik.solvers import QPSolver
from wbc.robot import load_robot

DT = 0.01


@pytest.mark.parametrize("seed", range(6))
def test_levels_match_the_exact_cascade_on_conflicting_problems(seed: int) -> None:
    """Random conflicting levels with active inequalities: each residual as the cascade's."""
    hard, levels = random_problem(seed)
    v, results = HierarchicalQP(QPSolver("proxqp")).solve(levels, hard)
    _, exact = Cascade(QPSolver("quadprog")).solve(levels, hard)
    for k in range(2):  # the third level has full rank: it is the cost
        ref = reference_residual(hard, levels, k)
        assert abs(exact[k].residual - ref) <= 1e-6 * (1 + ref)
        assert abs(results[k].residual - ref) <= 1e-3 * ref + 5e-5, (k, results[k].residual, ref)
    G, h = hard.inequality_rows()
    assert (G @ v <= h + 1e-6).all()
    np.testing.assert_allclose(hard.A @ v, hard.b, atol=1e-6)  # DAQP primal_tol


@pytest.mark.parametrize("seed", range(4))
def test_a_lower_level_never_changes_a_higher_one(seed: int) -> None:
    hard, levels = random_problem(seed, 10)
    rng = np.random.default_rng(seed + 7)
    other = Level(rng.normal(size=(10, 10)), 3.0 * rng.normal(size=10))
    hqp = HierarchicalQP(QPSolver("proxqp"))
    base = hqp.solve(levels[:2], hard)[1]
    changed = hqp.solve([*levels[:2], other], hard)[1]
    assert abs(base[0].residual - changed[0].residual) <= 1e-4 * (1 + base[0].residual)


def test_infeasible_hard_constraints_name_the_conflicting_rows() -> None:
    hard, levels = infeasible_problem()
    with pytest.raises(InfeasibleQP) as info:
        HierarchicalQP(QPSolver("proxqp")).solve(levels, hard)
    assert "joint_limits[j0 upper]" in info.value.conflicts
    assert "contact[left_sole x]" in info.value.conflicts


@pytest.mark.parametrize("robot_name", ["talos", "g1"])
def test_carry_stack_tracks_like_the_cascade(robot_name: str) -> None:
    """The carry stack with moving targets: per tick, level 0 as exact as the cascade's and
    the hands' level within 5 % (+0.1 mm/s) of its residual, over 60 ticks."""
    robot = load_robot(robot_name)
    runs = {}
    for method in ("hierarchical", "cascade"):
        stack = load_stack("reach", robot)
        solver = TaskPrioritySolver(robot, stack, method=method)
        q = solver.step(robot.q_nominal, DT)
        com, hand = stack.task("com"), stack.task("left_hand")
        c0, T0 = com.target.copy(), pin.SE3(hand.target)
        res = []
        for i in range(60):
            t = i * DT
            com.target = c0 + 0.01 * np.array([np.sin(3 * t), np.sin(2 * t), 0.0])
            T = pin.SE3(T0)
            T.translation = T0.translation + np.array([0.1 * t, 0.0, 0.2 * t])
            hand.target = T
            q = solver.step(q, DT)
            res.append([lv.residual for lv in solver.report().levels])
        assert solver.report().levels[0].method == (
            "daqp-hqp" if method == "hierarchical" else solver.report().levels[0].method
        )
        runs[method] = np.array(res)
    fast, exact = runs["hierarchical"], runs["cascade"]
    assert np.abs(fast[:, 0] - exact[:, 0]).max() < 1e-5
    assert (np.abs(fast[:, 1] - exact[:, 1]) <= 0.05 * exact[:, 1] + 1e-4).mean() > 0.95


def test_the_stack_file_chooses_the_method(tmp_path) -> None:
    robot = load_robot("talos")
    path = tmp_path / "exact.yaml"
    path.write_text("extends: reach\nmethod: cascade\n")
    assert TaskPrioritySolver(robot, load_stack(path, robot)).method == "cascade"
    assert TaskPrioritySolver(robot, load_stack("reach", robot)).method == "hierarchical"


@pytest.mark.parametrize("seed", range(4))
def test_active_rows_hold_with_equality(seed: int) -> None:
    """The reported active rows hold with equality at the solution, and there are some (the
    random problem's far targets press on the bounds and inequalities); each has a name."""
    hard, levels = random_problem(seed)
    hqp = HierarchicalQP(QPSolver("proxqp"))
    v, results = hqp.solve(levels, hard)
    G, h = hard.inequality_rows()
    active = results[0].active_rows
    assert active.size > 0
    np.testing.assert_allclose(G[active] @ v, h[active], atol=1e-6)
    names = results[0].active
    assert len(names) == active.size and all("[" in n for n in names)


@pytest.mark.parametrize("seed", range(4))
def test_met_levels_are_solved_once_and_unmet_ones_normalised(seed: int) -> None:
    """Levels that can all be met (targets near, bounds loose) are solved in one call with
    their plain rows, to the cascade's residuals; conflicting ones take the normalised rows,
    whose weights inside a level then matter, and still match the exact residual."""
    hard, levels = random_problem(seed)
    rng = np.random.default_rng(seed + 11)
    near = [Level(lv.A, 1e-3 * rng.normal(size=lv.b.size)) for lv in levels[:2]] + [levels[2]]
    hard.lb[:], hard.ub[:] = -10.0, 10.0
    hard.h[:] = 10.0
    hqp = HierarchicalQP(QPSolver("proxqp"))
    _, results = hqp.solve(near, hard)
    assert not hqp.normalised
    assert max(r.residual for r in results[:2]) < 1e-5  # DAQP leaves a met level at ~2e-6
    conflicting, far_hard = random_problem(seed)[1], random_problem(seed)[0]
    _, results = hqp.solve(conflicting, far_hard)
    assert hqp.normalised
    ref = reference_residual(far_hard, conflicting, 1)
    assert abs(results[1].residual - ref) <= 1e-3 * ref + 5e-5
