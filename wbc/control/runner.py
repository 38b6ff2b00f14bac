"""The one runner: a scenario in MuJoCo under the carry controller, its log and metrics.

:func:`run` is the documented call (notebooks, tests, ``wbc run``)::

    import wbc.control
    result = wbc.control.run("stand", overrides=["robot=g1"], out_dir="runs/g1-stand")
    result.success, result.min_zmp_margin_m, result.metrics["fall_reason"]

Every scenario has phases (``stand`` is one ``stand`` phase). Each control tick:
the simulator's readings -> the sensor faults of ``faults:`` (:mod:`wbc.sim.faults`, the
one sensor-fault model, seeded by ``faults.seed``) -> the sensor guard -> the controller
(:class:`~wbc.control.controller.CarryController`) -> a :class:`~wbc.sim.command.JointCommand`
-> the velocity cap and the pushes -> one simulation step; then fall detection, the
metrics tracker and one log row.

Outputs in ``out_dir`` (written only after the scenario, its robot, its stacks and its
fault bodies were all checked): ``metrics.json``, ``log.npz`` (see :mod:`wbc.sim.log`;
``true_*`` columns are simulator truth, logged for evaluation only; ``sensed_f_<sensor>``
the forces the faulty sensors delivered, before the guard, when F/T faults are on),
``scenario.yaml`` (the resolved scenario) and ``plots/``.
"""

from __future__ import annotations

import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from wbc.control.controller import CarryController
from wbc.control.metrics import MetricsTracker
from wbc.errors import ConfigError, WbcError
from wbc.models._common import norm
from wbc.robot.model import load_robot
from wbc.scenario.load import check_output_dir, load_scenario, override_scenario
from wbc.scenario.model import Scenario, scenario_robot_config
from wbc.sim.fall import FallConfig, FallDetector
from wbc.sim.faults import FaultHooks, SensorGuard
from wbc.sim.log import LogWriter, log_columns, write_metrics
from wbc.sim.simulation import Simulation


@dataclass
class RunResult:
    """Outcome of a run: the metrics (``metrics.json``), where the outputs went, the log.

    The properties are the metrics most callers read, typed.
    """

    metrics: dict[str, Any]
    out_dir: Path | None = None
    log: dict[str, np.ndarray] = field(default_factory=dict, repr=False)

    @property
    def success(self) -> bool:
        return bool(self.metrics.get("success"))

    @property
    def fell(self) -> bool:
        return bool(self.metrics.get("fell"))

    @property
    def min_zmp_margin_m(self) -> float | None:
        """Smallest ZMP margin of the run [m] (positive: inside the support polygon)."""
        value = self.metrics.get("min_zmp_margin_m")
        return float(value) if value is not None else None

    @property
    def sim_time_s(self) -> float:
        return float(self.metrics.get("sim_time_s", 0.0))

    @property
    def failed_phase(self) -> str | None:
        return self.metrics.get("failed_phase")


def run(
    scenario: Scenario | str | Path,
    overrides: Sequence[str] = (),
    out_dir: str | Path | None = None,
    *,
    overwrite: bool = False,
    quiet: bool = True,
    observers: Any = None,
    recorder: Any = None,
) -> RunResult:
    """Run a scenario (a :class:`Scenario`, a name in ``scenarios/`` or a path).

    Args:
        scenario: the scenario, or its name or path.
        overrides: ``--set`` assignments (``"robot=g1"``, ``"phases.stand.duration=2"``).
        out_dir: output folder (None: nothing written).
        overwrite: allow an ``out_dir`` that already holds a run's outputs.
        quiet: no progress line.
        observers: viewers / recorders following the run (:class:`wbc.viz.observer.Observers`).
        recorder: QP recorder (:class:`wbc.qpbench.record.QPRecorder`).

    Raises:
        ConfigError: bad input (file, key, what is allowed), raised before ``out_dir`` is
            created or touched.
    """
    if isinstance(scenario, Scenario):
        task = override_scenario(scenario, overrides) if overrides else scenario
    else:
        task = load_scenario(scenario, list(overrides))
    if out_dir is not None:
        check_output_dir(out_dir, overwrite=overwrite)
    return run_scenario(task, out_dir, quiet=quiet, observers=observers, recorder=recorder)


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


#: actions that press the palms on the box: they need the robot file's ``palm``
_GRASP_ACTIONS = ("approach", "squeeze", "lift")


def load_scenario_robot(scenario: Scenario) -> Any:
    """The scenario's robot; a robot name that does not load is reported on ``robot``, a
    robot without ``palm`` that the scenario's grasp phases need on the robot file."""
    try:
        robot = load_robot(scenario_robot_config(scenario))
    except ConfigError as exc:
        if exc.file is not None:  # the robot file itself is at fault: it is named
            raise
        raise ConfigError(
            exc.reason, file=scenario.source, key="robot", choices=exc.choices
        ) from None
    grasps = [p.name for p in scenario.phases if p.action.value in _GRASP_ACTIONS]
    if grasps and robot.config.palm is None:
        raise ConfigError(
            f"the grasp phases of {scenario.source} ({', '.join(grasps)}) need the hands' "
            "squeezing faces: palm: {left_axis: [x, y, z], right_axis: [x, y, z], depth: m}",
            file=robot.config.source,
            key="palm",
        )
    return robot


