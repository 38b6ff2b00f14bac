"""The references the phases shape and the IK follows, and small helpers."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

SIDES = ("left", "right")
#: Palm normal (grasp-frame x axis) of each hand, pointing into the box, at heading 0 (world).
PALM_NORMALS = {"left": np.array([0.0, -1.0, 0.0]), "right": np.array([0.0, 1.0, 0.0])}


def rot_z(yaw: float) -> np.ndarray:
    """Rotation about the world z axis by ``yaw`` [rad], shape (3, 3)."""
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def move_point(
    p: np.ndarray, d: np.ndarray, dyaw: float = 0.0, pivot: np.ndarray | None = None
) -> np.ndarray:
    """A point [m], shape (2,) or more (only x, y change), turned by ``dyaw`` [rad] about the
    vertical through ``pivot`` [m], shape (2,) (default the origin), then translated by
    ``d`` [m], shape (2,), in the ground plane; a new array."""
    out = np.array(p, dtype=float)
    c = np.zeros(2) if pivot is None else np.asarray(pivot, dtype=float)[:2]
    out[:2] = rot_z(dyaw)[:2, :2].dot(out[:2] - c) + c + np.asarray(d, dtype=float)[:2]
    return out


def move_base(
    base: np.ndarray, d: np.ndarray, dyaw: float = 0.0, pivot: np.ndarray | None = None
) -> np.ndarray:
    """A floating-base pose ``[x, y, z, qx, qy, qz, qw]``, shape (7,), moved as
    :func:`move_point` moves its position, its orientation turned by ``dyaw``."""
    out = move_point(base, d, dyaw, pivot)
    x, y, z, w = out[3:7]
    h = 0.5 * dyaw  # q_turn * q: the turn about z applied in the world frame
    cz, sz = np.cos(h), np.sin(h)
    out[3:7] = [cz * x - sz * y, cz * y + sz * x, cz * z + sz * w, cz * w - sz * z]
    return out


def blend_axis(a: np.ndarray, b: np.ndarray, w: float) -> np.ndarray:
    """Unit vector between unit vectors ``a`` (w = 0) and ``b`` (w = 1)."""
    v = (1.0 - w) * np.asarray(a) + w * np.asarray(b)
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-9 else np.asarray(b, dtype=float)


def smooth(a: float) -> float:
    """Quintic 0 -> 1 on [0, 1] with zero velocity and acceleration at both ends."""
    a = min(max(a, 0.0), 1.0)
    return a * a * a * (10.0 - 15.0 * a + 6.0 * a * a)


def ramp(now: float, start: float, duration: float) -> float:
    """:func:`smooth` 0 -> 1 from ``start`` [s] over ``duration`` [s]; 1 when ``duration``
    <= 0 (at once)."""
    return 1.0 if duration <= 0.0 else smooth((now - start) / duration)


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
    #: [rad] heading of the grasp: the palm normals turn with it (see :meth:`move`)
    yaw: float = 0.0
    #: [rad] the torso pitched forward from upright (a grasp low in front of the body)
    lean: float = 0.0
    #: the palm normals at the heading they were turned to (yaw, by side), see :meth:`normal`
    _normals: tuple[float, dict[str, np.ndarray]] | None = field(
        default=None, init=False, repr=False, compare=False
    )

    def copy(self) -> References:
        """A deep copy (new arrays and dicts: editing it leaves this one as it is)."""

        def axes(d: dict[str, np.ndarray | None]) -> dict[str, np.ndarray | None]:
            return {s: None if v is None else v.copy() for s, v in d.items()}

        return References(
            feet={s: T.copy() for s, T in self.feet.items()},
            balance_xy=self.balance_xy.copy(),
            com_z=self.com_z,
            zmp_ref=self.zmp_ref.copy(),
            box_center=self.box_center.copy(),
            half_width=self.half_width,
            gap=dict(self.gap),
            hands_active=self.hands_active,
            hand_free={s: p.copy() for s, p in self.hand_free.items()},
            walking=self.walking,
            zmp_override=None if self.zmp_override is None else self.zmp_override.copy(),
            palm_axis=axes(self.palm_axis),
            wrist_axis=axes(self.wrist_axis),
            yaw=self.yaw,
            lean=self.lean,
        )

    def normal(self, side: str) -> np.ndarray:
        """Palm normal of one hand (world, unit, into the box) at the current heading (a new
        array; the phases and the squeeze ask for it many times a tick)."""
        cached = self._normals
        if cached is None or cached[0] != self.yaw:  # the heading changed: turn them again
            c, s = math.cos(self.yaw), math.sin(self.yaw)
            turned = {
                k: np.array([c * n[0] - s * n[1], s * n[0] + c * n[1], n[2]])
                for k, n in PALM_NORMALS.items()
            }
            cached = self._normals = (self.yaw, turned)
        return cached[1][side].copy()

    @property
    def normals(self) -> dict[str, np.ndarray]:
        return {s: self.normal(s) for s in SIDES}

    def hand_target(self, side: str) -> np.ndarray:
        """Grasp-point target of one hand [m], shape (3,)."""
        if not self.hands_active:
            return self.hand_free[side]
        outward = -self.normal(side)
        return self.box_center + (self.half_width + self.gap[side]) * outward

    def hold_at(self, hands: dict[str, np.ndarray]) -> None:
        """Put the held point and the gaps so that the hand targets are at ``hands`` [m],
        shape (3,) by side, along the palm normals: the held point at their midpoint."""
        self.box_center = 0.5 * (hands["left"] + hands["right"])
        for side in SIDES:
            out = float((hands[side] - self.box_center).dot(-self.normal(side)))
            self.gap[side] = out - self.half_width

    def support_centre(self) -> np.ndarray:
        return 0.5 * (self.feet["left"][:2, 3] + self.feet["right"][:2, 3])

    #: [m] a planned sole more than this above the other is in the air (the contact schedule)
    LIFTED = 1e-3

    def soles_down(self) -> tuple[str, ...]:
        """The sides whose planned sole is on the ground (both, or the stance sole while the
        other swings): the gait's contact schedule."""
        z = {s: float(self.feet[s][2, 3]) for s in SIDES}
        low = min(z.values())
        return tuple(s for s in SIDES if z[s] - low <= self.LIFTED)

    def move(self, d: np.ndarray, dyaw: float = 0.0, pivot: np.ndarray | None = None) -> None:
        """Turn every world-frame reference by ``dyaw`` [rad] about the vertical through
        ``pivot`` [m], shape (2,) (default the support centre), then translate it by ``d``
        [m], shape (2,) (see :meth:`wbc.control.controller.CarryController.reanchor`)."""
        c = self.support_centre() if pivot is None else np.asarray(pivot, dtype=float)[:2]
        R = rot_z(dyaw)
        for side in SIDES:
            T = self.feet[side]
            T[:3, :3] = R @ T[:3, :3]
            T[:3, 3] = move_point(T[:3, 3], d, dyaw, c)
        self.balance_xy = move_point(self.balance_xy, d, dyaw, c)
        self.zmp_ref = move_point(self.zmp_ref, d, dyaw, c)
        if self.zmp_override is not None:
            self.zmp_override = move_point(self.zmp_override, d, dyaw, c)
        self.carry_along(d, dyaw, c)

    def carry_along(self, d: np.ndarray, dyaw: float, pivot: np.ndarray) -> None:
        """Move what the hands hold or reach for rigidly with the body: the held point, the
        free hand targets, the palm and wrist axes and the grasp's heading, turned by
        ``dyaw`` [rad] about the vertical through ``pivot`` [m], shape (2,), then translated
        by ``d`` [m], shape (2,); the feet and the balance point stay (a walk sets them)."""
        R = rot_z(dyaw)
        for side in SIDES:
            if side in self.hand_free:
                self.hand_free[side] = move_point(self.hand_free[side], d, dyaw, pivot)
            for axes in (self.palm_axis, self.wrist_axis):
                v = axes[side]
                if v is not None:
                    axes[side] = R @ v
        self.box_center = move_point(self.box_center, d, dyaw, pivot)
        self.yaw += dyaw
