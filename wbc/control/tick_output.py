"""What the carry controller computed in one tick (:class:`TickOutput`), and what it did
over a run (:class:`Outcome`): what the metrics, the log and the viewer read, instead of
the controller's internals.

:attr:`CarryController.output <wbc.control.controller.CarryController.output>` is the
last tick's, :meth:`CarryController.outcome
<wbc.control.controller.CarryController.outcome>` the run's so far. The log's columns
built from it are listed in docs/architecture.md (outputs of a run) and written by
:meth:`wbc.control.metrics.MetricsTracker.update`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from wbc.control.carry_ik import Diagnostics
from wbc.control.modes import Mode
from wbc.control.references import References
from wbc.control.walking import CarryWalk
from wbc.models.identification import ObjectEstimate
from wbc.scenario.model import Action


@dataclass(frozen=True)
class TickOutput:
    """One control tick of the carry controller. World frame, SI units; the arrays are
    this tick's (not copied: read them before the next tick).

    Attributes:
        time: the readings' time [s].
        phase_index: index of the phase in the scenario (``len(phases)`` once done).
        phase: the phase's name (None after the last; a failed phase's stays).
        action: the running phase's action (None once done or failed).
        failed: the phase that failed (None: none).
        mode: the controller's mode (:class:`~wbc.control.modes.Mode`).
        holding: a box may be held (before the release).
        refs: the references the IK was given this tick: feet (4, 4) by side,
            ``zmp_ref`` (2,), ``gap`` by side, ``hand_target(side)`` (3,), ...
        com: robot CoM from the encoders and the base pose [m], shape (3,).
        com_target: the robot CoM the balance task asked for [m], shape (3,).
        com_ik: the IK reference model's CoM [m], shape (3,).
        hand_ik: the IK reference model's grasp points [m], shape (3,) by side.
        zmp: measured ZMP [m], shape (3,) (None: feet unloaded).
        zmp_margin: signed distance of the measured ZMP inside the support polygon [m]
            (positive inside; -inf with no foot in contact).
        hand_forces: filtered, tared wrist forces on the hands [N], shape (3,) by side.
        squeeze: measured inward force of each hand [N], by side.
        load: vertical load of the object on both hands [N] (positive pulling down).
        lifted: the lift-off was detected.
        identifying: the identification takes samples.
        identification_frozen: the sampling is paused (a tilt's turn, a walk).
        estimate: the identification's result (None before it began).
        grasp_pose: the grasp frame from the encoders: origin [m] (3,), rotation (3, 3).
        object_mass: the mass of the object the controller believes in [kg].
        object_com: its CoG [m], shape (3,).
        waist_offset: the waist shift of eqs. 12-13 [m], shape (3,).
        stabilizer_offset: the ZMP feedback's CoM offset [m], shape (2,).
        effort_ratio: the worst joint's share of its effort limit in the standing posture
            [1] (:mod:`wbc.control.effort`).
        effort_pull: how far the held box was brought towards the body for it [m].
        squeeze_limit: the squeeze per hand the arms can add within the effort ratio [N].
        balance: the balance feedback's log columns by name (DCM error and integral offset,
            hand-wrench shift and offset, each foot's desired and measured CoP, force share
            and ankle offsets; units in docs/architecture.md).
        ik: the IK's last solve: role errors, level residuals, active rows, role levels.
        ik_levels: the priority level of each task of the stack solved, by task name.
        walk: the walk being followed (or last followed), None before any.
        solve_time_s: wall time of the IK solve [s].
    """

    time: float
    phase_index: int
    phase: str | None
    action: Action | None
    failed: str | None
    mode: Mode
    holding: bool
    refs: References
    com: np.ndarray
    com_target: np.ndarray
    com_ik: np.ndarray
    hand_ik: dict[str, np.ndarray]
    zmp: np.ndarray | None
    zmp_margin: float
    hand_forces: dict[str, np.ndarray]
    squeeze: dict[str, float]
    load: float
    lifted: bool
    identifying: bool
    identification_frozen: bool
    estimate: ObjectEstimate | None
    grasp_pose: tuple[np.ndarray, np.ndarray] | None
    object_mass: float
    object_com: np.ndarray
    waist_offset: np.ndarray
    stabilizer_offset: np.ndarray
    effort_ratio: float
    effort_pull: float
    squeeze_limit: float
    balance: dict[str, Any]
    ik: Diagnostics
    ik_levels: dict[str, int]
    walk: CarryWalk | None
    solve_time_s: float


@dataclass(frozen=True)
class Outcome:
    """What the controller did over the run so far (the final metrics read it).

    Attributes:
        completed: names of the phases completed, in order.
        failed: the phase that failed (None: none).
        phase: the phase under way (None once done or failed).
        lift_refused: the lift refused its load (eq. 11).
        lift_limit_n: eq. 11's limit of the refused lift's posture [N] (None: not refused).
        estimate: the identification's last result.
        feet: the sole references at the end, homogeneous (4, 4) by side.
        reanchor_shifts: ``[x m, y m, yaw rad]`` of each reanchor, shape (3,) each.
        effort_pull: how far the held box was brought towards the body [m] (the last).
        ik_first_failure: the first failed IK solve (stack, message, rows, levels).
    """

    completed: list[str]
    failed: str | None
    phase: str | None
    lift_refused: bool
    lift_limit_n: float | None
    estimate: ObjectEstimate | None
    feet: dict[str, np.ndarray]
    reanchor_shifts: list[np.ndarray]
    effort_pull: float
    ik_first_failure: dict[str, Any] | None
