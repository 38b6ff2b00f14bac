"""Phase behaviours: how each ``action`` of a scenario shapes the references.

A behaviour reads a :class:`~wbc.control.phase_io.PhaseView` (the references, the
estimates, the measured state, the time in the phase, its configuration) and returns a
:class:`~wbc.control.phase_io.Command` that the controller applies; it never touches the
controller. The controller calls :meth:`Behaviour.enter` and :meth:`Behaviour.start` once
when the phase begins (each with a fresh view: what ``enter`` asks is applied before
``start`` reads), then :meth:`Behaviour.update` every control tick; ``Command.done`` says
its own motion is over (an exit condition ``done: true`` can wait for it). What a
behaviour keeps between ticks (its start references, a planned walk) is its own.
"""

from __future__ import annotations

import numpy as np

from wbc.control.filters import Unload
from wbc.control.modes import Grasp, Load, hand_over
from wbc.control.phase_io import Carry, Command, PhaseView
from wbc.control.references import SIDES, References, blend_axis, move_point, rot_z, smooth
from wbc.control.walking import CarryWalk, body_pose, plan_carry_walk, yaw_of
from wbc.gait import Generator
from wbc.models._common import GRAVITY as G
from wbc.scenario.model import Action, PhaseConfig


class Behaviour:
    """Base: interpolates from the references at the start over ``duration``."""

    def __init__(self, phase: PhaseConfig) -> None:
        self.phase = phase
        self.targets = phase.targets
        self.duration = phase.duration or 1.0

    def enter(self, v: PhaseView) -> Command:
        """What the controller changes before :meth:`start` reads the references."""
        return Command()

    def start(self, v: PhaseView) -> Command:
        self.keep(v.refs)
        return Command()

    def keep(self, r: References) -> None:
        """Keep the start references the phase interpolates from."""
        self.com_z0 = r.com_z
        self.balance0 = r.balance_xy.copy()
        self.box0 = r.box_center.copy()
        self.gap0 = dict(r.gap)
        self.lean0 = r.lean
        self.free0 = {s: p.copy() for s, p in r.hand_free.items()}

    def progress(self, t: float) -> float:
        return smooth(t / self.duration)

    def update(self, v: PhaseView) -> Command:
        return Command(done=v.t >= self.duration)


class Stand(Behaviour):
    """Hold the current references; holding a lifted box with a ``tilt`` target, pitch it
    by ``tilt`` about the grasp axis and back (the vertical CoG becomes observable).

    The tilt turns both hands' wrist axes about the line through the grasp points (the
    grasp points stay): still for :attr:`SETTLE_S`, up over :attr:`TILT_UP` of the time
    left before the last :attr:`AFTER_S`, held, down over as long. The identification
    restarts at the phase's start (the hold's samples alone, none of the lift's transient)
    and pauses while the box turns and :attr:`PAUSE_S` after (the box's angular and the
    hands' accelerations are not modelled: fed those samples, carry_box's vertical CoG
    erred by 5 mm, without them by 2 mm).
    """

    SETTLE_S = 0.5  # [s] still before the tilt
    AFTER_S = 1.0  # [s] still after it
    TILT_UP = 0.3  # share of the tilt's time going up (as much coming back)
    PAUSE_S = 0.15  # [s] no identification samples after each turn of the box

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        r, e = v.refs, v.estimates
        self.tilting = self.targets.tilt != 0.0 and r.hands_active and e.lifted and e.identifying
        if not self.tilting:
            return Command()
        self.wrist0 = {}
        for s in SIDES:
            axis = r.wrist_axis[s]
            self.wrist0[s] = (v.wrist_axis if axis is None else axis).copy()
        self.axis = r.normal("right")  # right -> left grasp point: the grasp axis
        self.span = max(self.duration - self.SETTLE_S - self.AFTER_S, 0.0)
        return Command(restart_identification=True)

    def tilt_angle(self, t: float) -> float:
        """The box's pitch [rad] at ``t`` [s] since the phase began."""
        if not self.tilting or self.span <= 0.0:
            return 0.0
        u = (t - self.SETTLE_S) / self.span
        up = smooth(u / self.TILT_UP)
        down = smooth((u - (1.0 - self.TILT_UP)) / self.TILT_UP)
        return self.targets.tilt * (up - down)

    def turning(self, t: float) -> bool:
        """Is the box turning at ``t`` [s] since the phase began (or :attr:`PAUSE_S` after)?"""
        if not self.tilting or self.span <= 0.0:
            return False
        ramp = self.TILT_UP * self.span
        up = self.SETTLE_S
        down = self.SETTLE_S + self.span - ramp
        return any(t0 <= t < t0 + ramp + self.PAUSE_S for t0 in (up, down))

    def update(self, v: PhaseView) -> Command:
        t = v.t
        if not self.tilting:
            return Command(done=t >= self.duration)
        r = v.refs.copy()
        R = axis_rotation(self.axis, self.tilt_angle(t))
        for s in SIDES:
            r.wrist_axis[s] = R @ self.wrist0[s]
        frozen = self.turning(t) and t < self.duration
        return Command(done=t >= self.duration, refs=r, freeze_identification=frozen)


