"""The scenario format (``scenarios/*.yaml``): robot, world, controller, phases.

A scenario is parsed into :class:`Scenario`; unknown keys, wrong types and
unknown choices are :class:`~wbc.errors.ConfigError` naming the file and the
dotted key (``phases[3].exit.force_above``). ``world`` is the simulator's
truth (:class:`~wbc.robot.world.WorldConfig`); the controller sees only its
sensors plus the ``perception`` of the box (nominal pose and size: what a
camera would give the grasp planner), never the box's mass or CoG.
"""

from __future__ import annotations

from enum import Enum
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from wbc.config.loader import StrictModel
from wbc.models.compensation import Compensation
from wbc.robot.config import PDGains, RobotConfig, load_robot_config
from wbc.robot.world import WorldConfig
from wbc.scenario.conditions import ExitCondition
from wbc.sim.faults.config import FaultsConfig
from wbc.sim.faults.guard import SensorGuardConfig

Positive = Annotated[float, Field(gt=0.0)]
NonNegative = Annotated[float, Field(ge=0.0)]
Vec3 = tuple[float, float, float]


class Action(str, Enum):
    """What a phase does (its behaviour in :mod:`wbc.control.phases`)."""

    STAND = "stand"
    SQUAT = "squat"
    APPROACH = "approach"
    SQUEEZE = "squeeze"
    LIFT = "lift"
    STAND_UP = "stand_up"
    WALK = "walk"
    PLACE = "place"
    RELEASE = "release"
    STEP_BACK = "step_back"


class StabilizerConfig(StrictModel):
    """Balance feedback of the carry controller, every gain in one place (robot-specific
    values ``None`` here: the robot file's ``balance:`` section, robots/*.yaml).

    The parts, each of them off by its switch or a zero gain (docs/results.md, "Balance
    feedback", measures each):

    - DCM feedback on the CoM reference while walking (:mod:`wbc.control.dcm`):
      ``c_c = c_r - k e - k_I I(e)``, ``e`` the measured minus the planned DCM [m], ``I``
      its leaky integral [m s] (time constant ``dcm_integral_leak_s``, bounded so that
      ``k_I |I| <= dcm_integral_max``, reset when the plan's frame moves and when no walk
      runs), the whole offset bounded by ``dcm_max_offset``.
    - the measured hand wrenches as external wrenches of the balance model
      (:mod:`wbc.control.hand_wrench`, eqs. 9/10): the robot CoM moved against the ZMP
      shift of the part of the measured load the compensation's object model does not
      carry (low-passed, bounded), so that the load counts once.
    - the desired ZMP split between the feet in double support (:mod:`wbc.control.zmp_split`:
      each foot's desired CoP and force share), which foot damping tracks.
    - foot damping (:mod:`wbc.control.foot_damping`): ankle admittance from each ankle F/T
      sensor, ``d(delta)/dt = A f_z (cop_desired - cop_measured) - delta / T``, rate and
      angle bounded, faded out while walking (the DCM feedback's turn).
    - a slow integral of the measured CoM error while not walking, and, off by default, the
      ZMP feedback (HRP-2 style: ``dcom = -zmp_gain (zmp_measured - zmp_ref)`` low-passed,
      clamped to ``max_offset``; on, gain 0.1-1.0, the G1 fell in the squat or dropped the
      box).
    """

    enabled: bool = False  # the ZMP feedback
    zmp_gain: NonNegative = 0.3  # [m/m]
    cutoff_hz: Positive = 4.0  # low-pass on the measured ZMP [Hz]
    max_offset: NonNegative = 0.02  # [m]
    #: [1/s] on the measured-CoM error. 0.3: with the legs' feed-forward there is little
    #: static sag left, and at 1.0 the integral rocked Talos toe-to-heel after carry_box's
    #: release (5 kg and 10 kg; at 0 the 5 kg box was released off the stand)
    com_integral_gain: NonNegative = 0.3
    com_integral_max: NonNegative = 0.05  # [m]
    #: [m/m] DCM feedback on the CoM reference while walking (wbc.control.dcm; 0: off);
    #: None: the robot file's (``balance.dcm_gain`` in robots/*.yaml)
    dcm_gain: NonNegative | None = None
    #: [1/s] the DCM error's leaky integral [m s] on the CoM reference (0: off); None: the
    #: robot file's ``balance.dcm_integral_gain``
    dcm_integral_gain: NonNegative | None = None
    dcm_integral_leak_s: Positive = 10.0  # [s] time constant of the integral's leak
    dcm_integral_max: NonNegative = 0.02  # [m] bound of the integral's CoM offset
    dcm_cutoff_hz: Positive = 8.0  # low-pass of the measured CoM velocity [Hz]
    dcm_max_offset: NonNegative = 0.04  # [m]
    #: [s] the DCM feedback fades in as a walk starts and out after it, foot damping the
    #: other way round
    dcm_fade_s: NonNegative = 1.0
    #: the measured hand wrenches in the balance model (the CoM moved against the ZMP shift
    #: of the load the compensation does not carry)
    hand_wrench: bool = False
    hand_wrench_cutoff_hz: Positive = 0.1  # [Hz] low-pass of that CoM offset
    hand_wrench_max_offset: NonNegative = 0.02  # [m] its bound
    #: in double support the desired ZMP is split into each foot's CoP and force share
    #: (False: each foot's desired CoP at its sole centre, the ZMP reference in single
    #: support); what foot damping tracks
    zmp_split: bool = True
    foot_damping: bool = False  # ankle CoP admittance from the ankle F/T sensors
    #: [rad/(N m s)] ankle angular velocity per N m of ankle torque error; None: the robot
    #: file's ``balance.foot_damping_admittance``
    foot_damping_admittance: NonNegative | None = None
    foot_damping_leak_s: Positive = 0.1  # [s] the ankle offsets decay with this time constant
    foot_damping_max_angle: NonNegative = 0.02  # [rad] bound of each ankle offset
    foot_damping_max_rate: Positive = 0.2  # [rad/s] bound of its rate
    foot_damping_min_force: NonNegative = 50.0  # [N] a foot carrying less is not regulated
    foot_damping_cop_margin: NonNegative = 0.02  # [m] desired CoPs this far inside the sole


