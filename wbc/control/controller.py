"""The carry controller: sensors -> estimation -> phase references -> compensation and
stabilizer -> whole-body IK -> joint targets.

One :meth:`CarryController.tick` per control period. It reads only
:class:`~wbc.sim.sensors.SensorReadings` (wrist and ankle F/T, IMU, encoders,
base pose from the free joint as a stand-in for a state estimator) and the
perceived box pose and size; never the simulator's object mass, CoG or
contact forces.

The controller owns the state: the references, the estimator, the IK and the modes
(:mod:`wbc.control.modes`). The phase behaviours (:mod:`wbc.control.phases`) read a
:class:`~wbc.control.phase_io.PhaseView` and return a
:class:`~wbc.control.phase_io.Command`, which :meth:`CarryController._apply` applies;
what a tick computed is :attr:`CarryController.output`
(:class:`~wbc.control.tick_output.TickOutput`), what the run did
:meth:`CarryController.outcome`.
"""

from __future__ import annotations

import fnmatch
import time
from typing import Any

import numpy as np
import pinocchio as pin

from wbc.control.arm_impedance import ArmImpedance
from wbc.control.carry_ik import CarryIK, StackChoice, check_scenario_stacks
from wbc.control.dcm import DcmFeedback
from wbc.control.effort import EffortFit
from wbc.control.estimation import Estimator
from wbc.control.filters import FallingLowPass
from wbc.control.foot_damping import FootDamping, FootDampingGains
from wbc.control.hand_wrench import HandWrenchOffset, uncompensated_zmp_shift
from wbc.control.modes import (
    ArmsHeld,
    Carried,
    LiftRefused,
    Load,
    Modes,
    SettingDown,
    Unloading,
    hand_over,
)
from wbc.control.phase_io import Body, Command, Estimates, PhaseView, walk_height
from wbc.control.phases import Behaviour, make_behaviour
from wbc.control.references import SIDES, References, move_point, ramp, rot_z
from wbc.control.squeeze import SqueezeGains
from wbc.control.stabilizer import ZmpStabilizer
from wbc.control.statics import standing_torques, support_share
from wbc.control.tick_output import Outcome, TickOutput
from wbc.control.walking import CarryWalk, body_pose, yaw_of
from wbc.faults.recovery import QPFailureConfig, QPFailurePolicy, without_lowest_levels
from wbc.models._common import GRAVITY as G
from wbc.models._common import ModelError, clamp, norm
from wbc.models.compensation import Compensation, WaistShiftCompensator
from wbc.models.load_limit import check_lift
from wbc.robot.config import WRIST_PITCH
from wbc.robot.model import Robot
from wbc.scenario.conditions import PhaseStatus, evaluate
from wbc.scenario.model import Action, Scenario
from wbc.sim.command import JointCommand
from wbc.sim.sensors import SensorReadings

#: phases that start by moving the references onto the measured feet (controller.reanchor)
_REANCHOR_ACTIONS = (Action.WALK, Action.PLACE, Action.STEP_BACK)
#: The hand-over (``controller.handover``). [m] the palms' rise over their height at the
#: lift's start that latches the box off its stand (the load is commanded up, so a pause of
#: its rise proves nothing); [N] how far the commanded load (both hands) may lead the
#: measured one; [N] the bound of each hand's force correction; [s] over which the
#: correction and the tangent springs' anchor fade out once the box is off.
HANDOVER_RISE = 0.003
HANDOVER_LEAD = 15.0
HANDOVER_FORCE_MAX = 60.0
HANDOVER_FADE_S = 1.0


def squeeze_needed(mass: float, offset: np.ndarray, normal: np.ndarray, cfg: SqueezeGains) -> float:
    """Squeeze per hand [N] that holds a box of ``mass`` [kg] by friction: ``safety * m g (1 +
    |d| / pad_radius) / (2 friction)``, ``d`` the CoG's ``offset`` [m], shape (3,), from the
    grasp across the palm ``normal`` (its torque about the normal is resisted by the pads'
    spread)."""
    d = np.asarray(offset, dtype=float)
    n = np.asarray(normal, dtype=float)
    lever = 1.0 + norm(d - (d @ n) * n) / cfg.pad_radius
    return float(cfg.safety * mass * G * lever / (2.0 * cfg.friction))


