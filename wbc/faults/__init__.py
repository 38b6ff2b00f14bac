"""Disturbances, sensor faults and runtime failure handling.

- :mod:`wbc.faults.config`: the ``faults:`` scenario section (pydantic models).
- :class:`PushSchedule`: external pushes through ``xfrc_applied``.
- :class:`FaultInjector`: F/T noise, bias, dropout, NaN/Inf.
- :class:`SensorGuard`: controller-side rejection of non-finite or absurd readings.
- :class:`JointVelocitySaturation`: cap on commanded joint velocities.
- :class:`QPFailurePolicy`: relax, hold, log when a QP fails.
- :class:`FaultHooks`: the calls a runner makes (see its module for the wiring).
"""

from wbc.faults.config import FaultsConfig, FTFaultConfig, PushConfig
from wbc.faults.guard import SensorGuard, SensorGuardConfig
from wbc.faults.hooks import FaultHooks
from wbc.faults.injector import FaultInjector
from wbc.faults.push import PushSchedule
from wbc.faults.recovery import QPFailureConfig, QPFailureEvent, QPFailurePolicy
from wbc.faults.saturation import JointVelocitySaturation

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
