"""ZMP models (eqs. 5-10) against independent Newton-Euler computations."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.models import (
    GRAVITY,
    ModelError,
    ShapeError,
    cop_from_foot_wrenches,
    zmp_from_hand_wrenches,
    zmp_from_object_dynamics,
    zmp_shift_from_hand_load,
    zmp_with_hand_load,
)

G = np.array([0.0, 0.0, -GRAVITY])


def _zero_moment_point(force: np.ndarray, torque_origin: np.ndarray, z: float) -> np.ndarray:
    """Point (x, y, z) about which the horizontal moment of a wrench vanishes, by a linear solve."""

    # moment about p = tau_O - p x F is affine in (x, y): sample it and solve.
    def horizontal(p: np.ndarray) -> np.ndarray:
        return (torque_origin - np.cross(p, force))[:2]

    base = horizontal(np.array([0.0, 0.0, z]))
    jac = np.stack(
        [horizontal(np.array([1.0, 0.0, z])) - base, horizontal(np.array([0.0, 1.0, z])) - base],
        axis=1,
    )
    xy = np.linalg.solve(jac, -base)
    return np.array([xy[0], xy[1], z])


def _random_bodies(rng: np.random.Generator, n: int = 7) -> dict[str, np.ndarray]:
    """Random rigid bodies: masses, CoMs, CoM accelerations, and d/dt of their spin momenta."""
    masses = rng.uniform(1.0, 10.0, n)
    coms = rng.uniform([-0.2, -0.2, 0.1], [0.2, 0.2, 1.5], (n, 3))
    accs = rng.normal(0.0, 1.0, (n, 3))
    spin_rates = []
    for _ in range(n):
        a = rng.normal(size=(3, 3))
        inertia = a @ a.T * 0.05 + np.eye(3) * 0.01
        omega, alpha = rng.normal(size=3), rng.normal(size=3)
        spin_rates.append(inertia @ alpha + np.cross(omega, inertia @ omega))
    return {"m": masses, "c": coms, "a": accs, "spin": np.array(spin_rates)}


def _totals(b: dict[str, np.ndarray]) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    mass = float(b["m"].sum())
    com = b["m"] @ b["c"] / mass
    acc = b["m"] @ b["a"] / mass
    dL = (np.cross(b["c"] - com, b["m"][:, None] * b["a"]) + b["spin"]).sum(axis=0)
    return mass, com, acc, dL


@pytest.mark.parametrize("seed", range(6))
@pytest.mark.parametrize("n_hands", [1, 2, 3])
def test_hand_wrench_zmp_matches_newton_euler(seed: int, n_hands: int) -> None:
    rng = np.random.default_rng(seed)
    bodies = _random_bodies(rng)
    mass, com, acc, dL = _totals(bodies)
    p_H = rng.uniform([0.2, -0.3, 0.6], [0.5, 0.3, 1.2], (n_hands, 3))
    f_H = rng.normal([0, 0, -40], 10.0, (n_hands, 3))
    tau_H = rng.normal(0.0, 3.0, (n_hands, 3))
    z0 = rng.uniform(-0.05, 0.05)
    # Newton-Euler over the bodies: what the ground must supply.
    force = (bodies["m"][:, None] * (bodies["a"] - G)).sum(axis=0) - f_H.sum(axis=0)
    torque = (np.cross(bodies["c"], bodies["m"][:, None] * (bodies["a"] - G)) + bodies["spin"]).sum(
        axis=0
    ) - (np.cross(p_H, f_H) + tau_H).sum(axis=0)
    expected = _zero_moment_point(force, torque, z0)
    got = zmp_from_hand_wrenches(mass, com, acc, p_H, f_H, tau_H, dL, z_ground=z0)
    np.testing.assert_allclose(got, expected, atol=1e-10)
    # The same ground wrench split over two ankle sensors gives the same CoP.
    p_F = rng.uniform([-0.1, -0.2, 0.05], [0.1, 0.2, 0.12], (2, 3))
    share = rng.uniform(0.2, 0.8)
    f_F = np.stack([share * force, (1 - share) * force])
    tau_O = np.stack([share * torque, (1 - share) * torque])
    tau_F = tau_O - np.cross(p_F, f_F)  # moments about each sensor point
    np.testing.assert_allclose(cop_from_foot_wrenches(p_F, f_F, tau_F, z0), expected, atol=1e-10)


def test_foot_masses_below_the_ankle_sensors() -> None:
    """Sensors above heavy feet read the ground wrench minus the feet's weight; it is added back."""
    rng = np.random.default_rng(7)
    force = np.array([3.0, -2.0, 800.0])
    zmp_true = np.array([0.03, -0.02, 0.0])
    torque = np.cross(zmp_true, force) + np.array([0.0, 0.0, 1.5])  # ground wrench about O
    p_F = np.array([[0.0, 0.1, 0.1], [0.05, -0.1, 0.1]])
    c_F = p_F + rng.normal(0, 0.02, (2, 3))
    m_F = np.array([1.4, 1.4])
    shares = np.array([0.4, 0.6])
    f_S = shares[:, None] * force + m_F[:, None] * G  # what the sensors transmit
    n_S = shares[:, None] * torque + np.cross(c_F, m_F[:, None] * G)
    tau_S = n_S - np.cross(p_F, f_S)
    got = cop_from_foot_wrenches(p_F, f_S, tau_S, foot_masses=m_F, foot_coms=c_F)
    np.testing.assert_allclose(got, zmp_true, atol=1e-12)
    massless = cop_from_foot_wrenches(p_F, f_S, tau_S)
    assert np.linalg.norm(massless - zmp_true) > 1e-4