class FTConfig(StrictModel):
    """Wrist F/T processing: the low-pass cut-off (the simulated sensor faults, noise
    included, are the scenario's ``faults.ft``)."""

    cutoff_hz: Positive = 15.0


class SqueezeConfig(StrictModel):
    """The squeeze (internal) force task, regulated from the wrist sensors.

    The values ``None`` here are the robot's: the robot file's ``squeeze:`` section
    (:class:`wbc.robot.config.SqueezeDefaults`; Talos and the G1 squeeze boxes of 10 and
    2 kg with hands of their own), resolved by :meth:`wbc.control.squeeze.SqueezeGains.of`.
    """

    #: [N] desired inward force per hand (before the box is identified)
    force: Positive | None = None
    gain: NonNegative = 2.0  # integral gain on the force error [1/s]
    integral_limit: NonNegative = 0.5  # |integral| <= this fraction of the force
    preload: NonNegative = 0.005  # [m] palm target inside the measured palm position
    approach_speed: Positive | None = None  # [m/s] inward speed before contact
    max_offset: Positive | None = None  # [m] bound of the inward hand offset
    #: [1] squeeze at least ``safety * m g (1 + |d| / pad_radius) / (2 friction)`` per hand
    #: once the box's mass m and CoG offset d (horizontal, from the grasp midpoint) are
    #: identified (0: ``force`` only); ``friction`` is the controller's assumption, not the
    #: truth
    safety: NonNegative | None = None
    friction: Positive = 0.8
    #: [m] torsional lever of a palm's contact: an identified CoG offset d from the grasp
    #: needs ``(1 + |d| / pad_radius)`` times the squeeze, or the box turns in the grasp
    pad_radius: Positive | None = None
    rate: Positive = 60.0  # [N/s] at which the desired squeeze may change
    #: ramp up from the contact force at ``rate`` when the squeeze starts (False: at once)
    ramp_from_contact: bool | None = None
    max_force: Positive | None = None  # [N] bound of the adaptive squeeze per hand


