"""Disturbances and sensor faults as scenario options (the ``faults:`` section).

Example (``scenarios/*.yaml`` or ``--set faults.push.force=300``)::

    faults:
      seed: 1
      push:                       # one push (shorthand), or a list under `pushes:`
        body: torso               # torso | pelvis | box | any MuJoCo body name
        offset: [0.0, 0.0, 0.1]   # application point in the body frame [m]
        force: 200.0              # [N]
        direction: [1, 0, 0]      # world frame, normalised on use
        start: 6.0                # [s]
        duration: 0.1             # [s]
      ft:
        force_std: 2.0            # [N]
        torque_std: 0.2           # [N m]
        dropout: 0.01             # probability per tick per sensor
        nan_probability: 0.001    # probability per tick per sensor of a NaN reading
        latency: 0.01             # [s] every reading arrives this late
      joint_velocity_limit: 3.0   # [rad/s] cap on commanded joint velocities

All faults are off by default; every random draw comes from ``seed``.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, field_validator

from wbc.config.loader import StrictModel

Finite = Annotated[float, Field(allow_inf_nan=False)]
Vec3 = tuple[Finite, Finite, Finite]
NonNegative = Annotated[float, Field(ge=0.0, allow_inf_nan=False)]
Probability = Annotated[float, Field(ge=0.0, le=1.0)]

FTRole = Literal["left_wrist_ft", "right_wrist_ft", "left_ankle_ft", "right_ankle_ft"]
FT_SENSOR_ROLES: tuple[FTRole, ...] = (
    "left_wrist_ft",
    "right_wrist_ft",
    "left_ankle_ft",
    "right_ankle_ft",
)

#: Names a push ``body`` may use besides a MuJoCo body name.
BODY_ALIASES = ("torso", "pelvis", "box")

#: Named push directions in the world frame (x forward, y left, z up).
DIRECTIONS: dict[str, Vec3] = {
    "forward": (1.0, 0.0, 0.0),
    "backward": (-1.0, 0.0, 0.0),
    "left": (0.0, 1.0, 0.0),
    "right": (0.0, -1.0, 0.0),
    "up": (0.0, 0.0, 1.0),
    "down": (0.0, 0.0, -1.0),
}


class PushConfig(StrictModel):
    """An external force on one body over a time window, applied via ``xfrc_applied``.

    Attributes:
        body: ``torso``, ``pelvis``, ``box`` or a MuJoCo body name.
        offset: application point in the body frame [m], shape (3,).
        force: magnitude [N].
        direction: world-frame direction, shape (3,), or a name of :data:`DIRECTIONS`
            (``forward``, ``left``, ...), stored as its vector.
        start: start time [s]: from the start of the run, or of ``phase`` when given.
        duration: length of the push [s].
        phase: name of the scenario phase the start time is counted from (None: the run).
    """

    body: str = "torso"
    offset: Vec3 = (0.0, 0.0, 0.0)
    force: NonNegative = 0.0
    direction: Vec3 = DIRECTIONS["forward"]
    start: NonNegative = 0.0
    duration: Annotated[float, Field(gt=0.0, allow_inf_nan=False)] = 0.1
    phase: str | None = None

    @field_validator("direction", mode="before")
    @classmethod
    def _named(cls, value: object) -> object:
        if isinstance(value, str):
            if value not in DIRECTIONS:
                raise ValueError(
                    f"unknown direction '{value}': give [x, y, z] or one of "
                    + ", ".join(DIRECTIONS)
                )
            return DIRECTIONS[value]
        return value

    @field_validator("direction")
    @classmethod
    def _nonzero(cls, value: Vec3) -> Vec3:
        norm = math.sqrt(sum(c * c for c in value))
        if not math.isfinite(norm) or norm < 1e-9:
            raise ValueError("direction must be a finite non-zero vector")
        return value

    def unit_direction(self) -> Vec3:
        norm = math.sqrt(sum(c * c for c in self.direction))
        x, y, z = (c / norm for c in self.direction)
        return (x, y, z)

    @property
    def impulse(self) -> float:
        """Impulse of the push [N s]."""
        return self.force * self.duration


class FTFaultConfig(StrictModel):
    """Faults of the force/torque sensors, on top of whatever the simulator's sensor model adds.

    Attributes:
        sensors: roles affected (default all four F/T sensors).
        force_std: white noise on each force component [N].
        torque_std: white noise on each torque component [N m].
        force_bias: constant force bias, world frame [N].
        torque_bias: constant torque bias, world frame [N m].
        dropout: probability per tick and sensor that the reading is lost.
        dropout_mode: a lost reading repeats the previous one (``hold``) or reads ``nan``.
        nan_probability: probability per tick and sensor of a NaN reading.
        inf_probability: probability per tick and sensor of an infinite reading.
        latency: every reading of the sensors is delivered this late [s] (the newest
            reading at least this old; before the first one is, the first).
        start: faults active from this time [s].
        end: faults active until this time [s] (None: to the end).
    """

    sensors: list[FTRole] = Field(default_factory=lambda: list(FT_SENSOR_ROLES))
    force_std: NonNegative = 0.0
    torque_std: NonNegative = 0.0
    force_bias: Vec3 = (0.0, 0.0, 0.0)
    torque_bias: Vec3 = (0.0, 0.0, 0.0)
    dropout: Probability = 0.0
    dropout_mode: Literal["hold", "nan"] = "hold"
    nan_probability: Probability = 0.0
    inf_probability: Probability = 0.0
    latency: Annotated[float, Field(ge=0.0, le=1.0)] = 0.0
    start: NonNegative = 0.0
    end: NonNegative | None = None

    @property
    def active(self) -> bool:
        return bool(
            self.force_std
            or self.torque_std
            or any(self.force_bias)
            or any(self.torque_bias)
            or self.dropout
            or self.nan_probability
            or self.inf_probability
            or self.latency
        )


class FaultsConfig(StrictModel):
    """The ``faults:`` section of a scenario.

    Attributes:
        seed: seed of every random fault.
        push: a single push (shorthand for a one-element ``pushes``).
        pushes: pushes, any number, possibly overlapping.
        ft: force/torque sensor faults.
        joint_velocity_limit: cap on commanded joint velocities [rad/s] (None: no cap).
    """

    seed: int = 0
    push: PushConfig | None = None
    pushes: list[PushConfig] = Field(default_factory=list)
    ft: FTFaultConfig = Field(default_factory=FTFaultConfig)
    joint_velocity_limit: Annotated[float, Field(gt=0.0)] | None = None

    def all_pushes(self) -> list[PushConfig]:
        return ([self.push] if self.push is not None else []) + list(self.pushes)

    def push_keys(self) -> list[str]:
        """Dotted key of each push of :meth:`all_pushes`, for error messages."""
        first = ["faults.push"] if self.push is not None else []
        return first + [f"faults.pushes[{i}]" for i in range(len(self.pushes))]