def _sensed_forces(readings: Any) -> dict[str, np.ndarray]:
    """The F/T forces with the sensor faults (before the guard), ``sensed_f_<sensor>``."""
    return {f"sensed_f_{r.removesuffix('_ft')}": w.force for r, w in readings.wrenches.items()}


def run_scenario(
    scenario: Scenario,
    out: str | Path | None = None,
    quiet: bool = False,
    observers: Any = None,
    recorder: Any = None,
) -> RunResult:
    """Run a validated scenario; write the outputs into ``out`` (None: nothing written).

    ``observers`` (:class:`wbc.viz.observer.Observers`): live viewer / video recorder,
    their loop time reported as ``viewer_overhead_*`` metrics.
    ``recorder`` (:class:`wbc.qpbench.record.QPRecorder`): receives every QP of the IK
    cascade, tagged with robot, scenario and phase (``wbc run --record-qp``); needs
    ``controller.engine: wbc``.

    Raises:
        ConfigError: the robot, a stack or a push body is invalid (nothing written then).
    """
    robot = load_scenario_robot(scenario)
    cfg = scenario.controller
    dt = 1.0 / cfg.rate_hz
    sim = Simulation(robot, scenario.world, dt=dt, physics_dt=cfg.physics_dt)
    box, place = _perception(scenario)
    ctrl = CarryController(robot, scenario, box, place)
    qp_tags = _attach_recorder(ctrl, recorder, scenario) if recorder is not None else None
    # Faults (wbc.sim.faults): the controller sees faulty-then-guarded readings; the tracker
    # and the log keep the simulator's sensor values (and the faulty forces, sensed_f_*).
    hooks = FaultHooks.build(scenario.faults, sim.mm, file=scenario.source)
    guard = SensorGuard(scenario.sensor_guard)
    log_sensed = hooks.injector.config.active
    if out is not None:  # everything checked: from here on the outputs are written
        out = Path(out)
        out.mkdir(parents=True, exist_ok=True)
        (out / "scenario.yaml").write_text(
            yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False)
        )
    readings = sim.reset()
    error: str | None = None
    fall_phase: str | None = None
    fall = FallDetector(float(robot.q_nominal[2]), FallConfig(), tilt_body="torso")
    torso_body = int(sim.model.site_bodyid[sim.mm.frame_sites["torso"]])
    tracker = MetricsTracker(scenario, robot, sim, place)
    log = LogWriter(meta={"robot": robot.name, "scenario": scenario.name,
                          "description": scenario.description, "dt": dt,
                          "joint_names": robot.joint_names,
                          "phases": [p.name for p in scenario.phases],
                          "sole": [robot.config.sole.length, robot.config.sole.width]})  # fmt: skip
    budget = sum((p.max_duration or p.duration or 5.0) for p in scenario.phases) + 30.0
    cop_errors: list[float] = []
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
            sensed = hooks.on_readings(readings, now)  # the sensor faults
            cmd = ctrl.tick(guard.filter(sensed))
            q_target = hooks.on_targets(sim.q_target, cmd.q_target, dt)
            hooks.before_step(sim.model, sim.data, now, ctrl.phase_name)
            sim.step(q_target, v_target=cmd.v_target, tau_ff=cmd.tau_ff, pd_scale=cmd.pd_scale)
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
        assert ctrl.output is not None  # set by every tick
        row = tracker.update(ctrl.output, readings)
        row.update(log_columns(readings, sim))  # q, world-frame wrenches, box quat (replays)
        row["q_target"] = q_target
        if log_sensed:
            row.update(_sensed_forces(sensed))
        cop = sim.ground_truth.foot_cop()
        if cop is not None and np.all(np.isfinite(row["zmp"])):
            cop_errors.append(norm(row["zmp"] - cop[:2]))
        log.record(**row)
        if observers is not None:
            observers.tick(readings, ctrl.output)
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
    metrics = tracker.finish(ctrl.outcome(), fall.fell, wall, error)
    metrics.update(
        scenario=scenario.name,
        robot=robot.name,
        fall_time_s=fall.time,
        fall_phase=fall_phase,
        fall_reason=fall.reason,
        error=error,
        ticks=len(log),
        control_rate_hz=cfg.rate_hz,
        zmp_true_cop_error_max_m=max(cop_errors) if cop_errors else None,
        zmp_true_cop_error_median_m=float(np.median(cop_errors)) if cop_errors else None,
        faults=hooks.summary(),
        sensor_rejections=dict(guard.rejections),
        **ctrl.qp_policy.summary(),
    )
    if observers is not None:
        metrics.update(observers.on_close(wall))
    result = RunResult(metrics=metrics, out_dir=None, log=log.arrays())
    if out is not None:
        log.save(out / "log.npz")
        write_metrics(out / "metrics.json", metrics)
        from wbc.plots.figures import make_figures

        make_figures(out / "log.npz", out / "plots")
        result.out_dir = out
    return result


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
