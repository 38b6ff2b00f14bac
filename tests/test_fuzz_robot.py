"""Fuzzing the robot loader: no robot file makes it raise anything but a WbcError."""

from __future__ import annotations

import itertools
from pathlib import Path

import pytest
import yaml
from _fuzz import FUZZ, assert_only_wbc_errors, dump, mutated, yaml_text
from hypothesis import given
from hypothesis import strategies as st

from wbc.errors import ConfigError
from wbc.paths import data_dir
from wbc.robot import load_robot, load_robot_config

ROBOTS = ["talos", "g1"]
_counter = itertools.count()


def _document(name: str) -> dict:
    return yaml.safe_load((data_dir("robots") / f"{name}.yaml").read_text())


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / f"robot_{next(_counter)}.yaml"
    path.write_text(text)
    return path


@FUZZ
@given(text=yaml_text())
def test_malformed_yaml_gives_config_errors(tmp_path: Path, text: str) -> None:
    path = _write(tmp_path, text)
    error = assert_only_wbc_errors(lambda: load_robot_config(path))
    assert error is not None  # no such text is a valid robot file
    assert str(path) in str(error)


@pytest.mark.parametrize("robot", ROBOTS)
@FUZZ
@given(data=st.data())
def test_mutated_robot_config(tmp_path: Path, robot: str, data: st.DataObject) -> None:
    doc = data.draw(mutated(_document(robot)))
    path = _write(tmp_path, dump(doc))
    assert_only_wbc_errors(lambda: load_robot_config(path))


@pytest.mark.parametrize("robot", ROBOTS)
@FUZZ
@given(data=st.data())
def test_mutated_robot_model(tmp_path: Path, robot: str, data: st.DataObject) -> None:
    """The full loader (URDF, frames, joints, posture) on mutated files."""
    doc = data.draw(mutated(_document(robot), n_edits=1))
    path = _write(tmp_path, dump(doc))
    assert_only_wbc_errors(lambda: load_robot(path))


# Files that exist but are not what the key asks for; and names the model lacks.
def _bad_references(robot: str) -> list[tuple[str, object]]:
    doc = _document(robot)
    srdf_cases: list[tuple[str, object]] = [
        ("urdf", doc.get("srdf")),
        ("srdf", "/etc/hostname"),
        ("srdf", doc["urdf"]),
        ("nominal_posture.srdf_state", "no_such_state"),
    ]
    return [
        *(srdf_cases if doc.get("srdf") else []),
        ("urdf", "/etc/hostname"),
        ("urdf", str(data_dir("robots"))),
        ("urdf", "no/such/robot.urdf"),
        ("frames.torso", "no_such_frame"),
        ("frames.left_sole", ""),
        ("extra_frames", {"base_link": {"parent": "base_link"}}),
        ("extra_frames", {"x": {"parent": "nowhere"}}),
        ("locked_joints", ["no_such_joint"]),
        ("effort_limits", {"no_such_joint": 10.0}),
        ("pd.overrides", {"zz_*": {"kp": 1.0, "kd": 0.0}}),
        ("nominal_posture.joints", {"no_such_joint": 0.0}),
        ("mass_kg", -90.0),
        ("mass_kg", 1.0),
        ("pd.default.kp", -300.0),
        ("pd.default.kd", -1.0),
        ("sole.length", 0.0),
        ("sole.center", [float("nan"), 0.0]),
        ("extra_frames", {"x": {"parent": "base_link", "xyz": [float("inf"), 0, 0]}}),
        ("nominal_posture.joints", {"x": float("nan")}),
        ("pd.default.kp", float("inf")),
        ("effort_limits", {"leg_left_1_joint": -5.0}),
    ]


@pytest.mark.parametrize("robot", ROBOTS)
def test_bad_references_name_file_and_key(tmp_path: Path, robot: str) -> None:
    for key, value in _bad_references(robot):
        doc = _document(robot)
        node = doc
        *parents, last = key.split(".")
        for part in parents:
            node = node.setdefault(part, {})
        node[last] = value
        path = _write(tmp_path, dump(doc))
        with pytest.raises(ConfigError) as info:
            load_robot(path)
        text = str(info.value)
        assert str(path) in text, f"{key}={value!r}: the message must name the file: {text}"
        assert info.value.key is not None and key.split(".")[0] in info.value.key, (
            f"{key}={value!r}: the message must name the key: {text}"
        )


def test_missing_robot_file_lists_the_robots() -> None:
    with pytest.raises(ConfigError) as info:
        load_robot_config("no_such_robot")
    assert info.value.choices is not None and "talos" in info.value.choices
