"""QPs recorded from the wbc.ik cascade (kinematic replay): tags, structure, solvable."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.qpbench.harness import solve_one
from wbc.qpbench.ik_replay import replay_stack
from wbc.robot import load_robot


@pytest.mark.parametrize("robot_name", ["talos", "g1"])
def test_replayed_carry_qps_are_tagged_and_solvable(robot_name: str) -> None:
    robot = load_robot(robot_name)
    records = replay_stack(robot, "reach", seed=1, n_ticks=4)
    assert records, "the recorder hook of wbc.ik handed over no QP"
    assert {r.level for r in records} <= {0, 1, 2}
    assert all(r.n_levels == 3 for r in records)
    assert {r.tick for r in records} == {0, 1, 2, 3}
    for rec in records:
        assert rec.robot == robot_name and rec.scenario == "ik_replay" and rec.phase == "reach"
        assert rec.meta["method"] in ("ls", "qp") and rec.meta["seed"] == 1
        assert rec.n_ineq > 0 and rec.n <= robot.model.nv
        assert np.allclose(rec.P, rec.P.T)
        row = solve_one("ik", "p", rec, "daqp", "high_accuracy", False)
        assert row.success, (row.status, row.message)


def test_replay_is_reproducible() -> None:
    robot = load_robot("g1")
    a = replay_stack(robot, "squat", seed=2, n_ticks=3)
    b = replay_stack(robot, "squat", seed=2, n_ticks=3)
    assert len(a) == len(b) and all(x.equals(y) for x, y in zip(a, b, strict=True))
