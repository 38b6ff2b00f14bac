"""Where the scene's per-frame updates go: a live meshcat server or an animation clip.

The scene and the overlays describe a frame as node poses, node scales and node
visibility; a :class:`Sink` turns that into meshcat commands. :class:`LiveSink`
sends them now (and skips unchanged nodes); :class:`AnimationSink` records them
as keyframes of a :class:`meshcat.animation.Animation`, which the browser plays
and scrubs.
"""

from __future__ import annotations

from typing import Protocol

import meshcat
import numpy as np
from meshcat.animation import Animation


class Sink(Protocol):
    """Receives node poses and visibilities; paths are relative to the visualizer root."""

    def pose(self, path: str, T: np.ndarray, scale: np.ndarray | None = None) -> None:
        """Place node ``path``: rigid transform ``T`` shape (4, 4), then per-axis ``scale`` (3,)."""

    def visible(self, path: str, on: bool) -> None:
        """Show or hide node ``path``."""


class LiveSink:
    """Sends updates to a running meshcat server; unchanged nodes are not re-sent."""

    def __init__(self, vis: meshcat.Visualizer) -> None:
        self.vis = vis
        self._last: dict[str, bytes] = {}
        self._visible: dict[str, bool] = {}
        self.sent = 0  # commands sent, for the overhead report

    def pose(self, path: str, T: np.ndarray, scale: np.ndarray | None = None) -> None:
        M = T if scale is None else T @ np.diag([*scale, 1.0])
        key = M.astype(np.float32).tobytes()
        if self._last.get(path) == key:
            return
        self._last[path] = key
        self.vis[path].set_transform(M)
        self.sent += 1

    def visible(self, path: str, on: bool) -> None:
        if self._visible.get(path) == on:
            return
        self._visible[path] = on
        self.vis[path].set_property("visible", bool(on))
        self.sent += 1


class AnimationSink:
    """Records updates as keyframes; call :meth:`at` before each frame's updates."""

    def __init__(self, vis: meshcat.Visualizer, fps: float) -> None:
        self.vis = vis
        self.fps = fps
        self.animation = Animation(default_framerate=fps)
        self._frame = 0.0

    def at(self, t: float) -> None:
        """Following updates are keyframes at time ``t`` [s]."""
        self._frame = t * self.fps  # meshcat keys are in frames, the browser divides by fps

    def pose(self, path: str, T: np.ndarray, scale: np.ndarray | None = None) -> None:
        node = self.animation.at_frame(self.vis, self._frame)[path]
        node.set_transform(T)
        if scale is not None:  # a path is either always scaled or never: one track each
            node.set_property("scale", "vector3", [float(s) for s in scale])

    def visible(self, path: str, on: bool) -> None:
        node = self.animation.at_frame(self.vis, self._frame)[path]
        node.set_property("visible", "boolean", bool(on))
