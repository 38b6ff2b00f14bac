"""The carry controller's whole-body IK: a phase's task stack, solved on a reference model.

The IK runs on the *reference* model (as on HRP-2): it integrates its own configuration
from tick to tick, and the controller sends the resulting joint angles to the
position-controlled joints. What is solved is a stack file of ``tasks/`` (the phase's
``stack:``, with the scenario's ``stack_override``): its levels, tasks, weights, gains and
hard constraints. The controller only sets targets, on tasks found by their **role** (their
name in the stack, :data:`TASK_ROLES`):

================  ==========================================================  ==========
role              what the controller sets                                    needed by
================  ==========================================================  ==========
``contact``       constraint: both soles' placements (the swing foot too)     every phase
``com``           the balance point: the robot's CoM, or the augmented CoM    every phase
                  (eq. 16) when the stack's ``com`` is ``augmented`` and the
                  controller gives the identified object as the payload
``left_hand``,    grasp-point positions                                       grasping
``right_hand``
``left_palm``,    palm normals into the box (weight 0 while no target)        grasping
``right_palm``
``*_wrist_axis``  the grasp z axis (fingers to wrist; weight 0 while none)    optional
``waist``         the pelvis in x, y (the paper's waist shift; weight 0       waist_shift
                  while none)
``torso``,        upright (targets from the file)                             optional
``pelvis``,
``posture``,
``damping``
``held_joints``   constraint: joints held at given values this tick           optional
================  ==========================================================  ==========

A stack that lacks a role a phase needs is an error when the scenario is loaded
(:func:`check_roles`). Two engines solve the same stack behind the one method
``solve(q, dt) -> v``: ``wbc`` (:class:`wbc.ik.TaskPrioritySolver`, strict levels) and
``placo`` (:class:`wbc.ik.placo_engine.PlacoEngine`, hard + weighted soft tasks), the
peer the benchmarks compare against.

A stack switch carries every target over by role and blends the weights of the tasks both
stacks share from the old values to the new over ``blend_s``; the reference configuration
is continuous across it (it is integrated, never reset).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import pinocchio as pin

from wbc.control.references import move_base, rot_z
from wbc.errors import ConfigError, InfeasibleQP, QPError
from wbc.ik import Stack, TaskPrioritySolver, load_stack
from wbc.ik.constraints import Contact, HeldJoints, SupportPolygon
from wbc.ik.placo_engine import PlacoEngine
from wbc.ik.stack import OVERRIDES
from wbc.ik.task import Task
from wbc.robot.model import Robot

SIDES = ("left", "right")
#: task roles the controller sets targets on (see the module doc)
TASK_ROLES = (
    "com",
    "left_hand",
    "right_hand",
    "left_palm",
    "right_palm",
    "left_wrist_axis",
    "right_wrist_axis",
    "torso",
    "pelvis",
    "waist",
    "posture",
    "damping",
)
#: tasks that count only while the controller gives them a target
SWITCHED = ("left_palm", "right_palm", "left_wrist_axis", "right_wrist_axis", "waist")
#: roles every phase needs
REQUIRED = ("com",)
#: roles a grasping phase needs
GRASP = ("left_hand", "right_hand", "left_palm", "right_palm")
ENGINES = ("wbc", "placo")
#: placo engine: the weight factor of level 0's tasks (soft there; the CoM at 1000 as in the
#: carry's placo tuning: at 100 its CoM lagged 4-5 cm behind a target with the box ahead)
PLACO_TOP_WEIGHT = 1000.0
#: held joints are kept this far inside their limits [rad], so the limit rows stay feasible
_HOLD_MARGIN = 1e-4
_FRAMES = ("left_sole", "right_sole", "left_hand", "right_hand", "pelvis", "torso")


#: roles whose error norms the log keeps every tick (all but the damping), and their units
LOGGED_ROLES = TASK_ROLES[:-1]
LOGGED_UNITS = ("m", "m", "m", "1", "1", "1", "1", "rad", "rad", "m", "rad")
#: levels whose residuals the log keeps
MAX_LEVELS = 3


@dataclass
class Diagnostics:
    """One tick of the IK, for the log: role error norms (shape (len(LOGGED_ROLES),), in
    LOGGED_UNITS, NaN where absent), level residuals (shape (MAX_LEVELS,), weighted rows'
    units [m/s, rad/s], NaN below the last level), the active hard rows' names."""

    errors: np.ndarray
    residuals: np.ndarray
    active: list[str]
    #: the priority level of each role of LOGGED_ROLES in the stack solved now (NaN: absent)
    levels: np.ndarray


