"""Convex support polygons in the ground plane: hull, containment distance, ray exit."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.models._common import FloatArray, ShapeError


def as_polygon(vertices: ArrayLike) -> FloatArray:
    """Vertices of a convex polygon, counter-clockwise, shape (n, 2), n >= 3.

    The input may be in any order (and may hold interior points): its convex
    hull is returned.
    """
    array = np.asarray(vertices, dtype=float)
    if array.ndim != 2 or array.shape[1] < 2 or array.shape[0] < 3:
        raise ShapeError(f"polygon vertices must have shape (n >= 3, 2), got {array.shape}")
    return convex_hull(array[:, :2])


def convex_hull(xy: FloatArray) -> FloatArray:
    """Convex hull (monotone chain), counter-clockwise, shape (n, 2)."""
    pts = np.unique(np.round(xy, 12), axis=0)  # sorted by x then y
    if len(pts) < 3:
        raise ShapeError(f"a polygon needs 3 distinct vertices, got {len(pts)}")

    def cross(o: FloatArray, a: FloatArray, b: FloatArray) -> float:
        return float((a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]))

    lower: list[FloatArray] = []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[FloatArray] = []
    for p in pts[::-1]:
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _edges(polygon: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Outward unit normals, shape (n, 2), and offsets, shape (n,): inside iff n.p <= d."""
    nxt = np.roll(polygon, -1, axis=0)
    edge = nxt - polygon
    normal = np.stack([edge[:, 1], -edge[:, 0]], axis=1)  # outward for CCW order
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    return normal, np.einsum("ij,ij->i", normal, polygon)


def distance_outside(point: ArrayLike, polygon: FloatArray) -> FloatArray:
    """Euclidean distance [m] from points to a convex polygon, 0 inside.

    Args:
        point: points [m], shape (2,) or (N, 2) (extra columns ignored).
        polygon: CCW vertices, shape (n, 2).

    Returns:
        distances [m], shape () or (N,).
    """
    p = np.asarray(point, dtype=float)
    single = p.ndim == 1
    p = np.atleast_2d(p)[:, :2]
    a = polygon[None, :, :]
    b = np.roll(polygon, -1, axis=0)[None, :, :]
    ab = b - a
    t = np.clip(
        np.einsum("nij,nij->ni", p[:, None, :] - a, ab) / np.einsum("nij,nij->ni", ab, ab), 0, 1
    )
    closest = a + t[..., None] * ab
    dist = np.linalg.norm(p[:, None, :] - closest, axis=2).min(axis=1)
    normal, offset = _edges(polygon)
    inside = np.all(p @ normal.T <= offset[None, :] + 1e-12, axis=1)
    dist = np.where(inside, 0.0, dist)
    return dist[0] if single else dist


def signed_margin(point: ArrayLike, polygon: FloatArray) -> FloatArray:
    """Smallest distance [m] from inside points to the polygon's edge lines (negative outside).

    Args:
        point: points, shape (2,) or (N, 2).
        polygon: CCW vertices, shape (n, 2).
    """
    p = np.atleast_2d(np.asarray(point, dtype=float))[:, :2]
    normal, offset = _edges(polygon)
    margin = (offset[None, :] - p @ normal.T).min(axis=1)
    return margin[0] if np.asarray(point).ndim == 1 else margin


def ray_exit(origin: ArrayLike, direction: ArrayLike, polygon: FloatArray) -> float:
    """Largest s >= 0 with ``origin + s direction`` inside the polygon (inf if unbounded).

    ``origin`` must be inside the polygon; ``direction`` is not normalised.
    """
    o = np.asarray(origin, dtype=float)[:2]
    d = np.asarray(direction, dtype=float)[:2]
    normal, offset = _edges(polygon)
    rate = normal @ d
    slack = offset - normal @ o
    with np.errstate(divide="ignore"):
        s = np.where(rate > 1e-15, slack / np.where(rate > 1e-15, rate, 1.0), np.inf)
    return float(max(s.min(), 0.0))


def rectangle(center: ArrayLike, yaw: float, length: float, width: float) -> FloatArray:
    """Vertices of a sole rectangle, CCW, shape (4, 2).

    Args:
        center: sole centre [m], shape (2,) (extra entries ignored).
        yaw: sole heading [rad].
        length: sole length along its heading [m].
        width: sole width [m].
    """
    c = np.asarray(center, dtype=float)[:2]
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float) * [length / 2, width / 2]
    rot = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
    return c + half @ rot.T
