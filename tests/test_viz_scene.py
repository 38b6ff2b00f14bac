"""The meshcat scene, overlays and replay animation, without a browser (wbc.viz)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from wbc.robot import load_robot
from wbc.robot.world import ObjectConfig, StandConfig, WorldConfig
from wbc.viz.frame import convex_hull, synthetic_frames
from wbc.viz.markers import rot_z_to
from wbc.viz.overlays import OVERLAY_NODES
from wbc.viz.replay import animate, load_scene, resample
from wbc.viz.static import static_visualizer

WORLD = WorldConfig(
    stands=[StandConfig(name="pick", size=(0.3, 0.3, 0.4), position=(0.6, 0.0, 0.2))],
    object=ObjectConfig(position=(0.6, 0.0, 0.55)),
)


@pytest.fixture(scope="module", params=["talos", "g1"])
def robot(request):
    return load_robot(request.param)


def test_scene_holds_robot_world_and_every_overlay(robot):
    frames = synthetic_frames(robot, duration=1.0, rate_hz=10)
    vis, window = static_visualizer()
    scene = load_scene(vis, robot, WORLD, frames)
    paths = window.paths()
    # every visual geometry of the URDF is drawn (talos, g1: meshes and a few primitives)
    assert len(scene.robot.nodes) == scene.robot.geometry_model.ngeoms
    for node in scene.robot.nodes:
        assert f"/meshcat/{node}/shape" in paths
    for node in ("world/floor", "world/stands/pick", "world/box"):
        assert f"/meshcat/{node}" in paths
    for overlay in OVERLAY_NODES:
        assert any(p.startswith(f"/meshcat/overlays/{overlay}/") for p in paths), overlay
    assert scene.overlays.phases == ["squat", "stand_up"]
    assert scene.overlays.n_footsteps == 3


def test_animation_has_one_keyframe_per_frame(robot):
    frames = synthetic_frames(robot, duration=1.0, rate_hz=20)
    vis, _ = static_visualizer()
    scene = load_scene(vis, robot, WORLD, frames)
    sink = animate(vis, scene, frames, fps=20)
    clips = {path.lower(): clip for path, clip in sink.animation.clips.items()}
    base = clips[f"/meshcat/{scene.robot.nodes[0]}"]
    assert len(base.tracks["position"].frames) == len(frames)
    # the CoM marker moves with the synthetic motion
    com = np.array(clips["/meshcat/overlays/com"].tracks["position"].values)
    assert np.ptp(com[:, 0]) > 0.03  # the base sways 3 cm each way
    # the phase label switches: scale 1 while its phase is on, ~0 otherwise
    squat = np.array(clips["/meshcat/overlays/phase/squat"].tracks["scale"].values)[:, 0]
    assert squat[0] == 1.0 and squat[-1] < 1e-3


def test_resample_picks_a_regular_grid():
    robot = load_robot("talos")
    frames = synthetic_frames(robot, duration=1.0, rate_hz=100)
    picked = resample(frames, fps=25)
    assert len(picked) == 26
    assert np.allclose(np.diff([f.t for f in picked]), 0.04, atol=0.011)


def test_rot_z_to_maps_z_onto_direction():
    rng = np.random.default_rng(0)
    for d in [*rng.normal(size=(20, 3)), np.array([0, 0, -1.0]), np.array([0, 0, 1.0])]:
        d = d / np.linalg.norm(d)
        R = rot_z_to(d)
        assert np.allclose(R @ [0, 0, 1], d, atol=1e-9)
        assert np.allclose(R.T @ R, np.eye(3), atol=1e-9)


def test_convex_hull_of_two_soles_contains_all_corners():
    rng = np.random.default_rng(1)
    for _ in range(20):
        pts = rng.uniform(-1, 1, size=(8, 2))
        hull = convex_hull(pts)
        # counter-clockwise: every point is left of (or on) every edge
        for a, b in zip(hull, np.roll(hull, -1, axis=0), strict=True):
            cross = (b[0] - a[0]) * (pts[:, 1] - a[1]) - (b[1] - a[1]) * (pts[:, 0] - a[0])
            assert np.all(cross >= -1e-12)


def test_synthetic_frames_fill_every_field():
    robot = load_robot("talos")
    frame = synthetic_frames(robot, duration=0.5, rate_hz=10)[2]
    data = robot.new_data()
    assert np.allclose(frame.com, pin.centerOfMass(robot.model, data, frame.q))
    assert frame.box_pose is not None and frame.com_augmented is not None
    assert set(frame.wrenches) == {"left_wrist", "right_wrist", "left_ankle", "right_ankle"}
    assert len(frame.support_polygon) >= 4 and frame.targets and frame.footsteps
