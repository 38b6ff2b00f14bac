"""Whole-body IK for the carry controller on wbc's own task-priority solver (``wbc.ik``).

The same interface as :class:`~wbc.control.placo_ik.PlacoCarryIK` (the controller picks
one with ``controller.engine``), but a strict hierarchy instead of placo's hard + weighted
soft tasks. The stack is data, ``tasks/carry_control.yaml``:

- hard constraints: both soles (contacts moved each tick to the planned sole poses, the
  swing foot included), joint position and velocity limits, and the joints
  :meth:`WbcCarryIK.follow_joints` holds;
- level 0, balance: the CoM (the object-augmented CoM of eq. 16 once
  :meth:`WbcCarryIK.set_payload` gives an identified object);
- level 1: grasp-point positions, palm-normal and wrist-axis alignment (``axis_align``),
  torso and pelvis upright, waist xy, and the nominal posture and a damping as weak regularisers,
  weighted as placo's soft tasks.

Why: the arms and the posture can never pull the CoM off its target (the balance loop
relies on the CoM tracking the preview/stabilizer reference). The posture is not a third
level: measured, it then had no free dimension left (level 1 has rank 15 of 23 and its
active velocity limits are frozen for the levels below), the redundancy drifted, and the
undamped level 1 is near-singular (hands + torso with the CoM fixed), asking 3 rad/s of the
elbows for 1 mm of hand error; inside level 1 the posture damps those directions (see
``tasks/carry_control.yaml``). The weights of :class:`~wbc.control.placo_ik.IKWeights` are
applied each tick, so per-phase weights work; they trade tasks off inside level 1 only.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from wbc.control.placo_ik import SIDES, IKWeights
from wbc.control.references import move_base
from wbc.errors import InfeasibleQP, QPError
from wbc.ik import Stack, TaskPrioritySolver, load_stack
from wbc.ik.configuration import Configuration
from wbc.ik.constraint import Constraint, Equalities
from wbc.robot.model import Robot

#: Held joints are kept this far inside their limits [rad], so the limit rows stay feasible.
_HOLD_MARGIN = 1e-4
_ROLES = ("left_sole", "right_sole", "left_hand", "right_hand", "pelvis", "torso")


class HeldJoints(Constraint):
    """Joints fixed for this tick: ``v_j = 0`` (the controller sets their values in ``q``).

    Attributes:
        joints: indices into ``q[7:]`` of the held joints.
    """

    def __init__(self, name: str, robot: Robot) -> None:
        super().__init__(name)
        self.robot = robot
        self.joints: list[int] = []

    def compute(self, configuration: Configuration, dt: float) -> Equalities | None:
        if not self.joints:
            return None
        A = np.zeros((len(self.joints), configuration.nv))
        A[np.arange(len(self.joints)), 6 + np.asarray(self.joints)] = 1.0
        labels = [self.robot.joint_names[j] for j in self.joints]
        return Equalities(A, np.zeros(len(self.joints)), labels)


class WbcCarryIK:
    """The carry stack on ``wbc.ik`` (strict priorities), integrating its own reference.

    Args:
        robot: the Pinocchio robot (frames and nominal posture).
        dt: IK time step [s] (the control period).
        weights: task weights (only their ratios inside a level matter).
        palm_axis: per side, the palm normal in grasp-frame coordinates, shape (3,).
        stack: stack file (name in ``tasks/`` or path).
        solver: QP backend for the levels that need one.
    """

    def __init__(
        self,
        robot: Robot,
        dt: float,
        weights: IKWeights | None = None,
        palm_axis: dict[str, tuple[float, float, float]] | None = None,
        *,
        stack: str = "carry_control",
        solver: str = "proxqp",
    ) -> None:
        self.robot = robot
        self.dt = dt
        axes = palm_axis or {side: (1.0, 0.0, 0.0) for side in SIDES}
        self.palm_axis_local = {side: np.asarray(axes[side], dtype=float) for side in SIDES}
        self.weights = weights or IKWeights()
        self.stack_name = stack
        self.solver_name = solver
        self.frame_ids = {role: robot.frame_id(robot.frame(role)) for role in _ROLES}
        self.data = robot.new_data()
        self.reset(robot.q_nominal)

    # -- configuration ------------------------------------------------------
    @property
    def q(self) -> np.ndarray:
        """Reference configuration, shape (nq,)."""
        return self._q.copy()

    def reset(self, q: np.ndarray) -> None:
        """Restart from configuration ``q``, shape (nq,): targets and solver state rebuilt."""
        self._q = np.array(q, dtype=float)
        self._dirty = True
        self.stack: Stack = load_stack(self.stack_name, self.robot)
        #: task handles by name (looked up every tick; Stack.task is a linear search)
        self.tasks: dict[str, Any] = {t.name: t for t in self.stack.tasks}
        for side in SIDES:
            self.tasks[f"{side}_palm"].axis = self.palm_axis_local[side]
        self.held = HeldJoints("held_joints", self.robot)
        self.stack.constraints.append(self.held)
        old: TaskPrioritySolver | None = getattr(self, "solver", None)
        self.solver = TaskPrioritySolver(self.robot, self.stack, self.solver_name)
        self.solver.tags["engine"] = "wbc_carry"
        if old is not None:  # a QP recorder plugged in (wbc run --record-qp) survives a reset
            self.solver.recorder = old.recorder
            self.solver.tags.update(old.tags)
        self._waist_on = False
        self._palm_on = dict.fromkeys(SIDES, False)
        self._wrist_on = dict.fromkeys(SIDES, False)
        self._held_values: dict[int, float] = {}
        for side in SIDES:
            self.set_foot(side, self.frame_pose(f"{side}_sole"))
        self.set_com(self.com_position())

    def shift_base(self, d: np.ndarray, dyaw: float = 0.0, pivot: np.ndarray | None = None) -> None:
        """Move the reference model rigidly in the ground plane: turn by ``dyaw`` [rad] about
        the vertical through ``pivot`` [m], shape (2,) (default the origin), then translate by
        ``d`` [m], shape (2,). The joints stay as they are (the caller moves the targets
        the same way)."""
        q = self._q.copy()
        q[:7] = move_base(q[:7], d, dyaw, pivot)
        self._q = q
        self._dirty = True

    def _kinematics(self) -> pin.Data:
        if self._dirty:
            pin.framesForwardKinematics(self.robot.model, self.data, self._q)
            pin.centerOfMass(self.robot.model, self.data, self._q, False)
            self._dirty = False
        return self.data

    # -- targets ------------------------------------------------------------
    def frame_pose(self, role: str) -> np.ndarray:
        """Current reference pose of a frame role, homogeneous, shape (4, 4)."""
        return np.array(self._kinematics().oMf[self.frame_ids[role]].homogeneous)

    def com_position(self) -> np.ndarray:
        """Reference robot CoM [m], shape (3,)."""
        return np.array(self._kinematics().com[0])

    def set_foot(self, side: str, T_world_sole: np.ndarray) -> None:
        """Sole placement [m], homogeneous, shape (4, 4): a hard constraint."""
        contact: Any = self.stack.constraint("contact")
        contact.set_placement(self.frame_ids[f"{side}_sole"], pin.SE3(np.asarray(T_world_sole)))

    def set_com(self, com: np.ndarray, axes: str = "xyz") -> None:
        """CoM target [m], shape (3,), on the given axes: the robot's CoM, or the
        object-augmented CoM after :meth:`set_payload` with a positive mass."""
        task = self.tasks["com"]
        task.target = np.asarray(com, dtype=float)
        task.mask = [axis in axes for axis in "xyz"]

    def set_payload(self, mass: float, point: np.ndarray) -> None:
        """Identified object: mass [kg] and CoG [m], shape (3,), in the world at the current
        reference, carried by the left hand from now on. ``mass <= 0`` removes it."""
        payload = self.stack.payload
        if mass <= 0.0:
            payload.mass = 0.0
            return
        T = self._kinematics().oMf[self.frame_ids["left_hand"]]
        payload.mass = float(mass)
        payload.point = T.rotation.T @ (np.asarray(point, dtype=float) - T.translation)

    def set_waist(self, xy: np.ndarray | None) -> None:
        """Pelvis target in x, y [m]; None switches the task off."""
        if xy is None:
            self._waist_on = False
            return
        target = self.frame_pose("pelvis")[:3, 3]
        target[:2] = xy
        task = self.tasks["waist"]
        task.target = target
        self._waist_on = True

    def set_hand(
        self,
        side: str,
        position: np.ndarray,
        palm_normal: np.ndarray | None,
        wrist_axis: np.ndarray | None = None,
    ) -> None:
        """Grasp-point target [m], shape (3,); palm (``palm_axis``) along ``palm_normal``;
        the grasp z axis (from the fingers to the wrist) along ``wrist_axis``. A None
        ``palm_normal`` frees both axes; a None ``wrist_axis`` keeps the wrist task as is."""
        hand = self.tasks[f"{side}_hand"]
        hand.target = np.asarray(position, dtype=float)
        if palm_normal is None:
            self._palm_on[side] = self._wrist_on[side] = False
            return
        palm = self.tasks[f"{side}_palm"]
        palm.target = palm_normal
        self._palm_on[side] = True
        if wrist_axis is not None:
            wrist = self.tasks[f"{side}_wrist_axis"]
            wrist.target = wrist_axis
            self._wrist_on[side] = True

    def follow_joints(self, values: dict[str, float] | None) -> None:
        """Hold the named joints at measured values [rad] (fixed in the IK), or release
        every held joint (``None``): arms under impedance control keep the reference model,
        and so its CoM, where the real arms are."""
        if values is None:
            self._held_values.clear()
            self.held.joints = []
            return
        model = self.robot.model
        for name, value in values.items():
            j = self.robot.joint_index(name)
            lo = model.lowerPositionLimit[7 + j] + _HOLD_MARGIN
            hi = model.upperPositionLimit[7 + j] - _HOLD_MARGIN
            self._held_values[j] = float(np.clip(value, lo, hi))
        for j, value in self._held_values.items():
            self._q[7 + j] = value
        self.held.joints = sorted(self._held_values)
        self._dirty = True

    def _apply_weights(self) -> None:
        w = self.weights
        task = self.tasks.__getitem__
        task("com").weight = w.com
        task("torso").weight = w.torso
        task("pelvis").weight = w.pelvis
        task("waist").weight = 100.0 * max(w.waist, 1.0) if self._waist_on else 0.0
        for side in SIDES:
            task(f"{side}_hand").weight = w.hands
            task(f"{side}_palm").weight = w.palm_axis if self._palm_on[side] else 0.0
            task(f"{side}_wrist_axis").weight = w.wrist_axis if self._wrist_on[side] else 0.0
        task("posture").weight = w.posture
        task("damping").weight = w.regularization

    def solve(self) -> np.ndarray:
        """One IK step; returns the reference configuration, shape (nq,).

        Raises:
            InfeasibleQP: a level failed (the reference stays where it was).
        """
        self._apply_weights()
        try:
            v = self.solver.solve(self._q, self.dt)
        except InfeasibleQP:
            raise
        except QPError as exc:
            raise InfeasibleQP(f"wbc.ik: {exc}", level=exc.level) from exc
        self._q = pin.integrate(self.robot.model, self._q, v * self.dt)
        self._dirty = True
        return self.q
