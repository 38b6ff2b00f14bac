"""Replays of a run: a meshcat animation to play, pause and scrub, live or as static HTML.

:func:`load_scene` sends the robot, the world and the overlays to a visualizer;
:func:`animate` turns a list of :class:`~wbc.viz.frame.VizFrame` into a meshcat
:class:`~meshcat.animation.Animation` (one keyframe per frame) and hands it to
the visualizer, whose "Animations" panel then has play / pause / reset and a
time slider. :func:`write_html` does the same into a single HTML file that
needs no server.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import meshcat
import numpy as np

from wbc.robot.model import Robot
from wbc.robot.world import WorldConfig
from wbc.viz.frame import VizFrame, nearest_rows
from wbc.viz.overlays import Overlays
from wbc.viz.scene import RobotScene, WorldScene
from wbc.viz.sink import AnimationSink, LiveSink, Sink
from wbc.viz.static import StaticWindow, static_visualizer


@dataclass
class Scene:
    """Everything drawn: robot meshes, world, overlays."""

    robot: RobotScene
    world: WorldScene
    overlays: Overlays

    def update(self, sink: Sink, frame: VizFrame) -> None:
        """Pose all nodes for one frame."""
        data = self.robot.update(sink, frame.q)
        self.world.update(sink, frame.box_pose)
        self.overlays.update(sink, frame, data)


def set_camera(
    vis: meshcat.Visualizer,
    target: np.ndarray,
    offset: tuple[float, float, float] = (2.0, -1.0, 0.4),
) -> None:
    """Put the camera at ``target + offset`` [m] (world axes, z up).

    The meshcat camera (``/Cameras/default/rotated/<object>``) lives in a y-up
    frame, hence the axis swap. Its orbit centre stays where the browser has it
    (the origin); :class:`~wbc.viz.static.StaticWindow` pages aim it at ``target``.
    """
    x, y, z = np.asarray(target, dtype=float) + np.asarray(offset, dtype=float)
    vis["/Cameras/default/rotated/<object>"].set_property("position", [x, z, -y])


def load_scene(
    vis: meshcat.Visualizer,
    robot: Robot,
    world: WorldConfig | None,
    frames: Sequence[VizFrame] = (),
) -> Scene:
    """Send meshes, world and overlays; pool sizes come from ``frames``; pose the first frame."""
    scene = Scene(RobotScene(robot), WorldScene(world), Overlays(robot))
    scene.robot.load(vis)
    scene.world.load(vis)
    scene.overlays.load(vis, list(frames))
    if frames:
        scene.update(LiveSink(vis), frames[0])
        target = np.array([frames[0].q[0], frames[0].q[1], frames[0].com[2]])
        set_camera(vis, target)
        if isinstance(vis.window, StaticWindow):
            vis.window.camera_target = target
    return scene


def resample(frames: list[VizFrame], fps: float) -> list[VizFrame]:
    """Frames nearest to a regular ``fps`` [Hz] grid over the run (no interpolation)."""
    return [frames[i] for i in nearest_rows(np.array([f.t for f in frames]), fps)]


def animate(
    vis: meshcat.Visualizer,
    scene: Scene,
    frames: list[VizFrame],
    fps: float = 30.0,
    play: bool = True,
) -> AnimationSink:
    """Record ``frames`` (resampled to ``fps`` [Hz]) as an animation and send it to ``vis``."""
    sink = AnimationSink(vis, fps)
    t0 = frames[0].t if frames else 0.0
    for frame in resample(frames, fps):
        sink.at(frame.t - t0)
        scene.update(sink, frame)
    vis.set_animation(sink.animation, play=play, repetitions=1)
    return sink


def write_html(
    path: str | os.PathLike[str],
    robot: Robot,
    world: WorldConfig | None,
    frames: list[VizFrame],
    fps: float = 30.0,
    title: str = "wbc replay",
) -> Path:
    """Write a single HTML file that plays ``frames`` with all overlays; returns its path."""
    vis, window = static_visualizer()
    scene = load_scene(vis, robot, world, frames)
    animate(vis, scene, frames, fps)
    return window.write(path, title)
