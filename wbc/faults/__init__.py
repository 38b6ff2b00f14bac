"""Disturbances, sensor faults and runtime failure handling.

- :class:`QPFailurePolicy` (:mod:`wbc.faults.recovery`): relax, hold, log when a QP fails.
- Re-exported from :mod:`wbc.sim.faults`, where the simulation loop finds them
  (:mod:`wbc.layers`): the ``faults:`` scenario section (:class:`FaultsConfig`),
  :class:`PushSchedule` (external pushes through ``xfrc_applied``),
  :class:`FaultInjector` (F/T noise, bias, dropout, NaN/Inf), :class:`SensorGuard`
  (controller-side rejection of non-finite or absurd readings),
  :class:`JointVelocitySaturation` (cap on commanded joint velocities) and
  :class:`FaultHooks` (the calls a runner makes).
"""

from wbc.faults.recovery import QPFailureConfig, QPFailureEvent, QPFailurePolicy
from wbc.sim.faults import (
    FaultHooks,
    FaultInjector,
    FaultsConfig,
    FTFaultConfig,
    JointVelocitySaturation,
    PushConfig,
    PushSchedule,
    SensorGuard,
    SensorGuardConfig,
)

__all__ = [
    "FTFaultConfig",
    "FaultHooks",
    "FaultInjector",
    "FaultsConfig",
    "JointVelocitySaturation",
    "PushConfig",
    "PushSchedule",
    "QPFailureConfig",
    "QPFailureEvent",
    "QPFailurePolicy",
    "SensorGuard",
    "SensorGuardConfig",
]
