"""The references the phases shape and the IK follows, and small helpers."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

SIDES = ("left", "right")
#: Palm normal (grasp-frame x axis) of each hand, pointing into the box (world frame).
PALM_NORMALS = {"left": np.array([0.0, -1.0, 0.0]), "right": np.array([0.0, 1.0, 0.0])}


def blend_axis(a: np.ndarray, b: np.ndarray, w: float) -> np.ndarray:
    """Unit vector between unit vectors ``a`` (w = 0) and ``b`` (w = 1)."""
    v = (1.0 - w) * np.asarray(a) + w * np.asarray(b)
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else np.asarray(b, dtype=float)


def smooth(a: float) -> float:
    """Quintic 0 -> 1 on [0, 1] with zero velocity and acceleration at both ends."""
    a = min(max(a, 0.0), 1.0)
    return a * a * a * (10.0 - 15.0 * a + 6.0 * a * a)


@dataclass
class References:
    """Targets of one tick.

    Attributes:
        feet: sole poses, homogeneous (4, 4), by side.
        balance_xy: ground point [m], shape (2,), over which the compensated CoM should be
            (the support centre, or the gait's CoM plan).
        com_z: robot CoM height [m].
        zmp_ref: desired ZMP [m], shape (2,).
        box_center: where the hands hold the box's centre [m], shape (3,).
        half_width: half the box width [m] (distance from the box centre to a palm).
        gap: per hand, palm distance outside the box side [m] (negative: pressing in).
        hands_active: False keeps the hands on their own nominal targets.
        hand_free: per hand, free target [m] when not holding (e.g. nominal).
    """

    feet: dict[str, np.ndarray]
    balance_xy: np.ndarray
    com_z: float
    zmp_ref: np.ndarray
    box_center: np.ndarray = field(default_factory=lambda: np.zeros(3))
    half_width: float = 0.0  # [m] box half width plus the palm depth
    gap: dict[str, float] = field(default_factory=lambda: {s: 0.0 for s in SIDES})
    hands_active: bool = False
    hand_free: dict[str, np.ndarray] = field(default_factory=dict)
    walking: bool = False
    zmp_override: np.ndarray | None = None  # the gait's ZMP while walking
    #: per hand, palm normal and wrist axis targets (world, unit); None: orientation free
    palm_axis: dict[str, np.ndarray | None] = field(default_factory=lambda: dict.fromkeys(SIDES))
    wrist_axis: dict[str, np.ndarray | None] = field(default_factory=lambda: dict.fromkeys(SIDES))

    def hand_target(self, side: str) -> np.ndarray:
        """Grasp-point target of one hand [m], shape (3,)."""
        if not self.hands_active:
            return self.hand_free[side]
        outward = -PALM_NORMALS[side]
        return self.box_center + (self.half_width + self.gap[side]) * outward

    def support_centre(self) -> np.ndarray:
        return 0.5 * (self.feet["left"][:2, 3] + self.feet["right"][:2, 3])
