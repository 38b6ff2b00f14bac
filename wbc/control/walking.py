"""The carry's walks, planned by :mod:`wbc.gait` and sampled for the controller's references.

A walk goes from the feet where the references have them to a goal pose of the
body (the feet midpoint and heading), in any direction: forward, backward,
sideways, turning on the spot, or a mix (:func:`wbc.gait.plan_footsteps_to`).
The CoM is planned by the gait's generator (analytic, eqs. 16-20, by default;
preview control selectable) for the balance model's height, that of the
augmented CoM (robot + identified object, eq. 16): the plan is made for the
whole system, and the stack's ``com`` role (on the augmented CoM under
``compensation: augmented_com``) recovers the robot CoM from it (eq. 18).

Sampling at the control period gives per tick the feet poses, the planned CoM
(the balance point), the ZMP reference, the stance schedule and the body pose
(feet midpoint, heading), which the held box follows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from wbc.gait import (
    GaitPlan,
    GaitPlanner,
    GaitSamples,
    GaitTiming,
    Generator,
    plan_footsteps_to,
    steps_needed,
)
from wbc.models._common import FloatArray
from wbc.robot.config import GaitConfig
from wbc.scenario.model import PhaseTargets

SIDES = ("left", "right")


def yaw_of(T: np.ndarray) -> float:
    """Heading [rad] of a pose, homogeneous (4, 4) or a rotation (3, 3): its x axis's."""
    return float(np.arctan2(T[1, 0], T[0, 0]))


def body_pose(feet: dict[str, np.ndarray]) -> tuple[float, float, float]:
    """Body pose of two sole poses, homogeneous (4, 4) by side: their midpoint [m] and mean
    heading [rad], ``(x, y, yaw)``."""
    yl, yr = yaw_of(feet["left"]), yaw_of(feet["right"])
    yaw = yl + 0.5 * float(np.arctan2(np.sin(yr - yl), np.cos(yr - yl)))
    mid = 0.5 * (feet["left"][:2, 3] + feet["right"][:2, 3])
    return float(mid[0]), float(mid[1]), yaw


@dataclass(frozen=True)
class Landing:
    """One footstep of a walk: which foot, where [m], shape (3,) (on the ground), yaw [rad]."""

    side: str
    position: FloatArray
    yaw: float


@dataclass(frozen=True)
class CarryWalk:
    """A planned walk sampled every ``dt`` [s] (see :class:`wbc.gait.GaitSamples`).

    Attributes:
        plan: the gait's plan (footsteps, ZMP reference and its support polygons, CoM).
        samples: the plan sampled from 0 to the end.
        dt: sample period [s].
    """

    plan: GaitPlan
    samples: GaitSamples
    dt: float

    @property
    def n_steps(self) -> int:
        """Landings."""
        return self.plan.reference.plan.n_steps

    @property
    def footsteps(self) -> list[Landing]:
        """The landings in order (for the viewer)."""
        fp = self.plan.reference.plan
        z = self.plan.ground
        return [
            Landing(fp.side(k).value, np.r_[fp.positions[k], z], float(fp.yaws[k]))
            for k in range(2, len(fp.positions))
        ]

    @property
    def n(self) -> int:
        """Number of samples."""
        return len(self.samples.t)

    @property
    def duration(self) -> float:
        """[s]"""
        return self.n * self.dt

    def feet(self, i: int) -> dict[str, tuple[FloatArray, float]]:
        """Sole centre [m], shape (3,), and yaw [rad] by side at sample ``i``."""
        s = self.samples
        return {
            "left": (s.left_foot[i], float(s.left_yaw[i])),
            "right": (s.right_foot[i], float(s.right_yaw[i])),
        }

    def body(self, i: int) -> tuple[FloatArray, float]:
        """Feet midpoint [m], shape (2,), and heading [rad] at sample ``i``."""
        s = self.samples
        return 0.5 * (s.left_foot[i, :2] + s.right_foot[i, :2]), float(s.torso_yaw[i])


