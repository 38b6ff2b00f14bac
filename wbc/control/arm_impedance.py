"""Cartesian impedance of the arms while they hold the box, through position-controlled joints.

While grasping, each arm is driven by joint torques ``tau = g(q) + J^T w``: gravity of
the arm (RNEA at the measured configuration), and a wrench at the grasp point

``w = [K_t (p* - p) - D_t pdot + f_push n + f_load + K_m e_mid;  K_r e_R - D_r omega]``

with ``n`` the palm normal (into the box), ``f_push`` the squeeze force, ``f_load`` the
box's weight share measured by the wrist sensor (held up), ``e_R`` the misalignment of
the palm normal and wrist axis. Position-controlled joints realise it exactly by
``q* = q_measured`` and a feed-forward ``tau`` (the actuator is
``kp (q* - q) - kd qdot + tau_ff``). Soft along the palm normal (the squeeze force
rules; only the midpoint of the two palms, ``e_mid``, is held by a spring, so the pair
closes on the box wherever it is), stiff in the other directions (the box is lifted and
carried).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from wbc.models._common import cross3, norm
from wbc.robot.model import Robot
from wbc.scenario.model import ArmImpedanceConfig

SIDES = ("left", "right")


class ArmImpedance:
    """Joint torques of both arms for grasp-point impedance targets.

    Args:
        robot: the robot (grasp frames ``left_hand`` / ``right_hand``).
        gains: impedance gains: stiffness [N/m], [N m/rad], damping [N s/m], [N m s/rad]
            at the grasp point (the scenario's ``controller.arm_impedance``).
    """

    def __init__(
        self, robot: Robot, gains: ArmImpedanceConfig | None = None, n_torque_joints: int = 7
    ) -> None:
        self.robot = robot
        #: shoulder and elbow joints run in torque mode; the wrist stays position-controlled
        #: on the IK reference (it keeps the palm's orientation stiffly).
        self.n_torque_joints = n_torque_joints
        self.gains = gains or ArmImpedanceConfig()
        model = robot.model
        self.data = model.createData()
        torso_joint = model.frames[robot.frame_id(robot.frame("torso"))].parentJoint
        keep = set(model.supports[torso_joint])
        self.frame_ids: dict[str, int] = {}
        self.joints: dict[str, np.ndarray] = {}  # indices into q[7:] / v[6:]
        for side in SIDES:
            fid = robot.frame_id(robot.frame(f"{side}_hand"))
            self.frame_ids[side] = fid
            chain = [j for j in model.supports[model.frames[fid].parentJoint] if j not in keep]
            self.joints[side] = np.array([model.joints[j].idx_v - 6 for j in chain], dtype=int)

    def push_torques(
        self,
        q: np.ndarray,
        normals: dict[str, np.ndarray],
        f_push: float,
        push_offset: dict[str, np.ndarray],
    ) -> dict[str, np.ndarray]:
        """Arm joint torques [N m] that push each palm centre along its normal with
        ``f_push`` [N] (``J^T f``), for position-controlled arms."""
        model, data = self.robot.model, self.data
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        out = {}
        for side in SIDES:
            fid, idx = self.frame_ids[side], self.joints[side]
            J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            Ja = J[:, 6 + idx]
            r = data.oMf[fid].rotation.dot(push_offset[side])
            J_push = Ja[:3] - pin.skew(r).dot(Ja[3:])
            out[side] = J_push.T.dot(f_push * normals[side])
        return out

    def torques(
        self,
        q: np.ndarray,
        v: np.ndarray,
        targets: dict[str, np.ndarray],
        axes: dict[str, list[tuple[np.ndarray, np.ndarray]]],
        normals: dict[str, np.ndarray],
        f_push: float,
        f_load: dict[str, np.ndarray],
        free_normal: bool,
        hold_x: bool = True,
        push_offset: dict[str, np.ndarray] | None = None,
    ) -> dict[str, np.ndarray]:
        """Arm joint torques [N m] by side, each shape (len(joints[side]),).

        Args:
            q, v: measured configuration (nq,) and velocity (nv,).
            targets: grasp-point targets [m], shape (3,), by side.
            axes: per side, [(palm axis local, desired), (wrist axis local, desired)]: the palm
                normal is held softly (a pad pressed on a face aligns itself), the rotation
                about the normal by the wrist axis.
            normals: palm normals (into the box), world, shape (3,), by side.
            f_push: squeeze force along the normal [N].
            f_load: force the hand must add to hold the box up [N], shape (3,), by side.
            free_normal: no spring along the normal (the squeeze force alone acts).
            hold_x: with ``free_normal``, hold the tangent directions (False while the box
                still rests on its support: the hands then neither press it down nor push it
                along; friction alone holds them).
            push_offset: per side, where the squeeze force is applied, in the hand frame [m]
                (the palm centre): pushing through the contact face, not from behind it,
                keeps the palm from tipping onto an edge.
        """
        model, data, g = self.robot.model, self.data, self.gains
        tau_all = pin.rnea(model, data, q, np.zeros(model.nv), np.zeros(model.nv))[6:]
        pin.computeJointJacobians(model, data, q)
        pin.updateFramePlacements(model, data)
        frames = {s: data.oMf[self.frame_ids[s]].translation for s in SIDES}
        axis = normals["right"]  # common line of both palms (world)
        e_mid = float(
            (0.5 * (targets["left"] + targets["right"]) - 0.5 * (frames["left"] + frames["right"]))
            @ axis
        )
        out = {}
        for side in SIDES:
            fid, idx = self.frame_ids[side], self.joints[side]
            T = data.oMf[fid]
            J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
            Ja = J[:, 6 + idx]
            twist = Ja.dot(v[6 + idx])
            n = normals[side]
            err = targets[side] - T.translation
            e_n = float(err.dot(n))
            if free_normal:  # squeezing: the force sets the normal; height (and x) held
                tangent = err - e_n * n if hold_x else np.zeros(3)
                k_err = g.k_tangent * tangent
            else:
                k_err = g.k_tangent * (err - e_n * n) + g.k_normal * e_n * n
            force = k_err - g.d_linear * twist[:3]
            if free_normal:  # both palms free to close on the box, their midpoint held
                force += g.k_mid * e_mid * axis
            length = norm(force)
            if length > g.max_force:
                force *= g.max_force / length
            force += f_load[side] + (0.0 if push_offset is not None else f_push) * n
            (palm_local, palm_des), (wrist_local, wrist_des) = axes[side]
            e_tilt = cross3(T.rotation.dot(palm_local), palm_des)
            e_twist = float(cross3(T.rotation.dot(wrist_local), wrist_des).dot(n)) * n
            moment = g.k_tilt * e_tilt + g.k_twist * e_twist - g.d_rot * twist[3:]
            length = norm(moment)
            if length > g.max_moment:
                moment *= g.max_moment / length
            out[side] = tau_all[idx] + Ja.T.dot(np.concatenate((force, moment)))
            if f_push and push_offset is not None:
                r = T.rotation.dot(push_offset[side])
                J_push = Ja[:3] - pin.skew(r).dot(Ja[3:])
                out[side] += J_push.T.dot(f_push * n)
        return out
