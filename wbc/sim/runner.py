"""Run a scenario: the control loop around :class:`~wbc.sim.simulation.Simulation`.

:func:`run_scenario` builds the robot and its world, runs a controller at the
scenario's control rate, watches for falls, measures the ZMP margin from the
sensors, logs every tick and writes the outputs::

    DIR/metrics.json    success, fell, sim_time_s, realtime_factor, min_zmp_margin_m, ...
    DIR/log.npz         per-tick columns (format: wbc.sim.log)
    DIR/scenario.yaml   the resolved scenario (defaults and overrides applied)

A controller is any object with ``reset(readings)`` and
``__call__(readings) -> JointCommand``; it sees only :class:`SensorReadings`.
The default, :class:`HoldPosture`, holds the nominal posture (standing).
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, TextIO

import numpy as np
import pinocchio as pin

from wbc.errors import ConfigError, WbcError
from wbc.robot.model import Robot, load_robot
from wbc.sim.fall import FallDetector
from wbc.sim.faults import FaultHooks, SensorGuard
from wbc.sim.log import LogWriter, write_metrics
from wbc.sim.scenario import Scenario, dump_scenario
from wbc.sim.sensors import SensorReadings
from wbc.sim.simulation import Simulation
from wbc.sim.support import SIDES, SupportMonitor

#: Ticks logged after a fall before the run stops [s].
AFTER_FALL_S = 0.5


@dataclass
class JointCommand:
    """What a controller sends: joint targets, shape (n,) each, Pinocchio order."""

    q_target: np.ndarray
    v_target: np.ndarray | None = None
    tau_ff: np.ndarray | None = None


class Controller(Protocol):
    """The interface of a controller run by :func:`run_scenario`."""

    def reset(self, readings: SensorReadings) -> None: ...

    def __call__(self, readings: SensorReadings) -> JointCommand: ...


class HoldPosture:
    """Holds the robot's nominal posture (the standing scenario)."""

    def __init__(self, robot: Robot) -> None:
        self.q_target = robot.q_nominal[7:].copy()

    def reset(self, readings: SensorReadings) -> None:
        pass

    def __call__(self, readings: SensorReadings) -> JointCommand:
        return JointCommand(self.q_target)


class Progress:
    """One progress line on the terminal: sim time, realtime factor, ZMP margin."""

    def __init__(self, duration: float, stream: TextIO | None = None, quiet: bool = False) -> None:
        self.duration = duration
        self.stream = stream or sys.stderr
        self.quiet = quiet
        self.tty = self.stream.isatty()
        self._last = -1.0
        self._last_pct = -1

    def update(self, sim_time: float, wall: float, margin: float, done: bool = False) -> None:
        if self.quiet:
            return
        pct = int(100 * sim_time / self.duration)
        if self.tty:
            if not done and wall - self._last < 0.2:
                return
        elif not done and pct // 10 == self._last_pct // 10:
            return
        self._last, self._last_pct = wall, pct
        rtf = sim_time / wall if wall > 0 else float("inf")
        text = (
            f"t = {sim_time:6.2f} / {self.duration:.2f} s  ({pct:3d} %)  "
            f"realtime x{rtf:5.1f}  ZMP margin {margin * 100:6.2f} cm"
        )
        end = "\n" if done or not self.tty else ""
        self.stream.write(("\r" if self.tty else "") + text + end)
        self.stream.flush()


@dataclass
class RunResult:
    """Outcome of a run: its metrics and where the outputs went."""

    metrics: dict[str, Any]
    out_dir: Path | None = None
    log: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    @property
    def success(self) -> bool:
        return bool(self.metrics.get("success"))


def _row(
    sim: Simulation,
    readings: SensorReadings,
    margin: float,
    zmp: np.ndarray | None,
    contacts: list[str],
) -> dict[str, Any]:
    row: dict[str, Any] = {
        "time": readings.time,
        "q": readings.q,
        "v": readings.v,
        "q_target": sim.q_target,
        "zmp": zmp if zmp is not None else np.full(3, np.nan),
        "zmp_margin": margin,
    }
    for side in SIDES:
        row[f"contact_{side}"] = float(side in contacts)
    for role, w in readings.wrenches.items():
        name = role.removesuffix("_ft")
        row[f"f_{name}"] = w.force
        row[f"tau_{name}"] = w.torque
        row[f"p_{name}"] = w.point
    if readings.imu is not None:
        row["imu_gyro"] = readings.imu.gyro
        row["imu_accel"] = readings.imu.accel
        row["imu_quat"] = readings.imu.quat
    truth = sim.ground_truth
    cop = truth.foot_cop()
    row["true_cop"] = cop if cop is not None else np.full(3, np.nan)
    row["true_com"] = truth.robot_com()
    return row


