"""The ``faults:`` scenario section: defined in :mod:`wbc.sim.faults.config`, re-exported."""

from wbc.sim.faults.config import (
    BODY_ALIASES,
    DIRECTIONS,
    FT_SENSOR_ROLES,
    FaultsConfig,
    FTFaultConfig,
    FTRole,
    PushConfig,
)

__all__ = [
    "BODY_ALIASES",
    "DIRECTIONS",
    "FT_SENSOR_ROLES",
    "FTFaultConfig",
    "FTRole",
    "FaultsConfig",
    "PushConfig",
]
