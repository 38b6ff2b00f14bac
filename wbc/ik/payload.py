"""The held object as the controller estimates it, and the object-augmented CoM.

Harada et al. (eq. 16): with an object of mass ``m_o`` [kg] whose CoG is at
``p_o`` [m], the augmented CoM is ``p~_G = (M p_G + m_o p_o) / (M + m_o)``,
``M`` the robot mass. ``p_o`` may be fixed to a frame (the hands move it) or to
the world. The controller sets mass and point at run time (mass estimation).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from wbc.ik.configuration import Configuration


@dataclass
class Payload:
    """Estimated held object, set at run time by the controller.

    Attributes:
        mass: object mass [kg], >= 0 (0: no object).
        point: object CoG [m], shape (3,), in ``frame`` coordinates (world if frame_id is None).
        frame_id: Pinocchio frame the CoG is fixed to, or None for a world-fixed point.
    """

    mass: float = 0.0
    point: np.ndarray = field(default_factory=lambda: np.zeros(3))
    frame_id: int | None = None


def augmented_com(
    configuration: Configuration, payload: Payload | None
) -> tuple[np.ndarray, np.ndarray]:
    """Augmented CoM [m] (shape (3,)) and its Jacobian (shape (3, nv)); the plain CoM if no mass."""
    c, Jc = configuration.com(), configuration.com_jacobian()
    if payload is None or payload.mass <= 0.0:
        return c, Jc
    M = configuration.robot.mass
    m_o = payload.mass
    if payload.frame_id is None:
        p_o = np.asarray(payload.point, dtype=float)
        J_o = None
    else:
        T = configuration.T_world_frame(payload.frame_id)
        R = T.rotation
        lever = R.dot(np.asarray(payload.point, dtype=float))
        p_o = T.translation + lever
        J = configuration.frame_jacobian(payload.frame_id)
        # velocity of a point fixed to the frame: v + w x (R l) = v - [R l]x w
        J_o = J[:3] - pin.skew(lever).dot(J[3:])
    total = M + m_o
    c_aug = (M * c + m_o * p_o) / total
    J_aug = (M / total) * Jc if J_o is None else (M * Jc + m_o * J_o) / total
    return c_aug, J_aug