class Engine(Protocol):
    """What solves a stack: one velocity per tick (``TaskPrioritySolver``, ``PlacoEngine``)."""

    def solve(self, q: np.ndarray, dt: float) -> np.ndarray:
        """Joint velocity [m/s, rad/s], shape (nv,), at configuration ``q``, shape (nq,)."""
        ...


@dataclass(frozen=True)
class StackChoice:
    """A stack file and the overrides merged into it (``{task: {key: value}}``), hashable:
    the overrides are kept as canonical JSON, so equal choices share one loaded stack."""

    name: str
    overrides: str = "{}"
    #: the mode of the stack's ``compensation:`` section applied (None: none)
    compensation: str | None = None

    @classmethod
    def of(
        cls,
        name: str,
        overrides: Mapping[str, Mapping[str, Any]] | None = None,
        compensation: str | None = None,
    ) -> StackChoice:
        return cls(name, json.dumps(overrides or {}, sort_keys=True), compensation)

    def override_dict(self) -> dict[str, dict[str, Any]]:
        out: dict[str, dict[str, Any]] = json.loads(self.overrides)
        return out


def load_carry_stack(robot: Robot, choice: StackChoice) -> Stack:
    """The stack of a phase, with its overrides; checks the contact role.

    Raises:
        ConfigError: the file or an override is invalid, or the stack has no ``contact``
            constraint on both soles (named with the file and the valid choices).
    """
    stack = load_stack(
        choice.name,
        robot,
        overrides=choice.override_dict() or None,
        compensation=choice.compensation,
    )
    contact = next((c for c in stack.constraints if c.name == "contact"), None)
    if not isinstance(contact, Contact):
        raise ConfigError(
            "the carry controller needs a 'contact' constraint (type contact) on both soles",
            file=stack.source,
            key="constraints",
            choices=[c.name for c in stack.constraints],
        )
    soles = {robot.frame_id(robot.frame(f"{s}_sole")) for s in SIDES}
    if {fid for _, fid in contact.frames} != soles:
        raise ConfigError(
            "the carry controller moves both soles: 'contact' needs frames [left_sole, right_sole]",
            file=stack.source,
            key="constraints.contact.frames",
        )
    return stack


def check_roles(stack: Stack, roles: tuple[str, ...], where: str) -> None:
    """Raise a :class:`ConfigError` naming the stack file, the missing roles and ``where``
    (the phase that needs them) if ``stack`` lacks a task role of ``roles``."""
    names = {t.name for t in stack.tasks}
    missing = [r for r in roles if r not in names]
    if missing:
        raise ConfigError(
            f"stack '{stack.name}' has no task {', '.join(missing)}, which {where} needs",
            file=stack.source,
            key="levels",
            choices=sorted(names),
        )