class EffortConfig(StrictModel):
    """The held box brought in while the standing posture asks a joint for more than a share
    of its effort limit (:mod:`wbc.control.effort`), in the phases that stand holding it."""

    #: [1] share of each joint's effort limit the inverse statics of the standing posture
    #: (double support, the measured load in the hands) may reach; single support about
    #: doubles the legs' share and the walk adds its dynamics (0: off). None: the robot
    #: file's (``balance.effort_ratio`` in robots/*.yaml)
    ratio: NonNegative | None = None
    gain: Positive = 0.1  # [m/s] per unit of excess share: the speed of the held point
    speed: Positive = 0.02  # [m/s] the held point moves towards the body at most this fast
    max_pull: NonNegative = 0.08  # [m] and at most this far


class ArmImpedanceConfig(StrictModel):
    """Grasp-point impedance of the arms while holding (wbc.control.arm_impedance)."""

    k_normal: NonNegative = 1500.0  # [N/m] along the palm normal before contact
    k_mid: NonNegative = 1500.0  # [N/m] on the midpoint of both palms, while squeezing
    k_tangent: NonNegative = 2500.0  # [N/m]
    #: [N s/m] 150 rather than 60: at 15 kg the box swung sideways between Talos's palms in
    #: carry_box's hold and the robot fell
    d_linear: NonNegative = 150.0
    k_tilt: NonNegative = 300.0  # [N m/rad] palm normal alignment
    k_twist: NonNegative = 300.0  # [N m/rad] rotation about the palm normal
    d_rot: NonNegative = 6.0  # [N m s/rad]
    max_force: Positive = 250.0  # [N] bound of the impedance force (squeeze and load apart)
    max_moment: Positive = 80.0  # [N m]


