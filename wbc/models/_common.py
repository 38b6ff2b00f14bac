"""Shared helpers of the paper's models: gravity, shape checks, the model errors."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from wbc.errors import WbcError

#: Standard gravity [m/s^2] (MuJoCo's default magnitude).
GRAVITY = 9.81

FloatArray = NDArray[np.float64]


class ShapeError(WbcError, ValueError):
    """An array argument does not have the documented shape."""


class ModelError(WbcError):
    """A model cannot be evaluated for this input (e.g. no vertical ground force)."""


def cross3(a: FloatArray | Sequence[float], b: FloatArray | Sequence[float]) -> FloatArray:
    """``a x b`` of two 3-vectors, shape (3,): the products and differences of
    ``np.cross``, in the same order (so the same bits), without its axis handling, which
    costs ten times the arithmetic on 3-vectors."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def norm(v: FloatArray) -> float:
    """Euclidean norm [units of ``v``] of a float vector, shape (n,): what
    ``np.linalg.norm(v)`` computes (the square root of ``v . v`` over ``v`` raveled), the same
    bits, without its checks and dispatch (2 us a call less: the controller takes about 20
    a tick)."""
    x = v.ravel(order="K")
    return math.sqrt(x.dot(x))


def clamp(x: float, low: float, high: float) -> float:
    """``np.clip(x, low, high)`` of one number, the same value (NaN stays NaN), 4 us less."""
    return min(max(x, low), high)


def cross_rows(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise ``a x b`` of (k, 3) arrays, shape (k, 3) (``np.cross``'s arithmetic)."""
    out = np.empty((max(a.shape[0], b.shape[0]), 3))  # by column: a third of np.stack's time
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def vector(value: ArrayLike, size: int, name: str) -> FloatArray:
    """``value`` as a float array of shape (size,), or :class:`ShapeError`."""
    array = np.asarray(value, dtype=float)
    if array.shape != (size,):
        raise ShapeError(f"{name} must have shape ({size},), got {array.shape}")
    return array


def points(value: ArrayLike, name: str, count: int | None = None) -> FloatArray:
    """``value`` as a float array of shape (k, 3); a single (3,) point becomes (1, 3)."""
    array = np.asarray(value, dtype=float)
    if array.ndim == 1 and array.shape == (3,):
        array = array[None, :]
    if array.ndim != 2 or array.shape[1] != 3:
        raise ShapeError(f"{name} must have shape (k, 3), got {array.shape}")
    if count is not None and array.shape[0] != count:
        raise ShapeError(f"{name} must have shape ({count}, 3), got {array.shape}")
    return array


def optional_points(value: ArrayLike | None, name: str, count: int) -> FloatArray:
    """Like :func:`points`, but ``None`` means zeros of shape (count, 3)."""
    if value is None:
        return np.zeros((count, 3))
    return points(value, name, count)


def gravity_vector(g: float = GRAVITY) -> FloatArray:
    """The gravity vector ``[0, 0, -g]`` [m/s^2], shape (3,)."""
    return np.array([0.0, 0.0, -g])


def skew(v: FloatArray) -> FloatArray:
    """Cross-product matrix ``[v]x`` with ``[v]x w = v x w``, shape (3, 3)."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def lowpass_alpha(cutoff_hz: float | None, dt: float) -> float:
    """Smoothing factor of a discrete first-order low-pass, ``y += alpha (x - y)``, for a
    cutoff [Hz] at sampling period ``dt`` [s] (exact for a step input); 1 (no filtering)
    for a cutoff of None or <= 0."""
    if cutoff_hz is None or cutoff_hz <= 0.0:
        return 1.0
    return 1.0 - float(np.exp(-2.0 * np.pi * cutoff_hz * dt))
