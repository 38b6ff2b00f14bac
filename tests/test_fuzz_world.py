"""Fuzzing the world section (floor, stands, box) down to the compiled MuJoCo model."""

from __future__ import annotations

import pytest
from _fuzz import FUZZ, assert_only_wbc_errors, mutated
from hypothesis import given, settings
from hypothesis import strategies as st

from wbc.config.loader import validate
from wbc.errors import ConfigError
from wbc.robot.mujoco_model import build_mujoco
from wbc.robot.world import WorldConfig

WORLD = {
    "floor_friction": 1.0,
    "stands": [
        {"name": "pick", "size": [0.2, 0.25, 0.375], "position": [0.5, 0.0, 0.1875]},
        {"name": "place", "size": [0.2, 0.25, 0.55], "position": [1.55, 0.0, 0.275]},
    ],
    "object": {
        "size": [0.25, 0.35, 0.25],
        "mass": 10.0,
        "com_offset": [0.0, 0.0, 0.0],
        "friction": 1.0,
        "position": [0.5, 0.0, 0.5],
    },
}


@pytest.fixture(scope="module")
def talos():
    from wbc.robot import load_robot

    return load_robot("talos")


@settings(FUZZ, max_examples=30)
@given(data=st.data())
def test_mutated_worlds_compile_or_raise_config_errors(talos, data: st.DataObject) -> None:
    doc = data.draw(mutated(WORLD))

    def build() -> None:
        world = validate(WorldConfig, doc, file="s.yaml", prefix="world")
        build_mujoco(talos, world, 0.001)

    assert_only_wbc_errors(build)


@pytest.mark.parametrize(
    ("edit", "key"),
    [
        ({"object": {"position": [float("inf"), 0, 0.5]}}, "world.object.position[0]"),
        ({"object": {"size": [1e9, 0.3, 0.3]}}, "world.object.size[0]"),
        ({"object": {"mass": -1.0}}, "world.object.mass"),
        ({"object": {"mass": float("nan")}}, "world.object.mass"),
        ({"stands": [WORLD["stands"][0], WORLD["stands"][0]]}, "world.stands"),
        ({"floor_friction": 0.0}, "world.floor_friction"),
    ],
)
def test_bad_worlds_name_the_key(edit: dict, key: str) -> None:
    with pytest.raises(ConfigError) as info:
        validate(WorldConfig, {**WORLD, **edit}, file="s.yaml", prefix="world")
    assert info.value.key == key
