"""What a run loop calls so that viewers and recorders can follow it: :class:`Observer`.

A runner that accepts observers calls ``on_start`` once with the simulation,
``on_tick`` after every control tick, and ``on_close`` at the end; the dict
``on_close`` returns is merged into the run's metrics. :class:`Observers`
bundles several and measures the wall time spent in them, so the slowdown a
viewer causes is reported (``viewer_overhead_*`` metrics). Observers get a
*callable* that builds the :class:`~wbc.viz.frame.VizFrame`, so a tick on
which no observer wants a frame costs nothing.

:func:`frame_from_state` builds the frame from what the loop has: the sensor
readings, the simulation (the box pose, for display only) and, when there is
one, the controller's per-tick output (:class:`~wbc.control.tick_output.TickOutput`:
references, phase, targets, estimates, the IK's last solve).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from typing import Any, Protocol

import numpy as np
import pinocchio as pin

from wbc.control.carry_ik import LOGGED_ROLES, LOGGED_UNITS, Diagnostics
from wbc.control.tick_output import TickOutput
from wbc.robot.model import Robot
from wbc.viz.frame import SENSORS, Footstep, VizFrame, convex_hull, sole_corners
from wbc.viz.ik_panel import IKDiagnostics

FrameFn = Callable[[], VizFrame]


class Observer(Protocol):
    """Follows a run; all methods run on the control loop's thread."""

    def on_start(self, sim: Any) -> None:
        """Called once before the first tick with the :class:`~wbc.sim.simulation.Simulation`."""

    def on_tick(self, t: float, frame: FrameFn) -> None:
        """Called after each tick at simulation time ``t`` [s]; ``frame()`` builds the frame."""

    def on_close(self) -> dict[str, Any]:
        """Called once at the end; returns metrics to merge into the run's."""


class Observers:
    """Several observers; measures the wall time [s] they take on the loop's thread.

    A runner calls :meth:`on_start` with its simulation, :meth:`tick` once per
    control tick, and merges :meth:`on_close` into its metrics.
    """

    def __init__(self, observers: Sequence[Observer] = ()) -> None:
        self.observers = list(observers)
        self.time_s = 0.0
        self.ticks = 0
        self.startup_s = 0.0
        self.sim: Any = None
        self._data: pin.Data | None = None

    def __bool__(self) -> bool:
        return bool(self.observers)

    def on_start(self, sim: Any) -> None:
        t0 = time.perf_counter()
        self.sim = sim
        self._data = sim.robot.new_data()
        for o in self.observers:
            o.on_start(sim)
        self.startup_s = time.perf_counter() - t0  # before the loop: not a per-tick cost

    def tick(self, readings: Any, output: TickOutput | None = None) -> None:
        """After a control tick: observers may build the frame from ``readings`` and the
        controller's ``output``."""
        sim, data = self.sim, self._data
        assert sim is not None and data is not None, "on_start() first"  # caller's bug
        self.on_tick(
            float(sim.time), lambda: frame_from_state(sim.robot, data, readings, sim, output)
        )

    def on_tick(self, t: float, frame: FrameFn) -> None:
        t0 = time.perf_counter()
        cached: list[VizFrame] = []

        def once() -> VizFrame:  # several observers share one frame per tick
            if not cached:
                cached.append(frame())
            return cached[0]

        for o in self.observers:
            o.on_tick(t, once)
        self.time_s += time.perf_counter() - t0
        self.ticks += 1

    def on_close(self, wall_time_s: float | None = None) -> dict[str, Any]:
        """Close all; the merged metrics plus ``viewer_overhead_*``.

        ``viewer_overhead_s`` is the loop time spent in the observers' ticks [s],
        ``viewer_overhead_per_tick_us`` its mean per tick [us] and
        ``viewer_overhead_fraction`` its share of the run's wall time ``wall_time_s``.
        """
        metrics: dict[str, Any] = {}
        for o in self.observers:
            metrics.update(o.on_close())
        # time an observer slept on purpose (real-time pacing) is not overhead
        paced = sum(float(getattr(o, "paced_s", 0.0)) for o in self.observers)
        self.time_s -= paced
        metrics["viewer_startup_s"] = self.startup_s
        metrics["viewer_overhead_s"] = self.time_s
        metrics["viewer_overhead_per_tick_us"] = 1e6 * self.time_s / max(self.ticks, 1)
        if wall_time_s:
            metrics["viewer_overhead_fraction"] = self.time_s / max(wall_time_s - paced, 1e-9)
        return metrics


def _wrench_of(readings: Any, sensor: str) -> np.ndarray | None:
    w = getattr(readings, "wrenches", {}).get(f"{SENSORS[sensor]}")
    if w is None:
        return None
    return np.concatenate([np.asarray(w.force, dtype=float), np.asarray(w.torque, dtype=float)])


