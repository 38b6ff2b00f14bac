"""What a phase behaviour reads (:class:`PhaseView`) and what it returns (:class:`Command`).

A behaviour (:mod:`wbc.control.phases`) never touches the controller: each tick the
controller builds a view (the references, the estimates, the measured state, the time
in the phase, the phase's and the controller's configuration), the behaviour returns a
command, and the controller applies it (:meth:`CarryController._apply`, in the order of
the fields below). A view is built by hand in tests (tests/test_phase_behaviours.py).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from wbc.control.filters import Unload
from wbc.control.modes import Grasp, Load
from wbc.control.references import References
from wbc.control.squeeze import SqueezeGains
from wbc.control.walking import CarryWalk
from wbc.robot.config import GaitConfig
from wbc.scenario.model import ControllerConfig, PhaseConfig


@dataclass(frozen=True)
class Estimates:
    """What the controller estimates from its sensors, this tick.

    Attributes:
        lifted: the lift-off detector saw the box leave its support.
        identifying: the identification takes samples (from the lift to the release).
        load: vertical load of the object on both hands [N] (positive pulling down).
        object_mass: mass [kg] of the object the controller believes in.
        object_com: its CoG [m], shape (3,), world.
        squeeze: measured inward force of each hand [N], by side.
        set_down_mass: [kg] the set-down's low-passed mass, None before it began.
        off_support: in the lift's hand-over, the palms have risen (the box left its stand).
    """

    lifted: bool
    identifying: bool
    load: float
    object_mass: float
    object_com: np.ndarray
    squeeze: dict[str, float]
    set_down_mass: float | None = None
    off_support: bool = False

    @property
    def squeeze_min(self) -> float:
        """The smaller hand's inward force [N]."""
        return min(self.squeeze.values())

    @property
    def squeeze_mean(self) -> float:
        """Mean inward force of the two hands [N]."""
        return 0.5 * sum(self.squeeze.values())


@dataclass(frozen=True)
class Body:
    """The robot's constants a behaviour reads.

    Attributes:
        mass: robot mass [kg].
        com_nominal: CoM of the nominal posture [m], shape (3,).
        hand_nominal: grasp points of the nominal posture [m], shape (3,) by side.
        support_nominal: feet midpoint of the nominal posture [m], shape (2,).
        palm_axis_local: each palm's normal in its hand frame, shape (3,) by side.
        palm_depth: [m] of the squeezing face from the grasp point along its normal.
        gait: the robot's gait settings (robots/<robot>.yaml).
        sole: sole length and width [m].
    """

    mass: float
    com_nominal: np.ndarray
    hand_nominal: dict[str, np.ndarray]
    support_nominal: np.ndarray
    palm_axis_local: dict[str, np.ndarray]
    palm_depth: float
    gait: GaitConfig
    sole: tuple[float, float]


def _no_overload() -> float | None:
    return None


