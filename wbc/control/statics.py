"""Inverse statics: the joint torques that hold a posture on its feet, with a load in the hands.

The robot in static equilibrium on its soles satisfies (floating base, ``nv`` rows)

``g(q) = J_L^T w_L + J_R^T w_R + J_h^T f_h + S^T tau``

with ``g`` the generalized gravity (Pinocchio's RNEA at zero velocity), ``w_L, w_R``
the ground wrenches on the soles and ``f_h`` the forces the box applies to the hands
(all world-aligned, at the frame origins: the duals of ``LOCAL_WORLD_ALIGNED``
Jacobians). The six base rows fix the sum of the sole wrenches; the split between the
feet follows ``share`` (the left foot's fraction of the weight, from the ZMP reference
between the feet: 0 or 1 in single support). Among the wrenches with the right sum, the
one of least ``sum ||w_i||^2 / share_i`` is taken, so a foot with no share carries none.

Joint-position controlled legs sag by ``tau / kp`` under load (3-4 cm at the swing foot
for Talos in single support with kp 3000 at the hip roll): the stance leg's swing foot
touches down early. Sending these torques as a feed-forward leaves the PD only the
dynamic error.

While walking, most of that dynamic error is the CoM's planned acceleration ``a``: the
LIPM accelerates the body at ``omega^2 (c - p)`` towards or away from the ZMP ``p``, and a
static feed-forward puts each stance sole's centre of pressure under the CoM instead of at
``p``. With ``com_acceleration`` the torques hold the posture under the equivalent gravity
``g - a``: the generalized force of ``-m a`` on every body (``m J_com^T a``, exact for a
uniform translational acceleration; the rotational terms are neglected) is added to
``g(q)``, so the sole wrenches sum to ``m (a - g)`` and their centre of pressure is the
planned ZMP.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbc.models._common import clamp
from wbc.robot.model import Robot

SIDES = ("left", "right")
_EPS = 1e-3  # share of a foot in the air: keeps the weighted problem well posed


def support_share(zmp: np.ndarray, left: np.ndarray, right: np.ndarray) -> float:
    """The left foot's fraction of the weight: the ZMP projected on the segment between
    the soles [0, 1] (xy positions [m], shape (2,))."""
    d = np.asarray(left, float)[:2] - np.asarray(right, float)[:2]
    n2 = float(d.dot(d))
    if n2 < 1e-12:
        return 0.5
    return float(clamp((np.asarray(zmp, float)[:2] - right[:2]).dot(d) / n2, 0.0, 1.0))


def standing_torques(
    robot: Robot,
    data: pin.Data,
    q: np.ndarray,
    share_left: float,
    hand_forces: dict[str, np.ndarray] | None = None,
    com_acceleration: np.ndarray | None = None,
) -> np.ndarray:
    """Joint torques [N m], shape (nv - 6,), holding configuration ``q`` (nq,) on the soles.

    Args:
        robot: the robot (frames ``left_sole``, ``right_sole``, ``left_hand``, ``right_hand``).
        data: Pinocchio data of ``robot.model`` (overwritten).
        q: configuration, shape (nq,).
        share_left: the left sole's fraction of the support [0, 1].
        hand_forces: force [N], shape (3,), applied *to* each hand by the load (the box's
            weight pulls down: negative z), by side; None: no load.
        com_acceleration: the CoM's planned acceleration [m/s^2], shape (3,) or (2,) (xy);
            None: static.
    """
    model = robot.model
    g = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv)).copy()
    if com_acceleration is not None:
        a = np.zeros(3)
        a[: len(com_acceleration)] = com_acceleration
        J_com = pin.jacobianCenterOfMass(model, data, q)
        g += robot.mass * J_com.T.dot(a)
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for side, f in (hand_forces or {}).items():
        J = pin.getFrameJacobian(model, data, robot.frame_id(robot.frame(f"{side}_hand")), frame)
        g -= J[:3].T.dot(np.asarray(f, float))
    J_feet = [
        pin.getFrameJacobian(model, data, robot.frame_id(robot.frame(f"{s}_sole")), frame)
        for s in SIDES
    ]
    share = clamp(share_left, 0.0, 1.0)
    weights = np.array([share + _EPS] * 6 + [1.0 - share + _EPS] * 6)
    A = np.concatenate(
        [J[:, :6].T for J in J_feet], axis=1
    )  # (6, 12): base rows of the sole wrenches
    AD = A * weights
    wrenches = weights * A.T.dot(np.linalg.solve(AD.dot(A.T), g[:6]))
    tau = g[6:].copy()
    for k, J in enumerate(J_feet):
        tau -= (
            J[:, 6:].T @ wrenches[6 * k : 6 * k + 6]
        )  # @: .dot sums these strided rows in another order
    return tau
