"""The largest vertical hand load a posture can resist (eq. 11), toe and heel side.

Static model: the robot's weight acts at its CoM ``p_G``, a vertical load of
magnitude F (downward, F > 0 for a held object) at the hands' load point
``p_H`` (the load-weighted mean of the wrist points). The ZMP is then
``(M g p_G + F p_H) / (M g + F)`` (eq. 9 with static motion): as F grows it
slides from ``p_G`` towards ``p_H``. The limit is the load at which it reaches
the support polygon's edge. In one dimension with the toe at ``x_toe`` and
``l_t = x_toe - x_G`` this is eq. 11, ``F = M g l_t / (x_H - x_toe)``: the
printed ``x_H1 - x_Z`` is the hand's distance to the ZMP at the limit (the
toe), not to the unloaded ZMP (that reading underestimates the limit).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from wbc.models._common import GRAVITY, FloatArray, ModelError, ShapeError, points, vector
from wbc.models.polygon import as_polygon, ray_exit, signed_margin


def eq11_load_limit(mass: float, l_t: float, x_hand_from_toe: float, g: float = GRAVITY) -> float:
    """Eq. 11 in one dimension: ``M g l_t / (x_H - x_toe)`` [N].

    Args:
        mass: robot mass M [kg].
        l_t: distance from the unloaded ZMP (the CoM's ground projection) to the toe [m].
        x_hand_from_toe: horizontal distance from the toe to the hands, x_H - x_toe [m].
        g: gravity magnitude [m/s^2].

    Returns:
        the vertical load [N] at which the ZMP reaches the toe; inf if the hands
        are not beyond the toe.
    """
    if x_hand_from_toe <= 0.0:
        return float("inf")
    return mass * g * l_t / x_hand_from_toe


@dataclass(frozen=True)
class LoadLimit:
    """Largest hand loads for one posture and support polygon.

    Attributes:
        f_max_toe: largest downward hand load [N] before the ZMP leaves the
            polygon on the hands' side (the toe side when the hands are in front); inf if never.
        f_max_heel: largest upward hand force [N] (e.g. pushing up, or a held
            load released while the robot leans back) before the ZMP leaves on the other side.
        l_t: distance [m] from the unloaded ZMP to the edge on the hands' side.
        l_h: distance [m] from the unloaded ZMP to the edge on the other side.
        zmp_at_toe: ZMP at the toe-side limit [m], shape (2,).
        zmp_at_heel: ZMP at the heel-side limit [m], shape (2,).
    """

    f_max_toe: float
    f_max_heel: float
    l_t: float
    l_h: float
    zmp_at_toe: FloatArray
    zmp_at_heel: FloatArray


def load_limit(
    mass: float,
    com: ArrayLike,
    p_hands: ArrayLike,
    support_polygon: ArrayLike,
    load_shares: ArrayLike | None = None,
    g: float = GRAVITY,
) -> LoadLimit:
    """Largest vertical hand loads the posture resists statically (eq. 11, generalised to 2-D).

    Args:
        mass: robot mass M [kg].
        com: robot CoM [m], shape (3,); its ground projection must be inside the polygon.
        p_hands: wrist (load) points [m], shape (k, 3).
        support_polygon: support polygon vertices [m], shape (n, 2).
        load_shares: fraction of the load on each hand, shape (k,), sums to 1; equal if None.
        g: gravity magnitude [m/s^2].
    """
    p_G = vector(com, 3, "com")[:2]
    p_H = points(p_hands, "p_hands")
    shares = np.full(len(p_H), 1.0 / len(p_H)) if load_shares is None else np.asarray(load_shares)
    if shares.shape != (len(p_H),) or not np.isclose(shares.sum(), 1.0):
        raise ShapeError(f"load_shares must have shape ({len(p_H)},) and sum to 1, got {shares}")
    hand = shares @ p_H[:, :2]
    poly = as_polygon(support_polygon)
    weight = mass * g
    direction = hand - p_G
    if signed_margin(p_G, poly) < -1e-12:
        raise ModelError(f"the CoM projection {p_G} is outside the support polygon")
    # ZMP(F) = p_G + s (p_H - p_G) with s = F / (M g + F): s in [0, 1) for F >= 0.
    s_toe = ray_exit(p_G, direction, poly)
    s_heel = ray_exit(p_G, -direction, poly)  # s = -s_heel < 0 for an upward force
    dist = float(np.linalg.norm(direction))
    f_toe = float("inf") if s_toe >= 1.0 else weight * s_toe / (1.0 - s_toe)
    f_heel = weight * s_heel / (1.0 + s_heel) if np.isfinite(s_heel) else weight
    return LoadLimit(
        f_max_toe=f_toe,
        f_max_heel=f_heel,
        l_t=s_toe * dist if dist > 0 else float("inf"),
        l_h=s_heel * dist if dist > 0 else float("inf"),
        zmp_at_toe=p_G + min(s_toe, 1.0) * direction,
        zmp_at_heel=p_G - s_heel * direction if dist > 0 else p_G.copy(),
    )


@dataclass(frozen=True)
class LiftCheck:
    """Outcome of :func:`check_lift`.

    Attributes:
        ok: the expected load is below the limit divided by the safety factor.
        load: expected vertical load [N].
        limit: toe-side load limit [N].
        ratio: load / limit (>= 1 means the ZMP would leave the support polygon).
    """

    ok: bool
    load: float
    limit: float
    ratio: float


def check_lift(
    expected_mass: float,
    mass: float,
    com: ArrayLike,
    p_hands: ArrayLike,
    support_polygon: ArrayLike,
    safety_factor: float = 1.5,
    g: float = GRAVITY,
) -> LiftCheck:
    """Pre-lift check: can this posture hold an object of ``expected_mass`` [kg] uncompensated?

    Args:
        expected_mass: expected object mass [kg].
        mass: robot mass [kg].
        com: robot CoM [m], shape (3,).
        p_hands: wrist points [m], shape (k, 3).
        support_polygon: vertices [m], shape (n, 2).
        safety_factor: required ratio limit / load (>= 1).
        g: gravity magnitude [m/s^2].
    """
    limit = load_limit(mass, com, p_hands, support_polygon, g=g).f_max_toe
    load = expected_mass * g
    ratio = load / limit if np.isfinite(limit) else 0.0
    return LiftCheck(ok=ratio * safety_factor <= 1.0, load=load, limit=limit, ratio=ratio)