def test_hand_torques_matter() -> None:
    """The printed eq. 5 drops the hand torques; they shift the ZMP by tau_y / (M g - sum f_z)."""
    args = (60.0, [0.0, 0.0, 0.9], [0.0, 0.0, 0.0], [[0.4, 0.0, 1.0]], [[0.0, 0.0, -50.0]])
    without = zmp_from_hand_wrenches(*args)
    with_tau = zmp_from_hand_wrenches(*args, tau_hands=[[1.0, 2.0, 0.0]])
    den = 60.0 * GRAVITY + 50.0
    np.testing.assert_allclose(with_tau - without, [2.0 / den, -1.0 / den, 0.0], atol=1e-12)


@pytest.mark.parametrize("seed", range(4))
def test_object_dynamics_zmp_equals_hand_wrench_zmp(seed: int) -> None:
    """Eqs. 6/8 equal eqs. 5/7 when the hand wrench is the object's inertial + gravity wrench."""
    rng = np.random.default_rng(100 + seed)
    mass, com, acc, dL = _totals(_random_bodies(rng))
    m_o = rng.uniform(1.0, 15.0)
    p_o = rng.uniform([0.3, -0.1, 0.8], [0.5, 0.1, 1.1])
    a_o, dL_o = rng.normal(size=3), rng.normal(size=3)
    f_on_robot = -m_o * (a_o - G)  # the object pushes the robot with minus its net force
    tau_on_robot = -dL_o
    z0 = 0.01
    from_hands = zmp_from_hand_wrenches(mass, com, acc, [p_o], [f_on_robot], [tau_on_robot], dL, z0)
    from_object = zmp_from_object_dynamics(mass, com, acc, m_o, p_o, a_o, dL, dL_o, z0)
    np.testing.assert_allclose(from_object, from_hands, atol=1e-10)


