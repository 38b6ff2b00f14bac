"""The sensor guard: defined in :mod:`wbc.sim.faults.guard`, re-exported."""

from wbc.sim.faults.guard import SensorGuard, SensorGuardConfig

__all__ = ["SensorGuard", "SensorGuardConfig"]