def axis_rotation(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation by ``angle`` [rad] about the unit ``axis``, shape (3, 3) (Rodrigues)."""
    k = np.asarray(axis, dtype=float)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


class Squat(Behaviour):
    """Lower the CoM by ``com_drop`` and bring the palms to ``hand_clearance`` off the box."""

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        self.grasp = v.perceived_box is not None
        if v.perceived_box is None:  # a plain squat: the hands stay where they are
            return Command()
        box, size = v.perceived_box
        gx, _, gz = self.targets.grasp_offset
        self.box_target = box + np.array([gx, 0.0, gz])
        self.half_width = 0.5 * size[1] + v.body.palm_depth
        self.pregrasp = {
            s: self.box_target - (self.half_width + self.targets.hand_clearance) * v.refs.normal(s)
            for s in SIDES
        }
        # Turn the hands gradually: a sudden orientation task would jerk the arms.
        local = v.body.palm_axis_local
        self.palm0 = {s: v.ik_hands[s][:3, :3] @ local[s] for s in SIDES}
        self.wrist0 = {s: v.ik_hands[s][:3, 2].copy() for s in SIDES}
        return Command()

    def update(self, v: PhaseView) -> Command:
        t = v.t
        a = self.progress(t)
        r = v.refs.copy()
        r.com_z = self.com_z0 + a * (v.body.com_nominal[2] - self.targets.com_drop - self.com_z0)
        r.balance_xy = self.balance0 + a * np.array([self.targets.com_shift, 0.0])
        r.lean = self.lean0 + a * (self.targets.lean - self.lean0)
        if not self.grasp:
            return Command(done=t >= self.duration, refs=r)
        for s in SIDES:
            r.hand_free[s] = self.free0[s] + a * (self.pregrasp[s] - self.free0[s])
            r.palm_axis[s] = blend_axis(self.palm0[s], r.normal(s), a)
            r.wrist_axis[s] = blend_axis(self.wrist0[s], v.wrist_axis, a)
        # tare near the end: the hands nearly still, nothing touched yet
        cmd = Command(refs=r, tare=t >= self.duration - 0.3 and v.time is not None)
        if t >= self.duration:
            r.hands_active = True
            r.box_center = self.box_target.copy()
            r.half_width = self.half_width
            r.gap = {s: self.targets.hand_clearance for s in SIDES}
            cmd.done = True
        return cmd


def comply(r: References, palm_midpoint: np.ndarray, height: bool = True) -> None:
    """Move the held point of ``r`` (x, and z with ``height``) to the palms' midpoint [m],
    shape (3,) (encoders), so holding a box that still rests on its support neither
    presses it down nor pushes it away."""
    r.box_center[0] = palm_midpoint[0]
    if height:
        r.box_center[2] = palm_midpoint[2]


class Approach(Behaviour):
    """Move both palms in together until the mean inward force reaches ``contact_force``."""

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        return Command(grasp=Grasp.CONTACT)

    def update(self, v: PhaseView) -> Command:
        cfg = v.squeeze
        if v.estimates.squeeze_mean >= self.targets.contact_force:
            return Command(done=True)
        r = v.refs.copy()
        for s in SIDES:
            r.gap[s] = max(r.gap[s] - cfg.approach_speed * v.dt, -cfg.max_offset)
        return Command(refs=r)


class Squeeze(Behaviour):
    """Regulate the inward force to ``controller.squeeze.force`` (or the robot file's)."""

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        cmd = Command(grasp=Grasp.SQUEEZE)
        # From the contact force up, at squeeze.rate: started at the full force, the palms
        # jolted the body (the ankles' load fell from 1000 to 200 N for a tick).
        if v.squeeze.ramp_from_contact:
            cmd.squeeze_from = v.estimates.squeeze_min
        cmd.refs = v.refs.copy()
        comply(cmd.refs, v.palm_midpoint)  # hold the box where the palms met it
        return cmd

    def update(self, v: PhaseView) -> Command:
        f = v.estimates.squeeze_min
        return Command(done=f >= 0.9 * v.squeeze.force and v.t >= self.duration)


class Lift(Behaviour):
    """Raise the box by ``lift_height``; identification runs from here on."""

    LOWER_S = 1.0  # [s] to lower a refused box back to where the lift began
    #: [s] the hand-over's longest wait for the lift-off (an empty box never lifts off;
    #: 30 kg at 60 N/s take 4.6 s)
    HANDOVER_S = 6.0

    def start(self, v: PhaseView) -> Command:
        # Lift from where the palms hold the box; with ``lift_from_reference`` from the
        # reference's height: moved up to the palms (4 mm above it after the squeeze), the
        # IK's hand target rose with it in 40 ms, the IK raised the body and, through the
        # stretched arms, the hands took 26 N of the box at once (15 kg: 1.9 -> 3.0 cm).
        r = v.refs.copy()
        if not hand_over(v.controller):  # else the tangent springs engage where the hands are
            comply(r, v.palm_midpoint, height=not self.targets.lift_from_reference)
        self.keep(r)
        self.t_lifted: float | None = None  # [s] since the phase began, the lift-off
        self.t_refused = 0.0  # [s] since the phase began, when the load was refused
        self.box_refused = self.box0.copy()  # [m] box centre reference then, shape (3,)
        return Command(refs=r, identify=True)

    def update(self, v: PhaseView) -> Command:
        t = v.t
        r = v.refs.copy()
        if v.lift_refused:  # put the box back down, then end the run
            a = smooth((t - self.t_refused) / self.LOWER_S)
            r.box_center = self.box_refused + a * (self.box0 - self.box_refused)
            return Command(refs=r, fail=a >= 1.0)
        if v.controller.refuse_overload:
            limit = v.overload()
            if limit is not None:
                self.t_refused, self.box_refused = t, v.refs.box_center.copy()
                return Command(refuse_lift=limit)
        if hand_over(v.controller):  # the box goes up once it has lifted off
            off = v.estimates.lifted or v.estimates.off_support
            if self.t_lifted is None and (off or t >= self.HANDOVER_S):
                self.t_lifted = t
            t = 0.0 if self.t_lifted is None else t - self.t_lifted
        r.box_center = self.box0 + np.array([0.0, 0.0, self.targets.lift_height]) * (
            self.progress(t)
        )
        return Command(done=t >= self.duration, refs=r)


class StandUp(Behaviour):
    """Raise the CoM back to nominal (less ``com_drop``) and bring the box to the carry pose."""

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        self.box1 = self.box0.copy()
        if self.targets.carry_height is not None:
            self.box1[2] = self.targets.carry_height
        if self.targets.carry_reach is not None:
            self.box1[0] = v.refs.support_centre()[0] + self.targets.carry_reach
        self.com_z1 = v.body.com_nominal[2] - self.targets.com_drop
        self.balance1 = v.refs.support_centre() + np.array([self.targets.com_shift, 0.0])
        return Command()

    def update(self, v: PhaseView) -> Command:
        a = self.progress(v.t)
        r = v.refs.copy()
        r.com_z = self.com_z0 + a * (self.com_z1 - self.com_z0)
        r.box_center = self.box0 + a * (self.box1 - self.box0)
        r.balance_xy = self.balance0 + a * (self.balance1 - self.balance0)
        r.lean = (1.0 - a) * self.lean0
        return Command(done=v.t >= self.duration, refs=r)


class Walk(Behaviour):
    """Walk to a goal pose of the feet, carrying what the hands hold (:mod:`wbc.control.walking`):
    ``goal`` ``(x, y, yaw)`` in the body frame at the start, or ``goal_from_place``, the feet
    midpoint's ``(x, y)`` from the place position (world); at least ``steps`` landings.
    The held box, the free hands, the wrist axes and the torso's heading follow the body
    (the feet midpoint with the planned CoM's sway along the heading)."""

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        cmd = Command()
        if not v.controller.identify_while_walking:
            cmd.freeze_identification = True
        self.walk = self.plan(v, v.refs)
        if self.walk is None:
            self.duration = 0.0
            return cmd
        if v.controller.walk_arm_position_control:
            cmd.hold_arms = True  # stiff arms while walking (see ControllerConfig)
        self.duration = self.walk.duration
        cmd.refs = v.refs.copy()
        self.begin(cmd.refs, cmd)
        return cmd

    def begin(self, r: References, cmd: Command) -> None:
        """Start following the planned walk from the feet and carried point of ``r`` (set
        walking), the walk in ``cmd``."""
        assert self.walk is not None
        self.R0 = {s: r.feet[s][:3, :3].copy() for s in SIDES}
        self.yaw0 = {s: yaw_of(r.feet[s]) for s in SIDES}
        self.point, self.heading = self.carried_point(0)
        cmd.walk = self.walk
        r.walking = True

    def goal(self, v: PhaseView, r: References) -> tuple[float, float, float]:
        """The walk's goal pose of the body ``(x [m], y [m], yaw [rad])``, world."""
        tg = self.targets
        x, y, yaw = body_pose(r.feet)
        if tg.goal_from_place is not None:
            # as much closer as the held box was brought in (wbc.control.effort)
            ahead = v.effort_pulled * np.array([np.cos(yaw), np.sin(yaw)])
            gx, gy = np.asarray(v.place_position[:2], dtype=float) + tg.goal_from_place + ahead
            return float(gx), float(gy), yaw
        dx, dy, dyaw = tg.goal
        cy, sy = np.cos(yaw), np.sin(yaw)
        return x + cy * dx - sy * dy, y + sy * dx + cy * dy, yaw + dyaw

    def plan(self, v: PhaseView, r: References) -> CarryWalk | None:
        """The walk from the references ``r`` to :meth:`goal` (None: already there)."""
        b = v.body
        return plan_carry_walk(
            r.feet, r.balance_xy, v.walk_height(r.com_z), self.goal(v, r), self.targets,
            v.dt, b.mass, Generator(v.controller.gait_generator), b.gait, sole=b.sole,
        )  # fmt: skip

    def carried_point(self, i: int) -> tuple[np.ndarray, float]:
        """The point the held box moves with at sample ``i`` [m], shape (2,), and the body
        heading [rad]: the planned CoM along the heading, the feet midpoint across it (no
        sideways sway of the box)."""
        assert self.walk is not None
        mid, heading = self.walk.body(i)
        u = np.array([np.cos(heading), np.sin(heading)])
        com = self.walk.samples.com[i, :2]
        return mid + float((com - mid) @ u) * u, heading

    def follow(self, v: PhaseView, r: References, t: float, cmd: Command) -> bool:
        """Set the feet, the balance point, the ZMP and the carried references of ``r`` at
        ``t`` [s] (the carry in ``cmd``); True at the end of the walk."""
        assert self.walk is not None
        i = min(round(t / v.dt), self.walk.n - 1)
        for side, (p, yaw) in self.walk.feet(i).items():
            r.feet[side][:3, :3] = rot_z(yaw - self.yaw0[side]) @ self.R0[side]
            r.feet[side][:3, 3] = p
        r.balance_xy = self.walk.samples.com[i, :2].copy()
        r.zmp_override = self.walk.samples.zmp_ref[i, :2].copy()
        point, heading = self.carried_point(i)
        d, dyaw = point - self.point, heading - self.heading
        r.carry_along(d, dyaw, self.point)
        cmd.carry = Carry(d, dyaw, self.point)
        self.point, self.heading = point, heading
        if i >= self.walk.n - 1:
            r.walking = False
            r.zmp_override = None
            return True
        return False

    def update(self, v: PhaseView) -> Command:
        if self.walk is None:
            return Command(done=True)
        cmd = Command(refs=v.refs.copy())
        assert cmd.refs is not None
        cmd.done = self.follow(v, cmd.refs, v.t, cmd)
        return cmd


class Place(Behaviour):
    """Bring the box centre to the place position (CoM lowered by ``com_drop``); stop going
    down as soon as the support carries the box (the wrist sensors' load falls below
    :attr:`SUPPORTED` of its weight, or for a box lighter than :attr:`MIN_WEIGHT` the stand
    pushes it up into the hands), so the hands never press it into the stand."""

    #: share of the box's weight below which the hands' load means the stand has the box: at
    #: 0.3 (the stand holding 70 %) the descending body had already pressed the 15 kg box
    #: into the stand through the stretched arms (a foot unloaded to 7 N; margin -4.6 cm),
    #: at 0.7 the touch-down is one tick earlier (0.9 cm; 10 kg unchanged)
    SUPPORTED = 0.7
    #: [N] below this identified weight (0.5 kg) the share cannot be told from the sensors'
    #: noise: the touch-down is the stand pushing the box up into the hands by PRESS_N (the
    #: 50 g box of the 0 kg runs was pressed into the stand with 130 N: margin 0.02 cm)
    MIN_WEIGHT = 5.0
    PRESS_N = 10.0  # [N]
    SETTLE_S = 0.3  # [s] held still after touch-down
    LEFT = 0.1  # share of the weight the hands may keep after the touch-down (sink_speed)
    SINK_MAX = 0.01  # [m] the held point goes down at most this far after the touch-down
    TOUCH_FROM = 0.3  # progress of the descent before which no touch-down is looked for

    @classmethod
    def touch_down_load(cls, weight: float) -> float:
        """The hands' load [N] below which the stand has a box of ``weight`` [N]."""
        return cls.SUPPORTED * weight if weight >= cls.MIN_WEIGHT else -cls.PRESS_N

    def enter(self, v: PhaseView) -> Command:
        return Command(hold_arms=False)  # set down under grasp impedance (as it was lifted)

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        self.box1 = np.array(v.place_position, dtype=float)
        self.box1[2] -= self.targets.place_depth
        self.com_z1 = v.body.com_nominal[2] - self.targets.com_drop
        self.weight = v.estimates.object_mass * G  # [N]
        self.touch_load = self.touch_down_load(self.weight)
        self.touched: float | None = None  # [s] since the phase began, at touch-down
        self.sunk = 0.0  # [m] the held point went down since the touch-down
        return Command(load=self._load(0.0, v))

    def _load(self, a: float, v: PhaseView) -> Load:
        """The load state at progress ``a``: the compensation follows the measured load
        from where a touch-down may come (the switch from stiff to impedance-held arms at
        the phase's start shakes it for 0.3 s); unfiltered, from the start."""
        on = a > self.TOUCH_FROM or not v.controller.set_down_filter
        return Load.SETTING_DOWN if on else Load.CARRIED

    def update(self, v: PhaseView) -> Command:
        t, e = v.t, v.estimates
        r = v.refs.copy()
        if self.touched is not None:
            # Still carrying part of the box: lower the held point (the body, through the
            # stretched arms) until the stand has it, by SINK_MAX at most.
            speed = self.targets.sink_speed
            if speed > 0.0 and e.load > self.LEFT * self.weight:
                step = min(speed * v.dt, self.SINK_MAX - self.sunk)
                r.box_center[2] -= step
                self.sunk += step
            done = t - self.touched >= max(self.SETTLE_S, self.targets.unload_time)
            return Command(done=done, refs=r)
        a = self.progress(t)
        r.box_center = self.box0 + a * (self.box1 - self.box0)
        r.com_z = self.com_z0 + a * (self.com_z1 - self.com_z0)
        cmd = Command(refs=r, load=self._load(a, v))
        if a > self.TOUCH_FROM and e.load < self.touch_load:
            self.touched = t
            # Hold the box where it rests. Position-controlled arms already hold it there:
            # the IK keeps the hands short of their targets (the G1: 1.5 cm back, 2.5 cm up),
            # and targets moved onto the palms dragged the box 2-3 cm back on its stand.
            if not v.arms_position_controlled:
                comply(r, v.palm_midpoint)
            if self.targets.unload_time > 0.0 and v.time is not None:
                m = e.set_down_mass if e.set_down_mass is not None else self.weight / G
                load = max(e.load, 0.0)
                cmd.unload = Unload(v.time, m, load, self.targets.unload_time)
            return cmd
        cmd.done = t >= self.duration
        return cmd


class Release(Behaviour):
    """Stop squeezing and open the hands by ``release_distance``."""

    def start(self, v: PhaseView) -> Command:
        super().start(v)
        return Command(grasp=Grasp.OPEN, identify=False)

    def update(self, v: PhaseView) -> Command:
        a = self.progress(v.t)
        r = v.refs.copy()
        for s in SIDES:
            r.gap[s] = self.gap0[s] + a * (self.targets.release_distance - self.gap0[s])
        return Command(done=v.t >= self.duration, refs=r)


class StepBack(Walk):
    """Hands back to the nominal posture and CoM to the nominal height over :attr:`HOME_S`,
    then a walk to ``goal`` (body frame; e.g. ``[-0.3, 0, 0]``: backwards, away from the
    place stand), if any."""

    HOME_S = 2.0  # [s] hands home, CoM up, the set-down box's compensation faded out

    def start(self, v: PhaseView) -> Command:
        Behaviour.start(self, v)
        r = v.refs.copy()
        self.hand0 = {s: r.hand_target(s) for s in SIDES}
        # The arms stay under grasp impedance, now towards the hands' home: handed back to
        # the IK at once, its solution jumped by 3 mm for a tick and the measured ZMP left
        # the soles (step-back margin -0.1 -> 4.9 cm).
        # The free hands start where the held ones were: left at the squat's pregrasp, the
        # IK's hand targets jumped 7 cm for this tick (15 kg, CoG 4 cm forward: the
        # measured ZMP 1.6 cm towards the heels for 10 ms).
        r.hand_free = {s: p.copy() for s, p in self.hand0.items()}
        r.hands_active = False
        r.palm_axis = dict.fromkeys(SIDES)
        r.wrist_axis = dict.fromkeys(SIDES)
        self.walk = None
        self.planned = False
        self.duration = max(self.duration, self.HOME_S)
        return Command(refs=r, fade_unload=self.HOME_S)  # the hands are open now

    def update(self, v: PhaseView) -> Command:
        t, b = v.t, v.body
        r = v.refs.copy()
        cmd = Command(refs=r)
        if t < self.HOME_S or not self.planned:
            a = smooth(min(t / self.HOME_S, 1.0))
            r.com_z = self.com_z0 + a * (b.com_nominal[2] - self.com_z0)
            for s in SIDES:  # the nominal hands, turned and moved with the feet
                home = move_point(
                    b.hand_nominal[s], r.support_centre() - b.support_nominal, r.yaw,
                    b.support_nominal,
                )  # fmt: skip
                r.hand_free[s] = self.hand0[s] + a * (home - self.hand0[s])
        if t < self.HOME_S:
            return cmd
        if not self.planned:  # from the standing posture the hands and CoM reached
            self.planned = True
            self.walk = self.plan(v, r)
            if self.walk is not None:
                self.duration = max(self.duration, self.HOME_S + self.walk.duration)
                self.begin(r, cmd)
        if self.walk is not None and not self.follow(v, r, t - self.HOME_S, cmd):
            return cmd
        cmd.done = t >= self.duration
        return cmd


BEHAVIOURS: dict[Action, type[Behaviour]] = {
    Action.STAND: Stand,
    Action.SQUAT: Squat,
    Action.APPROACH: Approach,
    Action.SQUEEZE: Squeeze,
    Action.LIFT: Lift,
    Action.STAND_UP: StandUp,
    Action.WALK: Walk,
    Action.PLACE: Place,
    Action.RELEASE: Release,
    Action.STEP_BACK: StepBack,
}


def make_behaviour(phase: PhaseConfig) -> Behaviour:
    return BEHAVIOURS[phase.action](phase)
