"""What the viewer draws at one instant: :class:`VizFrame`, and synthetic frames.

A :class:`VizFrame` carries everything the meshcat scene and its overlays need
for one tick: the robot configuration, the box pose, the centres of mass, the
ZMPs, the support polygon, the wrenches of the four force/torque sensors, the
phase name, the targets of the frame tasks, the footstep plan and the IK's
debugging values (:class:`~wbc.viz.ik_panel.IKDiagnostics`). Live sessions
build one from the controller state; replays build a list from a run's output
folder (:mod:`wbc.viz.runlog`). :func:`synthetic_frames` makes frames from the
robot model alone (nominal posture, a sinusoidal motion) so the viewer can be
exercised without a run.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from wbc.models import polygon
from wbc.robot.model import Robot
from wbc.viz.ik_panel import IKDiagnostics

#: Force/torque sensors drawn as wrench arrows: name -> frame role of ``robot.config.frames``.
SENSORS: dict[str, str] = {
    "left_wrist": "left_wrist_ft",
    "right_wrist": "right_wrist_ft",
    "left_ankle": "left_ankle_ft",
    "right_ankle": "right_ankle_ft",
}


@dataclass
class Footstep:
    """One planned footstep: ``side`` is ``"left"`` or ``"right"``; sole pose on the floor.

    Attributes:
        side: which foot.
        position: sole centre in the world [m], shape (3,).
        yaw: heading about the world z axis [rad].
    """

    side: str
    position: np.ndarray
    yaw: float = 0.0


@dataclass
class VizFrame:
    """The viewer's state at one instant (all quantities in the world frame).

    Attributes:
        t: time [s].
        q: robot configuration (Pinocchio, free-flyer first), shape (nq,).
        box_pose: box pose as a homogeneous transform, shape (4, 4), or None (no box).
        com: robot centre of mass [m], shape (3,).
        com_augmented: centre of mass of robot + carried object [m], shape (3,), or None.
        zmp_measured: ZMP from the ankle sensors [m], shape (3,), or None.
        zmp_reference: ZMP the controller aims at [m], shape (3,), or None.
        support_polygon: vertices of the support polygon on the floor [m], shape (k, 2).
        wrenches: sensor name (keys of :data:`SENSORS`) -> wrench the robot receives at
            the sensor, ``[fx, fy, fz, tx, ty, tz]`` [N, N m], shape (6,).
        phase: name of the current phase of the scenario.
        targets: frame-task name -> target pose, shape (4, 4).
        footsteps: the footstep plan.
        ik: the IK's role errors, level residuals and active hard rows, or None (not
            known: the panel is not shown).
    """

    t: float
    q: np.ndarray
    box_pose: np.ndarray | None = None
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))
    com_augmented: np.ndarray | None = None
    zmp_measured: np.ndarray | None = None
    zmp_reference: np.ndarray | None = None
    support_polygon: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))
    wrenches: dict[str, np.ndarray] = field(default_factory=dict)
    phase: str = ""
    targets: dict[str, np.ndarray] = field(default_factory=dict)
    footsteps: list[Footstep] = field(default_factory=list)
    ik: IKDiagnostics | None = None


#: roles, units and levels of the synthetic frames' IK diagnostics
_SYNTHETIC_IK = (
    ("com", "m", 0),
    ("left_hand", "m", 1),
    ("right_hand", "m", 1),
    ("torso", "rad", 1),
    ("posture", "rad", 1),
)


def nearest_rows(times: np.ndarray, fps: float) -> np.ndarray:
    """Indices of the samples nearest to a regular ``fps`` [Hz] grid over ``times`` [s].

    Returns unique increasing indices, shape (k,) (no interpolation: a replay shows
    logged states only).
    """
    times = np.asarray(times, dtype=float)
    if len(times) < 2:
        return np.arange(len(times))
    grid = np.arange(times[0], times[-1] + 0.5 / fps, 1.0 / fps)
    hi = np.clip(np.searchsorted(times, grid), 1, len(times) - 1)
    lo = hi - 1
    idx = np.where(np.abs(times[lo] - grid) <= np.abs(times[hi] - grid), lo, hi)
    return np.unique(idx)


def sole_corners(robot: Robot, T_world_sole: pin.SE3) -> np.ndarray:
    """Corners of a sole rectangle on the floor [m], shape (4, 2), counter-clockwise."""
    sole = robot.config.sole
    cx, cy = sole.center
    hl, hw = 0.5 * sole.length, 0.5 * sole.width
    local = np.array([[cx + sx * hl, cy + sy * hw, 0.0] for sx, sy in _CCW])
    return (T_world_sole.rotation @ local.T).T[:, :2] + T_world_sole.translation[:2]


_CCW = ((1, 1), (-1, 1), (-1, -1), (1, -1))


def convex_hull(points: np.ndarray) -> np.ndarray:
    """Convex hull of 2-D points, shape (k, 2), counter-clockwise (fewer than 3: the points)."""
    pts = np.unique(np.asarray(points, dtype=float).reshape(-1, 2), axis=0)
    return pts if len(pts) < 3 else polygon.convex_hull(pts)


def synthetic_frames(robot: Robot, duration: float = 2.0, rate_hz: float = 30.0) -> list[VizFrame]:
    """Frames of a made-up motion of ``robot`` (no physics): a squat with arm swings.

    Every field is filled with values computed from the model (centre of mass,
    sole rectangles, hand poses), so every overlay has something to draw.

    Args:
        duration: length of the motion [s].
        rate_hz: frames per second [Hz].
    """
    model, data = robot.model, robot.new_data()
    n = max(2, round(duration * rate_hz) + 1)
    arm_joints = [i for i, j in enumerate(robot.joint_names) if "arm" in j or "shoulder" in j]
    leg_joints = [i for i, j in enumerate(robot.joint_names) if "knee" in j]
    weight = robot.mass * 9.81
    frames = []
    for k in range(n):
        t = k / rate_hz
        s = np.sin(2.0 * np.pi * t / duration)
        q = robot.q_nominal.copy()
        for i in arm_joints:
            q[7 + i] += 0.3 * s
        for i in leg_joints:
            q[7 + i] += 0.2 * (1.0 - np.cos(2.0 * np.pi * t / duration))
        q[0] += 0.03 * s
        q[7:] = np.clip(q[7:], model.lowerPositionLimit[7:], model.upperPositionLimit[7:])
        pin.framesForwardKinematics(model, data, q)
        com = pin.centerOfMass(model, data, q).copy()
        T_l = data.oMf[robot.frame_id(robot.frame("left_hand"))]
        T_r = data.oMf[robot.frame_id(robot.frame("right_hand"))]
        box = np.eye(4)
        box[:3, 3] = 0.5 * (T_l.translation + T_r.translation)
        soles = [data.oMf[robot.frame_id(robot.frame(f"{s_}_sole"))] for s_ in ("left", "right")]
        polygon = convex_hull(np.vstack([sole_corners(robot, T) for T in soles]))
        share = 0.5 + 0.3 * s  # left foot's share of the weight
        zmp = np.array([com[0], com[1], 0.0])
        frames.append(
            VizFrame(
                t=t,
                q=q,
                box_pose=box,
                com=com,
                com_augmented=com + np.array([0.02, 0.0, 0.0]),
                zmp_measured=zmp + np.array([0.01 * s, 0.0, 0.0]),
                zmp_reference=zmp,
                support_polygon=polygon,
                wrenches={
                    "left_wrist": np.array([0.0, 0.0, -30.0 - 10 * s, 0.0, 0.0, 0.0]),
                    "right_wrist": np.array([0.0, 0.0, -30.0 + 10 * s, 0.0, 0.0, 0.0]),
                    "left_ankle": np.array([0.0, 0.0, share * weight, 0.0, 0.0, 0.0]),
                    "right_ankle": np.array([0.0, 0.0, (1 - share) * weight, 0.0, 0.0, 0.0]),
                },
                phase="squat" if k < n // 2 else "stand_up",
                targets={"left_hand": T_l.homogeneous.copy(), "right_hand": T_r.homogeneous.copy()},
                footsteps=[
                    Footstep(side, np.array([0.2 * (i + 1), 0.1 if side == "left" else -0.1, 0]))
                    for i, side in enumerate(("left", "right", "left"))
                ],
                ik=_synthetic_ik(s),
            )
        )
    return frames


def _synthetic_ik(s: float) -> IKDiagnostics:
    """Made-up IK diagnostics that vary with the motion's phase ``s`` in [-1, 1]."""
    roles = [r for r, _, _ in _SYNTHETIC_IK]
    errors = np.array([1e-4, 2e-3 * (1 + s), 2e-3 * (1 - s), 0.01, 0.05])
    active = ["joint_limits[knee upper]"] if s > 0.5 else []
    return IKDiagnostics(
        roles=roles,
        units=[u for _, u, _ in _SYNTHETIC_IK],
        errors=errors,
        residuals=np.array([1e-8, 0.1 * (1 + s), np.nan]),
        active=active,
        n_active=len(active),
        levels={r: level for r, _, level in _SYNTHETIC_IK},
    )
