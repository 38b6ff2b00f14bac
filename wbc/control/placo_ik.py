"""Whole-body IK for the carry controller, solved by placo's ``KinematicsSolver``.

The IK runs on the *reference* model (as on HRP-2): it integrates its own
configuration from tick to tick, the feet held by hard frame tasks at their
planned poses, and the controller sends the resulting joint angles as targets
to the position-controlled joints. Tasks (soft ones weighted):

- ``left_sole`` / ``right_sole``: frame tasks (hard);
- ``com``: robot-CoM position (per-axis mask, for the waist-shift mode only ``z``);
- ``waist``: pelvis position in x, y (the paper's waist shift; weight 0 when unused);
- ``torso``, ``pelvis``: torso and pelvis orientations, upright;
- ``left_hand`` / ``right_hand``: grasp-point positions, the hand's palm normal (an axis
  of the grasp frame, ``palm_axis``) aligned with the direction into the box, and the
  grasp z axis (fingers to wrist) along a wrist direction;
- ``posture``: the nominal posture, weakly; a small velocity regularisation.

placo cannot add frames to its model after loading, so the robot file's
``extra_frames`` (e.g. the grasp points) are written into a copy of the URDF as
massless fixed links.
"""

from __future__ import annotations

import fnmatch
import tempfile
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import placo

from wbc.control.references import move_base
from wbc.errors import InfeasibleQP
from wbc.robot.model import Robot

SIDES = ("left", "right")


@dataclass
class IKWeights:
    """Weights of the soft tasks (dimensionless)."""

    com: float = 100.0
    waist: float = 0.0
    torso: float = 1.0
    pelvis: float = 0.0  # off: it did not help the walk with a box, and the lift got worse
    hands: float = 30.0
    palm_axis: float = 1.0
    wrist_axis: float = 0.5
    posture: float = 1e-2
    regularization: float = 1e-4


def joint_speeds(robot: Robot, patterns: dict[str, float]) -> dict[str, float]:
    """Speed bound [rad/s] by joint name: the first fnmatch pattern of ``patterns`` that
    matches it (joints that match none keep the URDF's)."""
    out: dict[str, float] = {}
    for joint in robot.joint_names:
        for pattern, speed in patterns.items():
            if fnmatch.fnmatchcase(joint, pattern):
                out[joint] = float(speed)
                break
    return out


def urdf_with_extra_frames(robot: Robot) -> Path:
    """A copy of the robot's URDF, next to it, with its extra frames as fixed links."""
    text = robot.urdf_path.read_text()
    links = []
    for name, extra in robot.config.extra_frames.items():
        if f'link name="{name}"' in text:
            continue
        xyz = " ".join(f"{v:.9g}" for v in extra.xyz)
        rpy = " ".join(f"{v:.9g}" for v in extra.rpy)
        links.append(
            f'<link name="{name}"/><joint name="{name}_fixed" type="fixed">'
            f'<parent link="{extra.parent}"/><child link="{name}"/>'
            f'<origin xyz="{xyz}" rpy="{rpy}"/></joint>'
        )
    text = text.replace("</robot>", "\n".join(links) + "\n</robot>")
    # Next to the original so relative mesh paths still resolve.
    with tempfile.NamedTemporaryFile(
        "w", suffix=".urdf", prefix=".wbc_", dir=robot.urdf_path.parent, delete=False
    ) as f:
        f.write(text)
    return Path(f.name)


