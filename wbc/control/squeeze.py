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
        """A scenario's ``controller.squeeze``, each value ``None`` there the robot file's."""
        return cls(
            force=robot.force if cfg.force is None else cfg.force,
            gain=cfg.gain,
            integral_limit=cfg.integral_limit,
            preload=cfg.preload,
            approach_speed=robot.approach_speed
            if cfg.approach_speed is None
            else cfg.approach_speed,
            max_offset=robot.max_offset if cfg.max_offset is None else cfg.max_offset,
            safety=robot.safety if cfg.safety is None else cfg.safety,
            friction=cfg.friction,
            pad_radius=robot.pad_radius if cfg.pad_radius is None else cfg.pad_radius,
            rate=cfg.rate,
            ramp_from_contact=robot.ramp_from_contact
            if cfg.ramp_from_contact is None
            else cfg.ramp_from_contact,
            max_force=robot.max_force if cfg.max_force is None else cfg.max_force,
        )
