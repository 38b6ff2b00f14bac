"""Runtime failure handling: the QP failure policy (relax, hold, give up)."""

from __future__ import annotations

import pytest

from wbc.errors import InfeasibleQP, QPError, SimulationError
from wbc.faults import QPFailureConfig, QPFailurePolicy


def _solver(fail_below: int, calls: list[int]):
    """A stack solve that fails until at least ``fail_below`` levels are dropped."""

    def solve(n_dropped: int) -> str:
        calls.append(n_dropped)
        if n_dropped < fail_below:
            raise InfeasibleQP("infeasible", level=3 - n_dropped, conflicts=["com_x", "zmp_row_2"])
        return f"cmd{n_dropped}"

    return solve


def test_success_needs_no_relaxation() -> None:
    policy: QPFailurePolicy[str] = QPFailurePolicy()
    calls: list[int] = []
    assert policy.solve(_solver(0, calls), t=0.0, phase="stand") == "cmd0"
    assert calls == [0] and policy.events == []


def test_relaxes_lowest_levels_and_logs_the_conflict() -> None:
    policy: QPFailurePolicy[str] = QPFailurePolicy(QPFailureConfig(max_relaxed_levels=2))
    calls: list[int] = []
    assert policy.solve(_solver(2, calls), t=1.5, phase="lift") == "cmd2"
    assert calls == [0, 1, 2]
    (event,) = policy.events
    assert (event.time, event.phase, event.level, event.resolution) == (1.5, "lift", 3, "relaxed:2")
    assert event.conflicts == ("com_x", "zmp_row_2")
    summary = policy.summary()
    assert summary["qp_failures"] == 1 and summary["qp_relaxed"] == 1
    assert summary["qp_first_failure"]["conflicts"] == ["com_x", "zmp_row_2"]  # type: ignore[index]


def test_holds_the_last_command_then_gives_up() -> None:
    policy: QPFailurePolicy[str] = QPFailurePolicy(
        QPFailureConfig(max_relaxed_levels=1, max_held_ticks=3)
    )
    assert policy.solve(_solver(0, []), t=0.0, phase="walk") == "cmd0"
    never = _solver(10, [])
    for k in range(3):
        assert policy.solve(never, t=0.01 * (k + 1), phase="walk") == "cmd0"
    assert policy.held_ticks == 3 and policy.summary()["qp_held"] == 3
    with pytest.raises(SimulationError, match="phase 'walk'"):
        policy.solve(never, t=0.04, phase="walk")
    # A success resets the count.
    policy.held_ticks = 0
    assert policy.solve(_solver(1, []), t=0.05, phase="walk") == "cmd1"
    assert policy.held_ticks == 0


def test_fails_at_once_with_nothing_to_hold() -> None:
    policy: QPFailurePolicy[str] = QPFailurePolicy()

    def broken(n_dropped: int) -> str:
        raise QPError("solver returned no solution")

    with pytest.raises(SimulationError, match="no previous command"):
        policy.solve(broken, t=0.0, phase="squat")


def test_other_errors_are_not_swallowed() -> None:
    policy: QPFailurePolicy[str] = QPFailurePolicy()

    def bug(n_dropped: int) -> str:
        raise ValueError("a bug, not a QP failure")

    with pytest.raises(ValueError):
        policy.solve(bug, t=0.0, phase="squat")


def test_without_lowest_levels_restores_the_stack() -> None:
    from types import SimpleNamespace

    from wbc.faults.recovery import without_lowest_levels

    stack = SimpleNamespace(levels=[["contacts"], ["com"], ["posture"]])
    assert without_lowest_levels(stack, 1, lambda: len(stack.levels)) == 2
    assert without_lowest_levels(stack, 5, lambda: len(stack.levels)) == 1
    with pytest.raises(QPError):
        without_lowest_levels(stack, 2, lambda: (_ for _ in ()).throw(QPError("x")))
    assert stack.levels == [["contacts"], ["com"], ["posture"]]


def test_a_real_placo_failure_is_held_and_logged() -> None:
    """Two hard joint tasks that contradict each other: placo fails, the policy holds."""
    placo = pytest.importorskip("placo")
    from wbc.faults.recovery import qp_errors_from
    from wbc.robot import load_robot

    robot = placo.RobotWrapper(str(load_robot("talos").urdf_path), placo.Flags.ignore_collisions)
    solver = placo.KinematicsSolver(robot)
    solver.mask_fbase(True)
    task = solver.add_joints_task()
    task.set_joint("leg_left_4_joint", 0.5)
    task.configure("knee", "hard", 1.0)
    policy: QPFailurePolicy[object] = QPFailurePolicy(QPFailureConfig(max_relaxed_levels=0))

    def solve(n_dropped: int) -> object:
        qp_errors_from(lambda: solver.solve(True))
        return robot.state.q.copy()

    first = policy.solve(solve, t=0.0, phase="squat")
    other = solver.add_joints_task()
    other.set_joint("leg_left_4_joint", 1.5)
    other.configure("conflict", "hard", 1.0)
    held = policy.solve(solve, t=0.005, phase="squat")
    assert held is first
    (event,) = policy.events
    assert event.resolution == "held" and event.phase == "squat" and "placo" in event.message


def test_qp_errors_from_lets_bugs_through() -> None:
    from wbc.faults.recovery import qp_errors_from

    def bug() -> None:
        raise RuntimeError("index out of range")

    with pytest.raises(RuntimeError, match="index"):
        qp_errors_from(bug)