def run_scenario(
    scenario: Scenario,
    out_dir: str | Path | None = None,
    *,
    controller: Controller | None = None,
    robot: Robot | None = None,
    quiet: bool = False,
    stream: TextIO | None = None,
    observers: Any = None,
) -> RunResult:
    """Run a scenario and write its outputs into ``out_dir`` (nothing written if None).

    Args:
        scenario: the validated scenario.
        out_dir: output folder (created if missing).
        controller: the controller (default :class:`HoldPosture`).
        robot: the robot, if already loaded (default from ``scenario.robot``).
        quiet: no progress line.
        stream: where progress goes (default stderr).
        observers: viewers / recorders following the run (:class:`wbc.viz.observer.Observers`);
            their loop time is reported as ``viewer_overhead_*`` metrics.

    Raises:
        ConfigError: the robot file is invalid (bad input).
    """
    if robot is None:
        try:
            robot = load_robot(scenario.robot)
        except ConfigError as exc:
            if exc.file is not None:  # the robot file itself is at fault: it is named
                raise
            raise ConfigError(
                exc.reason, file=scenario.source, key="robot", choices=exc.choices
            ) from None
    sim = Simulation(
        robot,
        scenario.world,
        dt=scenario.control_dt,
        physics_dt=scenario.physics_dt,
        noise=scenario.sensors,
    )
    controller = controller or HoldPosture(robot)
    monitor = SupportMonitor(robot)
    pdata = robot.model.createData()
    pin.framesForwardKinematics(robot.model, pdata, robot.q_nominal)
    pelvis_site = sim.mm.frame_sites["pelvis"]
    fall = FallDetector(
        float(pdata.oMf[robot.frame_id(robot.frame("pelvis"))].translation[2]), scenario.fall
    )
    log = LogWriter(
        {
            "robot": robot.name,
            "scenario": scenario.name,
            "joint_names": robot.joint_names,
            "control_dt": scenario.control_dt,
        }
    )
    progress = Progress(scenario.duration, stream, quiet)
    # Faults (wbc.sim.faults): the controller sees faulty-then-guarded readings; the
    # metrics and the log keep the simulator's sensor values.
    hooks = FaultHooks.build(scenario.faults, sim.mm, file=scenario.source)
    guard = SensorGuard(scenario.sensor_guard)

    readings = sim.reset()
    controller.reset(readings)
    n_ticks = round(scenario.duration / scenario.control_dt)
    min_margin, cop_errors = float("inf"), []
    diverged: str | None = None
    stop_at = n_ticks
    if observers is not None:
        observers.on_start(sim)
    start = time.perf_counter()
    margin = 0.0
    for tick in range(n_ticks):
        readings = sim.read_sensors()
        margin, zmp = monitor.zmp_margin(readings)
        contacts = monitor.feet_in_contact(readings)
        min_margin = min(min_margin, margin)
        if tick % scenario.log_every == 0:
            row = _row(sim, readings, margin, zmp, contacts)
            if zmp is not None and not np.isnan(row["true_cop"][0]):
                cop_errors.append(float(np.linalg.norm(zmp[:2] - row["true_cop"][:2])))
            log.record(**row)
        data = sim.data
        if not fall.fell and fall.update(
            sim.time, data.site_xpos[pelvis_site], data.site_xmat[pelvis_site].reshape(3, 3)
        ):
            stop_at = min(n_ticks, tick + round(AFTER_FALL_S / scenario.control_dt))
        if tick >= stop_at:
            break
        try:
            command = controller(guard.filter(hooks.on_readings(readings, sim.time)))
            q_target = hooks.on_targets(sim.q_target, command.q_target, scenario.control_dt)
            hooks.before_step(sim.model, sim.data, sim.time)
            sim.step(q_target, command.v_target, command.tau_ff)
        except WbcError as exc:  # a failed run still writes its metrics and log
            diverged = f"{type(exc).__name__}: {exc}"
            break
        if observers is not None:
            observers.tick(readings, controller)
        progress.update(sim.time, time.perf_counter() - start, margin)
    wall = time.perf_counter() - start
    progress.update(sim.time, wall, margin, done=True)

    fell = fall.fell or diverged is not None
    metrics: dict[str, Any] = {
        "scenario": scenario.name,
        "robot": robot.name,
        "success": (not fell) and min_margin > 0.0,
        "fell": fell,
        "fall_reason": diverged or fall.reason,
        "fall_time_s": fall.time,
        "sim_time_s": sim.time,
        "wall_time_s": wall,
        "realtime_factor": sim.time / wall if wall > 0 else None,
        "min_zmp_margin_m": min_margin,
        "zmp_true_cop_error_max_m": max(cop_errors) if cop_errors else None,
        "zmp_true_cop_error_median_m": float(np.median(cop_errors)) if cop_errors else None,
        "robot_mass_kg": sim.mm.mass,
        "control_rate_hz": scenario.control_rate,
        "ticks": len(log),
        "faults": hooks.summary(),
        "sensor_rejections": dict(guard.rejections),
    }
    if observers is not None:
        metrics.update(observers.on_close(wall))
    result = RunResult(metrics=metrics, log=log.arrays())
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        write_metrics(out / "metrics.json", metrics)
        log.save(out / "log.npz")
        (out / "scenario.yaml").write_text(dump_scenario(scenario))
        result.out_dir = out
    return result
