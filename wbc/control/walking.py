"""A straight-line walking pattern for the carry controller: footsteps, ZMP, CoM, swing feet.

The CoM follows Kajita's preview control of the cart-table (LIPM) on a
piecewise-linear ZMP reference (constant over each single support, moving
linearly across each double support). The height used is that of the
*augmented* CoM (robot + held object, paper eq. 16), so the plan is made for
the whole system; the robot CoM is recovered from it by eq. 18 in the
controller. The swing foot rises on a sine bump and advances on a smooth step.

This is the controller's own small generator; :mod:`wbc.gait` holds the
paper's analytic generator.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from wbc.models._common import GRAVITY as G


@dataclass
class WalkPlan:
    """A walking pattern sampled at ``dt``.

    Attributes:
        dt: sample period [s].
        com: CoM (of the planned system) in x, y [m], shape (N, 2).
        zmp: ZMP reference [m], shape (N, 2).
        feet: sole positions by side [m], shape (N, 3) each.
        support: per sample ``"double"``, ``"left"`` or ``"right"`` (the stance foot).
        footsteps: landing positions in order [m], shape (k, 3), with their sides.
    """

    dt: float
    com: np.ndarray
    zmp: np.ndarray
    feet: dict[str, np.ndarray]
    support: list[str]
    footsteps: list[tuple[str, np.ndarray]]

    @property
    def duration(self) -> float:
        return len(self.com) * self.dt


def _smooth(a: np.ndarray) -> np.ndarray:
    a = np.clip(a, 0.0, 1.0)
    return a * a * a * (10 - 15 * a + 6 * a * a)


def preview_gains(dt: float, height: float, horizon: int, q_e: float = 1.0, r: float = 1e-6):
    """Kajita preview-control gains (integral form) of the cart-table model.

    Returns ``(A, B, C, Ki, Kx, Gd)``: state matrices and gains, ``Gd`` shape (horizon,).
    """
    A = np.array([[1, dt, dt * dt / 2], [0, 1, dt], [0, 0, 1]])
    B = np.array([[dt**3 / 6], [dt * dt / 2], [dt]])
    C = np.array([[1, 0, -height / G]])
    A1 = np.block([[np.eye(1), C @ A], [np.zeros((3, 1)), A]])
    B1 = np.vstack([C @ B, B])
    Q = np.zeros((4, 4))
    Q[0, 0] = q_e
    P = scipy.linalg.solve_discrete_are(A1, B1, Q, np.array([[r]]))
    S = 1.0 / (r + (B1.T @ P @ B1).item())
    K = S * (B1.T @ P @ A1)
    Ki, Kx = K[0, 0], K[0, 1:]
    Ac = A1 - B1 @ K
    X = -Ac.T @ P @ np.array([[1.0], [0.0], [0.0], [0.0]])
    Gd = np.zeros(horizon)
    Gd[0] = -Ki
    for i in range(1, horizon):
        Gd[i] = (S * (B1.T @ X)).item()
        X = Ac.T @ X
    return A, B, C, Ki, Kx, Gd


def plan_walk(
    start_feet: dict[str, np.ndarray],
    com_start: np.ndarray,
    height: float,
    steps: int,
    step_length: float,
    step_duration: float,
    double_support_ratio: float,
    step_height: float,
    dt: float,
    first: str | None = None,
    lateral: float = 0.0,
    zmp_inset: float = 0.0,
    zmp_setback: float = 0.0,
    swing_end: float = 1.0,
    step_width: float | None = None,
) -> WalkPlan:
    """Plan ``steps`` steps ahead (x) and sideways (y), the last one bringing the feet together.

    Args:
        start_feet: sole positions at the start [m], shape (3,) by side.
        com_start: CoM x, y at the start [m], shape (2,).
        height: CoM height above the ground [m] (of the augmented CoM).
        steps: number of steps (>= 1); the last step closes the feet side by side.
        step_length: forward distance of each full step [m] (from one foot to the other).
        step_duration: single + double support of one step [s].
        double_support_ratio: fraction of ``step_duration`` in double support.
        step_height: swing apex [m].
        dt: sample period [s].
        first: the side that swings first; None: the right foot, or for a sideways walk the
            foot on the side it goes to (the other way the feet would cross).
        zmp_inset: the single-support ZMP this far inside the stance sole [m], towards the
            other foot (the measured ZMP overshoots the reference outwards at each step).
        zmp_setback: the single-support ZMP this far behind the stance ankle [m] (-x; the
            measured ZMP runs onto the toes in single support).
        lateral: sideways displacement of each swing foot [m] (+y: to the left); the feet keep
            their lateral distance, so the body moves ``lateral`` every two steps.
        swing_end: fraction (0, 1] of single support by which the swing foot has landed; it
            stays on the ground for the rest of the single support.
        step_width: lateral distance of the landings [m] (None: the start feet's); the first
            step puts the swing foot half of it from the start feet's midpoint.
    """
    feet = {s: np.array(p, dtype=float) for s, p in start_feet.items()}
    t_ds = step_duration * double_support_ratio
    t_ss = step_duration - t_ds
    n_ds, n_ss = max(1, round(t_ds / dt)), max(1, round(t_ss / dt))
    zmp: list[np.ndarray] = []
    traj = {s: [] for s in feet}  # type: dict[str, list[np.ndarray]]
    support: list[str] = []
    footsteps: list[tuple[str, np.ndarray]] = []

    def hold(n: int, a: np.ndarray, b: np.ndarray, kind: str) -> None:
        for i in range(n):
            w = (i + 1) / n
            zmp.append((1 - w) * a + w * b)
            for s in feet:
                traj[s].append(feet[s].copy())
            support.append(kind)

    centre = 0.5 * (feet["left"][:2] + feet["right"][:2])
    hold(round(0.6 / dt), np.asarray(com_start[:2], float), centre, "double")
    if first is None:
        first = "left" if lateral > 0.0 else "right"
    width = float(feet["left"][1] - feet["right"][1])  # [m] kept between the soles
    mid_y = 0.5 * float(feet["left"][1] + feet["right"][1])
    if step_width is not None:
        width = float(step_width)
    inset = float(zmp_inset)
    swing = first
    for k in range(steps):
        stance = "left" if swing == "right" else "right"
        last = k == steps - 1
        target = feet[swing].copy()
        advance = 0.0 if last else (step_length / 2 if k == 0 else step_length)
        target[0] = feet[stance][0] + advance
        target[1] = feet[stance][1] + (width if swing == "left" else -width)
        if k == 0 and step_width is not None:  # symmetric about the start midpoint
            target[1] = mid_y + (0.5 * width if swing == "left" else -0.5 * width)
        leading = lateral != 0.0 and (swing == "left") == (lateral > 0.0)
        if leading and not last:  # the leading foot opens the stance, the other closes it
            target[1] += lateral
        p_stance = feet[stance][:2] + np.array(
            [-float(zmp_setback), inset if stance == "right" else -inset]
        )
        hold(n_ds, zmp[-1], p_stance, "double")
        start = feet[swing].copy()
        n_swing = max(1, round(swing_end * n_ss))
        for i in range(n_ss):
            u = min((i + 1) / n_swing, 1.0)
            a = _smooth(np.array(u)).item()
            p = start + a * (target - start)
            p[2] = start[2] + step_height * np.sin(np.pi * u)
            zmp.append(p_stance.copy())
            traj[stance].append(feet[stance].copy())
            traj[swing].append(p)
            support.append(stance)
        feet[swing] = target
        footsteps.append((swing, target.copy()))
        swing = stance
    centre = 0.5 * (feet["left"][:2] + feet["right"][:2])
    hold(n_ds, zmp[-1], centre, "double")
    hold(round(1.0 / dt), centre, centre, "double")

    zref = np.array(zmp)
    horizon = round(1.6 / dt)
    A, B, C, Ki, Kx, Gd = preview_gains(dt, height, horizon)
    padded = np.vstack([zref, np.repeat(zref[-1:], horizon + 1, axis=0)])
    com = np.zeros_like(zref)
    for axis in range(2):
        x = np.array([com_start[axis], 0.0, 0.0])
        err = 0.0
        for i in range(len(zref)):
            com[i, axis] = x[0]
            err += (C @ x).item() - zref[i, axis]
            u = -Ki * err - Kx @ x - Gd @ padded[i + 1 : i + 1 + horizon, axis]
            x = A @ x + B[:, 0] * u
    return WalkPlan(
        dt=dt,
        com=com,
        zmp=zref,
        feet={s: np.array(v) for s, v in traj.items()},
        support=support,
        footsteps=footsteps,
    )