class CarryController:
    """Runs a scenario's phases on a robot, from sensor readings to joint targets.

    Args:
        robot: the Pinocchio robot.
        scenario: the validated scenario (``controller``, ``phases``, ``perception``).
        perceived_box: nominal box centre [m] and size [m] (the task's perception input).
        place_position: where the box centre should be put [m], shape (3,).
    """

    def __init__(
        self,
        robot: Robot,
        scenario: Scenario,
        perceived_box: tuple[np.ndarray, np.ndarray] | None,
        place_position: np.ndarray | None,
    ) -> None:
        cfg = scenario.controller
        self.robot = robot
        self.config = scenario
        self.dt = 1.0 / cfg.rate_hz
        palm = robot.config.palm  # the hands' squeezing faces (robots/<robot>.yaml)
        palm_axes = {"left": palm.left_axis, "right": palm.right_axis} if palm else None
        #: [m] of the squeezing face from the grasp point along its normal
        self.palm_depth = palm.depth if palm is not None else 0.0
        #: each phase's stack (file and overrides), checked for the roles its action needs
        self.stacks, loaded = check_scenario_stacks(scenario, robot)
        self.ik = CarryIK(
            robot,
            self.dt,
            self.stacks[0] if self.stacks else StackChoice.of("carry"),
            engine=cfg.engine,
            palm_axis=palm_axes,
            solver=cfg.solver,
            blend_s=cfg.weight_blend_s,
            loaded=loaded,
        )
        self.estimator = Estimator(robot, self.dt, cfg.ft.cutoff_hz, cfg.identification)
        self.estimator.model_blend_s = cfg.identified_blend_s
        self.stabilizer = ZmpStabilizer(cfg.stabilizer, self.dt)
        self.waist = WaistShiftCompensator(robot.mass, self.dt, cutoff=2.0)
        self.perceived_box = perceived_box
        self.place_position = place_position if place_position is not None else np.zeros(3)
        self.data = robot.new_data()  # the measured state (encoders + base pose), each tick
        #: the hands' and soles' frame indices, by role
        self._frame_ids = {
            f"{s}_{part}": robot.frame_id(robot.frame(f"{s}_{part}"))
            for s in SIDES
            for part in ("hand", "sole")
        }
        self._ff_data = robot.new_data()  # the feed-forward's, at the IK's reference q
        self.com_nominal = self.ik.com_position()
        self.hand_nominal = {s: self.ik.frame_pose(f"{s}_hand")[:3, 3].copy() for s in SIDES}
        feet = {s: self.ik.frame_pose(f"{s}_sole") for s in SIDES}
        self.refs = References(
            feet=feet,
            balance_xy=self.com_nominal[:2].copy(),
            com_z=float(self.com_nominal[2]),
            zmp_ref=self.com_nominal[:2].copy(),
            hand_free={s: p.copy() for s, p in self.hand_nominal.items()},
        )
        self.support_nominal = self.refs.support_centre()
        #: the grasp, the arms, the load on the compensation, a refused lift (modes.py)
        self.modes = Modes()
        self._box_blend: tuple[float, np.ndarray] | None = None
        self._f_load = 0.0  # [N] the load each hand is assumed to carry (load_rise_rate)
        self._f_load_time = float("nan")  # [s] the tick it was computed at
        #: the IK's hand targets [m] by side, rate-limited (None: restart from the references)
        self.ik_hand: dict[str, np.ndarray] | None = None
        self.walk_plan: CarryWalk | None = None
        self.phases = list(scenario.phases)
        self.index = -1
        self.behaviour: Behaviour | None = None
        self.phase_start = 0.0
        self.status = PhaseStatus()
        self.completed: list[str] = []
        self.failed: str | None = None
        self.readings: SensorReadings | None = None
        #: the last tick's output (None before the first tick)
        self.output: TickOutput | None = None
        self.com_target = self.com_nominal.copy()
        self.waist_offset = np.zeros(3)
        self.com_integral = np.zeros(2)
        self._compensating_since: float | None = None  # [s] when the compensation began
        # the hand-over (controller.handover): the tangent springs' anchor [m] by side; the
        # palms' height at the lift's start [m] and whether they have risen since; when the
        # box was first off its stand [s] (the anchor and the force correction fade from
        # then); the last commanded mass [kg] and its time [s]; the wrist-force correction [N]
        # by side; the compensated load [N], rising at most at load_rise_rate
        self._hold_offset: dict[str, np.ndarray] | None = None
        self._handover_z0: float | None = None
        self._handover_risen = False
        self._off_since: float | None = None
        self._handover_mass: tuple[float, float] | None = None
        self._force_integral: dict[str, np.ndarray] | None = None
        self._comp_load = 0.0
        self.dcm: DcmFeedback | None = None  # with stabilizer.dcm_gain > 0
        ratio = robot.config.balance.effort_ratio if cfg.effort.ratio is None else cfg.effort.ratio
        self.effort = EffortFit(robot, cfg.effort, ratio, self.dt)  # the held box brought in
        self._effort_moving = False
        self.squeeze_limit = float("inf")  # [N] per hand, what the arms can squeeze
        self._bound_time: float | None = None
        self._dcm_weight = 0.0  # 0 -> 1 while walking (see _dcm_offset)
        #: controller.squeeze, its robot-specific values the robot file's (squeeze:)
        self.squeeze = SqueezeGains.of(cfg.squeeze, robot.config.squeeze)
        self.f_squeeze_des = self.squeeze.force  # [N] per hand
        self.f_integral = 0.0  # [N]
        self.f_squeeze = 0.0  # [N] commanded push per hand
        gains = FootDampingGains.of(cfg.stabilizer, robot.config.balance)
        self.foot_damping = FootDamping(robot, self.dt, gains)
        #: the robot-CoM offset against the hand load the compensation does not carry
        self.hand_wrench = HandWrenchOffset.of(cfg.stabilizer, self.dt)
        self.impedance = ArmImpedance(robot, cfg.arm_impedance, cfg.arm_torque_joints)
        #: an infeasible or failed IK solve: relax the lowest levels (wbc engine), else hold the
        #: last reference (up to 50 ticks, then the run ends as a failure), every event logged
        self.qp_policy: QPFailurePolicy[np.ndarray] = QPFailurePolicy(
            QPFailureConfig(max_relaxed_levels=self.ik.relaxable_levels)
        )
        self.reanchor_shifts: list[np.ndarray] = []  # [m, m, rad] of each reanchor(), (3,)
        self._q_ref_prev: np.ndarray | None = None
        self.hand_measured = {s: p.copy() for s, p in self.hand_nominal.items()}
        #: Grasp z axis (fingers -> wrist) while holding: wrist behind and above the fingers,
        #: so the forearm stays clear of the box.
        pitch = cfg.wrist_pitch
        if pitch is None:  # the robot's (robots/<robot>.yaml palm.wrist_pitch)
            pitch = palm.wrist_pitch if palm is not None else WRIST_PITCH
        self.wrist_axis = np.array([-np.cos(pitch), 0.0, np.sin(pitch)])
        # the joints whose targets get the gravity feed-forward: the robot file's patterns
        patterns = robot.config.gravity_feedforward_joints
        self._ff_mask = np.array(
            [any(fnmatch.fnmatchcase(j, p) for p in patterns) for j in robot.joint_names]
        )
        rc = robot.config
        #: the robot's constants the phase behaviours read
        self.body = Body(
            mass=robot.mass,
            com_nominal=self.com_nominal,
            hand_nominal=self.hand_nominal,
            support_nominal=self.support_nominal,
            palm_axis_local=self.ik.palm_axis_local,
            palm_depth=self.palm_depth,
            gait=rc.gait,
            sole=(rc.sole.length, rc.sole.width),
        )
        self._next_phase(0.0)

    # -- phases -------------------------------------------------------------
    @property
    def phase_name(self) -> str | None:
        return self.phases[self.index].name if 0 <= self.index < len(self.phases) else None

    @property
    def finished(self) -> bool:
        return self.index >= len(self.phases) or self.failed is not None

    def _next_phase(self, now: float) -> None:
        self.index += 1
        self.phase_start = now
        self.status = PhaseStatus()
        if self.index < len(self.phases):
            phase = self.phases[self.index]
            # the phase's stack; the weights blend to it over controller.weight_blend_s (a
            # sudden jump of a posture weight, e.g. the pelvis upright, jerks the reference)
            self.ik.use_stack(self.stacks[self.index], now)
            if self.config.controller.reanchor and phase.action in _REANCHOR_ACTIONS:
                self.reanchor()
            self.behaviour = make_behaviour(phase)
            self._apply(self.behaviour.enter(self._view(0.0)))
            self._apply(self.behaviour.start(self._view(0.0)))

    def reanchor(self) -> None:
        """Move the references onto the measured feet (ground-plane translation and yaw).

        The IK integrates its own reference model; the real feet land a little off it
        (about 1 cm per step with a box, short and to one side, and a stance foot pivoting
        on its toe turns the robot by 10 degrees), so world targets drift away from the
        robot. Moving the references and the reference model together leaves every joint
        target unchanged; afterwards the references are where the encoders and the base
        pose put the real feet, and the grasp's heading (:attr:`References.yaw`) turns with
        them. Called in double support, at phase starts.
        """
        if self.readings is None:
            return
        meas = [self._measured_sole(s) for s in SIDES]
        ref = [self.refs.feet[s] for s in SIDES]
        dyaw = float(
            np.mean([yaw_of(m.rotation) - yaw_of(r) for m, r in zip(meas, ref, strict=True)])
        )
        dyaw = float(np.arctan2(np.sin(dyaw), np.cos(dyaw)))
        pivot = self.refs.support_centre()
        d = 0.5 * (meas[0].translation[:2] + meas[1].translation[:2]) - pivot
        self.refs.move(d, dyaw, pivot)
        self.ik.shift_base(d, dyaw, pivot)
        self._carry_extras(d, dyaw, pivot)
        if self.dcm is not None:
            self.dcm.forget_plan()
        self.reanchor_shifts.append(np.r_[d, dyaw])

    def _carry_extras(self, d: np.ndarray, dyaw: float, pivot: np.ndarray) -> None:
        """Move the controller's own carried targets with the body: the rate-limited hand
        targets, the wrist axis and the torso's and pelvis' upright targets, turned by
        ``dyaw`` [rad] about the vertical through ``pivot`` [m], shape (2,), then moved by
        ``d`` [m], shape (2,) (the references move by :meth:`References.carry_along`)."""
        if self.ik_hand is not None:  # the rate-limited hand targets move with the references
            self.ik_hand = {s: move_point(p, d, dyaw, pivot) for s, p in self.ik_hand.items()}
        if dyaw != 0.0:
            self.wrist_axis = rot_z(dyaw) @ self.wrist_axis
            self.ik.turn_upright(dyaw)

    def _phase_step(self, now: float) -> None:
        if self.finished or self.behaviour is None:
            return
        phase = self.phases[self.index]
        t = now - self.phase_start
        cmd = self.behaviour.update(self._view(t))
        self._apply(cmd)
        done = cmd.done
        s = self.status
        s.time, s.done, s.lifted = t, done, self.estimator.lifted
        s.squeeze_force = min(self.squeeze_force(side) for side in SIDES)
        if phase.exit is not None and phase.exit.reads_task_errors():
            self._task_errors(s)
        if self.modes.refused is not None:  # lowering the refused box: no exit
            return
        exit_ok = evaluate(phase.exit, s) if phase.exit is not None else done
        if exit_ok:
            self.completed.append(phase.name)
            self._next_phase(now)
        elif phase.max_duration is not None and t > phase.max_duration:
            self.failed = phase.name

    def _task_errors(self, s: PhaseStatus) -> None:
        """The task errors an exit condition may read (``task_error:``): the hands' [m]
        from their targets and the CoM's [m], at the IK's reference (only for a phase whose
        exit reads them)."""
        s.task_errors = {
            f"{side}_hand": norm(
                self.ik.frame_pose(f"{side}_hand")[:3, 3] - self.refs.hand_target(side))
            for side in SIDES
        }  # fmt: skip
        s.task_errors["com"] = norm(self.ik.com_position() - self.com_target)

    def _view(self, t: float) -> PhaseView:
        """What the current phase's behaviour may read, ``t`` [s] into the phase."""
        e = self.estimator
        m_o, p_o = e.object_model()
        sd = self.modes.load
        return PhaseView(
            phase=self.phases[self.index],
            controller=self.config.controller,
            squeeze=self.squeeze,
            t=t,
            dt=self.dt,
            time=self.readings.time if self.readings is not None else None,
            refs=self.refs,
            estimates=Estimates(
                lifted=e.lifted,
                identifying=e.identifying,
                load=e.load,
                object_mass=m_o,
                object_com=p_o,
                squeeze={s: self.squeeze_force(s) for s in SIDES},
                set_down_mass=sd.mass.value
                if isinstance(sd, SettingDown) and sd.mass is not None
                else None,
                off_support=self._handover_risen,
            ),
            body=self.body,
            palm_midpoint=self.palm_midpoint,
            ik_hands={s: self.ik.frame_pose(f"{s}_hand") for s in SIDES},
            wrist_axis=self.wrist_axis.copy(),
            perceived_box=self.perceived_box,
            place_position=self.place_position,
            holding=self.modes.holding,
            lift_refused=self.modes.refused is not None,
            overload=self._overload_limit,
            effort_pulled=self.effort.pulled,
            arms_position_controlled=self.arms_position_controlled,
        )

    def _apply(self, cmd: Command) -> None:
        """Apply a phase behaviour's command, in the order of its fields."""
        m = self.modes
        if cmd.refs is not None:
            self.refs = cmd.refs
        if cmd.carry is not None:
            self._carry_extras(cmd.carry.d, cmd.carry.dyaw, cmd.carry.pivot)
        if cmd.tare and self.readings is not None:
            self.estimator.tare(self.readings)
        if cmd.restart_identification:
            self.estimator.restart_identification()
        if cmd.identify is not None:
            self.estimator.identifying = cmd.identify
        if cmd.freeze_identification is not None:
            self.estimator.frozen = cmd.freeze_identification
        if cmd.grasp is not None:
            m.grasp = cmd.grasp
        if cmd.squeeze_from is not None:
            self.f_squeeze_des, self.f_integral = cmd.squeeze_from, 0.0
        if cmd.hold_arms is True:
            self.hold_arms()
        elif cmd.hold_arms is False:
            self.release_arms()
        if cmd.walk is not None:
            self.walk_plan = cmd.walk
        if cmd.load is not None and cmd.load is not m.load.kind:
            m.load = SettingDown() if cmd.load is Load.SETTING_DOWN else Carried()
        if cmd.unload is not None:
            m.load = Unloading(cmd.unload)
        if cmd.fade_unload is not None and m.unload is not None and self.readings is not None:
            m.unload.fade_out(self.readings.time, cmd.fade_unload)
        if cmd.refuse_lift is not None:
            m.refused = LiftRefused(cmd.refuse_lift)
        if cmd.fail:
            self.failed = self.phase_name

    @property
    def lift_refused(self) -> bool:
        """Did the lift refuse its load (eq. 11)?"""
        return self.modes.refused is not None

    @property
    def lift_limit_n(self) -> float | None:
        """[N] eq. 11's limit of the refused lift's posture (None: not refused)."""
        return self.modes.refused.limit_n if self.modes.refused is not None else None

    # -- estimation helpers -------------------------------------------------
    def squeeze_force(self, side: str) -> float:
        """Measured inward force of one hand [N] (tared, filtered wrist sensor)."""
        return self.estimator.squeeze_force(side, self.refs.normal(side))

    def _overload_limit(self) -> float | None:
        """Eq. 11's limit [N] when the measured vertical hand load is above it for the
        current posture, else None.

        Sensors only: the tared wrist load, the CoM and wrist points from the encoders
        (and base pose), the polygon of the soles the ankle sensors see in contact.
        :func:`~wbc.models.load_limit.check_lift` applies its safety factor (1.5). With a
        compensation on, the CoM it reads is the compensated one (shifted back against the
        load), so the limit grows as the compensation works.
        """
        # The 0.5 Hz low-passed load: the raw one spikes past 2 g as the box leaves its stand.
        load = self.estimator.load_slow
        if self.readings is None or load <= 0.0:
            return None
        polygon = self.estimator.support.support_polygon(self.readings)
        if polygon is None:
            return None
        hands = np.array([self.hand_measured[s] for s in SIDES])
        com = self.data.com[0]
        # Uncompensated, the posture is all there is: keep check_lift's margin (1.5). A
        # compensation shifts the CoM back as the load grows (the limit grows with it): refuse
        # only a load the current compensated posture cannot hold (factor 1).
        safety = 1.5 if self.config.controller.compensation is Compensation.NONE else 1.0
        try:
            check = check_lift(load / G, self.robot.mass, com, hands, polygon, safety, g=G)
        except ModelError:  # the CoM already left the support polygon
            return None
        return None if check.ok else float(check.limit)

    def _grasp_offset(self, p_o: np.ndarray) -> np.ndarray:
        """Horizontal offset [m], shape (3,) (z = 0), of the object's CoG ``p_o`` [m] from the
        grasp, the palms' midpoint (encoders). (It was taken from the wrist sensors' midpoint,
        where the identification refers its CoG: 7.9 cm behind the G1's palms, 1.9 cm behind
        Talos's, so the compensation put the box that much further ahead than it was.)"""
        mid = self.palm_midpoint
        return np.array([p_o[0] - mid[0], p_o[1] - mid[1], 0.0])

    @property
    def palm_midpoint(self) -> np.ndarray:
        """Midpoint of the two grasp points from the encoders [m], shape (3,)."""
        return 0.5 * (self.hand_measured["left"] + self.hand_measured["right"])

    def hold_arms(self) -> None:
        """Switch the arms from grasp impedance to position control, frozen at their measured
        configuration: released into the IK, they found another solution and turned the box
        by 80 degrees in the grasp.

        Arms already under position control (``controller.arm_torque_joints: 0``, the G1) are
        frozen at their joint targets, the IK's reference angles, instead: their measured
        angles sag under the box by ``tau / kp``, and sent as targets they dropped the hands
        by 1 cm at the walk start (and jumped back up when released in the place)."""
        if self.modes.arms is not None or self.readings is None:
            return
        names = self.robot.joint_names
        position_controlled = self.impedance.n_torque_joints == 0
        source = self.ik.q if position_controlled else self.readings.q
        self.impedance.n_torque_joints = 0
        self.modes.arms = ArmsHeld({
            names[j]: float(source[7 + j]) for s in SIDES for j in self.impedance.joints[s]
        })  # fmt: skip
        if position_controlled and self.refs.hands_active:
            self._targets_on_ik_hands()

    def _targets_on_ik_hands(self) -> None:
        """Move the held point and the gaps so that the hand targets are where the IK holds
        the hands. With the arms frozen the IK can only chase a hand target with the body:
        the G1's targets 2-3 cm below its hands bent its torso forward by 0.8 rad in the
        walk with a 3 kg box."""
        self.refs.hold_at({s: self.ik.frame_pose(f"{s}_hand")[:3, 3].copy() for s in SIDES})

    @property
    def arms_position_controlled(self) -> bool:
        """Whether the grasp is held by the arms' joint positions alone
        (``controller.arm_torque_joints: 0``, the G1), not by the grasp impedance."""
        return self.config.controller.arm_torque_joints == 0

    def held_hands(self) -> dict[str, np.ndarray]:
        """Where the hands are held now [m], shape (3,) by side: under grasp impedance the
        palms (encoders); with position-controlled arms the IK's hands, whose joint targets
        the arms follow (the palms sag behind them by ``tau / kp``: a target put on the
        palms moves the hands back by that much, each time)."""
        if self.arms_position_controlled:
            return {s: self.ik.frame_pose(f"{s}_hand")[:3, 3].copy() for s in SIDES}
        return {s: p.copy() for s, p in self.hand_measured.items()}

    def release_arms(self) -> None:
        """Back from :meth:`hold_arms` to the grasp impedance, its targets where the hands are
        held (:meth:`held_hands`)."""
        if self.modes.arms is None:
            return
        self.modes.arms = None
        self.impedance.n_torque_joints = self.config.controller.arm_torque_joints
        r = self.refs
        held = self.held_hands()
        # The compensation's box moves from the old reference to the palms over
        # controller.box_reference_blend_s: moved at once (Talos: 5 cm), it jumped the CoM
        # target by 5 mm in one tick and the measured ZMP by 8 cm towards the toes.
        now = self.readings.time if self.readings is not None else 0.0
        self._box_blend = (now, r.box_center - 0.5 * (held["left"] + held["right"]))
        r.hold_at(held)

    def walk_height(self) -> float:
        """Height of the augmented CoM above the ground [m], for the LIPM of the gait."""
        m_o, p_o = self.estimator.object_model() if self.modes.holding else (0.0, np.zeros(3))
        return walk_height(self.robot.mass, self.refs.com_z, m_o, p_o)

    # -- one tick -----------------------------------------------------------
    def tick(self, readings: SensorReadings) -> JointCommand:
        """One control period: returns the joint targets to send."""
        self.readings = readings
        pin.framesForwardKinematics(self.robot.model, self.data, readings.q)
        # the CoM on the joint placements just computed (not a second forward kinematics)
        pin.centerOfMass(self.robot.model, self.data, pin.KinematicLevel.POSITION, True)
        self.hand_measured = {
            s: self.data.oMf[self._frame_ids[f"{s}_hand"]].translation.copy() for s in SIDES
        }
        if hand_over(self.config.controller):  # lift-off only once the palms have risen
            z = 0.5 * (self.hand_measured["left"][2] + self.hand_measured["right"][2])
            if self.estimator.identifying and self._handover_z0 is None:
                self._handover_z0 = z
            risen = self._handover_z0 is not None and z - self._handover_z0 > HANDOVER_RISE
            self._handover_risen = self._handover_risen or risen  # latched: the box is off
            self.estimator.identifier.detector.gate = self._handover_risen
        # the estimator and its support monitor read these placements (no kinematics of their own)
        self.estimator.update(readings, self.data.com[0].copy(), kinematics=self.data)
        self._phase_step(readings.time)
        self._squeeze_step()
        r = self.refs
        cfg = self.config.controller
        zmp_ref = r.zmp_override if r.zmp_override is not None else r.balance_xy
        r.zmp_ref = np.asarray(zmp_ref, dtype=float)
        self._fit_effort()
        com, feedback = self._com_target()
        self.ik.set_com(com, offset=feedback)
        self.com_target = self.ik.robot_com_target()
        self.ik.set_support(r.soles_down())
        self.ik.set_lean(r.lean)
        for s in SIDES:
            self.ik.set_foot(s, r.feet[s])
            self.ik.set_hand(s, self._ik_hand_target(s), r.palm_axis[s], r.wrist_axis[s])
        if self.modes.arms is not None:  # stiff arms while walking: frozen where they were
            self.ik.follow_joints(self.modes.arms.joints)
        elif self.modes.impedance and self.impedance.n_torque_joints:
            names = self.robot.joint_names
            self.ik.follow_joints({
                names[j]: float(readings.q[7 + j])
                for s in SIDES for j in self.impedance.joints[s]
            })  # fmt: skip
        else:
            self.ik.follow_joints(None)
        t0 = time.perf_counter()
        if self.qp_policy.last_command is None:
            self.qp_policy.last_command = self.ik.q  # a failure at the first tick holds this
        q_ref = self.qp_policy.solve(self._solve_ik, t=readings.time, phase=self.phase_name or "-")
        solve_time = time.perf_counter() - t0
        tau_ff = self._feedforward(q_ref) if cfg.gravity_feedforward else np.zeros(len(q_ref) - 7)
        q_target = q_ref[7:].copy()
        # Velocity feed-forward: with v* = 0 the joint damping brakes every planned motion
        # (kd v, ~60 N m at the knees while walking) and the robot lags its reference.
        v_target = None
        if cfg.velocity_feedforward:
            prev = self._q_ref_prev if self._q_ref_prev is not None else q_target
            v_target = (q_target - prev) / self.dt
        self._q_ref_prev = q_target.copy()
        if cfg.stabilizer.foot_damping:
            self.foot_damping.update(readings, r.feet, r.zmp_ref, r.soles_down(), r.walking)
            self.foot_damping.apply(q_target)
        if self.modes.impedance:
            self._arm_impedance(readings, q_target, tau_ff)
            if v_target is not None and self.impedance.n_torque_joints:
                for s in SIDES:
                    v_target[self.impedance.joints[s][: self.impedance.n_torque_joints]] = 0.0
        self.output = self._output(solve_time)
        pd_scale = None  # the torque-controlled arm joints' servo gains while squeezing
        n = self.impedance.n_torque_joints
        if cfg.arm_torque_pd_scale < 1.0 and self.modes.squeezing and n:
            pd_scale = np.ones(len(q_target))
            for s in SIDES:
                pd_scale[self.impedance.joints[s][:n]] = cfg.arm_torque_pd_scale
        return JointCommand(
            q_target=q_target,
            tau_ff=tau_ff,
            solve_time_s=solve_time,
            v_target=v_target,
            pd_scale=pd_scale,
        )

    def _output(self, solve_time: float) -> TickOutput:
        """This tick's :class:`~wbc.control.tick_output.TickOutput` (after the solve)."""
        e, r = self.estimator, self.refs
        m_o, p_o = e.object_model()
        running = not self.finished
        levels = {t.name: k for k, level in enumerate(self.ik.stack.levels) for t in level}
        return TickOutput(
            time=self.readings.time if self.readings is not None else 0.0,
            phase_index=self.index,
            phase=self.phase_name,
            action=self.phases[self.index].action if running else None,
            failed=self.failed,
            mode=self.modes.mode(r.walking),
            holding=self.modes.holding,
            refs=r,
            com=self.data.com[0].copy(),
            com_target=self.com_target,
            com_ik=self.ik.com_position(),
            hand_ik={s: self.ik.frame_pose(f"{s}_hand")[:3, 3] for s in SIDES},
            zmp=e.zmp,
            zmp_margin=e.zmp_margin,
            hand_forces={s: e.hands[s].force for s in SIDES},
            squeeze={s: self.squeeze_force(s) for s in SIDES},
            load=e.load,
            lifted=e.lifted,
            identifying=e.identifying,
            identification_frozen=e.frozen,
            estimate=e.estimate,
            grasp_pose=e.grasp_pose,
            object_mass=m_o,
            object_com=p_o,
            waist_offset=self.waist_offset,
            stabilizer_offset=self.stabilizer.offset,
            effort_ratio=self.effort.ratio,
            effort_pull=self.effort.pulled,
            squeeze_limit=self.squeeze_limit,
            balance=self._balance_columns(),
            ik=self.ik.diagnostics(),
            ik_levels=levels,
            walk=self.walk_plan,
            solve_time_s=solve_time,
        )

    def _balance_columns(self) -> dict[str, Any]:
        """The balance feedback's quantities this tick (docs/architecture.md, log.npz): the DCM
        error and the integral's CoM offset [m], (2,); the hand wrenches' uncompensated ZMP
        shift and its CoM offset [m], (2,); each foot's desired and measured CoP [m], (2,), its
        desired force share, and its ankle offsets (pitch, roll) [rad], (2,)."""
        dcm = self.dcm
        fd = self.foot_damping
        out: dict[str, Any] = dict(
            dcm_error=dcm.error.copy() if dcm is not None else np.zeros(2),
            dcm_integral_offset=(
                -dcm.integral_gain * dcm.integral.value if dcm is not None else np.zeros(2)
            ),
            hand_wrench_shift=self.hand_wrench.shift.copy(),
            hand_wrench_offset=self.hand_wrench.offset.copy(),
        )
        for s in SIDES:
            out[f"cop_desired_{s}"] = np.asarray(fd.cop_desired[s], float).copy()
            out[f"cop_measured_{s}"] = np.asarray(fd.cop_measured[s], float).copy()
            out[f"foot_share_{s}"] = float(fd.share[s])
            out[f"ankle_offset_{s}"] = fd.delta[s].copy()
        return out

    def outcome(self) -> Outcome:
        """What the controller did over the run so far (see
        :class:`~wbc.control.tick_output.Outcome`)."""
        return Outcome(
            completed=list(self.completed),
            failed=self.failed,
            phase=self.phase_name,
            lift_refused=self.lift_refused,
            lift_limit_n=self.lift_limit_n,
            estimate=self.estimator.estimate,
            feet={s: T.copy() for s, T in self.refs.feet.items()},
            reanchor_shifts=list(self.reanchor_shifts),
            effort_pull=self.effort.pulled,
            ik_first_failure=self.ik.first_failure,
        )

    def _arm_impedance(
        self, readings: SensorReadings, q_target: np.ndarray, tau_ff: np.ndarray
    ) -> None:
        """Arms under grasp-point impedance: ``q* = q_measured``, torques as feed-forward."""
        r = self.refs
        f_load = -self._hand_load() if self.estimator.identifying else np.zeros(3)
        axes: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
        for s in SIDES:
            palm, wrist = r.palm_axis[s], r.wrist_axis[s]
            axes[s] = [
                (self.ik.palm_axis_local[s], r.normal(s) if palm is None else palm),
                (np.array([0.0, 0.0, 1.0]), self.wrist_axis if wrist is None else wrist),
            ]
        push_offset = {s: self.ik.palm_axis_local[s] * self.palm_depth for s in SIDES}
        if self.impedance.n_torque_joints == 0:  # position-controlled arms, pushed by torques
            push = self.impedance.push_torques(readings.q, r.normals, self.f_squeeze, push_offset)
            for s in SIDES:
                tau_ff[self.impedance.joints[s]] += push[s]
            return
        targets = {s: r.hand_target(s) for s in SIDES}
        loads = {s: f_load.copy() for s in SIDES}
        cfg = self.config.controller
        off = self.estimator.lifted or self._handover_risen  # the box left its stand
        if hand_over(cfg) and self.estimator.identifying and off and self._off_since is None:
            self._off_since = readings.time
        fade = 1.0  # the hand-over's corrections, faded out once the box is off
        if self._off_since is not None:
            fade -= ramp(readings.time, self._off_since, HANDOVER_FADE_S)
        gain = cfg.handover_force_gain if hand_over(cfg) else 0.0
        if gain > 0.0 and (self.estimator.identifying or self.modes.squeezing):
            # the hand-over regulated on the wrist sensors, from the squeeze to the lift-off:
            # each hand applies to the box the commanded vertical load and no force along x
            # (world; the squeeze owns y)
            if self._force_integral is None:
                self._force_integral = {s: np.zeros(3) for s in SIDES}
            for s in SIDES:
                applied = -self.estimator.hands[s].force
                err = f_load - applied
                err[1] = 0.0
                if self._off_since is None:
                    self._force_integral[s] = np.clip(
                        self._force_integral[s] + gain * self.dt * err,
                        -HANDOVER_FORCE_MAX, HANDOVER_FORCE_MAX,
                    )  # fmt: skip
                loads[s] = f_load + fade * self._force_integral[s]
        if hand_over(cfg) and self.estimator.identifying:
            # the tangent springs engage at the lift's start: anchored where the hands are
            if self._hold_offset is None:
                self._hold_offset = {s: targets[s] - self.hand_measured[s] for s in SIDES}
            targets = {s: targets[s] - fade * self._hold_offset[s] for s in SIDES}
        tau = self.impedance.torques(
            readings.q, readings.v, targets, axes, r.normals,
            self.f_squeeze, loads, free_normal=self.modes.squeezing,
            hold_x=self.estimator.identifying,
            push_offset=push_offset,
        )  # fmt: skip
        for s in SIDES:
            idx = self.impedance.joints[s]
            n = self.impedance.n_torque_joints
            q_target[idx[:n]] = readings.q[7 + idx[:n]]
            tau_ff[idx[:n]] = tau[s][:n]

    def _squeeze_step(self) -> None:
        """The squeeze (internal force) task, regulated from the wrist sensors.

        Each palm pushes along its normal with ``f = f_des + k_i * integral(f_des - f_meas)``;
        the arms' impedance (:mod:`wbc.control.arm_impedance`) leaves the normal direction
        to the force alone.
        """
        if not self.modes.squeezing:
            self.f_squeeze = 0.0
            return
        cfg = self.squeeze
        target = cfg.force
        handing_over = hand_over(self.config.controller) and self.estimator.identifying
        if cfg.safety > 0.0 and self.estimator.lifted:  # friction carries the identified box
            m_o, p_o = self.estimator.object_model()
            need = squeeze_needed(m_o, self._grasp_offset(p_o), self.refs.normal("right"), cfg)
            target = max(target, min(need, cfg.max_force, self._squeeze_bound()))
        elif cfg.safety > 0.0 and handing_over:  # the load the hands are commanded to take
            need = squeeze_needed(
                2.0 * self._f_load / G, np.zeros(3), self.refs.normal("right"), cfg
            )
            target = max(target, min(need, cfg.max_force, self._squeeze_bound()))
        step = cfg.rate * self.dt
        self.f_squeeze_des += float(clamp(target - self.f_squeeze_des, -step, step))
        f_meas = 0.5 * sum(self.squeeze_force(s) for s in SIDES)
        self.f_integral += cfg.gain * (self.f_squeeze_des - f_meas) * self.dt
        bound = cfg.integral_limit * self.f_squeeze_des
        self.f_integral = float(clamp(self.f_integral, -bound, bound))
        self.f_squeeze = max(self.f_squeeze_des + self.f_integral, 0.0)
        if self.impedance.n_torque_joints == 0:
            # Position-controlled arms: the palm target follows the measured palm (pressed in
            # by ``preload``), so the joint PD holds the posture without fighting the push.
            r = self.refs
            for s in SIDES:
                gap = float((self.hand_measured[s] - r.box_center).dot(-r.normal(s)))
                gap -= r.half_width + cfg.preload
                r.gap[s] = float(clamp(gap, -cfg.max_offset, cfg.max_offset))

    def _com_target(self) -> tuple[np.ndarray, np.ndarray]:
        """The balance task's inputs: the phase's balance point and height [m], shape (3,),
        and a feedback offset of the robot CoM [m], shape (2,) (the slow integral of the
        measured CoM error, the optional DCM and ZMP feedback). Gives the IK the held
        object and the waist shift (eqs. 12-13) first; the stack decides which of them the
        balance task uses (``controller.compensation`` picks a mode of the stack's
        ``compensation:`` section, :mod:`wbc.control.carry_ik`)."""
        r = self.refs
        cfg = self.config.controller
        # Set down (placed, then released): the compensation follows the measured load to 0
        # rather than dropping at the release (the CoM target jumped 4.5 cm forward there and
        # the robot rocked heel-to-toe).
        filtered_set_down = self.modes.setting_down and cfg.set_down_filter
        carrying = self.modes.holding or filtered_set_down
        m_o, p_o = self.estimator.object_model() if carrying else (0.0, np.zeros(3))
        if self._handing_over() and carrying:
            # the hand-over: the load the hands are commanded to take (they take it: the box
            # rests on its support until it lifts off), ahead of the filtered measurement
            m_o = -2.0 * float(self._hand_load()[2]) / G
            self._handover_mass = (m_o, self.readings.time if self.readings is not None else 0.0)
        elif hand_over(cfg) and self._handover_mass is not None and carrying:
            m_last, t_last = self._handover_mass  # from the hand-over's last value, blended
            now = self.readings.time if self.readings is not None else 0.0
            m_o = m_last + ramp(now, t_last, cfg.identified_blend_s) * (m_o - m_last)
        if self.modes.setting_down:  # the support takes the box: compensate what the hands carry
            m_o = self._set_down_mass(m_o)
        com = np.array([r.balance_xy[0], r.balance_xy[1], r.com_z])
        # Compensate only once the lift has begun: before, the wrist load is the squeeze's
        # friction against a box still resting on its support, not the box's weight.
        lifted = self.estimator.identifying or filtered_set_down
        holding_pose = r.hands_active or self.modes.unload is not None
        mass, point, shift = 0.0, np.zeros(3), np.zeros(3)
        compensating = holding_pose and carrying and lifted and m_o > 0.0
        if compensating:
            # Faded in over compensation_ramp_s: switched on at once, the CoM target jumped
            # 3 cm back at the lift's start and the ZMP hit the toes.
            now = self.readings.time if self.readings is not None else 0.0
            if self._compensating_since is None:
                self._compensating_since = now
            if hand_over(cfg):  # at most as fast as the hands are loaded (no fade-in)
                self._comp_load = min(self._comp_load + cfg.load_rise_rate * self.dt, G * m_o)
                w = self._comp_load / (G * m_o)
            else:
                w = ramp(now, self._compensating_since, cfg.compensation_ramp_s)
            p_h = np.array([self.estimator.hands[s].point for s in SIDES])
            f_h = np.array([self.estimator.hands[s].force for s in SIDES])
            self.waist_offset = self.waist.update(r.zmp_ref, p_h, f_h)
            # the compensation fades in through the object's mass (eq. 16 is linear in it)
            mass = w * m_o
            point = r.box_center + self._grasp_offset(p_o) + self._box_offset(now)
            shift = w * self.waist_offset
        self.ik.set_compensation(mass, point, shift)
        robot_com = self.ik.robot_com_for(com)  # the robot CoM the compensation asks for
        # Slow integral on the measured CoM (encoders + base pose): removes the static error
        # the joint PD sag leaves between the reference model and the robot.
        if not r.walking:  # while walking the lag is dynamic, not a static offset: hold it
            self.com_integral += (
                cfg.stabilizer.com_integral_gain * self.dt * (robot_com[:2] - self.data.com[0][:2])
            )
        bound = cfg.stabilizer.com_integral_max
        self.com_integral = np.clip(self.com_integral, -bound, bound)
        feedback = self.com_integral.copy()
        if cfg.stabilizer.hand_wrench:  # before the DCM feedback: its reference includes it
            # only for an identified box hanging in the hands: while it rests on a stand (the
            # squeeze, the set-down) the arms are struts between the legs and the box, and a
            # CoM following their wrenches closed a loop through the stand (the squeeze's
            # load swung by 80 N, the ZMP from heel to toe); before the identification the
            # model is the measured load, low-passed on purpose (the lift's load arrives as
            # a step), and undoing that low-pass rocked the robot heel to toe in the lift
            est = self.estimator.estimate
            identified = est is not None and est.lifted and bool(np.isfinite(est.mass))
            hanging = compensating and identified and not self.modes.setting_down
            hanging = hanging and self.modes.unload is None
            feedback += self._hand_wrench_offset(mass, point, hanging)
        feedback += self._dcm_offset(robot_com[:2] + feedback)
        if cfg.stabilizer.enabled and self.estimator.zmp is not None:
            feedback += self.stabilizer.update(self.estimator.zmp[:2], r.zmp_ref)
        return com, feedback

    def _hand_wrench_offset(self, mass: float, point: np.ndarray, active: bool) -> np.ndarray:
        """The robot-CoM offset [m], shape (2,), against the ZMP shift of the measured hand
        wrenches beyond the compensated object (``mass`` [kg] at ``point`` [m], shape (3,),
        with the walk's planned acceleration; :mod:`wbc.control.hand_wrench`); decaying
        while the hands hold nothing (``active`` False)."""
        if not active:
            return self.hand_wrench.fade()
        r = self.refs
        acc = None
        if r.walking:  # the box accelerates with the augmented CoM (LIPM: omega^2 (c - p))
            acc = (G / self.walk_height()) * (r.balance_xy[:2] - r.zmp_ref[:2])
        hands = [self.estimator.hands[s] for s in SIDES]
        shift = uncompensated_zmp_shift(
            self.robot.mass,
            r.zmp_ref,
            np.array([h.point for h in hands]),
            np.array([h.force for h in hands]),
            np.array([h.torque for h in hands]),
            mass,
            point,
            acc,
        )
        return self.hand_wrench.update(shift)

    def _dcm_offset(self, com_xy: np.ndarray) -> np.ndarray:
        """The DCM feedback's CoM offset [m], shape (2,) (``stabilizer.dcm_gain``, else the
        robot file's ``balance.dcm_gain``;
        :mod:`wbc.control.dcm`, measured against the support), for the robot CoM the balance
        task asks for, ``com_xy`` [m], shape (2,).

        The feedback runs every tick (its filters stay warm) and acts while walking: its
        weight rises from 0 to 1 as a walk starts and falls back after it, at most
        ``1 / stabilizer.dcm_fade_s`` per second, so that no walk start or end makes the
        CoM target jump (started at full gain from an empty filter, the carry's walk
        started with the measured ZMP 0.7 cm outside the soles; dropped at once, the offset
        rocked the G1 on its soles for a second after the walk)."""
        st = self.config.controller.stabilizer
        gain = self.robot.config.balance.dcm_gain if st.dcm_gain is None else st.dcm_gain
        if gain <= 0.0:
            return np.zeros(2)
        if self.dcm is None:
            balance = self.robot.config.balance
            self.dcm = DcmFeedback.of(st, balance, gain, self.walk_height(), self.dt)
        self.dcm.set_height(self.walk_height())
        target = 1.0 if self.refs.walking else 0.0
        rate = self.dt / st.dcm_fade_s if st.dcm_fade_s > 0.0 else 1.0
        self._dcm_weight += float(clamp(target - self._dcm_weight, -rate, rate))
        offset = self.dcm.update(
            com_xy, self.data.com[0][:2], self._support_shift(), self._dcm_weight > 0.0
        )
        return self._dcm_weight * offset

    def _measured_sole(self, side: str) -> pin.SE3:
        """Pose of one sole from the encoders and the base pose (this tick's kinematics)."""
        return self.data.oMf[self._frame_ids[f"{side}_sole"]]

    def _support_shift(self) -> np.ndarray:
        """Planned minus measured support point [m], shape (2,): the feet (references and
        encoders + base pose) weighted by the ZMP reference's share of each."""
        r = self.refs
        planned = [r.feet[s][:2, 3] for s in SIDES]
        share = support_share(r.zmp_ref, planned[0], planned[1])
        measured = [self._measured_sole(s).translation[:2] for s in SIDES]
        w = np.array([share, 1.0 - share])
        return w.dot(np.array(planned)) - w.dot(np.array(measured))

    def _ik_hand_target(self, side: str) -> np.ndarray:
        """The IK's grasp-point target [m], shape (3,): the reference's, followed at most at
        ``controller.ik_hand_speed`` while the arms are held at their encoders (grasp
        impedance, or stiff while walking), five times that while the IK drives the arms
        (fast enough for the squat's hands; tests/test_ik_hand_limit.py).

        While held, the IK's arms follow the encoders and only the body can move its
        hands: a target that jumps (the palms' targets reset where they met the box, or
        where it touched the stand) jolted the body by a centimetre in one tick, the
        ankles' load fell from 1000 to 300 N and the ZMP hit the toes."""
        target = self.refs.hand_target(side)
        v_max = self.config.controller.ik_hand_speed
        if v_max <= 0.0:
            self.ik_hand = None
            return target
        arms_followed = self.modes.arms is not None or (
            self.modes.impedance and self.impedance.n_torque_joints > 0
        )
        if not arms_followed:  # the IK's own arms: five times faster, the squat's hands
            v_max *= 5.0  # must keep up (the wrist sensors are tared at its end)
        if self.ik_hand is None:
            self.ik_hand = {s: self.ik.frame_pose(f"{s}_hand")[:3, 3] for s in SIDES}
        step = target - self.ik_hand[side]
        length = norm(step)
        if length > v_max * self.dt:
            step *= v_max * self.dt / length
        self.ik_hand[side] = self.ik_hand[side] + step
        return self.ik_hand[side].copy()

    def _box_offset(self, now: float) -> np.ndarray:
        """What is left [m], shape (3,), of the jump of the box reference when the arms went
        back to grasp impedance (:meth:`release_arms`), fading out over
        ``controller.box_reference_blend_s``."""
        if self._box_blend is None:
            return np.zeros(3)
        t0, delta = self._box_blend
        return delta * (1.0 - ramp(now, t0, self.config.controller.box_reference_blend_s))

    def _hand_load(self) -> np.ndarray:
        """Vertical force of the box on each hand [N], shape (3,) (negative: pulling down),
        as the feed-forward and the arms' impedance assume it: the wrist sensors' mean (with
        ``controller.load_rise_rate``: none before the lift, then rising at most that fast),
        or on the unload ramp its value at the touch-down, ramped to 0.

        While the box rests on a stand the stretched arms are struts between the stiff legs
        and the box: what the feed-forward assumes they carry, they press or lift. Following
        the measured load, the 15 kg box came onto the hands in 0.15 s at the lift's start,
        and after the touch-down the body settled on the box (60 N for 0.3 s) and sprang back
        up at the release."""
        now = self.readings.time if self.readings is not None else 0.0
        unload = self.modes.unload
        if unload is not None:
            return np.array([0.0, 0.0, -0.5 * unload.hand_load(now)])
        if now == self._f_load_time:  # once per tick: the rate limit below has a state
            return np.array([0.0, 0.0, -self._f_load])
        load = 0.5 * (self.estimator.hands["left"].force + self.estimator.hands["right"].force)
        down = measured = max(-float(load[2]), 0.0)
        rate = self.config.controller.load_rise_rate
        if rate > 0.0:  # none before the lift, then rising at most this fast (both hands)
            limit = self._f_load + 0.5 * rate * self.dt if self.estimator.identifying else 0.0
            down = min(down, limit)
            if self._handing_over():
                # the hand-over: the load commanded up until the palms rise, at most
                # HANDOVER_LEAD ahead of the measured one (a box the palms slip on is not
                # taken, and neither the hands nor the compensation pretend it is)
                down = min(limit, measured + 0.5 * HANDOVER_LEAD)
        self._f_load, self._f_load_time = down, now
        return np.array([0.0, 0.0, -down])

    def _handing_over(self) -> bool:
        """In the lift's hand-over (``controller.handover``): the hands' load is commanded
        up, the box still on its stand (not lifted off, the palms not risen)."""
        e = self.estimator
        ready = hand_over(self.config.controller) and e.identifying
        return ready and not e.lifted and not self._handover_risen

    def _set_down_mass(self, m_o: float) -> float:
        """The object mass [kg] to compensate while the box is set down: the load the wrist
        sensors measure, low-passed (``controller.set_down_cutoff_hz``) and never rising.

        Followed tick by tick, the load closed a loop at the control rate: the CoM target
        jumped 5 mm per tick with it, the stiff legs followed, the hands shook and the load
        swung by 40 N (the measured ZMP jumped by 10 cm between ticks in the place phase).
        """
        state = self.modes.load
        if isinstance(state, Unloading) and self.readings is not None:
            return state.unload.compensated_mass(self.readings.time)
        measured = min(m_o, max(self.estimator.load, 0.0) / G)
        cfg = self.config.controller
        if not cfg.set_down_filter:
            return measured
        if not isinstance(state, SettingDown):  # not reached: the place sets it down first
            return measured
        if state.mass is None:
            state.mass = FallingLowPass(cfg.set_down_cutoff_hz, self.dt, m_o)
        return state.mass.update(measured)

    def _solve_ik(self, n_dropped: int) -> np.ndarray:
        """One IK solve without the ``n_dropped`` lowest priority levels (at most
        ``ik.relaxable_levels``: placo solves one weighted QP, nothing to relax)."""
        now = self.readings.time if self.readings is not None else 0.0
        if n_dropped == 0:
            return self.ik.solve(now)
        return without_lowest_levels(self.ik.stack, n_dropped, lambda: self.ik.solve(now))

    #: [s] between two evaluations of the arms' squeeze bound (two inverse statics)
    SQUEEZE_BOUND_PERIOD = 0.1

    def _reference_share(self) -> float:
        """The left foot's share of the weight [1] where the ZMP reference splits it between
        the reference soles (:func:`wbc.control.statics.support_share`)."""
        r = self.refs
        return support_share(r.zmp_ref, r.feet["left"][:2, 3], r.feet["right"][:2, 3])

    def _squeeze_bound(self) -> float:
        """The squeeze per hand [N] the arms can add to the posture's load within the
        effort ratio (:meth:`wbc.control.effort.EffortFit.squeeze_bound`), refreshed every
        :attr:`SQUEEZE_BOUND_PERIOD`."""
        now = self.readings.time if self.readings is not None else 0.0
        if self._bound_time is None or now - self._bound_time >= self.SQUEEZE_BOUND_PERIOD:
            r = self.refs
            share = self._reference_share()
            f = self._hand_load()
            self.squeeze_limit = self.effort.squeeze_bound(
                self.ik.q, share, {s: f for s in SIDES}, r.normals
            )
            self._bound_time = now
        return self.squeeze_limit

    def _fit_effort(self) -> None:
        """Standing with the lifted box (a ``stand`` phase), bring the held point towards the
        body while the posture asks a joint for more than ``controller.effort.ratio`` of its
        limit (:mod:`wbc.control.effort`); the identification restarts once it stops moving
        (samples taken while a saturated posture sags, or while the box moves in, are not
        those of a still hold)."""
        r = self.refs
        standing = not self.finished and self.modes.holding and self.estimator.lifted
        standing = standing and self.phases[self.index].action is Action.STAND and not r.walking
        step = 0.0
        if standing:
            share = self._reference_share()
            f = self._hand_load()
            step = self.effort.step(self.ik.q, share, {s: f for s in SIDES})
        if step > 0.0:
            _, _, yaw = body_pose(r.feet)
            r.box_center[:2] -= step * np.array([np.cos(yaw), np.sin(yaw)])
            self._effort_moving = True
        elif self._effort_moving:
            self._effort_moving = False
            self.estimator.restart_identification()

    def _feedforward(self, q_ref: np.ndarray) -> np.ndarray:
        """Gravity torques of the upper body and of the measured hand load [N m], shape (n,);
        with ``controller.leg_feedforward`` the legs' too, by inverse statics on the soles
        (:mod:`wbc.control.statics`), the weight split by the ZMP reference."""
        model, data = self.robot.model, self._ff_data
        forces: dict[str, np.ndarray] = {}
        if self.refs.hands_active:
            f = self._hand_load()  # vertical, the squeeze cancels out
            forces = {s: f for s in SIDES}
        if self.config.controller.leg_feedforward:
            r = self.refs
            share = self._reference_share()
            rd = self.readings
            if self.config.controller.leg_feedforward_share == "measured" and rd is not None:
                # the split the ankle sensors see: the feed-forward holds what each leg
                # carries now, never pushes the body toward where the plan wants the weight
                fz = [max(float(rd.wrenches[f"{s}_ankle_ft"].force[2]), 0.0) for s in SIDES]
                if sum(fz) > 1.0:
                    share = fz[0] / sum(fz)
            acc = None
            if self.config.controller.leg_feedforward_dynamics and r.walking:
                # the LIPM of the gait: c'' = omega^2 (c - p) [m/s^2]
                acc = (G / self.walk_height()) * (r.balance_xy[:2] - r.zmp_ref[:2])
            return standing_torques(self.robot, data, q_ref, share, forces, acc)
        tau = pin.rnea(model, data, q_ref, np.zeros(model.nv), np.zeros(model.nv))[6:].copy()
        if forces:
            pin.computeJointJacobians(model, data, q_ref)
            pin.updateFramePlacements(model, data)
            for s in SIDES:
                fid = self.robot.frame_id(self.robot.frame(f"{s}_hand"))
                J = pin.getFrameJacobian(model, data, fid, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
                tau -= J[:3, 6:].T @ forces[s]  # @: .dot sums these strided rows in another order
        tau[~self._ff_mask] = 0.0
        return tau
