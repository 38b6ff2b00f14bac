"""Support polygon: the (augmented) CoM projected inside the hull of the soles.

The hull of the sole rectangles (``robots/*.yaml`` ``sole:``) at their current
placements is shrunk by ``margin`` [m]; for each hull edge with outward normal
``n`` and offset ``d`` the linearised row is

    n^T J_xy v dt <= max(gain * (d - margin - n^T c_xy), -recovery * dt)

so the CoM may close only a fraction ``gain`` of its distance to an edge per tick,
and a CoM outside comes back at up to ``recovery`` [m/s].
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Literal

import numpy as np
from pydantic import Field

from wbc.errors import ConfigError
from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Constraint, Inequalities
from wbc.ik.naming import resolve_frame
from wbc.ik.params import BuildContext, ConstraintParams
from wbc.ik.payload import Payload, augmented_com
from wbc.ik.registry import CONSTRAINTS

if TYPE_CHECKING:
    from wbc.robot import Robot


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Counter-clockwise convex hull of 2-D points (shape (k, 2)), monotone chain."""
    pts = sorted(map(tuple, np.asarray(points, dtype=float)))

    def cross(o: tuple, a: tuple, b: tuple) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 1e-12:
            lower.pop()
        lower.append(p)
    upper: list[tuple] = []
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 1e-12:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def hull_halfspaces(hull: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Outward unit normals (shape (k, 2)) and offsets (shape (k,)) with ``n^T x <= d`` inside."""
    edges = np.roll(hull, -1, axis=0) - hull
    normals = np.stack((edges[:, 1], -edges[:, 0]), axis=1)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    return normals, np.einsum("ij,ij->i", normals, hull)


@CONSTRAINTS.register("support_polygon")
class SupportPolygon(Constraint):
    """Keep the CoM (or augmented CoM) over the sole hull, ``margin`` [m] inside it.

    Args:
        name: constraint name.
        frames: sole frame indices whose rectangles form the polygon.
        corners: sole rectangle corners in the sole frame [m], shape (4, 3).
        margin: distance kept from each edge [m].
        gain: fraction of the distance to an edge the CoM may close per tick, in (0, 1].
        recovery: speed [m/s] at which a CoM outside an edge is brought back, at most.
        payload: held-object model, used when ``augmented``.
        augmented: constrain the augmented CoM of eq. 16.
        single_support: with one sole in contact (:attr:`in_contact`), ``"stance"`` keeps
            the CoM over that sole, ``"off"`` drops the constraint (a walking CoM passes
            between the feet: the ZMP, not the CoM, must stay over the stance sole).

    Attributes:
        in_contact: the sole frames in contact now (None: all of ``frames``); a controller
            sets it from its contact schedule.
    """

    class Params(ConstraintParams):
        frames: list[str] = Field(default_factory=lambda: ["left_sole", "right_sole"])
        margin: float = Field(0.02, ge=0.0)  # [m]
        gain: float = Field(0.5, gt=0.0, le=1.0)
        recovery: float = Field(0.02, ge=0.0)  # [m/s] return speed when outside
        augmented: bool = False
        single_support: Literal["stance", "off"] = "stance"

    def __init__(
        self,
        name: str,
        frames: list[int],
        corners: np.ndarray,
        *,
        margin: float = 0.02,
        gain: float = 0.5,
        recovery: float = 0.02,
        payload: Payload | None = None,
        augmented: bool = False,
        single_support: str = "stance",
    ) -> None:
        super().__init__(name)
        self.frames = list(frames)
        self.in_contact: list[int] | None = None
        self.single_support = single_support
        self.corners = np.asarray(corners, dtype=float)
        self.margin = margin
        self.gain = gain
        self.recovery = recovery
        self.payload = payload
        self.augmented = augmented
        self._cache: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._key = np.zeros((0, 4, 3))  # the soles' placements of this tick
        self._diff = np.zeros((0, 4, 3))
        self._labels: list[str] = []

    def polygon(self, configuration: Configuration) -> np.ndarray:
        """Hull of the soles in the world xy-plane [m], shape (k, 2), counter-clockwise."""
        pts = [
            (configuration.T_world_frame(f).rotation @ self.corners.T).T
            + configuration.T_world_frame(f).translation
            for f in self.soles
        ]
        return convex_hull(np.vstack(pts)[:, :2])

    def halfspaces(self, configuration: Configuration) -> tuple[np.ndarray, np.ndarray]:
        """Edge normals (shape (k, 2)) and offsets (shape (k,)) of the sole hull.

        Cached while the soles move less than 0.1 mm (they are held by contacts), since
        the hull costs more than the rest of the constraint.
        """
        key = self._sole_key(configuration)
        cache = self._cache
        if cache is None or cache[0].shape != key.shape or self._moved(cache[0], key):
            self._cache = cache = (key.copy(), *hull_halfspaces(self.polygon(configuration)))
        return cache[1], cache[2]

    def _sole_key(self, configuration: Configuration) -> np.ndarray:
        """The soles' placements, shape (n_soles, 4, 3): rotation rows, then translation
        (written into one buffer: no array per sole)."""
        soles = self.soles
        key = self._key
        if key.shape[0] != len(soles):
            key = self._key = np.zeros((len(soles), 4, 3))
        for i, f in enumerate(soles):
            R, p = configuration.frame_placement(f)
            key[i, :3] = R
            key[i, 3] = p
        return key

    def _moved(self, old: np.ndarray, new: np.ndarray) -> bool:
        """Whether an entry of the soles' placements moved by more than 1e-4 since ``old``."""
        diff = self._diff
        if diff.shape != new.shape:
            diff = self._diff = np.empty_like(new)
        np.subtract(old, new, out=diff)
        np.abs(diff, out=diff)
        return bool(np.maximum.reduce(diff, axis=None) > 1e-4)  # diff.max(), without its wrapper

    @property
    def soles(self) -> list[int]:
        """The sole frames whose hull is the polygon now."""
        return self.frames if self.in_contact is None else self.in_contact

    def compute(self, configuration: Configuration, dt: float) -> Inequalities | None:
        soles = self.soles
        if not soles or (len(soles) == 1 < len(self.frames) and self.single_support == "off"):
            return None
        normals, offsets = self.halfspaces(configuration)
        c, J = augmented_com(configuration, self.payload if self.augmented else None)
        G = dt * normals.dot(J[:2])
        # outside an edge the CoM must come back, but at most at `recovery` [m/s]: a
        # faster return (gain * distance per tick) could conflict with the other limits
        h = np.maximum(
            self.gain * (offsets - self.margin - normals.dot(c[:2])), -self.recovery * dt
        )
        if len(self._labels) != len(offsets):
            self._labels = [f"edge {i}" for i in range(len(offsets))]
        return Inequalities(G, h, self._labels)

    @classmethod
    def from_params(cls, robot: Robot, params: Any, context: BuildContext) -> SupportPolygon:
        if not params.frames:
            raise ConfigError("support_polygon needs at least one sole frame", key="frames")
        ids = [resolve_frame(robot, f, key=f"frames[{i}]")[1] for i, f in enumerate(params.frames)]
        sole = robot.config.sole
        hx, hy = sole.length / 2.0, sole.width / 2.0
        cx, cy = sole.center
        corners = np.array(
            [[cx + sx * hx, cy + sy * hy, 0.0] for sx, sy in ((1, 1), (-1, 1), (-1, -1), (1, -1))]
        )
        return cls(
            params.name,
            ids,
            corners,
            margin=params.margin,
            gain=params.gain,
            recovery=params.recovery,
            payload=context.payload,
            augmented=params.augmented,
            single_support=params.single_support,
        )
