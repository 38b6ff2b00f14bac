"""Built-in test sets: whole-body IK QP cascades posed directly on the Talos and G1 models.

Needs nothing but Pinocchio and the robot files. For each phase (``stand``,
``squat``, ``reach``, ``carry``) and each seeded sequence, a random posture near
the nominal one is driven for a few ticks by a three-level lexicographic cascade;
each level is one recorded QP:

* level 0: CoM tracking, subject to both sole contacts (equalities), the CoM in
  the support polygon (inequalities), joint position and speed limits (box);
  in ``carry`` the hands also keep their relative pose (they hold a box);
* level 1: hand (``carry``: box) pose tracking, subject to level 0's
  constraints and level 0's optimum ``J_com dq = J_com dq*_0`` as equality;
* level 2: posture regularisation, subject to level 1's constraints and its
  optimum as equality.

Each level's optimum is computed with a reference solver to pose the next one,
and the warm start ``x0`` of a QP is the previous tick's solution at that level
(zeros at the first tick). Problems are reproducible for a given seed and
versions of Pinocchio and the reference solver.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin
import qpsolvers

from wbc.qpbench.problem import QPRecord
from wbc.qpbench.wbik import (
    Kinematics,
    contact_rows,
    least_squares_cost,
    pose_rows,
    support_polygon,
    support_polygon_rows,
    velocity_box,
)
from wbc.robot import Robot, load_robot

PHASES = ("stand", "squat", "reach", "carry")
GENERATOR_VERSION = 1
DT = 0.01  # [s] control tick
DAMPING = 1e-6  # Levenberg-Marquardt damping of the tracking levels (keeps P definite)
POSTURE_GAIN = 0.2
# Task steps per tick [m]: 0.3 m/s for the CoM, 0.5 m/s for the hands at DT (brisk, not ballistic).
MAX_COM_STEP = 0.003
MAX_HAND_STEP = 0.005  # fraction of the posture error corrected per tick
# Exact (active-set) first: a level's optimum must satisfy the box and inequalities to round-off,
# or the next level, which keeps that optimum as an equality, is infeasible by a hair.
REFERENCE_SOLVERS = ("daqp", "piqp", "clarabel")
_LEG_WORDS = ("leg", "hip", "knee", "ankle")


@dataclass
class Targets:
    """What one sequence tracks (world frame)."""

    com: np.ndarray  # [m], shape (3,)
    left_hand: pin.SE3
    right_hand: pin.SE3


def _reference_solve(
    rec: QPRecord, solvers: tuple[str, ...] = REFERENCE_SOLVERS
) -> tuple[np.ndarray | None, str]:
    """A level's optimum (clipped to the box) and the solver that found it ("failed": none)."""
    for solver in solvers:
        if solver not in qpsolvers.available_solvers:
            continue
        options: dict[str, Any] = {}
        if solver == "piqp":
            options = {"eps_abs": 1e-10, "eps_rel": 0.0}
        try:
            sol = qpsolvers.solve_problem(rec.to_problem(), solver, **options)
        except Exception:  # a reference backend failing is not fatal: try the next one
            continue
        if sol.found and sol.x is not None and np.all(np.isfinite(sol.x)):
            x = np.asarray(sol.x)
            if rec.lb is not None and rec.ub is not None:
                x = np.clip(x, rec.lb, rec.ub)
            return x, solver
    return None, "failed"


