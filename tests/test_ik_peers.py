"""The placo and pink engines solve the same stacks and follow the same targets."""

from __future__ import annotations

import logging
from functools import cache

import numpy as np
import pinocchio as pin
import pytest

from wbc.ik import Configuration, TaskPrioritySolver, load_stack
from wbc.ik.pink_engine import PinkEngine
from wbc.ik.placo_engine import PlacoEngine
from wbc.robot import Robot, load_robot

DT = 0.01


@cache
def robot(name: str) -> Robot:
    return load_robot(name)


@pytest.mark.parametrize("robot_name", ["talos", "g1"])
@pytest.mark.parametrize("engine_cls", [PlacoEngine, PinkEngine], ids=["placo", "pink"])
def test_peer_engine_tracks_the_stack_targets(robot_name: str, engine_cls: type) -> None:
    logging.getLogger().setLevel(logging.ERROR)  # pink warns on every limit touch
    r = robot(robot_name)
    stack = load_stack("reach", r)
    TaskPrioritySolver(r, stack).solve(r.q_nominal, DT)  # sets the targets
    com, hand = stack.task("com"), stack.task("left_hand")
    com.target = com.target + np.array([0.01, 0.005, 0.0])
    T = pin.SE3(hand.target)
    T.translation = T.translation + np.array([0.0, 0.0, 0.02])
    hand.target = T
    engine = engine_cls(r, stack)
    q = r.q_nominal.copy()
    cfg = Configuration(r, q)
    e0 = np.linalg.norm(com.masked_error(cfg)), np.linalg.norm(hand.masked_error(cfg)[:3])
    for _ in range(60):
        q = pin.integrate(r.model, q, engine.solve(q, DT) * DT)
    cfg = Configuration(r, q)
    e1 = np.linalg.norm(com.masked_error(cfg)), np.linalg.norm(hand.masked_error(cfg)[:3])
    assert e1[0] < 0.2 * e0[0] and e1[1] < 0.2 * e0[1], (e0, e1)
    # the feet stayed where they were (contacts are hard in placo, constraints in pink)
    contact = stack.constraint("contact")
    for _, fid in contact.frames:
        drift = contact.placements[fid].translation - cfg.T_world_frame(fid).translation
        assert np.linalg.norm(drift) < 1e-3
