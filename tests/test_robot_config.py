"""Robot files: both load; a bad file fails with a message naming file, key and choices."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from wbc.errors import ConfigError, FrameNotFound, JointNotFound
from wbc.paths import data_dir
from wbc.robot.model import load_robot


def _write(tmp_path: Path, data: dict) -> Path:
    path = tmp_path / "broken.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _talos() -> dict:
    return yaml.safe_load((data_dir("robots") / "talos.yaml").read_text())


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_robots_load_with_soles_on_the_ground(name):
    import pinocchio as pin

    robot = load_robot(name)
    assert robot.config.mass_kg is not None
    assert abs(robot.mass - robot.config.mass_kg) < 1e-3 * robot.config.mass_kg
    data = robot.model.createData()
    pin.framesForwardKinematics(robot.model, data, robot.q_nominal)
    for side in ("left", "right"):
        T = data.oMf[robot.frame_id(robot.frame(f"{side}_sole"))]
        assert abs(T.translation[2]) < 1e-9
        assert T.rotation[2, 2] > 0.999  # flat soles in the nominal posture


def test_unknown_frame_names_file_key_and_choices(tmp_path):
    data = _talos()
    data["frames"]["left_hand"] = "no_such_link"
    path = _write(tmp_path, data)
    with pytest.raises(FrameNotFound) as info:
        load_robot(path)
    text = str(info.value)
    assert str(path) in text and "frames.left_hand" in text and "no_such_link" in text
    assert "wrist_left_ft_link" in (info.value.choices or [])


def test_unknown_joint_in_posture(tmp_path):
    data = _talos()
    data["nominal_posture"]["joints"] = {"leg_left_9_joint": 0.1}
    with pytest.raises(JointNotFound) as info:
        load_robot(_write(tmp_path, data))
    assert "nominal_posture.joints.leg_left_9_joint" in str(info.value)
    assert "leg_left_4_joint" in (info.value.choices or [])


def test_missing_key(tmp_path):
    data = _talos()
    del data["sole"]
    path = _write(tmp_path, data)
    with pytest.raises(ConfigError) as info:
        load_robot(path)
    assert str(path) in str(info.value) and "sole" in str(info.value)
    assert info.value.key == "sole"


def test_wrong_type(tmp_path):
    data = _talos()
    data["sole"]["length"] = "long"
    path = _write(tmp_path, data)
    with pytest.raises(ConfigError) as info:
        load_robot(path)
    assert info.value.key == "sole.length" and str(path) in str(info.value)


def test_unknown_key_lists_valid_keys(tmp_path):
    data = _talos()
    data["sole"]["lenght"] = 0.2
    with pytest.raises(ConfigError) as info:
        load_robot(_write(tmp_path, data))
    assert info.value.key == "sole.lenght"
    assert {"length", "width", "center"} <= set(info.value.choices or [])


@pytest.mark.parametrize("name", ["talos", "g1"])
def test_palm_face_is_where_the_hand_pads_touch(name):
    """The squeezing face of each hand (``palm``) is the plane of its pad studs' tips."""
    import numpy as np

    config = load_robot(name).config
    assert config.palm is not None and config.hand_pad is not None
    pad = config.hand_pad
    for axis, points in (
        (config.palm.left_axis, pad.points),
        (config.palm.right_axis, pad.right_points or pad.points),
    ):
        reach = np.asarray(points) @ np.asarray(axis) + pad.radius  # [m] stud tips
        assert np.all(np.abs(reach - config.palm.depth) < 2e-3), reach


@pytest.mark.parametrize(
    ("palm", "key", "words"),
    [
        ({"left_axis": [0.5, 0.0, 0.0]}, "palm.left_axis", "unit vector"),
        ({"depth": -0.01}, "palm.depth", "greater than or equal"),
        ({"normal": [1.0, 0.0, 0.0]}, "palm.normal", "unknown key"),
    ],
)
def test_bad_palm_names_file_and_key(tmp_path, palm, key, words):
    data = _talos()
    data["palm"].update(palm)
    path = _write(tmp_path, data)
    with pytest.raises(ConfigError) as info:
        load_robot(path)
    assert info.value.key == key and str(path) in str(info.value) and words in str(info.value)
    if words == "unknown key":
        assert sorted(info.value.choices or []) == [
            "depth",
            "left_axis",
            "right_axis",
            "wrist_pitch",
        ]


def test_grasp_phases_need_the_robots_palm(tmp_path):
    """A robot file without ``palm`` stands and walks, but a scenario that grasps is
    refused, naming the robot file and the key."""
    from wbc.control.runner import load_scenario_robot
    from wbc.scenario.load import load_scenario

    data = _talos()
    del data["palm"]
    path = _write(tmp_path, data)
    assert load_scenario_robot(load_scenario("stand", [f"robot={path}"])).config.palm is None
    with pytest.raises(ConfigError) as info:
        load_scenario_robot(load_scenario("lift_box", [f"robot={path}"]))
    assert info.value.key == "palm" and str(path) in str(info.value)
    assert "approach, squeeze, lift" in str(info.value)
