"""The desired ZMP distributed between the feet: each foot's desired CoP and force share.

With both feet down, a ZMP ``p`` is realised by the feet's CoPs ``p_l``, ``p_r`` and the
left foot's share ``s`` of the vertical force when ``s p_l + (1 - s) p_r = p``. Among the
many splits this one is analytic (mc_rtc solves a small QP for it): the share is ``p``
projected on the segment between the sole centres, ``s = clip((p - c_r).(c_l - c_r) /
|c_l - c_r|^2, 0, 1)``, and both CoPs are the centres moved by the same residual ``r = p -
(s c_l + (1 - s) c_r)`` (what lies off the segment), each clipped into its sole (less a
margin): both feet take the same part of the ZMP that is off the segment, each its moment
in proportion to its load. Unless a clip binds (``p`` outside what the
soles can realise), the split conserves the total wrench: the vertical forces sum to the
total and their moments to the total's about ``p``. With one foot down it takes
everything, its CoP at ``p`` clipped into its sole.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc.control.references import SIDES
from wbc.control.statics import support_share


@dataclass(frozen=True)
class Sole:
    """A sole on the ground: its centre [m], shape (2,), its rotation (yaw) in the plane,
    shape (2, 2), and its half length and half width [m], shape (2,)."""

    center: np.ndarray
    rotation: np.ndarray
    half: np.ndarray

    def clip(self, point: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """``point`` [m], shape (2,), clipped into the sole shrunk by ``margin`` [m]."""
        half = np.maximum(self.half - margin, 0.0)
        local = self.rotation.T @ (np.asarray(point, float)[:2] - self.center)
        return self.center + self.rotation @ np.clip(local, -half, half)


@dataclass(frozen=True)
class FootTarget:
    """One foot's desired CoP [m], shape (2,) (world), and share of the vertical force."""

    cop: np.ndarray
    share: float


def split_zmp(
    zmp: np.ndarray, soles: dict[str, Sole], down: tuple[str, ...], margin: float = 0.0
) -> dict[str, FootTarget]:
    """Each foot's desired CoP and force share for the desired ZMP ``zmp`` [m], shape (2,).

    Args:
        zmp: desired ZMP [m], shape (2,) or (3,).
        soles: both soles by side.
        down: the sides on the ground (one or two).
        margin: desired CoPs at least this far [m] inside each sole's edges.

    Returns:
        by side, the desired CoP and share (a foot in the air: its centre, share 0).
    """
    p = np.asarray(zmp, float)[:2]
    if not down:
        return {s: FootTarget(soles[s].center.copy(), 0.0) for s in SIDES}
    if len(down) == 1:
        (stance,) = down
        out = {s: FootTarget(soles[s].center.copy(), 0.0) for s in SIDES}
        out[stance] = FootTarget(soles[stance].clip(p, margin), 1.0)
        return out
    c_l, c_r = soles["left"].center, soles["right"].center
    share = support_share(p, c_l, c_r)
    residual = p - (share * c_l + (1.0 - share) * c_r)
    return {
        "left": FootTarget(soles["left"].clip(c_l + residual, margin), share),
        "right": FootTarget(soles["right"].clip(c_r + residual, margin), 1.0 - share),
    }


def center_targets(
    zmp: np.ndarray, soles: dict[str, Sole], down: tuple[str, ...], margin: float = 0.0
) -> dict[str, FootTarget]:
    """Without the split: in double support each foot's desired CoP at its sole centre
    (shares by the projection, as :func:`split_zmp`), one foot down at ``zmp``."""
    targets = split_zmp(zmp, soles, down, margin)
    if len(down) < 2:
        return targets
    return {s: FootTarget(soles[s].center.copy(), targets[s].share) for s in SIDES}