class ControllerConfig(StrictModel):
    """How the robot is controlled."""

    rate_hz: Positive = 200.0  # control rate; physics runs at 1 / physics_dt
    physics_dt: Positive = 0.001  # [s]
    #: who solves the phases' stacks: wbc's task-priority IK, or placo (a peer to compare)
    engine: Literal["wbc", "placo"] = "wbc"
    solver: str = "proxqp"  # QP backend of wbc's exact cascade (stacks with method: cascade)
    #: merged into every phase's stack: ``{task or constraint: {key: value}}`` (as a stack
    #: file's ``override:``; docs/tasks.md)
    stack_override: dict[str, dict[str, Any]] = Field(default_factory=dict)
    compensation: Compensation = Compensation.AUGMENTED_COM
    #: [s] the compensation fades in over this as the lift starts (0: at once). 1.0: switched
    #: on at once in carry_box the CoM target jumped 3 cm back and the ZMP hit the toes (the
    #: lift spent 28 % of its time within 2 cm of a sole edge, faded in 7 %)
    compensation_ramp_s: NonNegative = 1.0
    #: the lift as a hand-over the compensation leads (docs/results.md, "The lift"): the
    #: hands' vertical load is commanded up at ``load_rise_rate`` while the box rests on its
    #: stand, and the compensation follows that command (not the filtered measurement),
    #: rising at most as fast (no fade-in: ``compensation_ramp_s`` is not used); lift-off
    #: is latched once the palms have risen 3 mm and the load no longer rises, and only then
    #: does the box go up; the tangent springs engage where the hands are (no pull at the
    #: lift's start). False: the load followed as measured, the box raised from the lift's
    #: start. carry_box 10 kg: the lift's ZMP shift 8.2 -> 2.1 cm (none: 7.2 cm). Only with
    #: torque-controlled arms (``arm_torque_joints`` > 0; :func:`wbc.control.modes.hand_over`)
    handover: bool = True
    #: [1/s] integral gain of the hands' force regulation on the wrist sensors from the
    #: squeeze to the lift-off: each hand applies the commanded vertical load and no force
    #: along x (world; the squeeze owns y), then the correction fades out over 1 s (0: off).
    #: With stretched arms the commanded wrench was realised 20-30 N off along the arm's
    #: weak direction (joint friction 1 N m through a 0.08 m lever)
    handover_force_gain: NonNegative = 10.0
    #: the servo gains of the arms' torque-controlled joints while squeezing, scaled by this
    #: (1: the robot file's; the joints' targets are their encoders): at kp 3000 the servo
    #: locked each joint to its last reading for the 5 ms of a tick, and the box, tick-locked,
    #: read 1-3 N light on the wrist sensors (mass 2-3 % off); at 0 the arms swung free
    #: (stand-up margin 7.6 -> 3.3 cm)
    arm_torque_pd_scale: Annotated[float, Field(ge=0.0, le=1.0)] = 0.1
    #: while the box is set down, the compensated mass follows the wrist load through a
    #: low-pass that never rises (from 30 % of the descent, and on through the release);
    #: False: the load as measured, from the place's start, dropped at the release
    set_down_filter: bool = True
    set_down_cutoff_hz: NonNegative = 0.5  # [Hz] of that low-pass (0: follows falls at once)
    #: [s] when the arms go back to grasp impedance at the place, the compensation's box
    #: moves from its old reference to the palms over this time (0: at once). 1.0: in
    #: carry_box at once (5 cm) the CoM target jumped 5 mm, the ZMP 8 cm towards the toes
    #: (place margin 1.7 -> 4.1 cm)
    box_reference_blend_s: NonNegative = 1.0
    #: [N/s] the hands' load in the feed-forward and the arms' impedance: none before the
    #: lift, then the measured load rising at most this fast (both hands together; 0: the
    #: measured load throughout), the lift as a gradual hand-over. 60: followed as measured
    #: it is a positive feedback through the stretched arms (carry_box: the 15 kg box jumped
    #: onto the hands in 0.15 s, before the compensation could follow)
    load_rise_rate: NonNegative = 60.0
    #: [s] at the lift-off the compensated object goes from the measured load at the hands'
    #: midpoint to the identified mass and CoG over this time (0: at once). 1.5: at once it
    #: jumped 3 cm at carry_box's lift-off (the G1's CoM target 1.5 cm)
    identified_blend_s: NonNegative = 1.5
    identification: bool = True
    #: [m/s] the IK's grasp-point targets follow the references at most this fast (0: at
    #: once). While the arms are held at their encoders (grasp impedance, stiff while
    #: walking) only the body can move the IK's hands: 0.1, as a reset target jolted the body
    #: (carry_box: the ankles' load fell to 300 N; the walk spent 11 % of its time within
    #: 2 cm of a sole edge, at 0.1 m/s 0 %; at 0.05 m/s the box slipped 12 cm and Talos fell)
    ik_hand_speed: NonNegative = 0.1
    stabilizer: StabilizerConfig = Field(default_factory=StabilizerConfig)

    ft: FTConfig = Field(default_factory=FTConfig)
    squeeze: SqueezeConfig = Field(default_factory=SqueezeConfig)
    effort: EffortConfig = Field(default_factory=EffortConfig)
    arm_impedance: ArmImpedanceConfig = Field(default_factory=ArmImpedanceConfig)
    #: while walking, hold the box with position-controlled arms (the squeeze as a torque
    #: feed-forward) rather than the grasp impedance, whose compliant arms sway the box.
    walk_arm_position_control: bool = False
    #: at the start of each walk and place phase, move the references (and the IK's reference
    #: model) onto the measured feet, so that world targets (the place stand) are met where the
    #: robot really stands, not where its drifting reference thinks it does
    reanchor: bool = False
    #: keep identifying the object while walking (the walk's accelerations bias the estimate)
    identify_while_walking: bool = False
    #: the walks' CoM generator (wbc.gait): the analytic solution of eqs. 16-20 or Kajita's
    #: preview control, both on the augmented CoM
    gait_generator: Literal["analytic", "preview"] = "analytic"
    arm_torque_joints: Annotated[int, Field(ge=0, le=7)] = 7  # per arm, from the shoulder,
    # under grasp impedance (torque) control while holding; 0: position control + push
    #: [rad] of the forearm above horizontal while holding (None: the robot file's
    #: palm.wrist_pitch)
    wrist_pitch: float | None = None
    weight_blend_s: NonNegative = 0.0  # [s] IK weights blend to a new phase's stack (0: at once)
    velocity_feedforward: bool = False  # joint velocity targets from the IK reference
    gravity_feedforward: bool = True  # arm/torso joint targets offset by tau_g / kp
    #: the legs' static torques too (inverse statics on the soles, wbc.control.statics)
    leg_feedforward: bool = False
    #: how the legs' feed-forward splits the weight: by the ZMP reference, or as the ankle
    #: sensors measure it
    leg_feedforward_share: Literal["planned", "measured"] = "planned"
    #: while walking, the legs' feed-forward also carries the gait's planned CoM
    #: acceleration (LIPM, ``omega^2 (c - p_ref)``; wbc.control.statics): the stance sole's
    #: centre of pressure is put at the planned ZMP rather than under the CoM
    leg_feedforward_dynamics: bool = False
    #: during the lift, refuse a load above eq. 11's limit (``check_lift``'s safety factor):
    #: lower the box back and end the run as ``lift_refused`` rather than fall.
    refuse_overload: bool = True