def plan_carry_walk(
    feet: dict[str, np.ndarray],
    balance_xy: np.ndarray,
    height: float,
    goal: tuple[float, float, float],
    targets: PhaseTargets,
    dt: float,
    robot_mass: float,
    generator: Generator = Generator.ANALYTIC,
    gait: GaitConfig | None = None,
    sole: tuple[float, float] = (0.2, 0.1),
) -> CarryWalk | None:
    """Plan a walk of the balance point from the sole poses ``feet`` (homogeneous (4, 4) by
    side) to the body pose ``goal`` ``(x [m], y [m], yaw [rad])``, world.

    Args:
        feet: the soles where the walk starts.
        balance_xy: the balance model's CoM at the start [m], shape (2,), at rest.
        height: the balance model's CoM height above the soles [m].
        goal: where the feet midpoint and heading end.
        targets: the phase's targets: ``steps`` (the fewest landings), ``step_width``,
            ``goal_tolerance``, and the step bounds ``max_step_length``,
            ``max_step_lateral``, ``max_step_turn`` and ``step_duration``,
            ``double_support_ratio``, ``step_height`` where they are set (else ``gait``'s).
        dt: sample period [s].
        robot_mass: the robot's mass [kg] (the LIPM's; the plan is of one point mass).
        generator: the gait's CoM generator.
        gait: the robot file's walking values (None: the defaults): the ZMP inset and
            what the targets leave unset.
        sole: the soles' length and width [m] (the support polygons of the plan).

    Returns:
        The walk, or None when the goal is within ``goal_tolerance`` (no step to take).
    """
    start = body_pose(feet)
    lin = float(np.hypot(goal[0] - start[0], goal[1] - start[1]))
    turn = abs(float(np.arctan2(np.sin(goal[2] - start[2]), np.cos(goal[2] - start[2]))))
    if lin <= targets.goal_tolerance and turn <= targets.goal_tolerance:
        return None
    tg = targets
    g = gait if gait is not None else GaitConfig()

    def pick(value: float | None, robot: float) -> float:  # the phase's, else the robot's
        return float(robot if value is None else value)

    length = pick(tg.max_step_length, g.max_step_length)
    lateral = pick(tg.max_step_lateral, g.max_step_lateral)
    n = max(
        int(tg.steps),
        steps_needed(start, goal, length, length, lateral,
                     pick(tg.max_step_turn, g.max_step_turn)),
    )  # fmt: skip
    left = np.r_[feet["left"][:2, 3], yaw_of(feet["left"])]
    right = np.r_[feet["right"][:2, 3], yaw_of(feet["right"])]
    steps = plan_footsteps_to(
        left, right, goal, n, step_width=tg.step_width, foot_length=sole[0], foot_width=sole[1]
    )
    duration = pick(tg.step_duration, g.step_duration)
    ratio = pick(tg.double_support_ratio, g.double_support_ratio)
    ds = duration * ratio
    timing = GaitTiming(
        step_duration=duration,
        double_support_ratio=ratio,
        initial_shift=max(ds, HOLD_S),
        final_shift=max(ds, HOLD_S),
        hold=HOLD_S,
    )
    ground = float(np.mean([feet[s][2, 3] for s in SIDES]))
    planner = GaitPlanner(
        robot_mass, height, timing, generator=generator, preview_dt=dt,
        step_height=pick(tg.step_height, g.step_height), ground=ground, zmp_inset=g.zmp_inset,
    )  # fmt: skip
    plan = planner.plan(steps, balance_xy)
    return CarryWalk(plan, plan.sample(dt), dt)


#: [s] at rest at each end of a walk (the CoM leaves and reaches the balance point at rest),
#: and the least time the ZMP takes to move onto the first stance sole and back between
#: the feet
HOLD_S = 0.6