def _random_posture(robot: Robot, rng: np.random.Generator, scale: float) -> np.ndarray:
    model = robot.model
    q = robot.q_nominal.copy()
    q[7:] += rng.normal(0.0, scale, model.nv - 6)
    q[7:] = np.clip(q[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
    return q


def _targets(robot: Robot, phase: str, kin: Kinematics, rng: np.random.Generator) -> Targets:
    lh, rh = robot.frame("left_hand"), robot.frame("right_hand")
    T_lh, T_rh = kin.T_world_frame(lh), kin.T_world_frame(rh)
    center = support_polygon(kin).mean(axis=0)
    height = kin.com[2]
    com = np.array([center[0], center[1], height])
    com[:2] += rng.uniform(-0.015, 0.015, 2)
    shift = np.zeros(3)
    if phase == "stand":
        shift = rng.uniform(-0.03, 0.03, 3)
    elif phase == "squat":
        com[2] -= rng.uniform(0.08, 0.15) * height
        shift = np.array([0.0, 0.0, com[2] - height])
    elif phase == "reach":
        # Hand poses of a random arm/torso posture: reachable by construction.
        q_reach = kin.q.copy()
        moving = [i for i, n in enumerate(robot.joint_names) if not any(w in n for w in _LEG_WORDS)]
        q_reach[[7 + i for i in moving]] += rng.uniform(-0.4, 0.4, len(moving))
        model = robot.model
        q_reach[7:] = np.clip(
            q_reach[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:]
        )
        reach = Kinematics.at(robot, q_reach)
        return Targets(com, reach.T_world_frame(lh), reach.T_world_frame(rh))
    elif phase == "carry":
        com[0] -= 0.03  # lean back against the load in front (Harada et al. 2005)
        shift = np.array([rng.uniform(0.0, 0.05), 0.0, rng.uniform(0.05, 0.12)])
    return Targets(
        com,
        pin.SE3(T_lh.rotation, T_lh.translation + shift),
        pin.SE3(T_rh.rotation, T_rh.translation + shift),
    )


def _stack(*blocks: tuple[np.ndarray, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """Row blocks ``(J, e)`` stacked into one ``(A, b)``."""
    return np.vstack([J for J, _ in blocks]), np.concatenate([e for _, e in blocks])


def _tick_levels(
    robot: Robot, phase: str, kin: Kinematics, targets: Targets
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, str]]:
    """Per level: the cost (P, q) and the task rows (J, e) whose optimum binds the next level."""
    nv = robot.model.nv
    com_J, com_e = kin.J_com, np.clip(0.5 * (targets.com - kin.com), -MAX_COM_STEP, MAX_COM_STEP)
    P0, q0 = least_squares_cost(com_J, com_e, np.ones(3), DAMPING)
    lh, rh = robot.frame("left_hand"), robot.frame("right_hand")
    J_l, e_l = pose_rows(kin, lh, targets.left_hand, 0.5, MAX_HAND_STEP)
    J_r, e_r = pose_rows(kin, rh, targets.right_hand, 0.5, MAX_HAND_STEP)
    if phase == "carry":  # track the box: the mean of both hands
        J_h, e_h = 0.5 * (J_l + J_r), 0.5 * (e_l + e_r)
        w_h = np.array([1.0] * 3 + [0.1] * 3)
    else:
        J_h, e_h = np.vstack([J_l, J_r]), np.concatenate([e_l, e_r])
        w_h = np.array(([1.0] * 3 + [0.1] * 3) * 2)
    P1, q1 = least_squares_cost(J_h, e_h, w_h, DAMPING)
    q_err = pin.difference(robot.model, kin.q, robot.q_nominal)
    w_post = np.concatenate([np.full(6, 1e-3), np.ones(nv - 6)])
    P2, q2 = least_squares_cost(np.eye(nv), POSTURE_GAIN * q_err, w_post, 0.0)
    return [
        (P0, q0, com_J, com_e, "com"),
        (P1, q1, J_h, e_h, "hands"),
        (P2, q2, np.eye(nv), q_err, "posture"),
    ]


def generate_sequence(
    robot: Robot,
    phase: str,
    seed: int,
    n_ticks: int = 8,
    scenario: str = "builtin",
    reference: tuple[str, ...] = REFERENCE_SOLVERS,
) -> Iterator[QPRecord]:
    """The QPs of ``n_ticks`` ticks of one seeded sequence, three levels per tick.

    ``reference``: solvers tried in turn for each level's optimum (it shapes the lower levels).
    """
    if phase not in PHASES:
        raise ValueError(f"unknown phase '{phase}', expected one of {', '.join(PHASES)}")
    rng = np.random.default_rng(seed)
    q = _random_posture(robot, rng, 0.03)
    kin = Kinematics.at(robot, q)
    feet = {r: kin.T_world_frame(robot.frame(r)) for r in ("left_sole", "right_sole")}
    targets = _targets(robot, phase, kin, rng)
    lh, rh = robot.frame("left_hand"), robot.frame("right_hand")
    T_rel = kin.T_world_frame(lh).actInv(kin.T_world_frame(rh))
    previous: list[np.ndarray] = [np.zeros(robot.model.nv)] * 3
    for tick in range(n_ticks):
        A, b = _stack(*(contact_rows(kin, robot.frame(r), T) for r, T in feet.items()))
        if phase == "carry":  # the hands hold a rigid box: keep their relative pose
            J_rel = kin.jacobian(rh, pin.LOCAL) - kin.T_world_frame(lh).actInv(
                kin.T_world_frame(rh)
            ).inverse().toActionMatrix() @ kin.jacobian(lh, pin.LOCAL)
            e_rel = pin.log6(
                kin.T_world_frame(lh).actInv(kin.T_world_frame(rh)).actInv(T_rel)
            ).vector
            A, b = np.vstack([A, J_rel]), np.concatenate([b, e_rel])
        G, h = support_polygon_rows(kin)
        lb, ub = velocity_box(robot, kin.q, DT)
        solutions = []
        for level, (P, c, J, _, task) in enumerate(_tick_levels(robot, phase, kin, targets)):
            rec = QPRecord(
                P=P,
                q=c,
                G=G,
                h=h,
                A=A,
                b=b,
                lb=lb,
                ub=ub,
                x0=previous[level],
                robot=robot.name,
                scenario=scenario,
                phase=phase,
                tick=tick,
                level=level,
                n_levels=3,
                meta={"seed": seed, "task": task, "generator_version": GENERATOR_VERSION},
            )
            x, used = _reference_solve(rec, reference)
            rec.meta["reference"] = used
            yield rec
            if x is None:
                return  # the cascade broke down here (all reference solvers failed): end it
            solutions.append(x)
            # The optimum of this level becomes an equality of the next one.
            A, b = np.vstack([A, J]), np.concatenate([b, J @ x])
        previous = solutions
        q_next = pin.integrate(robot.model, kin.q, solutions[-1])
        model = robot.model
        q_next[7:] = np.clip(q_next[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
        kin = Kinematics.at(robot, q_next)


def generate_builtin(
    robot_name: str,
    seed: int = 0,
    n_sequences: int = 2,
    n_ticks: int = 8,
    phases: tuple[str, ...] = PHASES,
    reference: tuple[str, ...] = REFERENCE_SOLVERS,
) -> list[QPRecord]:
    """All QPs of the built-in test set of one robot (``"talos"`` or ``"g1"``)."""
    robot = load_robot(robot_name)
    records: list[QPRecord] = []
    for p, phase in enumerate(phases):
        for s in range(n_sequences):
            seq_seed = seed * 1000 + 10 * p + s
            records.extend(generate_sequence(robot, phase, seq_seed, n_ticks, reference=reference))
    return records
