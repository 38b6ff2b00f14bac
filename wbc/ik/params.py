"""Validated YAML parameters shared by every task and constraint entry of a stack."""

from __future__ import annotations

from dataclasses import dataclass, field

from pydantic import Field

from wbc.config.loader import StrictModel
from wbc.ik.payload import Payload


class TaskParams(StrictModel):
    """Keys every task entry accepts; task classes extend it with their own keys."""

    name: str
    type: str
    gain: float = Field(1.0, ge=0.0)  # fraction of the error removed per tick
    weight: float = Field(1.0, ge=0.0)  # relative weight inside the level
    mask: list[bool] | None = None


class ConstraintParams(StrictModel):
    """Keys every constraint entry accepts."""

    name: str
    type: str


@dataclass
class BuildContext:
    """What task and constraint builders share: the payload model of the held object."""

    payload: Payload = field(default_factory=Payload)
