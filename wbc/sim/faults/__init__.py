"""The faults the simulation loop applies around the simulator, and the sensor guard.

- :mod:`wbc.sim.faults.config`: the ``faults:`` scenario section (pydantic models).
- :class:`PushSchedule`: external pushes through ``xfrc_applied``.
- :class:`FaultInjector`: F/T noise, bias, dropout, NaN/Inf.
- :class:`SensorGuard`: controller-side rejection of non-finite or absurd readings.
- :class:`JointVelocitySaturation`: cap on commanded joint velocities.
- :class:`FaultHooks`: the calls a runner makes (see its module for the wiring).

They sit in :mod:`wbc.sim` because they wrap the simulator, below the controller
(:mod:`wbc.layers`); the runner (:mod:`wbc.control.runner`) wires them; :mod:`wbc.faults`
re-exports them next to the controller's QP failure policy.
"""

from wbc.sim.faults.config import FaultsConfig, FTFaultConfig, PushConfig
from wbc.sim.faults.guard import SensorGuard, SensorGuardConfig
from wbc.sim.faults.hooks import FaultHooks
from wbc.sim.faults.injector import FaultInjector
from wbc.sim.faults.push import PushSchedule
from wbc.sim.faults.saturation import JointVelocitySaturation

__all__ = [
    "FTFaultConfig",
    "FaultHooks",
    "FaultInjector",
    "FaultsConfig",
    "JointVelocitySaturation",
    "PushConfig",
    "PushSchedule",
    "SensorGuard",
    "SensorGuardConfig",
]
