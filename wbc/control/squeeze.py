"""The squeeze's gains of one run: a scenario's ``controller.squeeze`` over its robot's
(``squeeze:`` in robots/*.yaml)."""

from __future__ import annotations

from dataclasses import dataclass

from wbc.robot.config import SqueezeDefaults
from wbc.scenario.model import SqueezeConfig


@dataclass(frozen=True)
class SqueezeGains:
    """The squeeze (internal force) task's settings, every one resolved (the meaning and
    unit of each: :class:`wbc.scenario.model.SqueezeConfig`)."""

    force: float  # [N] per hand
    gain: float  # [1/s]
    integral_limit: float  # [1] of the force
    preload: float  # [m]
    approach_speed: float  # [m/s]
    max_offset: float  # [m]
    safety: float  # [1]
    friction: float  # [1]
    pad_radius: float  # [m]
    rate: float  # [N/s]
    ramp_from_contact: bool
    max_force: float  # [N]

    @classmethod
    def of(cls, cfg: SqueezeConfig, robot: SqueezeDefaults) -> SqueezeGains:
        """A scenario's ``controller.squeeze``, each value ``None`` there the robot file's
        (the fields of :class:`~wbc.robot.config.SqueezeDefaults`)."""
        values = cfg.model_dump()
        for name, value in robot.model_dump().items():
            if values[name] is None:
                values[name] = value
        return cls(**values)