@dataclass(frozen=True)
class PhaseView:
    """What a phase behaviour may read, one tick (read-only).

    Attributes:
        phase: the phase's configuration (``targets``, ``duration``, ...).
        controller: the scenario's controller settings.
        squeeze: the squeeze's settings (``controller.squeeze`` over the robot file's).
        t: time since the phase began [s].
        dt: control period [s].
        time: the sensor readings' time [s] (None before the first reading).
        refs: the controller's references, not to be changed: a behaviour returns new
            ones in :attr:`Command.refs`, edited on a :meth:`References.copy`
            (tests/test_phase_behaviours.py checks that none changes them).
        estimates: the estimator's view of the box and the hands.
        body: the robot's constants.
        palm_midpoint: midpoint of the grasp points from the encoders [m], shape (3,).
        ik_hands: the IK reference model's hand poses, homogeneous (4, 4), by side.
        wrist_axis: the grasp's wrist axis while holding (world, unit), shape (3,).
        perceived_box: the box's nominal centre [m] and size [m], if the task has one.
        place_position: where the box centre should be put [m], shape (3,).
        holding: a box may be held (before the release).
        lift_refused: the lift refused the load (eq. 11): the box goes back down.
        overload: the limit of eq. 11 [N] when the measured hand load is above it for the
            current posture, else None (a call: only the lift asks).
        effort_pulled: how far the held box was brought towards the body for the joints'
            effort limits [m] (:mod:`wbc.control.effort`; the walk to the place stops that
            much closer).
        arms_position_controlled: the grasp is held by the arms' joint positions alone
            (``controller.arm_torque_joints: 0``), not by the grasp impedance.
    """

    phase: PhaseConfig
    controller: ControllerConfig
    squeeze: SqueezeGains
    t: float
    dt: float
    time: float | None
    refs: References
    estimates: Estimates
    body: Body
    palm_midpoint: np.ndarray
    ik_hands: dict[str, np.ndarray]
    wrist_axis: np.ndarray
    perceived_box: tuple[np.ndarray, np.ndarray] | None = None
    place_position: np.ndarray = field(default_factory=lambda: np.zeros(3))
    holding: bool = True
    lift_refused: bool = False
    overload: Callable[[], float | None] = _no_overload
    effort_pulled: float = 0.0
    arms_position_controlled: bool = False

    def walk_height(self, com_z: float) -> float:
        """Height of the augmented CoM above the ground [m] for a robot CoM at ``com_z``
        [m] (the held object's CoG counts while ``holding``): the LIPM's of the gait."""
        e = self.estimates
        m_o, p_o = (e.object_mass, e.object_com) if self.holding else (0.0, np.zeros(3))
        M = self.body.mass
        return walk_height(M, com_z, m_o, p_o)


def walk_height(mass: float, com_z: float, m_o: float, p_o: np.ndarray) -> float:
    """Height [m] of the CoM of a robot of ``mass`` [kg] at ``com_z`` [m] and an object of
    ``m_o`` [kg] at ``p_o`` [m], shape (3,)."""
    return float((mass * com_z + m_o * p_o[2]) / (mass + m_o))


@dataclass(frozen=True)
class Carry:
    """The body moved by a walk: what the hands hold turns by ``dyaw`` [rad] about the
    vertical through ``pivot`` [m], shape (2,), then moves by ``d`` [m], shape (2,)."""

    d: np.ndarray
    dyaw: float
    pivot: np.ndarray


@dataclass
class Command:
    """What a phase behaviour asks of the controller, one tick (None / False: no change).

    The controller applies the fields in this order.

    Attributes:
        done: the behaviour's own motion is over (an exit ``done: true`` waits for it).
        refs: the new references (targets of the IK's roles: feet, balance point, CoM
            height, held point, gaps, free hands, palm and wrist axes, walking).
        carry: the body moved by a walk (``refs`` already carried along): the
            controller's own carried targets (the rate-limited hand targets, the wrist
            axis, the upright torso and pelvis) follow.
        tare: zero the wrist sensors now (hands still, nothing touched).
        restart_identification: forget the identification's samples so far.
        identify: start (True) or stop (False) the identification's sampling.
        freeze_identification: pause (True) or resume (False) the sampling.
        grasp: the grasp mode to enter.
        squeeze_from: [N] start the squeeze's force ramp from this force, its integral
            emptied.
        hold_arms: True: position-controlled arms frozen where they are (walking with the
            box); False: back to grasp impedance, the targets where the palms are.
        walk: the walk now followed (the viewer's footsteps).
        load: the load state the compensation follows.
        unload: the touch-down's hand-over ramp (enters the unloading state).
        fade_unload: [s] fade the unloaded box's compensation out over this time.
        refuse_lift: [N] the load is above eq. 11's limit: refuse the lift.
        fail: the phase failed (the run ends).
    """

    done: bool = False
    refs: References | None = None
    carry: Carry | None = None
    tare: bool = False
    restart_identification: bool = False
    identify: bool | None = None
    freeze_identification: bool | None = None
    grasp: Grasp | None = None
    squeeze_from: float | None = None
    hold_arms: bool | None = None
    walk: CarryWalk | None = None
    load: Load | None = None
    unload: Unload | None = None
    fade_unload: float | None = None
    refuse_lift: float | None = None
    fail: bool = False
