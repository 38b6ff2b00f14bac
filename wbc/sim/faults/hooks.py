"""The three calls a runner makes to apply a scenario's ``faults:`` section.

Wiring, in the simulation loop (each call is a no-op when its fault is off)::

    hooks = FaultHooks.build(scenario.faults, mm, file=scenario_file)
    guard = SensorGuard(SensorGuardConfig())          # controller side, always on
    while running:
        hooks.before_step(mm.model, data, data.time, phase)  # pushes -> xfrc_applied
        mujoco.mj_step(mm.model, data)
        readings = hooks.on_readings(reader.read(data), data.time)  # sensor faults
        readings = guard.filter(readings)             # what the controller sees
        q_target = hooks.on_targets(q_prev, controller(readings).q_target, dt)  # velocity cap
    metrics.update(hooks.summary())
    metrics["sensor_rejections"] = guard.total_rejections
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from wbc.robot.mujoco_model import OBJECT_BODY, MujocoModel
from wbc.sim.faults.config import FaultsConfig
from wbc.sim.faults.injector import FaultInjector
from wbc.sim.faults.push import PushSchedule
from wbc.sim.faults.saturation import JointVelocitySaturation
from wbc.sim.sensors import SensorReadings


@dataclass
class FaultHooks:
    """Pushes, sensor faults and velocity saturation of one run.

    Attributes:
        config: the ``faults:`` section.
        pushes: the push schedule.
        injector: the F/T fault injector.
        saturation: the joint velocity cap, or None.
    """

    config: FaultsConfig
    pushes: PushSchedule
    injector: FaultInjector
    saturation: JointVelocitySaturation | None = None

    @classmethod
    def build(
        cls, config: FaultsConfig | None, mm: MujocoModel, *, file: str | None = None
    ) -> FaultHooks:
        """Resolve the faults against a MuJoCo model (push bodies by alias or name).

        Raises:
            ConfigError: a push names a body the model does not have.
        """
        config = config or FaultsConfig()
        frames = mm.robot.config.frames
        aliases = {"torso": frames.torso, "pelvis": frames.pelvis, "box": OBJECT_BODY}
        pushes = PushSchedule.build(
            config.all_pushes(), mm.model, aliases, file=file, keys=config.push_keys()
        )
        injector = FaultInjector(config.ft, seed=config.seed)
        limit = config.joint_velocity_limit
        saturation = JointVelocitySaturation(limit) if limit is not None else None
        return cls(config, pushes, injector, saturation)

    def before_step(
        self, mj_model: mujoco.MjModel, mj_data: mujoco.MjData, t: float, phase: str | None = None
    ) -> np.ndarray:
        """Apply the pushes active at ``t`` (``phase``: the current phase, for phase-timed
        pushes); returns the total push force [N], world frame, shape (3,)."""
        if not self.pushes.pushes:
            return np.zeros(3)
        return self.pushes.apply(mj_model, mj_data, t, phase)

    def on_readings(self, readings: SensorReadings, t: float) -> SensorReadings:
        """The sensor readings with the F/T faults applied."""
        return self.injector.apply(readings, t)

    def on_command(self, v: np.ndarray) -> np.ndarray:
        """The commanded velocity (free-flyer first, shape (nv,)) with joints capped."""
        return self.saturation.apply(v) if self.saturation is not None else v

    def on_targets(self, q_prev: np.ndarray, q_target: np.ndarray, dt: float) -> np.ndarray:
        """Joint position targets [rad], shape (n,), rate-limited by the velocity cap."""
        if self.saturation is None:
            return q_target
        return self.saturation.apply_targets(q_prev, q_target, dt)

    def summary(self) -> dict[str, object]:
        """Fault statistics for ``metrics.json``."""
        pushes = [
            {
                "body": p.config.body,
                "force_n": p.config.force,
                "direction": list(p.direction.round(6)),
                "start_s": p.config.start,
                "phase": p.config.phase,
                "applied_at_s": self.pushes.started.get(i),
                "duration_s": p.config.duration,
                "impulse_ns": p.config.impulse,
            }
            for i, p in enumerate(self.pushes.pushes)
            if p.config.force > 0.0
        ]
        out: dict[str, object] = {
            "pushes": pushes,
            "ft_faults_injected": dict(self.injector.counts),
        }
        if self.saturation is not None:
            out["velocity_saturated_ticks"] = self.saturation.saturated_ticks
        return out
