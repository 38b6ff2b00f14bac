"""Stack files: extends + override, and errors naming file, key and choices."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np
import pytest

from wbc.errors import ConfigError, FrameNotFound, JointNotFound, UnknownTypeError
from wbc.ik import TaskPrioritySolver, load_stack
from wbc.ik.tasks import CoMTask, PoseTask
from wbc.paths import available
from wbc.robot import Robot, load_robot


@cache
def robot(name: str = "talos") -> Robot:
    return load_robot(name)


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


BASE = """
constraints:
  - {name: contact, type: contact}
levels:
  - - {name: com, type: com, mask: [true, true, false]}
  - - {name: posture, type: posture, weight: 0.01}
"""


@pytest.mark.parametrize("robot_name", ["talos", "g1"])
@pytest.mark.parametrize("name", ["stand", "carry", "squat", "walk"])
def test_shipped_stacks_load_and_solve(robot_name: str, name: str) -> None:
    assert name in available("tasks")
    r = robot(robot_name)
    stack = load_stack(name, r)
    solver = TaskPrioritySolver(r, stack)
    v = solver.solve(r.q_nominal, 0.01)
    assert v.shape == (r.model.nv,) and np.all(np.isfinite(v))


def test_carry_has_the_issue_tasks_in_three_levels() -> None:
    stack = load_stack("reach", robot())
    assert len(stack.levels) >= 3
    names = {t.name for t in stack.tasks} | {c.name for c in stack.constraints}
    assert {"contact", "com", "waist", "torso", "left_hand", "right_hand", "posture"} <= names
    assert {"joint_limits", "velocity_limits", "support_polygon"} <= names
    com = stack.task("com")
    assert isinstance(com, CoMTask) and com.augmented and com.payload is stack.payload
    assert isinstance(stack.task("left_hand"), PoseTask)


def test_extends_override_add_remove(tmp_path: Path) -> None:
    write(tmp_path, "base", BASE)
    child = write(
        tmp_path,
        "child",
        """
extends: base.yaml
override:
  com: {mask: [true, true, true], gain: 0.3}
  posture: {level: 0}
add:
  - {level: 2, name: hand, type: position, frame: left_hand}
remove: [contact]
""",
    )
    stack = load_stack(child, robot(), overrides={"com": {"weight": 2.0}})
    com = stack.task("com")
    assert com.gain == 0.3 and com.weight == 2.0 and com.mask is None
    assert stack.level_of("posture") == 0
    assert stack.level_of("hand") == 1  # the emptied level 1 is dropped
    assert stack.constraints == []
    assert stack.name == "child"


@pytest.mark.parametrize(
    ("entry", "error", "key", "choice"),
    [
        ("{name: x, type: comm}", UnknownTypeError, "levels[0][1].type", "com"),
        (
            "{name: x, type: pose, frame: left_handd}",
            FrameNotFound,
            "levels[0][1].frame",
            "left_grasp",
        ),
        (
            "{name: x, type: posture, joints: [knee]}",
            JointNotFound,
            "levels[0][1].joints",
            "leg_left_4_joint",
        ),
        ("{name: x, type: com, weight: -1.0}", ConfigError, "levels[0][1].weight", None),
        ("{name: x, type: com, wieght: 1.0}", ConfigError, "levels[0][1].wieght", "weight"),
    ],
)
def test_bad_entries_name_file_key_and_choices(
    tmp_path: Path, entry: str, error: type, key: str, choice: str | None
) -> None:
    path = write(
        tmp_path,
        "bad",
        BASE.replace("mask: [true, true, false]}", "mask: [true, true, false]}\n    - " + entry),
    )
    with pytest.raises(error) as info:
        load_stack(path, robot())
    exc = info.value
    assert exc.file == str(path)
    assert exc.key == key
    if choice is not None:
        assert exc.choices is not None and choice in exc.choices
    assert str(path) in str(exc) and key in str(exc)


def test_override_error_names_the_child_file(tmp_path: Path) -> None:
    write(tmp_path, "base", BASE)
    child = write(tmp_path, "child", "extends: base.yaml\noverride:\n  com: {frame_typo: 1}\n")
    with pytest.raises(ConfigError) as info:
        load_stack(child, robot())
    assert info.value.file == str(child) and info.value.key == "override.com.frame_typo"
    unknown = write(tmp_path, "child2", "extends: base.yaml\noverride:\n  cmo: {gain: 1}\n")
    with pytest.raises(ConfigError) as info:
        load_stack(unknown, robot())
    assert info.value.key == "override.cmo" and "com" in (info.value.choices or [])


def test_unknown_solver_lists_installed(tmp_path: Path) -> None:
    path = write(tmp_path, "s", "solver: gurobi_typo\n" + BASE)
    with pytest.raises(ConfigError) as info:
        load_stack(path, robot())
    assert info.value.key == "solver" and "proxqp" in (info.value.choices or [])
