"""Balance compensation for a hand load: the waist shift (eqs. 12, 13) and the augmented CoM.

``waist_shift`` moves the waist by ``Δx_B = -sum_j (x_Z - x_Hj) f_Hjz / (M g)``
(and likewise in y), computed from low-pass filtered wrist forces; it is
served to the IK as a waist-task offset. With the feet fixed a waist shift
moves the whole-body CoM by less than the shift, so ``augmented_com`` is the
more exact alternative: keep the CoM of robot + object over the desired point,
served to the IK as a CoM-task target.
"""

from __future__ import annotations

import enum

import numpy as np
from numpy.typing import ArrayLike

from wbc.models._common import GRAVITY, FloatArray, ModelError, lowpass_alpha, norm, points, vector


class Compensation(enum.Enum):
    """How the controller compensates a hand load (``compensation:`` in a scenario)."""

    NONE = "none"
    WAIST_SHIFT = "waist_shift"
    AUGMENTED_COM = "augmented_com"


class WaistShiftCompensator:
    """Waist offset from filtered wrist wrenches (eqs. 12, 13).

    Args:
        mass: robot mass M [kg].
        dt: sample period of :meth:`update` [s].
        cutoff: cut-off frequency of the first-order low-pass on the wrist forces [Hz];
            ``None`` for no filtering.
        max_offset: bound on the horizontal offset norm [m] (a safety clamp).
        gain: multiplies the offset; >1 makes up for the waist moving the CoM by less than itself.
        g: gravity magnitude [m/s^2].
    """

    def __init__(
        self,
        mass: float,
        dt: float,
        cutoff: float | None = 2.0,
        max_offset: float = 0.15,
        gain: float = 1.0,
        g: float = GRAVITY,
    ) -> None:
        if mass <= 0 or dt <= 0:
            raise ModelError(f"mass and dt must be positive, got mass={mass}, dt={dt}")
        self.mass = mass
        self.max_offset = max_offset
        self.gain = gain
        self.g = g
        self._alpha = lowpass_alpha(cutoff, dt)
        self._f_filtered: FloatArray | None = None
        self._offset = np.zeros(3)

    def reset(self) -> None:
        """Forget the filter state (e.g. after a tare)."""
        self._f_filtered = None
        self._offset = np.zeros(3)

    @property
    def offset(self) -> FloatArray:
        """Last waist offset [m], shape (3,) (z is 0)."""
        return self._offset.copy()

    def update(self, zmp_ref: ArrayLike, p_hands: ArrayLike, f_hands: ArrayLike) -> FloatArray:
        """Filter one sample of wrist forces and return the waist offset.

        Args:
            zmp_ref: desired ZMP x_Z [m], shape (2,) or (3,).
            p_hands: wrist points [m], shape (k, 3).
            f_hands: object forces applied to the robot (tared) [N], shape (k, 3).

        Returns:
            waist offset Δp_B [m], shape (3,).
        """
        z = np.asarray(zmp_ref, dtype=float)[:2]
        p_H = points(p_hands, "p_hands")
        f_H = points(f_hands, "f_hands", len(p_H))
        if self._f_filtered is None or self._f_filtered.shape != f_H.shape:
            self._f_filtered = f_H.copy()
        else:
            self._f_filtered += self._alpha * (f_H - self._f_filtered)
        self._offset = self.gain * waist_shift(z, self.mass, p_H, self._f_filtered, self.g)
        length = norm(self._offset[:2])
        if length > self.max_offset:
            self._offset *= self.max_offset / length
        return self.offset


def waist_shift(
    zmp_ref: ArrayLike, mass: float, p_hands: ArrayLike, f_hands: ArrayLike, g: float = GRAVITY
) -> FloatArray:
    """Eqs. 12, 13: ``Δx_B = -sum_j (x_Z - x_Hj) f_Hjz / (M g)`` [m], shape (3,) (z is 0)."""
    z = np.asarray(zmp_ref, dtype=float)[:2]
    p_H = points(p_hands, "p_hands")
    f_H = points(f_hands, "f_hands", len(p_H))
    shift = -((z[None, :] - p_H[:, :2]) * f_H[:, 2:3]).sum(axis=0) / (mass * g)
    return np.array([shift[0], shift[1], 0.0])


def augmented_com(
    com: ArrayLike, mass: float, object_mass: float, object_com: ArrayLike
) -> FloatArray:
    """CoM of robot + object ``(M p_G + m_o p_o) / (M + m_o)`` [m], shape (3,)."""
    p_G = vector(com, 3, "com")
    p_o = vector(object_com, 3, "object_com")
    return (mass * p_G + object_mass * p_o) / (mass + object_mass)


def robot_com_target(
    target: ArrayLike,
    com: ArrayLike,
    mass: float,
    object_mass: float,
    object_com: ArrayLike,
    object_moves_with_com: bool = False,
) -> FloatArray:
    """Robot-CoM target that puts the augmented CoM horizontally over ``target``.

    Args:
        target: desired ground point of the augmented CoM [m], shape (2,) or (3,).
        com: current robot CoM [m], shape (3,); its height is kept.
        mass: robot mass M [kg].
        object_mass: object mass m_o [kg].
        object_com: current object CoG [m], shape (3,).
        object_moves_with_com: if True the object is assumed to translate with the robot
            CoM (hands fixed to the torso); if False it stays where it is (held by the arms
            while the body moves under it).

    Returns:
        robot CoM target [m], shape (3,).
    """
    t = np.asarray(target, dtype=float)[:2]
    p_G = vector(com, 3, "com")
    p_o = vector(object_com, 3, "object_com")
    out = p_G.copy()
    if object_moves_with_com:
        out[:2] = p_G[:2] + t - augmented_com(p_G, mass, object_mass, p_o)[:2]
    else:
        out[:2] = ((mass + object_mass) * t - object_mass * p_o[:2]) / mass
    return out
