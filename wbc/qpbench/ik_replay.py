"""Test sets of the controller's own QPs: kinematic replays of the ``wbc.ik`` stacks.

Until ``wbc run SCENARIO --record-qp`` records full simulated runs, these sets
take the QPs straight from :class:`wbc.ik.TaskPrioritySolver`: the ``stand``,
``squat`` and ``reach`` stacks of ``tasks/`` on Talos and G1, integrated
kinematically (no MuJoCo) from a seeded perturbation of the nominal posture,
while scripted targets ramp (CoM shift, CoM lowered by 8 cm, box lifted by
10 cm). The recorder hook of the cascade hands over each level's QP, tagged with
the level and, in ``meta["method"]``, whether the controller's exact
least-squares/active-set shortcut solved it (``ls``) or it went to the QP
backend (``qp``). The cascade works in the null space of the higher levels, so
these QPs are small (n = 5-26) with 60-70 inequality rows and no equality.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from wbc.qpbench.problem import QPRecord
from wbc.robot import Robot, load_robot

STACKS = ("stand", "squat", "reach")
DT = 0.01  # [s]
RAMP_TICKS = 20  # ticks over which the scripted targets reach their offsets
#: offsets of the scripted targets [m], reached after RAMP_TICKS
COM_OFFSET = {"stand": np.array([0.02, 0.01, 0.0]), "squat": np.array([0.0, 0.0, -0.08])}
HAND_OFFSET = np.array([0.05, 0.0, 0.10])


def replay_stack(robot: Robot, stack_name: str, seed: int = 0, n_ticks: int = 30) -> list[QPRecord]:
    """The QPs of ``n_ticks`` ticks of one stack on one robot (every level the cascade poses)."""
    from wbc.ik import TaskPrioritySolver, load_stack  # the controller, imported when used

    stack = load_stack(stack_name, robot)
    records: list[QPRecord] = []
    solver = TaskPrioritySolver(robot, stack, recorder=records.append)
    solver.cascade.tags.update(scenario="ik_replay", phase=stack_name)
    rng = np.random.default_rng(seed)
    model = robot.model
    q = robot.q_nominal.copy()
    q[7:] = np.clip(
        q[7:] + rng.normal(0.0, 0.02, model.nv - 6),
        model.lowerPositionLimit[7:],
        model.upperPositionLimit[7:],
    )
    com_start: np.ndarray | None = None
    hand_start: dict[str, pin.SE3] = {}
    for tick in range(n_ticks):
        if tick > 0:  # targets are set from the state at the first tick, then ramp
            ramp = min(1.0, tick / RAMP_TICKS)
            if stack_name in COM_OFFSET:
                com: Any = stack.task("com")
                if com_start is None:
                    com_start = np.array(com.target)
                com.target = com_start + ramp * COM_OFFSET[stack_name]
            if stack_name == "reach":
                for hand in ("left_hand", "right_hand"):
                    task: Any = stack.task(hand)
                    T0 = hand_start.setdefault(hand, pin.SE3(task.target))
                    task.target = pin.SE3(T0.rotation, T0.translation + ramp * HAND_OFFSET)
        q = solver.step(q, DT)
    for rec in records:
        rec.meta["seed"] = seed
    return [_dense(rec) for rec in records]


def _dense(rec: QPRecord | dict) -> QPRecord:
    """Records arrive as QPRecord (or as dicts if qpbench were absent when wbc.ik loaded)."""
    return rec if isinstance(rec, QPRecord) else QPRecord(**rec)


def replay_builtin(robot_name: str, seed: int = 0, n_ticks: int = 30) -> list[QPRecord]:
    """All QPs of the ``ik_<robot>`` test set: every stack of :data:`STACKS`."""
    robot = load_robot(robot_name)
    return [rec for name in STACKS for rec in replay_stack(robot, name, seed, n_ticks)]
