"""Running a task scenario in MuJoCo: the controller loop, the log, the metrics.

Outputs in ``out``: ``metrics.json``, ``log.npz`` (see :mod:`wbc.sim.log`;
``true_*`` columns are simulator truth, logged for evaluation only),
``scenario.yaml`` (the resolved scenario) and ``plots/``.
"""

from __future__ import annotations

import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from wbc.control.controller import CarryController
from wbc.control.metrics import MetricsTracker
from wbc.errors import ConfigError, WbcError
from wbc.robot.model import load_robot
from wbc.scenario.model import Scenario, scenario_robot_config
from wbc.sim.fall import FallConfig, FallDetector
from wbc.sim.faults import FaultHooks, SensorGuard
from wbc.sim.log import LogWriter, log_columns, write_metrics
from wbc.sim.simulation import Simulation


@dataclass
class CarryResult:
    metrics: dict[str, Any]
    out: Path

    @property
    def success(self) -> bool:
        return bool(self.metrics.get("success"))


def _perception(scenario: Scenario) -> tuple[tuple[np.ndarray, np.ndarray] | None, np.ndarray]:
    """The box's nominal pose and size and the place target, as the task knows them."""
    p, obj = scenario.perception, scenario.world.object
    box = None
    if obj is not None or p.object_position is not None:
        pos = p.object_position if p.object_position is not None else obj.position  # type: ignore[union-attr]
        size = p.object_size if p.object_size is not None else obj.size  # type: ignore[union-attr]
        box = (np.array(pos, dtype=float), np.array(size, dtype=float))
    place = np.array(p.place_position, dtype=float) if p.place_position is not None else None
    if place is None and box is not None:
        place = box[0].copy()
    return box, place if place is not None else np.zeros(3)


def run_carry(
    scenario: Scenario,
    out: Path,
    quiet: bool = False,
    observers: Any = None,
    recorder: Any = None,
) -> CarryResult:
    """Run a scenario with phases; write the outputs into ``out``.

    ``observers`` (:class:`wbc.viz.observer.Observers`): live viewer / video recorder,
    their loop time reported as ``viewer_overhead_*`` metrics.
    ``recorder`` (:class:`wbc.qpbench.record.QPRecorder`): receives every QP of the IK
    cascade, tagged with robot, scenario and phase (``wbc run --record-qp``); needs
    ``controller.engine: wbc``.
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "scenario.yaml").write_text(
        yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False)
    )
    robot = load_robot(scenario_robot_config(scenario))
    cfg = scenario.controller
    dt = 1.0 / cfg.rate_hz
    sim = Simulation(robot, scenario.world, dt=dt, physics_dt=cfg.physics_dt, noise=cfg.ft.noise)
    readings = sim.reset()
    box, place = _perception(scenario)
    ctrl = CarryController(robot, scenario, box, place)
    qp_tags = _attach_recorder(ctrl, recorder, scenario) if recorder is not None else None
    # Faults (wbc.sim.faults): the controller sees faulty-then-guarded readings; the tracker
    # and the log keep the simulator's sensor values.
    hooks = FaultHooks.build(scenario.faults, sim.mm, file=scenario.source)
    guard = SensorGuard(scenario.sensor_guard)
    error: str | None = None
    fall_phase: str | None = None
    fall = FallDetector(float(robot.q_nominal[2]), FallConfig(), tilt_body="torso")
    torso_body = int(sim.model.site_bodyid[sim.mm.frame_sites["torso"]])
    tracker = MetricsTracker(scenario, robot, sim, place)
    log = LogWriter(meta={"robot": robot.name, "scenario": scenario.name, "dt": dt,
                          "phases": [p.name for p in scenario.phases],
                          "sole": [robot.config.sole.length, robot.config.sole.width]})  # fmt: skip
    budget = sum((p.max_duration or p.duration or 5.0) for p in scenario.phases) + 30.0
    if observers is not None:
        observers.on_start(sim)
    wall0 = time.perf_counter()
    settle_end: float | None = None
    last_print = -1.0
    while True:
        now = sim.time
        if ctrl.finished and settle_end is None:
            settle_end = now + scenario.settle_time
        if (settle_end is not None and now >= settle_end) or now > budget:
            break
        if qp_tags is not None:
            qp_tags["phase"] = ctrl.phase_name or "settle"
        try:
            cmd = ctrl.tick(guard.filter(hooks.on_readings(readings, now)))
            q_target = hooks.on_targets(sim.q_target, cmd.q_target, dt)
            hooks.before_step(sim.model, sim.data, now, ctrl.phase_name)
            sim.step(q_target, v_target=cmd.v_target, tau_ff=cmd.tau_ff)
        except WbcError as exc:  # a failed run still writes its metrics and log
            error = f"{type(exc).__name__}: {exc}"
            break
        readings = sim.read_sensors()
        # Pelvis height, torso tilt: a deep squat pitches the pelvis by ~45 deg while the
        # torso stays upright; a fall tilts both.
        pos, _ = sim.ground_truth.base_pose()
        fell = fall.update(sim.time, pos, sim.data.xmat[torso_body].reshape(3, 3))
        if fell and fall_phase is None:
            fall_phase = ctrl.phase_name or ("settle" if ctrl.finished else None)
        row = tracker.update(ctrl, readings, cmd.solve_time_s)
        row.update(log_columns(readings, sim))  # q, world-frame wrenches, box quat (replays)
        log.record(**row)
        if observers is not None:
            observers.tick(readings, ctrl)
        if fell or tracker.object_dropped:
            break
        if not quiet and now - last_print >= 1.0:
            last_print = now
            phase = ctrl.phase_name or "-"
            margin = tracker.margin_now * 100
            print(f"\r t={now:6.2f} s  phase={phase:10s} zmp margin={margin:5.1f} cm",
                  end="", file=sys.stderr)  # fmt: skip
    wall = time.perf_counter() - wall0
    if not quiet:
        print(file=sys.stderr)
    if not ctrl.finished and ctrl.failed is None:
        ctrl.failed = ctrl.phase_name or "timeout"
    metrics = tracker.finish(ctrl, fall.fell, wall)
    metrics.update(
        fall_time_s=fall.time,
        fall_phase=fall_phase,
        fall_reason=fall.reason,
        error=error,
        faults=hooks.summary(),
        sensor_rejections=dict(guard.rejections),
        **ctrl.qp_policy.summary(),
    )
    if error is not None:
        metrics["success"] = False
    if observers is not None:
        metrics.update(observers.on_close(wall))
    log.save(out / "log.npz")
    write_metrics(out / "metrics.json", metrics)
    from wbc.plots.figures import make_figures

    make_figures(out / "log.npz", out / "plots")
    return CarryResult(metrics=metrics, out=out)


def _attach_recorder(ctrl: CarryController, recorder: Any, scenario: Scenario) -> dict[str, Any]:
    """Plug a QP recorder into the controller's wbc.ik solver; its tags dict (phase is set
    by the loop each tick)."""
    if ctrl.ik.engine_name != "wbc":
        raise ConfigError(
            f"recording QPs needs wbc's own IK, not engine '{scenario.controller.engine}'",
            file=scenario.source,
            key="controller.engine",
            choices=["wbc"],
        )
    ctrl.ik.recorder = recorder.add
    ctrl.ik.tags["scenario"] = scenario.name
    return ctrl.ik.tags
