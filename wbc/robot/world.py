"""The world around the robot: floor, stands or tables, and the object to carry.

A scenario's ``world:`` section is validated into :class:`WorldConfig` and
added to the MuJoCo model by :func:`wbc.robot.mujoco_model.build_mujoco`.
These values are the simulator's *truth*: the controller never reads them
(it learns about the object from its wrist and ankle sensors only).

Example (YAML)::

    world:
      floor_friction: 1.0
      stands:
        - {name: pick, size: [0.4, 0.4, 0.45], position: [0.55, 0.0, 0.225]}
      object:
        size: [0.3, 0.4, 0.3]       # [m] edge lengths along the box's x, y, z
        mass: 10.0                  # [kg]
        com_offset: [0.0, 0.0, 0.0] # [m] CoG from the box centre, in the box frame
        friction: 1.0
        position: [0.55, 0.0, 0.6]  # [m] box centre in the world at the start
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field, field_validator

from wbc.config.loader import StrictModel

# NaN and infinity are refused (YAML reads .nan and .inf as floats); sizes are bounded
# so that a typo (1e9) is an error, not an unstable simulation.
Finite = Annotated[float, Field(allow_inf_nan=False)]
Vec3 = tuple[Finite, Finite, Finite]
Positive = Annotated[float, Field(gt=0.0, allow_inf_nan=False)]
Length = Annotated[float, Field(gt=0.0, le=100.0)]
Friction = Annotated[float, Field(gt=0.0, le=10.0)]
Size3 = tuple[Length, Length, Length]


class StandConfig(StrictModel):
    """A static box (stand, table) fixed to the world.

    Attributes:
        name: unique name; the MuJoCo body is ``stand_<name>``.
        size: edge lengths [m] along world x, y, z, shape (3,).
        position: centre of the box in the world [m], shape (3,) (top at ``z + size[2] / 2``).
        yaw: rotation about the world z axis [rad].
        friction: sliding friction coefficient of its surface.
    """

    name: str
    size: Size3
    position: Vec3
    yaw: Finite = 0.0
    friction: Friction = 1.0

    @property
    def top_z(self) -> float:
        """Height of the top face [m]."""
        return self.position[2] + 0.5 * self.size[2]


class ObjectConfig(StrictModel):
    """The box to carry: a free rigid body with its own mass and centre of gravity.

    Attributes:
        size: edge lengths [m] along the box's x, y, z, shape (3,).
        mass: mass [kg].
        com_offset: centre of gravity relative to the box centre [m], in the box frame, shape (3,).
        friction: sliding friction coefficient of its faces (used against hands and stands).
        position: box centre in the world at the start [m], shape (3,).
        yaw: rotation about the world z axis at the start [rad].
    """

    size: Size3 = (0.3, 0.4, 0.3)
    mass: Annotated[float, Field(ge=0.0, allow_inf_nan=False)] = 10.0
    com_offset: Vec3 = (0.0, 0.0, 0.0)
    friction: Friction = 1.0
    position: Vec3 = (0.6, 0.0, 0.15)
    yaw: Finite = 0.0


class WorldConfig(StrictModel):
    """A scenario's ``world:`` section.

    Attributes:
        floor_friction: sliding friction coefficient of the floor.
        stands: static boxes (stands, tables).
        object: the box to carry, or ``None`` for none.
    """

    floor_friction: Friction = 1.0
    stands: list[StandConfig] = Field(default_factory=list)
    object: ObjectConfig | None = None

    @field_validator("stands")
    @classmethod
    def _unique_names(cls, stands: list[StandConfig]) -> list[StandConfig]:
        names = [s.name for s in stands]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"stand names must be unique, repeated: {', '.join(dup)}")
        return stands
