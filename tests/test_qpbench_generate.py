"""Built-in whole-body IK test sets: structure of the cascade, feasibility, reproducibility."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import qpsolvers

from wbc.qpbench.generate import PHASES, generate_sequence
from wbc.qpbench.residuals import primal_residual
from wbc.qpbench.wbik import Kinematics, _convex_hull, support_polygon, support_polygon_rows
from wbc.robot import load_robot

ROBOTS = ["talos", "g1"]


@pytest.fixture(scope="module", params=ROBOTS)
def robot(request: pytest.FixtureRequest):  # type: ignore[no-untyped-def]
    return load_robot(request.param)


@pytest.mark.parametrize("phase", PHASES)
def test_cascade_structure_and_feasibility(robot, phase: str) -> None:  # type: ignore[no-untyped-def]
    records = list(generate_sequence(robot, phase, seed=3, n_ticks=2))
    assert len(records) == 6
    nv = robot.model.nv
    n_contact = 12 + (6 if phase == "carry" else 0)
    n_hands = 6 if phase == "carry" else 12
    for rec in records:
        assert rec.n == nv and rec.robot == robot.name and rec.phase == phase
        assert rec.n_levels == 3 and rec.meta["reference"] == "daqp"
        assert np.all(rec.lb <= 0.0) and np.all(rec.ub >= 0.0)  # dq = 0 within the box
        assert np.all(rec.h >= 0.0)  # the CoM never has to jump back into the polygon
        assert np.allclose(rec.P, rec.P.T)
        np.linalg.cholesky(rec.P)  # positive definite (damped least squares)
    assert [r.n_eq for r in records[:3]] == [n_contact, n_contact + 3, n_contact + 3 + n_hands]
    # each level's optimum is feasible for the next level, which keeps it as an equality
    for upper, lower in ((records[0], records[1]), (records[1], records[2])):
        x = qpsolvers.solve_problem(upper.to_problem(), "daqp").x
        assert primal_residual(lower, np.clip(x, upper.lb, upper.ub)) < 1e-9
    # warm start: zeros at the first tick, then the previous tick's solution at the same level
    assert not np.any(records[0].x0)
    assert np.any(records[3].x0) or np.any(records[4].x0)


def test_sequences_are_reproducible(robot) -> None:  # type: ignore[no-untyped-def]
    a = list(generate_sequence(robot, "reach", seed=5, n_ticks=2))
    b = list(generate_sequence(robot, "reach", seed=5, n_ticks=2))
    c = list(generate_sequence(robot, "reach", seed=6, n_ticks=2))
    assert all(x.equals(y) for x, y in zip(a, b, strict=True))
    assert not a[0].equals(c[0])


def test_support_polygon_contains_the_soles(robot) -> None:  # type: ignore[no-untyped-def]
    kin = Kinematics.at(robot, robot.q_nominal)
    vertices = support_polygon(kin)
    G, h = support_polygon_rows(kin)
    assert 4 <= len(vertices) <= 8 and G.shape == (len(vertices), robot.model.nv)
    # the nominal CoM is inside, with margin: h > 0 on every edge
    assert np.all(h > 0.0)
    # the support-polygon rows are the CoM Jacobian seen through the edge normals: a
    # finite-difference CoM displacement matches G dq to first order
    rng = np.random.default_rng(0)
    dq = 1e-6 * rng.normal(size=robot.model.nv)
    com0 = pin.centerOfMass(robot.model, robot.model.createData(), robot.q_nominal)
    com1 = pin.centerOfMass(
        robot.model, robot.model.createData(), pin.integrate(robot.model, robot.q_nominal, dq)
    )
    normals = G @ np.linalg.pinv(kin.J_com[:2])  # recover the normals, shape (k, 2)
    assert np.allclose(normals @ (com1 - com0)[:2], G @ dq, atol=1e-11)


def test_convex_hull_of_a_square_with_inner_points() -> None:
    pts = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.2, 0.8]], dtype=float)
    hull = _convex_hull(pts)
    assert len(hull) == 4
    assert {tuple(p) for p in hull} == {(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)}
    area = 0.5 * np.sum(hull[:, 0] * np.roll(hull[:, 1], -1) - np.roll(hull[:, 0], -1) * hull[:, 1])
    assert area == pytest.approx(1.0)  # counter-clockwise: positive area
