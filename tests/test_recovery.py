"""Runtime failure handling: QP failure policy (relax, hold, give up) and fall detection."""

from __future__ import annotations

import math

import numpy as np
import pytest

from wbc.errors import InfeasibleQP, QPError, SimulationError
from wbc.faults import FallDetector, FallDetectorConfig, QPFailureConfig, QPFailurePolicy
from wbc.faults.fall import tilt_deg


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


def _q(height: float, roll: float = 0.0) -> np.ndarray:
    quat_xyzw = [math.sin(roll / 2), 0.0, 0.0, math.cos(roll / 2)]
    return np.r_[0.0, 0.0, height, quat_xyzw, np.zeros(4)]


@pytest.mark.parametrize("roll_deg", [0.0, 30.0, 60.0, 90.0, 180.0])
def test_tilt_of_a_rolled_pelvis(roll_deg: float) -> None:
    assert tilt_deg(_q(1.0, math.radians(roll_deg))[3:7]) == pytest.approx(roll_deg, abs=1e-6)


def test_fall_detected_with_time_and_phase() -> None:
    detector = FallDetector(FallDetectorConfig(min_height_ratio=0.5, max_tilt_deg=45.0))
    assert detector.update(_q(1.0), 0.0, "stand") is None
    assert detector.update(_q(0.7), 1.0, "squat") is None  # a squat is not a fall
    assert detector.update(_q(0.9, math.radians(30)), 2.0, "walk") is None
    event = detector.update(_q(0.9, math.radians(50)), 2.5, "walk")
    assert event is not None and (event.time, event.phase) == (2.5, "walk")
    assert "tilt" in event.reason
    # The first fall stays the reported one.
    assert detector.update(_q(0.1), 3.0, "place") is event
    assert event.as_dict()["phase"] == "walk"


def test_fall_by_height_and_by_non_finite_pose() -> None:
    low = FallDetector(initial_height=1.0)
    assert low.update(_q(0.4), 4.0, "lift") is not None and "height" in low.event.reason  # type: ignore[union-attr]
    nan = FallDetector(initial_height=1.0)
    assert nan.update(_q(float("nan")), 0.5, "lift") is not None