class PlacoCarryIK:
    """The carry stack on placo.

    Args:
        robot: the Pinocchio robot (frames and nominal posture).
        dt: IK time step [s] (the control period).
        weights: soft-task weights.
    """

    def __init__(
        self,
        robot: Robot,
        dt: float,
        weights: IKWeights | None = None,
        palm_axis: dict[str, tuple[float, float, float]] | None = None,
        joint_speed: dict[str, float] | None = None,
    ) -> None:
        self.robot = robot
        axes = palm_axis or {side: (1.0, 0.0, 0.0) for side in SIDES}
        self.palm_axis_local = {side: np.asarray(axes[side], dtype=float) for side in SIDES}
        self.weights = weights or IKWeights()
        #: identified object (mass [kg], CoG in the left-hand frame [m]); see set_payload
        self._payload: tuple[float, np.ndarray] | None = None
        path = urdf_with_extra_frames(robot)
        try:
            self.pr = placo.RobotWrapper(str(path), placo.Flags.ignore_collisions)
        finally:
            path.unlink(missing_ok=True)
        names = list(self.pr.joint_names())
        if names != robot.joint_names:
            order = [names.index(n) for n in robot.joint_names]
        else:
            order = list(range(len(names)))
        self._order = np.array(order)
        self.frames = {
            role: robot.frame(role)
            for role in ("left_sole", "right_sole", "left_hand", "right_hand", "pelvis", "torso")
        }
        self.solver = self.pr.make_solver()
        self.solver.mask_fbase(False)
        self.solver.enable_joint_limits(True)
        self.solver.enable_velocity_limits(True)
        self.solver.dt = dt
        for name, speed in joint_speeds(robot, joint_speed or {}).items():
            self.pr.set_velocity_limit(name, speed)
        self.reset(robot.q_nominal)

    # -- configuration ------------------------------------------------------
    @property
    def q(self) -> np.ndarray:
        """Reference configuration, shape (nq,), in the robot's (Pinocchio) joint order."""
        q = np.array(self.pr.state.q, dtype=float)
        out = q.copy()
        out[7:] = q[7:][self._order]
        return out

    def reset(self, q: np.ndarray) -> None:
        """Restart from configuration ``q``, shape (nq,), and rebuild every task."""
        q_placo = np.array(q, dtype=float)
        q_placo[7 + self._order] = q[7:]
        self.pr.state.q = q_placo
        self.pr.state.qd = np.zeros(self.pr.model.nv)
        self.pr.update_kinematics()
        s, w, pr = self.solver, self.weights, self.pr
        s.clear()
        self.feet = {}
        for side in SIDES:
            frame = self.frames[f"{side}_sole"]
            task = s.add_frame_task(frame, pr.get_T_world_frame(frame))
            task.configure(f"{side}_sole", "hard", 1.0, 1.0)
            self.feet[side] = task
        self.com = s.add_com_task(pr.com_world())
        self.com.configure("com", "soft", w.com)
        self.waist = s.add_position_task(
            self.frames["pelvis"], pr.get_T_world_frame(self.frames["pelvis"])[:3, 3]
        )
        self.waist.configure("waist", "soft", max(w.waist, 1e-9))
        self.waist.mask.set_axises("xy")
        self.torso = s.add_orientation_task(self.frames["torso"], np.eye(3))
        self.torso.configure("torso", "soft", w.torso)
        # The pelvis upright too: alone, the torso task lets a deep squat leave the pelvis
        # pitched by ~45 deg with the torso joint at its limit, a posture it cannot walk from.
        self.pelvis = s.add_orientation_task(self.frames["pelvis"], np.eye(3))
        self.pelvis.configure("pelvis", "soft", max(w.pelvis, 1e-9))
        self.hands = {}
        self.palms = {}
        self.wrist_axes = {}
        for side in SIDES:
            frame = self.frames[f"{side}_hand"]
            task = s.add_position_task(frame, pr.get_T_world_frame(frame)[:3, 3])
            task.configure(f"{side}_hand", "soft", w.hands)
            self.hands[side] = task
            R = pr.get_T_world_frame(frame)[:3, :3]
            local = self.palm_axis_local[side]
            palm = s.add_axisalign_task(frame, local, R @ local)
            palm.configure(f"{side}_palm", "soft", 1e-9)
            self.palms[side] = palm
            wrist = s.add_axisalign_task(frame, np.array([0.0, 0.0, 1.0]), R[:, 2].copy())
            wrist.configure(f"{side}_wrist_axis", "soft", 1e-9)
            self.wrist_axes[side] = wrist
        self.posture = s.add_joints_task()
        nominal = self.robot.q_nominal[7:]
        self.posture.set_joints(
            {n: float(nominal[i]) for i, n in enumerate(self.robot.joint_names)}
        )
        self.posture.configure("posture", "soft", w.posture)
        s.add_regularization_task(w.regularization)

    def apply_weights(self) -> None:
        """Reconfigure the CoM, torso, pelvis and posture tasks with the current ``weights``.

        placo keeps the weight given at configure time, so without this a phase's overrides of
        these tasks had no effect (the hand tasks take theirs in :meth:`set_hand`)."""
        w = self.weights
        self.com.configure("com", "soft", w.com)
        self.torso.configure("torso", "soft", w.torso)
        self.pelvis.configure("pelvis", "soft", max(w.pelvis, 1e-9))
        self.posture.configure("posture", "soft", w.posture)

    def shift_base(self, d: np.ndarray, dyaw: float = 0.0, pivot: np.ndarray | None = None) -> None:
        """Move the reference model rigidly in the ground plane: turn by ``dyaw`` [rad] about
        the vertical through ``pivot`` [m], shape (2,) (default the origin), then translate by
        ``d`` [m], shape (2,). The joints stay as they are (the caller moves the targets
        the same way)."""
        q = np.array(self.pr.state.q, dtype=float).copy()
        q[:7] = move_base(q[:7], d, dyaw, pivot)
        self.pr.state.q = q
        self.pr.update_kinematics()

    # -- targets ------------------------------------------------------------
    def frame_pose(self, role: str) -> np.ndarray:
        """Current reference pose of a frame role, homogeneous, shape (4, 4)."""
        return np.array(self.pr.get_T_world_frame(self.frames[role]))

    def com_position(self) -> np.ndarray:
        """Reference robot CoM [m], shape (3,)."""
        return np.array(self.pr.com_world())

    def set_foot(self, side: str, T_world_sole: np.ndarray) -> None:
        self.feet[side].T_world_frame = T_world_sole

    def set_com(self, com: np.ndarray, axes: str = "xyz") -> None:
        """CoM target [m], shape (3,): the robot's, or the augmented CoM after set_payload."""
        com = np.asarray(com, dtype=float)
        if self._payload is not None:  # placo has no augmented CoM: robot-CoM target, eq. 16
            m_o, local = self._payload
            T = self.frame_pose("left_hand")
            p_o = T[:3, :3] @ local + T[:3, 3]
            com = ((self.robot.mass + m_o) * com - m_o * p_o) / self.robot.mass
        self.com.target_world = com
        self.com.mask.set_axises(axes)

    def set_payload(self, mass: float, point: np.ndarray) -> None:
        """Identified object: mass [kg] and CoG [m], shape (3,), in the world at the current
        reference, carried by the left hand from now on. ``mass <= 0`` removes it."""
        if mass <= 0.0:
            self._payload = None
            return
        T = self.frame_pose("left_hand")
        self._payload = (float(mass), T[:3, :3].T @ (np.asarray(point, dtype=float) - T[:3, 3]))

    def set_waist(self, xy: np.ndarray | None) -> None:
        """Pelvis target in x, y [m]; None switches the task off (weight ~0)."""
        if xy is None:
            self.waist.configure("waist", "soft", 1e-9)
            return
        target = self.frame_pose("pelvis")[:3, 3]
        target[:2] = xy
        self.waist.target_world = target
        self.waist.configure("waist", "soft", max(self.weights.waist, 1.0) * 100.0)

    def set_hand(
        self,
        side: str,
        position: np.ndarray,
        palm_normal: np.ndarray | None,
        wrist_axis: np.ndarray | None = None,
    ) -> None:
        """Grasp-point target [m], shape (3,); palm (grasp x axis) along ``palm_normal``;
        the grasp z axis (from the fingers to the wrist) along ``wrist_axis``."""
        self.hands[side].target_world = np.asarray(position, dtype=float)
        self.hands[side].configure(f"{side}_hand", "soft", self.weights.hands)
        if palm_normal is None:
            self.palms[side].configure(f"{side}_palm", "soft", 1e-9)
            self.wrist_axes[side].configure(f"{side}_wrist_axis", "soft", 1e-9)
            return
        self.palms[side].targetAxis_world = np.asarray(palm_normal, dtype=float)
        self.palms[side].configure(f"{side}_palm", "soft", self.weights.palm_axis)
        if wrist_axis is not None:
            self.wrist_axes[side].targetAxis_world = np.asarray(wrist_axis, dtype=float)
            self.wrist_axes[side].configure(f"{side}_wrist_axis", "soft", self.weights.wrist_axis)

    def follow_joints(self, values: dict[str, float] | None) -> None:
        """Hold the named joints at measured values [rad] (masked out of the IK), or release
        every held joint (``None``): arms under impedance control keep the reference model,
        and so its CoM, where the real arms are."""
        held: set[str] = getattr(self, "_held", set())
        if values is None:
            for name in held:
                self.solver.unmask_dof(name)
            self._held: set[str] = set()
            return
        model = self.robot.model
        for name, value in values.items():
            if name not in held:
                self.solver.mask_dof(name)
                held.add(name)
            j = 7 + self.robot.joint_index(name)
            eps = 1e-4  # inside the limits, or the hard limit rows make the QP infeasible
            lo, hi = model.lowerPositionLimit[j] + eps, model.upperPositionLimit[j] - eps
            self.pr.set_joint(name, float(np.clip(value, lo, hi)))
        self._held = held

    def solve(self) -> np.ndarray:
        """One IK step; returns the reference configuration, shape (nq,).

        Raises:
            InfeasibleQP: placo's QP failed (the reference stays where it was).
        """
        try:
            self.solver.solve(True)
        except RuntimeError as exc:
            raise InfeasibleQP(f"placo: {exc}") from exc
        self.pr.update_kinematics()
        return self.q
