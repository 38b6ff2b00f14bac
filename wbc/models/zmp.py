"""The ZMP of a humanoid that holds an object (Harada et al. 2005, eqs. 1-10, corrected).

Conventions (see ``docs/theory.md``): world frame with z up, gravity
``g = [0, 0, -g]``; a wrench ``(f, tau)`` is the force/torque applied **to the
robot**, expressed in the world frame, the torque taken about the point given
with it (the wrist sensor point ``p_H`` or the ankle sensor point ``p_F``).
``dL`` is the rate of change of the angular momentum about the CoM [N m].
Every function returns the ZMP as a point on the ground plane ``z = z_ground``,
shape (3,).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.models._common import (
    GRAVITY,
    FloatArray,
    ModelError,
    cross_rows,
    optional_points,
    points,
    vector,
)

# Below this vertical force [N] the ZMP is undefined (robot in the air).
_MIN_VERTICAL_FORCE = 1e-9


def _check_denominator(value: float, what: str) -> None:
    if value <= _MIN_VERTICAL_FORCE:
        raise ModelError(f"{what} = {value:.3g} N is not positive: the ZMP is undefined")


def zmp_from_hand_wrenches(
    mass: float,
    com: ArrayLike,
    com_acc: ArrayLike,
    p_hands: ArrayLike,
    f_hands: ArrayLike,
    tau_hands: ArrayLike | None = None,
    dL: ArrayLike | None = None,
    z_ground: float = 0.0,
    g: float = GRAVITY,
) -> FloatArray:
    """ZMP from the robot's motion and the measured hand wrenches (eqs. 5, 7, corrected).

    Unlike the printed equations, the hand torques ``tau_hands`` enter (they come
    from the horizontal part of eq. 2 being zero).

    Args:
        mass: mass M [kg] of the robot on the body side of the wrist sensors; the hands
            below the sensors are in the measured wrenches (or give M with the hands and
            wrenches with the hands' weight removed).
        com: CoM p_G [m] of that same mass, shape (3,).
        com_acc: CoM acceleration [m/s^2], shape (3,).
        p_hands: wrist sensor points p_Hj [m], shape (k, 3).
        f_hands: forces applied to the robot at the wrists [N], shape (k, 3).
        tau_hands: torques applied to the robot about p_Hj [N m], shape (k, 3); zeros if None.
        dL: rate of change of the angular momentum about the CoM [N m], shape (3,).
        z_ground: height of the ground plane z_Z [m].
        g: gravity magnitude [m/s^2].

    Returns:
        ZMP p_Z [m], shape (3,).
    """
    p_G = vector(com, 3, "com")
    a_G = vector(com_acc, 3, "com_acc")
    p_H = points(p_hands, "p_hands")
    f_H = points(f_hands, "f_hands", len(p_H))
    tau_H = optional_points(tau_hands, "tau_hands", len(p_H))
    dl = np.zeros(3) if dL is None else vector(dL, 3, "dL")
    gz = a_G[2] + g
    den = mass * gz - f_H[:, 2].sum()
    _check_denominator(den, "M (ddz_G + g) - sum f_Hz")
    h_H = p_H[:, 2] - z_ground
    h_G = p_G[2] - z_ground
    x_num = (
        -dl[1]
        + mass * p_G[0] * gz
        - mass * h_G * a_G[0]
        - np.sum(p_H[:, 0] * f_H[:, 2] - h_H * f_H[:, 0])
        + tau_H[:, 1].sum()
    )
    y_num = (
        dl[0]
        + mass * p_G[1] * gz
        - mass * h_G * a_G[1]
        - np.sum(p_H[:, 1] * f_H[:, 2] - h_H * f_H[:, 1])
        - tau_H[:, 0].sum()
    )
    return np.array([x_num / den, y_num / den, z_ground])


def zmp_from_object_dynamics(
    mass: float,
    com: ArrayLike,
    com_acc: ArrayLike,
    object_mass: float,
    object_com: ArrayLike,
    object_com_acc: ArrayLike,
    dL: ArrayLike | None = None,
    object_dL: ArrayLike | None = None,
    z_ground: float = 0.0,
    g: float = GRAVITY,
) -> FloatArray:
    """ZMP from the robot's and the object's motion (eqs. 6, 8).

    Args:
        mass: robot mass M [kg].
        com: robot CoM p_G [m], shape (3,).
        com_acc: robot CoM acceleration [m/s^2], shape (3,).
        object_mass: object mass m_o [kg].
        object_com: object CoG p_o [m], shape (3,).
        object_com_acc: object CoG acceleration [m/s^2], shape (3,).
        dL: rate of change of the robot's angular momentum about p_G [N m], shape (3,).
        object_dL: rate of change of the object's angular momentum about p_o [N m], shape (3,).
        z_ground: ground height z_Z [m].
        g: gravity magnitude [m/s^2].

    Returns:
        ZMP p_Z [m], shape (3,).
    """
    p_G = vector(com, 3, "com")
    a_G = vector(com_acc, 3, "com_acc")
    p_o = vector(object_com, 3, "object_com")
    a_o = vector(object_com_acc, 3, "object_com_acc")
    dl = np.zeros(3) if dL is None else vector(dL, 3, "dL")
    dl_o = np.zeros(3) if object_dL is None else vector(object_dL, 3, "object_dL")
    gz, gz_o = a_G[2] + g, a_o[2] + g
    den = mass * gz + object_mass * gz_o
    _check_denominator(den, "M (ddz_G + g) + m_o (ddz_o + g)")
    h_G, h_o = p_G[2] - z_ground, p_o[2] - z_ground
    x_num = (
        -dl[1]
        + mass * p_G[0] * gz
        - mass * h_G * a_G[0]
        - dl_o[1]
        + object_mass * p_o[0] * gz_o
        - object_mass * h_o * a_o[0]
    )
    y_num = (
        dl[0]
        + mass * p_G[1] * gz
        - mass * h_G * a_G[1]
        + dl_o[0]
        + object_mass * p_o[1] * gz_o
        - object_mass * h_o * a_o[1]
    )
    return np.array([x_num / den, y_num / den, z_ground])


def zmp_with_hand_load(
    zmp_free: ArrayLike,
    mass: float,
    p_hands: ArrayLike,
    f_hands: ArrayLike,
    tau_hands: ArrayLike | None = None,
    com_acc_z: float = 0.0,
    g: float = GRAVITY,
) -> FloatArray:
    """ZMP under hand wrenches, from the ZMP ``p̄_Z`` of the same motion without them (eqs. 9, 10).

    Eqs. 9/10 hold ``x_Z`` on both sides; this solves them for ``x_Z``
    (and adds the hand torques that the printed form drops):
    ``x_Z = [x̄_Z M (ddz_G+g) + sum((z_H - z_Z) f_x - x_H f_z) + sum tau_y]``
    ``/ [M (ddz_G+g) - sum f_z]``.

    Args:
        zmp_free: ZMP without the hand wrenches p̄_Z [m], shape (3,); its z is the ground height.
        mass: robot mass M [kg].
        p_hands: wrist points [m], shape (k, 3).
        f_hands: forces applied to the robot [N], shape (k, 3).
        tau_hands: torques about p_Hj [N m], shape (k, 3); zeros if None.
        com_acc_z: vertical CoM acceleration ddz_G [m/s^2].
        g: gravity magnitude [m/s^2].

    Returns:
        ZMP p_Z [m], shape (3,).
    """
    zbar = vector(zmp_free, 3, "zmp_free")
    p_H = points(p_hands, "p_hands")
    f_H = points(f_hands, "f_hands", len(p_H))
    tau_H = optional_points(tau_hands, "tau_hands", len(p_H))
    weight = mass * (com_acc_z + g)
    den = weight - f_H[:, 2].sum()
    _check_denominator(den, "M (ddz_G + g) - sum f_Hz")
    h_H = p_H[:, 2] - zbar[2]
    x = (
        zbar[0] * weight + np.sum(h_H * f_H[:, 0] - p_H[:, 0] * f_H[:, 2]) + tau_H[:, 1].sum()
    ) / den
    y = (
        zbar[1] * weight + np.sum(h_H * f_H[:, 1] - p_H[:, 1] * f_H[:, 2]) - tau_H[:, 0].sum()
    ) / den
    return np.array([x, y, zbar[2]])


def zmp_shift_from_hand_load(
    zmp: ArrayLike,
    mass: float,
    p_hands: ArrayLike,
    f_hands: ArrayLike,
    tau_hands: ArrayLike | None = None,
    com_acc_z: float = 0.0,
    g: float = GRAVITY,
) -> FloatArray:
    """Right-hand side of eqs. 9/10, ``p_Z - p̄_Z``, evaluated at a known loaded ZMP ``p_Z``.

    Returns:
        the horizontal ZMP shift [m], shape (3,) (z component 0).
    """
    p_Z = vector(zmp, 3, "zmp")
    p_H = points(p_hands, "p_hands")
    f_H = points(f_hands, "f_hands", len(p_H))
    tau_H = optional_points(tau_hands, "tau_hands", len(p_H))
    weight = mass * (com_acc_z + g)
    _check_denominator(weight, "M (ddz_G + g)")
    h_H = p_H[:, 2] - p_Z[2]
    dx = np.sum(h_H * f_H[:, 0] + (p_Z[0] - p_H[:, 0]) * f_H[:, 2]) + tau_H[:, 1].sum()
    dy = np.sum(h_H * f_H[:, 1] + (p_Z[1] - p_H[:, 1]) * f_H[:, 2]) - tau_H[:, 0].sum()
    return np.array([dx / weight, dy / weight, 0.0])


def cop_from_foot_wrenches(
    p_sensors: ArrayLike,
    f_feet: ArrayLike,
    tau_feet: ArrayLike,
    z_ground: float = 0.0,
    min_force: float = 1.0,
    foot_masses: ArrayLike | None = None,
    foot_coms: ArrayLike | None = None,
    g: float = GRAVITY,
) -> FloatArray:
    """Measured ZMP (centre of pressure) from ankle force/torque sensors.

    Each sensor wrench is what the part below the sensor (the foot) applies to
    the robot above it, in the world frame, the torque about the sensor point.
    For a foot at rest on the ground the ground wrench is that wrench plus the
    foot's weight; give ``foot_masses`` and ``foot_coms`` to add it (else the
    feet below the sensors are taken as massless).

    Args:
        p_sensors: sensor points p_Fi [m], shape (k, 3).
        f_feet: forces [N], shape (k, 3).
        tau_feet: torques about p_Fi [N m], shape (k, 3).
        z_ground: ground height [m].
        min_force: smallest total vertical force [N] for which a CoP is returned.
        foot_masses: mass below each sensor [kg], shape (k,); zeros if None.
        foot_coms: CoM of each of those masses [m], shape (k, 3); needed with foot_masses.
        g: gravity magnitude [m/s^2].

    Returns:
        ZMP [m], shape (3,).

    Raises:
        ModelError: the feet carry less than ``min_force`` vertically (no contact).
    """
    p_F = points(p_sensors, "p_sensors")
    f_F = points(f_feet, "f_feet", len(p_F))
    tau_F = points(tau_feet, "tau_feet", len(p_F))
    force = f_F.sum(axis=0)
    torque = (cross_rows(p_F, f_F) + tau_F).sum(axis=0)  # about the world origin
    if foot_masses is not None:
        masses = np.asarray(foot_masses, dtype=float).reshape(len(p_F))
        coms = points(foot_coms if foot_coms is not None else p_F, "foot_coms", len(p_F))
        weights = masses[:, None] * np.array([0.0, 0.0, -g])
        force = force - weights.sum(axis=0)  # the ground also carries the feet
        torque = torque - cross_rows(coms, weights).sum(axis=0)
    if force[2] < min_force:
        raise ModelError(
            f"total vertical foot force {force[2]:.3g} N < {min_force} N: no ground contact"
        )
    # Zero horizontal torque about (x, y, z_ground): tau - p x f = 0 in x and y.
    x = (z_ground * force[0] - torque[1]) / force[2]
    y = (z_ground * force[1] + torque[0]) / force[2]
    return np.array([x, y, z_ground])