@pytest.mark.parametrize("seed", range(3))
def test_zmp_matches_pinocchio_rnea(seed: int) -> None:
    """Sample humanoid with wrist wrenches: eq. 5/7 vs the free-flyer wrench of pinocchio's RNEA."""
    model = pin.buildSampleModelHumanoid()
    data = model.createData()
    rng = np.random.default_rng(seed)
    pin.seed(seed)
    q = pin.randomConfiguration(model, -np.ones(model.nq), np.ones(model.nq))
    q[:3] = [0.0, 0.0, 1.0]
    q[3:7] = pin.Quaternion(pin.rpy.rpyToMatrix(*rng.normal(0, 0.1, 3))).coeffs()
    v, a = rng.normal(0, 0.5, model.nv), rng.normal(0, 0.5, model.nv)
    wrists = [model.getJointId("larm_wrist2_joint"), model.getJointId("rarm_wrist2_joint")]
    pin.forwardKinematics(model, data, q, v, a)
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    p_H, f_H, tau_H = [], [], []
    for j in wrists:
        placement = data.oMi[j]
        p = placement.translation + placement.rotation @ np.array([0.0, 0.0, -0.1])
        f, tau = rng.normal([0, 0, -30], 5, 3), rng.normal(0, 2, 3)
        r = p - placement.translation
        fext[j] = pin.Force(placement.rotation.T @ f, placement.rotation.T @ (tau + np.cross(r, f)))
        p_H.append(p), f_H.append(f), tau_H.append(tau)
    tau_ff = pin.rnea(model, data, q, v, a, fext)[:6]  # base wrench, base frame
    base = data.oMi[1]
    force = base.rotation @ tau_ff[:3]
    torque = base.rotation @ tau_ff[3:] + np.cross(base.translation, force)
    expected = _zero_moment_point(force, torque, 0.0)
    mass = sum(inertia.mass for inertia in model.inertias)
    pin.centerOfMass(model, data, q, v, a)
    dh = pin.computeCentroidalMomentumTimeVariation(model, data, q, v, a)
    got = zmp_from_hand_wrenches(mass, data.com[0], data.acom[0], p_H, f_H, tau_H, dh.angular)
    np.testing.assert_allclose(got, expected, atol=1e-9)


@pytest.mark.parametrize("seed", range(4))
def test_load_shift_eqs_9_10(seed: int) -> None:
    rng = np.random.default_rng(200 + seed)
    mass, com, acc, dL = _totals(_random_bodies(rng))
    p_H = rng.uniform([0.2, -0.3, 0.6], [0.5, 0.3, 1.2], (2, 3))
    f_H, tau_H = rng.normal([0, 0, -40], 10.0, (2, 3)), rng.normal(0, 2.0, (2, 3))
    free = zmp_from_hand_wrenches(mass, com, acc, p_H, np.zeros((2, 3)), dL=dL, z_ground=0.02)
    loaded = zmp_from_hand_wrenches(mass, com, acc, p_H, f_H, tau_H, dL, z_ground=0.02)
    solved = zmp_with_hand_load(free, mass, p_H, f_H, tau_H, acc[2])
    np.testing.assert_allclose(solved, loaded, atol=1e-10)
    shift = zmp_shift_from_hand_load(loaded, mass, p_H, f_H, tau_H, acc[2])
    np.testing.assert_allclose(shift[:2], (loaded - free)[:2], atol=1e-10)


def test_carrying_in_front_shifts_zmp_forward() -> None:
    static = (58.0, [0.0, 0.0, 0.8], np.zeros(3), [[0.35, 0.2, 0.9], [0.35, -0.2, 0.9]])
    loaded = zmp_from_hand_wrenches(*static, f_hands=[[0, 0, -8.5 * GRAVITY / 2]] * 2)
    assert loaded[0] > 0.04
    pushed = zmp_from_hand_wrenches(*static, f_hands=[[-20.0, 0, 0]] * 2)  # pushing a wall
    assert pushed[0] < -0.01


def test_errors() -> None:
    with pytest.raises(ShapeError, match=r"\(2, 3\)"):
        zmp_from_hand_wrenches(60.0, [0, 0, 1], [0, 0, 0], [[0, 0, 1]] * 2, [[0, 0, 1]])
    with pytest.raises(ModelError):
        zmp_from_hand_wrenches(60.0, [0, 0, 1], [0, 0, -GRAVITY], [[0, 0, 1]], [[0, 0, 0]])
    with pytest.raises(ModelError, match="no ground contact"):
        cop_from_foot_wrenches([[0, 0, 0.1]], [[0, 0, 0.1]], [[0, 0, 0]])