class CarryIK:
    """The phase's stack on the reference model, with targets set by role.

    Args:
        robot: the Pinocchio robot (frames and nominal posture).
        dt: IK time step [s] (the control period).
        stack: the first stack (file name in ``tasks/`` or path, and overrides).
        engine: ``"wbc"`` or ``"placo"``.
        palm_axis: per side, the palm normal in grasp-frame coordinates, shape (3,).
        solver: QP backend of wbc's cascade (``method: cascade`` stacks, conflict analysis).
        blend_s: [s] weights blend from the old stack's to the new at a switch (0: at once).
        loaded: stacks already loaded for these choices (:func:`check_scenario_stacks`'s),
            used instead of loading them again.
    """

    def __init__(
        self,
        robot: Robot,
        dt: float,
        stack: StackChoice,
        *,
        engine: str = "wbc",
        palm_axis: dict[str, tuple[float, float, float]] | None = None,
        solver: str = "proxqp",
        blend_s: float = 0.0,
        loaded: Mapping[StackChoice, Stack] | None = None,
    ) -> None:
        if engine not in ENGINES:
            raise ConfigError(f"unknown IK engine '{engine}'", key="engine", choices=ENGINES)
        self.robot = robot
        self.dt = dt
        self.engine_name = engine
        self.solver_name = solver
        self.blend_s = blend_s
        axes = palm_axis or {side: (1.0, 0.0, 0.0) for side in SIDES}
        self.palm_axis_local = {side: np.asarray(axes[side], dtype=float) for side in SIDES}
        self.frame_ids = {role: robot.frame_id(robot.frame(role)) for role in _FRAMES}
        self.data = robot.new_data()
        self._stacks: dict[StackChoice, tuple[Stack, Engine]] = {}
        self._loaded = dict(loaded or {})
        self._role_levels: dict[StackChoice, np.ndarray] = {}
        #: each stack's weights as its file (and overrides) give them
        self._file_weights: dict[StackChoice, dict[str, float]] = {}
        self._q = np.array(robot.q_nominal, dtype=float)
        self._dirty = True
        self._on: dict[str, bool] = dict.fromkeys(SWITCHED, False)
        self._weights_key: tuple[Any, ...] | None = None  # what the tasks' weights were set for
        self._held: dict[int, float] = {}
        self._joint_index = {name: j for j, name in enumerate(robot.joint_names)}
        self._hold_lo = np.asarray(robot.model.lowerPositionLimit[7:]) + _HOLD_MARGIN
        self._hold_hi = np.asarray(robot.model.upperPositionLimit[7:]) - _HOLD_MARGIN
        self._payload: tuple[float, np.ndarray] = (0.0, np.zeros(3))
        self._shift = np.zeros(3)
        self._blend: tuple[float, dict[str, float]] | None = None
        #: the torso's upright target while :meth:`set_lean` pitches it (None: not leaning yet)
        self._upright: np.ndarray | None = None
        self._time = 0.0
        self.recorder: Any = None
        #: the first failed solve: time, stack, message, conflicting rows, the levels and
        #: task errors of the tick before (written into metrics.json by the runner)
        self.first_failure: dict[str, Any] | None = None
        self.tags: dict[str, Any] = {}
        self.choice = stack
        self.stack, self.engine = self._get(stack)
        self.tasks: dict[str, Task] = {t.name: t for t in self.stack.tasks}
        for side in SIDES:
            self.set_foot(side, self.frame_pose(f"{side}_sole"))
        self.set_com(self.com_position())

    # -- stacks -------------------------------------------------------------
    def _get(self, choice: StackChoice) -> tuple[Stack, Engine]:
        cached = self._stacks.get(choice)
        if cached is None:
            stack = self._loaded.pop(choice, None) or load_carry_stack(self.robot, choice)
            for side in SIDES:
                palm = next((t for t in stack.tasks if t.name == f"{side}_palm"), None)
                if palm is not None:
                    palm.axis = self.palm_axis_local[side]  # type: ignore[attr-defined]
            engine: Engine
            if self.engine_name == "wbc":
                solver = TaskPrioritySolver(self.robot, stack, self.solver_name)
                solver.tags["engine"] = "wbc_carry"
                engine = solver
            else:  # level 0 soft, weighted far above the rest (hard, placo's QP had no
                # solution with the CoM, the feet and the joint limits all hard)
                engine = PlacoEngine(self.robot, stack, top_weight=PLACO_TOP_WEIGHT)
            cached = self._stacks[choice] = (stack, engine)
            self._file_weights[choice] = {t.name: float(t.weight) for t in stack.tasks}
        return cached

    def use_stack(self, choice: StackChoice, now: float = 0.0) -> None:
        """Solve ``choice`` from now on: targets, contacts, payload and held joints carried
        over by role; the weights of shared tasks blend over ``blend_s`` from the old ones."""
        if choice == self.choice:
            return
        old_weights = self._weights()
        old_tasks, old_stack = self.tasks, self.stack
        self.choice = choice
        self.stack, self.engine = self._get(choice)
        self.tasks = {t.name: t for t in self.stack.tasks}
        for name, task in self.tasks.items():
            before = old_tasks.get(name)
            if before is not None and type(before) is type(task):
                _copy_target(before, task)
        old_contact: Any = old_stack.constraint("contact")
        contact: Any = self.stack.constraint("contact")
        contact.placements = {fid: pin.SE3(T) for fid, T in old_contact.placements.items()}
        self.set_compensation(*self._payload, self._shift)
        self._apply_held()
        self._time = now
        if self.blend_s > 0.0:
            self._blend = (now, old_weights)

    def _weights(self) -> dict[str, float]:
        """The weight each task has now (a blend in progress included)."""
        return {name: self._weight(name) for name in self.tasks}

    def _weight(self, name: str) -> float:
        w = self._file_weights[self.choice][name]
        if name in self._on and not self._on[name]:
            w = 0.0
        if self._blend is not None:
            start, old = self._blend
            a = min(max((self._time - start) / self.blend_s, 0.0), 1.0)
            if a >= 1.0:
                self._blend = None
            elif name in old:
                w = (1.0 - a) * old[name] + a * w
        return w

    def _apply_weights(self) -> None:
        # the weights change only with the stack choice, a switch or a blend: skip the
        # tasks when none of them did since the last tick
        key = (self.choice, id(self._file_weights.get(self.choice)), tuple(self._on.items()))
        if self._blend is None and key == self._weights_key:
            return
        for name, task in self.tasks.items():
            task.weight = self._weight(name)
        self._weights_key = key

    # -- configuration ------------------------------------------------------
    @property
    def q(self) -> np.ndarray:
        """Reference configuration, shape (nq,)."""
        return self._q.copy()

    def shift_base(self, d: np.ndarray, dyaw: float = 0.0, pivot: np.ndarray | None = None) -> None:
        """Move the reference model rigidly in the ground plane: turn by ``dyaw`` [rad] about
        the vertical through ``pivot`` [m], shape (2,) (default the origin), then translate by
        ``d`` [m], shape (2,). The joints stay as they are (the caller moves the targets
        the same way)."""
        self._q[:7] = move_base(self._q[:7], d, dyaw, pivot)
        self._dirty = True

    def set_lean(self, pitch: float) -> None:
        """Pitch the ``torso`` orientation target ``pitch`` [rad] forward of upright (about
        its own lateral axis); 0 is the stack file's upright target, turned with the heading."""
        task: Any = self.tasks.get("torso")
        if task is None or getattr(task, "target", None) is None:
            return
        if self._upright is None:
            if pitch == 0.0:
                return
            self._upright = np.array(task.target)
        c, s = math.cos(pitch), math.sin(pitch)
        task.target = self._upright @ np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])

    def turn_upright(self, dyaw: float) -> None:
        """Turn the ``torso`` and ``pelvis`` orientation targets by ``dyaw`` [rad] about the
        world vertical (the body's heading when the robot turns; a stack's other tasks
        carry the targets over)."""
        R = rot_z(dyaw)
        if self._upright is not None:
            self._upright = R @ self._upright
        for role in ("torso", "pelvis"):
            task: Any = self.tasks.get(role)
            if task is not None and getattr(task, "target", None) is not None:
                task.target = R @ task.target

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
        contact.placements[self.frame_ids[f"{side}_sole"]] = pin.SE3(np.asarray(T_world_sole))

    def set_com(self, com: np.ndarray, axes: str = "xyz", offset: np.ndarray | None = None) -> None:
        """Balance target: the robot CoM at ``com`` [m], shape (3,), on the given axes, plus
        a feedback ``offset`` [m], shape (2,) or (3,), of the robot CoM.

        How the stack poses the compensation decides what ``com`` means (the controller does
        not branch on it): with an augmented ``com`` task and a payload
        (:meth:`set_compensation`) the augmented CoM (eq. 16) is put horizontally at ``com``
        (the robot CoM at ``com``'s height); with a ``waist_shift`` task the target is offset
        by the waist shift; else the robot CoM is put at ``com``.
        """
        task: Any = self.tasks["com"]
        task.target, task.offset = self._balance_target(task, com, offset)
        task.mask = [axis in axes for axis in "xyz"]

    def robot_com_target(self) -> np.ndarray:
        """The robot CoM [m], shape (3,), that the balance task asks for now."""
        task: Any = self.tasks["com"]
        return self._robot_com(task, task.target, task.offset)

    def robot_com_for(self, com: np.ndarray) -> np.ndarray:
        """The robot CoM [m], shape (3,), that :meth:`set_com` with ``com`` and no offset
        would ask for under the current compensation; nothing is set."""
        task: Any = self.tasks["com"]
        return self._robot_com(task, *self._balance_target(task, com, None))

    def _balance_target(
        self, task: Any, com: np.ndarray, offset: np.ndarray | None
    ) -> tuple[np.ndarray, np.ndarray]:
        """The balance task's target and offset [m], shape (3,) each, for :meth:`set_com`."""
        target = np.array(com, dtype=float)
        feedback = np.zeros(3)
        if offset is not None:
            feedback[: len(offset)] = offset
        m, p = self._compensation_mass_point(task)
        M = self.robot.mass
        if m > 0.0:  # augmented: robot CoM at ((M + m) t - m p) / M horizontally, at t_z
            target[:2] += feedback[:2] * M / (M + m)
            target[2] = (M * (target[2] + feedback[2]) + m * p[2]) / (M + m)
        else:
            target += feedback
        shift = self._shift if getattr(task, "waist_shift", False) else np.zeros(3)
        return target, shift

    def _robot_com(self, task: Any, target: np.ndarray, offset: np.ndarray) -> np.ndarray:
        """The robot CoM [m], shape (3,), of the balance task's target and offset."""
        aim = target + offset
        m, p = self._compensation_mass_point(task)
        if m <= 0.0:
            return np.array(aim, dtype=float)
        M = self.robot.mass
        return np.asarray(((M + m) * aim - m * p) / M, dtype=float)

    def _compensation_mass_point(self, task: Any) -> tuple[float, np.ndarray]:
        """The payload the balance task augments its CoM with (0 if it does not)."""
        if not getattr(task, "augmented", False):
            return 0.0, np.zeros(3)
        return self._payload

    def set_compensation(self, mass: float, point: np.ndarray, shift: np.ndarray) -> None:
        """The held object as the controller estimates it, and the waist shift: mass [kg]
        and CoG [m], shape (3,), in the world (where the hands hold it: fixed while the
        body moves under it), and the waist shift of eqs. 12-13 [m], shape (3,). The stack
        decides which of them the balance task uses (its ``compensation:`` section)."""
        self._payload = (float(max(mass, 0.0)), np.array(point, dtype=float))
        self._shift = np.array(shift, dtype=float)
        self.stack.payload.mass = self._payload[0]
        self.stack.payload.point = self._payload[1].copy()
        self.stack.payload.frame_id = None

    def set_support(self, sides: tuple[str, ...]) -> None:
        """The soles in contact now (the gait's contact schedule): the ``support_polygon``
        constraint, if the stack has one, keeps the (augmented) CoM over their hull."""
        polygon: Any = next(
            (c for c in self.stack.constraints if isinstance(c, SupportPolygon)), None
        )
        if polygon is not None:
            polygon.in_contact = [self.frame_ids[f"{s}_sole"] for s in sides]

    def set_waist(self, xy: np.ndarray | None) -> None:
        """Pelvis target in x, y [m]; None switches the task off."""
        if "waist" not in self.tasks or xy is None:
            self._on["waist"] = False
            return
        target = self.frame_pose("pelvis")[:3, 3]
        target[:2] = xy
        task: Any = self.tasks["waist"]
        task.target = target
        self._on["waist"] = True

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
        hand: Any = self.tasks.get(f"{side}_hand")
        if hand is not None:
            hand.target = np.asarray(position, dtype=float)
        palm_role, wrist_role = f"{side}_palm", f"{side}_wrist_axis"
        if palm_normal is None:
            self._on[palm_role] = self._on[wrist_role] = False
            return
        palm: Any = self.tasks.get(palm_role)
        if palm is not None:
            palm.target = palm_normal
            self._on[palm_role] = True
        wrist: Any = self.tasks.get(wrist_role)
        if wrist_axis is not None and wrist is not None:
            wrist.target = wrist_axis
            self._on[wrist_role] = True

    def follow_joints(self, values: dict[str, float] | None) -> None:
        """Hold the named joints at measured values [rad] (fixed in the IK), or release
        every held joint (``None``): arms under impedance control keep the reference model,
        and so its CoM, where the real arms are."""
        if values is None:
            self._held.clear()
        else:
            index, lo, hi = self._joint_index, self._hold_lo, self._hold_hi
            for name, value in values.items():
                j = index[name] if name in index else self.robot.joint_index(name)
                v = float(min(max(value, lo[j]), hi[j]))
                self._held[j] = v
                self._q[7 + j] = v
            self._dirty = True
        self._apply_held()

    def _apply_held(self) -> None:
        held = next((c for c in self.stack.constraints if isinstance(c, HeldJoints)), None)
        if held is not None:
            joints = sorted(self._held)
            if joints != held.joints:
                held.joints = joints
        elif self._held:
            raise ConfigError(
                "the controller holds joints but the stack has no held_joints constraint",
                file=self.stack.source,
                key="constraints",
            )

    # -- solve ----------------------------------------------------------------
    def solve(self, now: float | None = None) -> np.ndarray:
        """One IK step at time ``now`` [s] (for a weight blend); returns the reference
        configuration, shape (nq,).

        Raises:
            InfeasibleQP: the solve failed (the reference stays where it was).
        """
        if now is not None:
            self._time = now
        self._apply_weights()
        solver = self.engine
        if isinstance(solver, TaskPrioritySolver) and self.recorder is not None:
            solver.recorder = self.recorder
            solver.tags.update(self.tags)
        try:
            v = solver.solve(self._q, self.dt)
        except InfeasibleQP as exc:
            self._note_failure(exc)
            raise
        except QPError as exc:
            self._note_failure(exc)
            raise InfeasibleQP(f"{self.engine_name}: {exc}", level=exc.level) from exc
        except RuntimeError as exc:  # placo
            self._note_failure(exc)
            raise InfeasibleQP(f"{self.engine_name}: {exc}") from exc
        self._q = pin.integrate(self.robot.model, self._q, v * self.dt)
        self._dirty = True
        return self.q

    def diagnostics(self) -> Diagnostics:
        """What the last solve did, for the log and the viewer (wbc engine; NaN and none
        for placo): the error norm of each role of :data:`LOGGED_ROLES` (NaN if the stack
        lacks it or it is off), each level's residual, the active hard rows' names."""
        errors = np.full(len(LOGGED_ROLES), np.nan)
        residuals = np.full(MAX_LEVELS, np.nan)
        active: list[str] = []
        levels_of = self._role_levels.get(self.choice)
        if levels_of is None:
            by_name = {t.name: k for k, lv in enumerate(self.stack.levels) for t in lv}
            levels_of = np.array([by_name.get(r, np.nan) for r in LOGGED_ROLES], dtype=float)
            self._role_levels[self.choice] = levels_of
        engine = self.engine
        if isinstance(engine, TaskPrioritySolver):
            by_task = engine.task_errors()
            for i, role in enumerate(LOGGED_ROLES):
                if role in by_task and self._on.get(role, True):
                    errors[i] = by_task[role]
            levels = engine.levels
            for k, lv in enumerate(levels[:MAX_LEVELS]):
                residuals[k] = lv.residual
            # the rows active at the solution (one DAQP solve: the same for every level)
            active = list(dict.fromkeys(name for lv in levels for name in lv.active))
        return Diagnostics(errors, residuals, active, levels_of)

    @property
    def relaxable_levels(self) -> int:
        """How many of the lowest levels a failed solve may drop (placo: none, it solves
        one weighted QP)."""
        if self.engine_name != "wbc":
            return 0
        return max(len(self.stack.levels) - 1, 0)

    def _note_failure(self, exc: Exception) -> None:
        """Keep the first failed tick's report (:attr:`first_failure`)."""
        if self.first_failure is not None:
            return
        engine = self.engine
        levels = engine.levels if isinstance(engine, TaskPrioritySolver) else None
        self.first_failure = {
            "time_s": self._time,
            "stack": self.stack.name,
            "stack_file": self.stack.source,
            "engine": self.engine_name,
            "message": str(exc),
            "conflicts": list(getattr(exc, "conflicts", [])),
            "level": getattr(exc, "level", None),
            "levels_before": None
            if levels is None
            else [
                {"level": lv.level, "residual": lv.residual, "active": lv.active} for lv in levels
            ],
            "task_errors_before": {}
            if not isinstance(self.engine, TaskPrioritySolver)
            else self.engine.task_errors(),
        }

    def report(self) -> Any:
        """The wbc engine's last report (levels, task errors), None for placo."""
        return self.engine.report() if isinstance(self.engine, TaskPrioritySolver) else None