class Perception(StrictModel):
    """What the task knows of the box: nominal pose and size (a camera's output).

    Defaults (``None``) take the box's initial position and size from ``world.object``,
    a stand-in for perception; never its mass or centre of gravity.
    """

    object_position: Vec3 | None = None
    object_size: Vec3 | None = None
    place_position: Vec3 | None = None  # where the box centre should end up [m]


class PhaseTargets(StrictModel):
    """Targets of one phase; each action reads the ones it needs (see docs/scenarios.md)."""

    com_drop: NonNegative = 0.0  # [m] CoM lowered from the nominal height
    com_shift: float = 0.0  # [m] CoM forward shift
    hand_clearance: NonNegative = 0.08  # [m] between palm and box side before approach
    grasp_offset: Vec3 = (0.0, 0.0, 0.0)  # [m] grasp point from the box centre (x, z used)
    #: [rad] squat: the torso pitched forward by this at the squat's end, held through the
    #: grasp and the lift, back upright over the stand-up (the shoulders nearer the box: the
    #: arms reach it with bent elbows, not stretched into struts)
    lean: Annotated[float, Field(ge=0.0, le=0.6)] = 0.0
    contact_force: Positive = 15.0  # [N] inward force that counts as contact
    lift_height: NonNegative = 0.05  # [m]
    #: lift: from the held point's reference height, not the palms' (carry_box: moved up to
    #: the palms at the lift's start, the IK raised the body and the hands took 26 N at once)
    lift_from_reference: bool = False
    carry_height: float | None = None  # [m] hand height while carrying (None: keep)
    carry_reach: float | None = None  # [m] box centre ahead of the CoM while carrying
    #: walk: the fewest landings (more are taken when a step would exceed the bounds below)
    steps: Annotated[int, Field(ge=0)] = 0
    #: walk: the feet midpoint's goal ``(x [m], y [m], yaw [rad])`` in the body frame at
    #: the walk's start (x forward, y to the left); ``[-0.3, 0, 0]`` steps back 0.3 m
    goal: tuple[float, float, float] = (0.0, 0.0, 0.0)
    #: [m] lateral distance of the sole centres while walking (None: the feet's at the start)
    step_width: Positive | None = None
    #: walk: the step's timing and swing; None: the robot file's (``gait`` in robots/*.yaml)
    step_duration: Positive | None = None  # [s] one step (single + double support)
    double_support_ratio: Annotated[float, Field(gt=0.0, lt=1.0)] | None = None
    step_height: NonNegative | None = None  # [m] swing-foot apex
    release_distance: NonNegative = 0.08  # [m] hands open outwards
    #: [m] place: the descent aims this far below the place position and stops at the
    #: touch-down (the wrist load falling below 30 %), so the stand, not the release, takes
    #: the box's weight even when the perceived height is a few millimetres off
    place_depth: NonNegative = 0.0
    #: [s] place: from the touch-down, the load the hands carried then is ramped to 0 over
    #: this time in every model that uses it (feed-forward, compensation); 0: the measured
    #: load is followed
    unload_time: NonNegative = 0.0
    #: [m/s] place: after the touch-down the held point keeps going down at this speed, by
    #: 1 cm at most, while the hands carry more than 10 % of the box (0: it stays)
    sink_speed: NonNegative = 0.0
    #: walk to the place: the feet midpoint ends at the place position plus this offset
    #: [m] (x, y, world), the heading kept; replaces ``goal``
    goal_from_place: tuple[float, float] | None = None
    #: walk: bounds of a step's advance; None: the robot file's (``gait``)
    max_step_length: Positive | None = None  # [m] forward or backward
    max_step_lateral: Positive | None = None  # [m] sideways
    max_step_turn: Positive | None = None  # [rad]
    goal_tolerance: NonNegative = 0.01  # [m] and [rad]: closer to the goal, no step at all
    #: [rad] stand (a hold with the box): the held box is pitched by this about the grasp
    #: axis (the line through both grasp points) and back, smoothly, during the phase, so
    #: that its vertical CoG shows in the wrist torques and is identified; 0: no tilt
    tilt: Annotated[float, Field(ge=-0.35, le=0.35)] = 0.0