def support_polygon(robot: Robot, data: pin.Data, contacts: Sequence[str]) -> np.ndarray:
    """Convex hull of the soles in contact [m], shape (k, 2); FK must be up to date in ``data``."""
    corners = [
        sole_corners(robot, data.oMf[robot.frame_id(robot.frame(f"{side}_sole"))])
        for side in contacts
    ]
    return convex_hull(np.vstack(corners)) if corners else np.zeros((0, 2))


def frame_from_state(
    robot: Robot, data: pin.Data, readings: Any, sim: Any = None, output: TickOutput | None = None
) -> VizFrame:
    """A frame from the loop's live objects (``data`` is scratch Pinocchio data) and the
    controller's per-tick ``output``: its phase, ZMP reference, sole, hand and CoM
    targets, measured ZMP, the held object's model (the augmented CoM), the walk's
    footsteps and the IK's last solve."""
    q = np.asarray(readings.q, dtype=float)
    pin.framesForwardKinematics(robot.model, data, q)
    com = pin.centerOfMass(robot.model, data, q).copy()
    wrenches = {s: w for s in SENSORS if (w := _wrench_of(readings, s)) is not None}
    contacts = [s for s in ("left", "right") if s + "_ankle" not in wrenches
                or wrenches[s + "_ankle"][2] > 0.05 * robot.mass * 9.81]  # fmt: skip
    zmp = _zmp(readings)
    frame = VizFrame(t=float(readings.time), q=q, com=com, zmp_measured=zmp, wrenches=wrenches,
                     support_polygon=support_polygon(robot, data, contacts))  # fmt: skip
    if sim is not None:
        pose = sim.ground_truth.object_pose()
        if pose is not None:
            frame.box_pose = np.eye(4)
            frame.box_pose[:3, 3], frame.box_pose[:3, :3] = pose
    if output is not None:
        _controller_fields(frame, output, robot)
    return frame


def _zmp(readings: Any) -> np.ndarray | None:
    """ZMP on the floor (z = 0) [m] from the ankle wrenches, or None when the feet are unloaded.

    With the moment ``M`` of all ankle wrenches about the origin and their force
    ``F``, the point ``(x, y, 0)`` where the moment has no x, y part is
    ``x = -M_y / F_z``, ``y = M_x / F_z``.
    """
    force, moment = np.zeros(3), np.zeros(3)
    for side in ("left", "right"):
        w = getattr(readings, "wrenches", {}).get(f"{side}_ankle_ft")
        if w is None:
            continue
        f = np.asarray(w.force, dtype=float)
        force += f
        moment += np.asarray(w.torque, dtype=float) + np.cross(np.asarray(w.point, dtype=float), f)
    if force[2] < 1.0:
        return None
    return np.array([-moment[1] / force[2], moment[0] / force[2], 0.0])


def _controller_fields(frame: VizFrame, o: TickOutput, robot: Robot) -> None:
    frame.phase = o.phase or ""
    refs = o.refs
    z = np.asarray(refs.zmp_ref, dtype=float)
    frame.zmp_reference = np.array([z[0], z[1], 0.0])
    for side, T in refs.feet.items():
        frame.targets[f"{side}_foot"] = np.asarray(T, dtype=float)
    for side in ("left", "right"):
        frame.targets[f"{side}_hand"] = _as_pose(refs.hand_target(side))
    frame.targets["com"] = _as_pose(o.com_target)
    if o.zmp is not None:  # the controller's own measured ZMP (it accounts for the feet)
        frame.zmp_measured = np.array([o.zmp[0], o.zmp[1], 0.0])
    if o.holding and o.object_mass > 0.0:
        m_o, p_o = o.object_mass, o.object_com
        frame.com_augmented = (robot.mass * frame.com + m_o * np.asarray(p_o)) / (robot.mass + m_o)
    frame.ik = ik_diagnostics(o.ik, o.ik_levels)
    for step in o.walk.footsteps if o.walk is not None else []:
        position = np.asarray(step.position, dtype=float)
        frame.footsteps.append(Footstep(str(step.side), position, float(step.yaw)))


def ik_diagnostics(d: Diagnostics, levels: dict[str, int]) -> IKDiagnostics:
    """The IK's last solve (:class:`~wbc.control.carry_ik.Diagnostics`) for the panel,
    with each task's priority level in the stack solved (``levels``, by task name)."""
    errors = np.asarray(d.errors, dtype=float)
    n = min(len(errors), len(LOGGED_ROLES))
    active = [str(a) for a in d.active]
    return IKDiagnostics(
        roles=LOGGED_ROLES[:n],
        units=LOGGED_UNITS[:n],
        errors=errors[:n].copy(),
        residuals=np.array(d.residuals, dtype=float),
        active=active,
        n_active=len(active),
        levels=dict(levels),
    )


def _as_pose(target: Any) -> np.ndarray:
    """A target as a (4, 4) pose: poses pass, positions (3,) get the identity rotation."""
    a = np.asarray(target, dtype=float)
    if a.shape == (4, 4):
        return a
    T = np.eye(4)
    T[:3, 3] = a[:3]
    return T