def _copy_target(src: Task, dst: Task) -> None:
    """Carry a task's run-time target over to the same role of another stack (masks stay
    the file's: the controller sets the CoM's every tick)."""
    value = getattr(src, "target", None)
    if value is not None:
        dst.target = value.copy()  # type: ignore[attr-defined]


#: actions that hold or move the box with the palms pressed on it
_GRASP_ACTIONS = ("approach", "squeeze", "lift", "place", "release")


def phase_stack(scenario: Any, index: int) -> StackChoice:
    """Phase ``index``'s stack: its ``stack`` file with ``controller.stack_override`` and the
    phase's ``stack_override`` merged (the phase's keys win)."""
    phase = scenario.phases[index]
    merged: dict[str, dict[str, Any]] = {
        k: dict(v) for k, v in scenario.controller.stack_override.items()
    }
    for task, keys in phase.stack_override.items():
        merged.setdefault(task, {}).update(keys)
    return StackChoice.of(phase.stack, merged, scenario.controller.compensation.value)


def check_scenario_stacks(
    scenario: Any, robot: Robot
) -> tuple[list[StackChoice], dict[StackChoice, Stack]]:
    """Every phase's stack, loaded once and checked for the roles its action needs: the
    phases' choices and the loaded stacks (for :class:`CarryIK`'s ``loaded``).

    Raises:
        ConfigError: a stack file or override is invalid, or a stack lacks a role: named
            with the scenario file, the phase's ``stack`` key and the stack file.
    """
    choices = [phase_stack(scenario, i) for i in range(len(scenario.phases))]
    carries = any(p.action.value in _GRASP_ACTIONS for p in scenario.phases)
    loaded: dict[StackChoice, Stack] = {}
    for i, (phase, choice) in enumerate(zip(scenario.phases, choices, strict=True)):
        key = f"phases[{i}].stack"
        try:
            stack = loaded.get(choice) or load_carry_stack(robot, choice)
        except ConfigError as exc:
            if exc.file in (None, OVERRIDES):  # an override's error: where it was written
                rest = (exc.key or "").removeprefix("override.")
                key_o = f"phases[{i}].stack_override" + (f".{rest}" if rest else "")
                raise ConfigError(
                    exc.reason, file=scenario.source, key=key_o, choices=exc.choices
                ) from None
            raise
        loaded[choice] = stack
        roles: tuple[str, ...] = REQUIRED
        if phase.action.value in _GRASP_ACTIONS:
            roles = (*roles, *GRASP)
        elif carries:  # the box is held between the grasp phases
            roles = (*roles, "left_hand", "right_hand")
        try:
            check_roles(stack, roles, f"phase '{phase.name}' (action {phase.action.value})")
        except ConfigError as exc:
            raise ConfigError(
                f"{exc.reason} (stack file {stack.source})",
                file=scenario.source,
                key=key,
                choices=exc.choices,
            ) from None
    return choices, loaded
