"""placo's walk pattern generator on our footsteps, for the ``wbc bench gait`` comparison.

placo's :class:`placo.WalkPatternGenerator` needs a :class:`placo.HumanoidRobot`
with frames ``left_foot``, ``right_foot`` and ``trunk``: we load Talos from
example-robot-data and add them as fixed frames on the soles and the torso.
placo plans the CoM by a QP over its own time steps (single support
duration / ``single_support_timesteps``) with the ZMP constrained to the
support polygons at those steps; our timing is mapped to whole time steps.
"""

from __future__ import annotations

import functools
import os
import sysconfig
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from wbc.gait.footsteps import FootstepPlan, Side
from wbc.gait.zmp_reference import GaitTiming
from wbc.models._common import GRAVITY, FloatArray, ModelError
from wbc.models.polygon import as_polygon, signed_margin

_EXTRA_FRAMES = "".join(
    f'<link name="{name}"/><joint name="wbc_{name}" type="fixed">'
    f'<parent link="{parent}"/><child link="{name}"/></joint>\n'
    for name, parent in (
        ("left_foot", "left_sole_link"),
        ("right_foot", "right_sole_link"),
        ("trunk", "torso_2_link"),
    )
)


def example_robot_data_share() -> Path:
    """``<site-packages>/cmeel.prefix/share``, where example-robot-data installs its robots."""
    share = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "share"
    if not (share / "example-robot-data").is_dir():
        raise ModelError(
            f"example-robot-data not found under {share}: pip install example-robot-data"
        )
    return share


@functools.lru_cache(maxsize=1)
def talos_placo_robot() -> Any:
    """placo HumanoidRobot of Talos (talos_reduced) with the frames placo expects."""
    import placo

    share = example_robot_data_share()
    urdf = share / "example-robot-data" / "robots" / "talos_data" / "robots" / "talos_reduced.urdf"
    os.environ.setdefault("ROS_PACKAGE_PATH", str(share))  # package:// meshes
    content = urdf.read_text().replace("</robot>", _EXTRA_FRAMES + "</robot>")
    return placo.HumanoidRobot(str(urdf.parent), 0, content)


def placo_footsteps(plan: FootstepPlan) -> Any:
    """Our footsteps as a ``placo.Footsteps`` list (same order: initial feet, then landings)."""
    import placo

    steps = placo.Footsteps()
    for i, (xy, yaw) in enumerate(zip(plan.positions, plan.yaws, strict=True)):
        step = placo.Footstep(plan.foot_width, plan.foot_length)
        left = plan.side(i) is Side.LEFT
        step.side = placo.HumanoidRobot_Side.left if left else placo.HumanoidRobot_Side.right
        frame = np.eye(4)
        frame[:2, :2] = [[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]
        frame[:2, 3] = xy
        step.frame = frame
        steps.append(step)
    return steps


@dataclass(frozen=True)
class PlacoGait:
    """A placo walk trajectory with the accessors the benchmark needs."""

    trajectory: Any
    height: float
    g: float = GRAVITY

    @property
    def duration(self) -> float:
        return float(self.trajectory.t_end)

    def com(self, t: ArrayLike) -> tuple[FloatArray, FloatArray]:
        """CoM position [m] and acceleration [m/s^2] at ``t`` [s], each shape (N, 3)."""
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        pos = np.array([self.trajectory.get_p_world_CoM(float(x)) for x in tt])
        acc = np.array([self.trajectory.get_a_world_CoM(float(x)) for x in tt])
        return pos, acc

    def zmp_of_com(self, t: ArrayLike) -> FloatArray:
        """Eq. 16 on placo's CoM [m], shape (N, 2)."""
        pos, acc = self.com(t)
        return pos[:, :2] - self.height / self.g * acc[:, :2]

    def zmp_margin(self, t: ArrayLike, zmp: ArrayLike) -> FloatArray:
        """Signed distance [m] to placo's own support polygon at ``t`` (negative = outside)."""
        tt = np.atleast_1d(np.asarray(t, dtype=float))
        points = np.asarray(zmp, dtype=float)
        out = np.empty(len(tt))
        cache: dict[tuple[float, ...], FloatArray] = {}
        for k, x in enumerate(tt):
            support = self.trajectory.get_support(float(x))
            vertices = np.array([np.asarray(v) for v in support.support_polygon()])
            key = tuple(np.round(vertices.ravel(), 9))
            if key not in cache:
                cache[key] = as_polygon(vertices)
            out[k] = float(signed_margin(points[k, :2], cache[key]))
        return out


class PlacoWalkPeer:
    """placo's WalkPatternGenerator configured like our planner.

    Args:
        timing: our durations; mapped to placo time steps of ``dt``.
        com_height: CoM height [m].
        dt: placo's planning time step [s] (single support = whole number of them).
    """

    def __init__(self, timing: GaitTiming, com_height: float, dt: float = 0.05) -> None:
        import placo

        self.timing, self.com_height = timing, com_height
        ss = timing.step_duration * (1.0 - timing.double_support_ratio)
        ds = timing.step_duration * timing.double_support_ratio
        params = placo.HumanoidParameters()
        params.single_support_timesteps = max(round(ss / dt), 1)
        params.single_support_duration = params.single_support_timesteps * dt
        params.double_support_ratio = ds / params.single_support_duration
        params.startend_double_support_ratio = timing.initial_shift / params.single_support_duration
        params.walk_com_height = com_height
        self.params = params
        self.robot = talos_placo_robot()

    def plan(self, footsteps: FootstepPlan, com_start: ArrayLike) -> PlacoGait:
        """Plan the whole walk in one QP (horizon covering every support)."""
        import placo

        self.params.foot_length = footsteps.foot_length
        self.params.foot_width = footsteps.foot_width
        steps = placo_footsteps(footsteps)
        supports = placo.FootstepsPlanner.make_supports(steps, 0.0, True, True, True)
        duration = (
            2 * self.params.startend_double_support_duration()
            + footsteps.n_steps * self.params.single_support_duration
            + max(footsteps.n_steps - 1, 0) * self.params.double_support_duration()
        )
        self.params.planned_timesteps = int(np.ceil(duration / self.params.dt())) + 10
        generator = placo.WalkPatternGenerator(self.robot, self.params)
        start = np.array([*np.asarray(com_start, dtype=float)[:2], self.com_height])
        trajectory = generator.plan(supports, start, 0.0)
        return PlacoGait(trajectory, self.com_height)
