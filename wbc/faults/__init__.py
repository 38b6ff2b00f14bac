"""Runtime failure handling of the controller: :class:`QPFailurePolicy`
(:mod:`wbc.faults.recovery`) relaxes, holds and logs when a QP fails.

The fault model the run loop applies around the simulator (the ``faults:`` scenario
section, pushes, F/T faults, the velocity cap, the sensor guard) is :mod:`wbc.sim.faults`.
"""

from wbc.faults.recovery import QPFailureConfig, QPFailureEvent, QPFailurePolicy

__all__ = ["QPFailureConfig", "QPFailureEvent", "QPFailurePolicy"]