#: the targets of a walk (wbc.control.phases.Walk and its footsteps)
_WALK_TARGETS = (
    "steps", "goal", "goal_from_place", "step_width", "step_duration",
    "double_support_ratio", "step_height", "max_step_length", "max_step_lateral",
    "max_step_turn", "goal_tolerance",
)  # fmt: skip

#: The targets each action reads (its behaviour in wbc.control.phases); a phase that sets
#: another is refused (:func:`wbc.scenario.load.check_references`): it would change nothing.
ACTION_TARGETS: dict[Action, tuple[str, ...]] = {
    Action.STAND: ("tilt",),
    Action.SQUAT: ("com_drop", "com_shift", "hand_clearance", "grasp_offset", "lean"),
    Action.APPROACH: ("contact_force",),
    Action.SQUEEZE: (),
    Action.LIFT: ("lift_height", "lift_from_reference"),
    Action.STAND_UP: ("com_drop", "com_shift", "carry_height", "carry_reach"),
    Action.WALK: _WALK_TARGETS,
    Action.PLACE: ("com_drop", "place_depth", "unload_time", "sink_speed"),
    Action.RELEASE: ("release_distance",),
    Action.STEP_BACK: _WALK_TARGETS,
}


#: How long a phase of an action lasts and how it ends when the scenario leaves out its
#: ``duration`` [s], ``exit`` or ``max_duration`` [s] (a phase that writes one keeps its own;
#: ``exit: null`` is no exit, the action's own end). The grasp and the lift as every shipped
#: scenario runs them: the squeeze for 1 s and until it is at 0.9 of its force (the
#: action's own end, wbc.control.phases.Squeeze; it ramps up from the contact force at
#: ``squeeze.rate``, and the lift starts once it is near its target), the lift's motion over
#: and the box lifted off (an empty box never lifts off: 3 s), the grasp's phases failed
#: past 3-4 s; the lift past 9 s (its hand-over waits up to 6 s for the lift-off, 30 kg at
#: ``load_rise_rate`` take 4.6 s).
ACTION_PHASE_DEFAULTS: dict[Action, dict[str, Any]] = {
    Action.SQUAT: {"duration": 3.0},
    Action.APPROACH: {"max_duration": 3.0},
    Action.SQUEEZE: {"duration": 1.0, "max_duration": 4.0},
    Action.LIFT: {
        "duration": 1.5,
        "exit": {"all": [{"done": True}, {"any": [{"lifted": True}, {"timeout": 3.0}]}]},
        "max_duration": 9.0,
    },
    Action.STAND_UP: {"duration": 3.0},
}


