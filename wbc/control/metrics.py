"""Per-tick log rows and the final metrics of a carry run.

Ground truth (object pose, mass, CoG) is read here for evaluation only; the
controller never sees it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from wbc.control.carry_ik import LOGGED_ROLES
from wbc.control.modes import MODES
from wbc.control.tick_output import Outcome, TickOutput
from wbc.models._common import norm
from wbc.robot.model import Robot
from wbc.scenario.model import Action, Scenario
from wbc.sim.sensors import SensorReadings
from wbc.sim.simulation import Simulation

SIDES = ("left", "right")
#: [m] the box must rise this much above its start for a lifting scenario to succeed
MIN_LIFT_RISE = 0.02


#: active hard rows of the IK kept in the log per tick (the first ones), and their name length
ACTIVE_LOGGED = 8
ACTIVE_CHARS = 64
#: [m] an IK hand error above this in the place is reported as the place's target unreached
UNREACHED = 0.01
#: the hands' columns of the IK's role errors
_HANDS = [LOGGED_ROLES.index("left_hand"), LOGGED_ROLES.index("right_hand")]


def _finite(v: float | np.floating) -> float | None:
    """A float for metrics.json, None when infinite or undefined."""
    return float(v) if np.isfinite(v) else None


class MetricsTracker:
    """Collects what the metrics need while a scenario runs."""

    def __init__(self, scenario: Scenario, robot: Robot, sim: Simulation, place: np.ndarray):
        self.scenario = scenario
        self.robot = robot
        self.sim = sim
        self.place = place
        self.margins: list[float] = []
        self.solve_times: list[float] = []
        self.squeeze: list[float] = []
        self.lift_zmp: list[np.ndarray] = []
        self.slip_ref: np.ndarray | None = None
        self.slip_max = 0.0
        self.object_dropped = False
        self.margin_now = float("nan")
        self.start_feet: np.ndarray | None = None
        self.com_error: float | None = None
        #: the identification's last update (estimate - truth in the grasp frame [m], shape
        #: (3,); the estimate's standard deviations there [m], shape (3,); mass std [kg])
        self.ident: tuple[np.ndarray, np.ndarray, float] | None = None
        obj = sim.ground_truth.object_pose()
        self.obj_z0 = obj[0][2] if obj is not None else None
        self.max_rise = 0.0  # [m] highest rise of the box above its start (truth)
        #: the place phase's largest IK hand error [m] and the hard rows active then
        self.place_ik: tuple[float, list[str]] | None = None

    def _hands_mid(self) -> np.ndarray:
        d, mm = self.sim.data, self.sim.mm
        return 0.5 * (
            d.site_xpos[mm.frame_sites["left_hand"]] + d.site_xpos[mm.frame_sites["right_hand"]]
        )

    def _in_grasp(self, p: np.ndarray) -> np.ndarray:
        """A world point [m], shape (3,), relative to the hands' midpoint, in axes that turn
        with the grasp about the vertical (x: the heading, across the right -> left hand
        axis): a box turned with the robot has not slipped."""
        d, mm = self.sim.data, self.sim.mm
        axis = d.site_xpos[mm.frame_sites["left_hand"]] - d.site_xpos[mm.frame_sites["right_hand"]]
        psi = float(np.arctan2(axis[1], axis[0])) - 0.5 * np.pi
        rel = np.asarray(p, dtype=float) - self._hands_mid()
        c, s = np.cos(psi), np.sin(psi)
        return np.array([c * rel[0] + s * rel[1], -s * rel[0] + c * rel[1], rel[2]])

    def update(self, o: TickOutput, r: SensorReadings) -> dict[str, Any]:
        """Follow one tick (the controller's output ``o``, the readings after the step
        ``r``); the log row."""
        refs = o.refs
        truth = self.sim.ground_truth
        action = o.action
        solve_time = o.solve_time_s
        self.margin_now = o.zmp_margin
        if math.isfinite(o.zmp_margin) or o.zmp_margin == -np.inf:
            self.margins.append(o.zmp_margin)
        self.solve_times.append(solve_time)
        if self.start_feet is None:
            self.start_feet = 0.5 * (refs.feet["left"][:3, 3] + refs.feet["right"][:3, 3])
        obj = truth.object_pose()
        obj_pos = obj[0] if obj is not None else np.full(3, np.nan)
        com_truth = truth.object_com() if obj is not None else None
        obj_com = com_truth if com_truth is not None else np.full(3, np.nan)
        holding = action in (Action.LIFT, Action.STAND_UP, Action.WALK, Action.PLACE)
        if obj is not None and self.obj_z0 is not None and holding:
            self.max_rise = max(self.max_rise, float(obj_pos[2] - self.obj_z0))
        if obj is not None and holding and action is not Action.LIFT:
            rel = self._in_grasp(obj_pos)
            if self.slip_ref is None:
                self.slip_ref = rel
            self.slip_max = max(self.slip_max, norm(rel - self.slip_ref))
            self.squeeze.append(min(o.squeeze[s] for s in SIDES))
            if self.slip_max > 0.15:
                self.object_dropped = True
        if action is Action.LIFT and o.zmp is not None:
            self.lift_zmp.append(o.zmp[:2].copy())
        if (o.lifted and o.holding and o.estimate is not None and action is not None
                and action not in (Action.LIFT, Action.RELEASE, Action.STEP_BACK)):  # fmt: skip
            p = o.object_com  # the last estimate while the box is held
            self.com_error = norm(p[:2] - obj_com[:2])
        if (obj is not None and self.obj_z0 is not None and o.lifted
                and action is not None and obj_pos[2] < 0.3 * self.obj_z0):  # fmt: skip
            self.object_dropped = True
        self._walked()
        e = o.estimate
        nan3 = np.full(3, np.nan)
        # the estimate against the truth in the frame it lives in: the grasp frame of the
        # encoders (a box slipping in the grasp moves its true CoG there)
        true_grasp, pitch = nan3, np.nan
        if o.grasp_pose is not None and o.identifying:
            origin, R = o.grasp_pose
            true_grasp = R.T.dot(obj_com - origin)
            pitch = float(np.arctan2(-R[2, 0], R[0, 0]))
            if (e is not None and e.lifted and np.isfinite(e.mass)
                    and not o.identification_frozen and action is not Action.LIFT):  # fmt: skip
                self.ident = (e.com_grasp - true_grasp, e.com_grasp_std.copy(), e.mass_std)
        diag = o.ik
        active = (diag.active + [""] * ACTIVE_LOGGED)[:ACTIVE_LOGGED]
        if action is Action.PLACE:  # why a place falls short: the IK's hands and limits
            e_hands = diag.errors[_HANDS]
            hands = float(np.nanmax(e_hands)) if np.isfinite(e_hands).any() else 0.0
            if self.place_ik is None or hands >= self.place_ik[0]:
                self.place_ik = (hands, list(diag.active))
        return dict(
            time=r.time,
            phase=float(o.phase_index),
            mode=float(MODES.index(o.mode)),
            zmp=o.zmp[:2] if o.zmp is not None else np.full(2, np.nan),
            zmp_ref=refs.zmp_ref,
            zmp_margin=o.zmp_margin if math.isfinite(o.zmp_margin) else np.nan,
            com=o.com,
            com_target=o.com_target,
            com_ik=o.com_ik,
            left_foot=refs.feet["left"][:3, 3].copy(),
            right_foot=refs.feet["right"][:3, 3].copy(),
            f_left_hand=o.hand_forces["left"],
            f_right_hand=o.hand_forces["right"],
            squeeze_left=o.squeeze["left"],
            squeeze_right=o.squeeze["right"],
            load=o.load,
            mass_estimate=e.mass if e is not None else np.nan,
            mass_std=e.mass_std if e is not None else np.nan,
            com_estimate=e.com if e is not None else nan3,
            com_std=e.com_std if e is not None else nan3,
            com_grasp_estimate=e.com_grasp if e is not None else nan3,
            com_grasp_std=e.com_grasp_std if e is not None else nan3,
            true_com_grasp=true_grasp,
            grasp_pitch=pitch,
            lifted=float(o.lifted),
            waist_offset=o.waist_offset,
            stabilizer_offset=o.stabilizer_offset,
            effort_ratio=o.effort_ratio,
            effort_pull=o.effort_pull,
            squeeze_limit=o.squeeze_limit,
            **o.balance,
            gap=np.array([refs.gap["left"], refs.gap["right"]]),
            hand_target_left=refs.hand_target("left"),
            hand_target_right=refs.hand_target("right"),
            hand_ref_left=o.hand_ik["left"],
            hand_ref_right=o.hand_ik["right"],
            true_hand_left=self.sim.data.site_xpos[self.sim.mm.frame_sites["left_hand"]].copy(),
            true_hand_right=self.sim.data.site_xpos[self.sim.mm.frame_sites["right_hand"]].copy(),
            solve_time_us=solve_time * 1e6,
            ik_error=diag.errors,
            ik_residual=diag.residuals,
            ik_level=diag.levels,
            ik_active=np.array(active, dtype=f"<U{ACTIVE_CHARS}"),
            ik_n_active=float(len(diag.active)),
            true_object_position=obj_pos,
            true_object_com=obj_com,
            true_object_mass=truth.object_mass or 0.0,
            true_com=truth.robot_com(),
        )

    def finish(
        self, outcome: Outcome, fell: bool, wall: float, error: str | None = None
    ) -> dict[str, Any]:
        """The run's metrics; ``error``: the :class:`~wbc.errors.WbcError` that stopped the
        loop (``"SimulationError: ..."``), if any: the run failed, and that is why."""
        truth = self.sim.ground_truth
        true_mass = truth.object_mass if self.scenario.world.object is not None else None
        if self.scenario.world.object is not None and self.scenario.world.object.mass == 0.0:
            true_mass = 0.0
        e = outcome.estimate
        ident = float(e.mass) if e is not None and np.isfinite(e.mass) else None
        err = None
        if ident is not None and true_mass:
            err = 100.0 * abs(ident - true_mass) / true_mass
        feet = 0.5 * (outcome.feet["left"][:3, 3] + outcome.feet["right"][:3, 3])
        obj = truth.object_pose()
        place_err = None
        if obj is not None and any(p.action is Action.PLACE for p in self.scenario.phases):
            place_err = float(np.linalg.norm(obj[0] - self.place))
        walked = None
        if self.start_feet is not None and self.sim.ground_truth is not None:
            walked = self._walked()
        st = np.array(self.solve_times) * 1e6
        lift = np.array(self.lift_zmp)
        shift = float(np.max(np.linalg.norm(lift - lift[0], axis=1))) if len(lift) else None
        completed = list(outcome.completed)
        # A scenario that lifts succeeds only if the box really left its stand (truth:
        # a grasp that never held the box completes every phase without lifting it).
        lifts = self.obj_z0 is not None and any(
            p.action is Action.LIFT for p in self.scenario.phases
        )
        lifted = not lifts or self.max_rise >= MIN_LIFT_RISE
        placed = place_err is None or place_err <= self.scenario.place_tolerance
        success = (error is None and not fell and not self.object_dropped
                   and outcome.failed is None and lifted and placed
                   and len(completed) == len(self.scenario.phases))  # fmt: skip
        margin = float(np.min(self.margins)) if self.margins else None
        return {
            "success": bool(success),
            "fell": bool(fell),
            "object_dropped": bool(self.object_dropped),
            "object_max_rise_m": self.max_rise if self.obj_z0 is not None else None,
            "object_lifted": bool(lifted),
            "phases_completed": completed,
            # no rise: "lift"; every phase done but the box off its target: "place"
            "failed_phase": None
            if success
            else (
                outcome.failed
                or outcome.phase
                or ("settle" if fell else None)
                or ("place" if not placed else "lift")
            ),
            "lift_refused": bool(outcome.lift_refused),
            "lift_limit_n": outcome.lift_limit_n,
            "true_object_mass_kg": true_mass,
            "identified_object_mass_kg": ident,
            "mass_error_pct": err,
            # the identification's final estimate (end of the hold: frozen while walking)
            # against the truth, in the grasp frame (x, y about horizontal, z up)
            "com_xy_error_m": _finite(float(np.linalg.norm(self.ident[0][:2])))
            if self.ident
            else None,
            # None while the vertical CoG is not observable (no tilt): nothing identified
            "com_z_error_m": _finite(float(abs(self.ident[0][2])))
            if self.ident and np.isfinite(self.ident[1][2])
            else None,
            "com_error_grasp_m": [_finite(v) for v in self.ident[0]] if self.ident else None,
            "com_std_m": [_finite(v) for v in self.ident[1]] if self.ident else None,
            "mass_std_kg": _finite(self.ident[2]) if self.ident else None,
            # the controller's CoG model (world) against the truth, last while the box is
            # held (walk and place included: slips in the grasp add to it)
            "com_xy_error_held_m": self.com_error,
            "min_zmp_margin_m": margin,
            "max_zmp_shift_lift_m": shift,
            "walked_distance_m": walked,
            "place_error_m": place_err,
            # [x m, y m, yaw rad] each reanchor moved the references by (controller.reanchor)
            "reanchor_shifts": [[float(v) for v in d] for d in outcome.reanchor_shifts],
            "squeeze_force_n": float(np.median(self.squeeze)) if self.squeeze else None,
            # [m] the held box brought towards the body for the actuators (wbc.control.effort)
            "effort_pull_m": outcome.effort_pull,
            "object_slip_m": self.slip_max if self.slip_ref is not None else None,
            # None when no tick was solved (a run stopped at its first tick)
            "solve_time_us": {
                "median": float(np.median(st)) if len(st) else None,
                "p99": float(np.percentile(st, 99)) if len(st) else None,
            },
            "realtime_factor": self.sim.time / wall if wall > 0 else None,
            "sim_time_s": self.sim.time,
            "wall_time_s": wall,
            "robot_mass_kg": self.robot.mass,
            "compensation": self.scenario.controller.compensation.value,
            "final_feet_center": feet,
            # the first failed IK solve (stack, message, conflicting rows, levels before)
            "ik_first_failure": outcome.ik_first_failure,
            "failure_reason": None
            if success
            else self._reason(fell, placed, place_err, outcome, error),
        }

    def _reason(
        self,
        fell: bool,
        placed: bool,
        place_err: float | None,
        outcome: Outcome,
        error: str | None = None,
    ) -> str:
        """One line on why the run failed, with what the IK saw where it explains it."""
        if error is not None:
            text = f"stopped by {error}"
        elif fell:
            text = "fell"
        elif self.object_dropped:
            text = "the box was dropped"
        elif outcome.failed is not None:
            text = f"phase '{outcome.failed}' failed"
        elif not placed and place_err is not None:
            text = f"the box is {100 * place_err:.1f} cm from its place target"
        else:
            text = "not every phase completed"
        if self.place_ik is not None and self.place_ik[0] > UNREACHED:
            hands, active = self.place_ik
            text += (
                f"; in the place the IK's hands stayed up to {1000 * hands:.0f} mm off their "
                "targets"
            )
            if active:
                text += f", held by the hard rows {', '.join(active)}"
        return text

    def _walked(self) -> float:
        """Largest forward distance of the measured feet midpoint from the start [m]."""
        d, mm = self.sim.data, self.sim.mm
        mid = 0.5 * (
            d.site_xpos[mm.frame_sites["left_sole"]] + d.site_xpos[mm.frame_sites["right_sole"]]
        )
        start = self.start_feet if self.start_feet is not None else mid
        self._max_walk = max(getattr(self, "_max_walk", 0.0), float(mid[0] - start[0]))
        return self._max_walk
