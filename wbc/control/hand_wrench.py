"""The measured hand wrenches as external wrenches of the balance model (eqs. 9/10).

The gait plans the augmented CoM (eq. 16) of the robot and the object the controller
believes in (identified mass and CoG, or the measured load before the lift and while
setting down); the balance task turns it into a robot CoM, which is where the hands'
load is compensated. What the wrist sensors measure can differ from that model (the
identification still converging, the box moving in the grasp, the stand taking some of
the weight, a push on the box). By eqs. 9/10 a hand wrench shifts the ZMP of the robot's
own motion ``p̄_Z`` by

``p_Z - p̄_Z = [sum((z_H - z_Z) f_x + (x_Z - x_H) f_z) + sum tau_y] / (M g)``  (and in y),

so the ZMP shift of the measured wrenches minus that of the model's object (its weight and
its planned inertial force ``-m_o c''`` at its CoG: the walk's box accelerations are in the
plan already) is the shift nobody compensates. Moving the robot CoM by minus that
difference keeps the ZMP where the plan puts it. The load is counted once: the model's
part by the compensation, the rest here, and the DCM feedback compares the measured CoM
with the plan plus this offset.
"""

from __future__ import annotations

import numpy as np

from wbc.models._common import GRAVITY as G
from wbc.models._common import lowpass_alpha, norm
from wbc.models.zmp import zmp_shift_from_hand_load
from wbc.scenario.model import StabilizerConfig


def uncompensated_zmp_shift(
    robot_mass: float,
    zmp: np.ndarray,
    p_hands: np.ndarray,
    f_hands: np.ndarray,
    tau_hands: np.ndarray,
    object_mass: float,
    object_com: np.ndarray,
    object_acc: np.ndarray | None = None,
) -> np.ndarray:
    """ZMP shift [m], shape (2,), of the measured hand wrenches beyond the object model's.

    Args:
        robot_mass: M [kg], the robot with its hands (the wrenches are tared).
        zmp: the ZMP where the shifts are evaluated [m], shape (2,) or (3,) (z: ground).
        p_hands: wrist sensor points [m], shape (k, 3).
        f_hands: measured forces on the robot [N], shape (k, 3).
        tau_hands: measured torques about ``p_hands`` [N m], shape (k, 3).
        object_mass: m_o [kg] the compensation carries (0: none).
        object_com: its CoG [m], shape (3,).
        object_acc: its planned acceleration [m/s^2], shape (2,) or (3,) (None: at rest).
    """
    p_z = np.zeros(3)
    p_z[: len(zmp[:3])] = np.asarray(zmp, float)[:3]
    measured = zmp_shift_from_hand_load(p_z, robot_mass, p_hands, f_hands, tau_hands)
    acc = np.zeros(3)
    if object_acc is not None:
        a = np.asarray(object_acc, float)
        acc[: len(a)] = a
    f_model = -object_mass * (acc + np.array([0.0, 0.0, G]))
    model = zmp_shift_from_hand_load(p_z, robot_mass, [object_com], [f_model])
    return (measured - model)[:2]


class HandWrenchOffset:
    """Robot-CoM offset [m], shape (2,), against the uncompensated hand load: minus
    :func:`uncompensated_zmp_shift`, low-passed and bounded.

    Args:
        dt: control period [s].
        cutoff_hz: low-pass [Hz] (the set-down showed that a CoM target following the wrist
            load tick by tick closes a loop at the control rate).
        max_offset: bound of the offset's norm [m].
    """

    def __init__(self, dt: float, cutoff_hz: float, max_offset: float) -> None:
        self.alpha = lowpass_alpha(cutoff_hz, dt)
        self.max_offset = max_offset
        self.shift = np.zeros(2)  # [m] the raw uncompensated ZMP shift, this tick
        self.offset = np.zeros(2)  # [m]

    @classmethod
    def of(cls, st: StabilizerConfig, dt: float) -> HandWrenchOffset:
        """The one of a scenario's ``controller.stabilizer``, at control period ``dt`` [s]."""
        return cls(dt, st.hand_wrench_cutoff_hz, st.hand_wrench_max_offset)

    def update(self, shift: np.ndarray) -> np.ndarray:
        """One tick with the uncompensated ZMP shift [m], shape (2,); the offset [m]."""
        self.shift = np.asarray(shift, float)[:2].copy()
        self.offset = self.offset + self.alpha * (-self.shift - self.offset)
        length = norm(self.offset)
        if length > self.max_offset:
            self.offset *= self.max_offset / length
        return self.offset.copy()

    def fade(self) -> np.ndarray:
        """One tick without a held load: the offset decays through the low-pass."""
        return self.update(np.zeros(2))