class PhaseConfig(StrictModel):
    """One phase: a name, an action, its task stack and targets, how it ends (``duration``,
    ``exit`` and ``max_duration`` left out: the action's, :data:`ACTION_PHASE_DEFAULTS`)."""

    name: str
    action: Action
    stack: str = "carry"  # the task stack solved in this phase: tasks/<stack>.yaml or a path
    #: merged into the stack (after ``controller.stack_override``): ``{task: {key: value}}``
    stack_override: dict[str, dict[str, Any]] = Field(default_factory=dict)
    targets: PhaseTargets = Field(default_factory=PhaseTargets)
    duration: Positive | None = None  # [s] motion time (and the exit when ``exit`` is unset)
    exit: ExitCondition | None = None
    max_duration: Positive | None = None  # [s] without reaching ``exit``: the phase fails

    @model_validator(mode="after")
    def _action_defaults(self) -> PhaseConfig:
        """Fill what the phase leaves out from its action's defaults."""
        for name, value in ACTION_PHASE_DEFAULTS.get(self.action, {}).items():
            if name not in self.model_fields_set:
                # set as validated, not assigned (an assignment validates the model again)
                self.__dict__[name] = (
                    ExitCondition.model_validate(value) if name == "exit" else value
                )
        return self


class RobotOverrides(StrictModel):
    """Changes a scenario makes to its robot file (``robots/<robot>.yaml``)."""

    #: joint-name glob -> PD gains of the position servos, matched before the robot file's
    pd: dict[str, PDGains] = Field(default_factory=dict)
    effort_limits: dict[str, Positive] = Field(default_factory=dict)  # [N m] by joint name


class Scenario(StrictModel):
    """One scenario file."""

    name: str = "scenario"
    description: str = ""
    robot: str = "talos"
    robot_overrides: RobotOverrides = Field(default_factory=RobotOverrides)
    world: WorldConfig = Field(default_factory=WorldConfig)
    controller: ControllerConfig = Field(default_factory=ControllerConfig)
    perception: Perception = Field(default_factory=Perception)
    #: at least one (``stand``: a single ``stand`` phase); a file without is no scenario
    phases: list[PhaseConfig] = Field(min_length=1)
    settle_time: NonNegative = 0.5  # [s] after the last phase, to check the final state
    #: [m] a scenario with a ``place`` phase succeeds only with the box's centre this close to
    #: ``perception.place_position`` at the end
    place_tolerance: Positive = 0.05
    faults: FaultsConfig = Field(default_factory=FaultsConfig)  # pushes, F/T faults (wbc.faults)
    sensor_guard: SensorGuardConfig = Field(default_factory=SensorGuardConfig)  # NaN/absurd filter
    source: str | None = Field(default=None, exclude=True)


def scenario_robot_config(scenario: Scenario) -> RobotConfig:
    """The scenario's robot file with its ``robot_overrides`` applied (its PD patterns are
    matched first, its effort limits replace the file's)."""
    config = load_robot_config(scenario.robot)
    o = scenario.robot_overrides
    if not o.pd and not o.effort_limits:
        return config
    patterns = dict(o.pd)  # first match wins: the scenario's first, the file's after
    for pattern, gains in config.pd.overrides.items():
        patterns.setdefault(pattern, gains)
    pd = config.pd.model_copy(update={"overrides": patterns})
    limits = {**config.effort_limits, **o.effort_limits}
    return config.model_copy(update={"pd": pd, "effort_limits": limits})
