"""Where the scene's per-frame updates go: a live meshcat server or an animation clip.

The scene and the overlays describe a frame as node poses, node scales, node
visibility and node texts (a string property the page shows: :mod:`wbc.viz.ik_panel`);
a :class:`Sink` turns that into meshcat commands. :class:`LiveSink`
sends them now (and skips unchanged nodes); :class:`AnimationSink` records them
as keyframes of a :class:`meshcat.animation.Animation`, which the browser plays
and scrubs.
"""

from __future__ import annotations

from typing import Protocol

import meshcat
import meshcat.geometry as g
import numpy as np
from meshcat.animation import Animation

from wbc.viz.ik_panel import PROPERTY

#: Live texts sent on one node before its placeholder object is re-sent: the meshcat
#: server keeps every property a node received (for late browsers) until the node's
#: object is set again, so this bounds what it keeps.
TEXT_RESET = 200


class Sink(Protocol):
    """Receives node poses and visibilities; paths are relative to the visualizer root."""

    def pose(self, path: str, T: np.ndarray, scale: np.ndarray | None = None) -> None:
        """Place node ``path``: rigid transform ``T`` shape (4, 4), then per-axis ``scale`` (3,)."""

    def visible(self, path: str, on: bool) -> None:
        """Show or hide node ``path``."""

    def text(self, path: str, value: str) -> None:
        """Set the text node ``path`` carries (its ``wbc_text`` property)."""


class LiveSink:
    """Sends updates to a running meshcat server; unchanged nodes are not re-sent."""

    def __init__(self, vis: meshcat.Visualizer) -> None:
        self.vis = vis
        self._last: dict[str, bytes] = {}
        self._visible: dict[str, bool] = {}
        self._text: dict[str, tuple[str, int]] = {}  # last text, texts since the reset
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

    def text(self, path: str, value: str) -> None:
        last, count = self._text.get(path, (None, TEXT_RESET))
        if last == value:
            return
        if count >= TEXT_RESET:  # drops the server's backlog of this node's properties
            placeholder = g.MeshBasicMaterial(opacity=0.0, transparent=True)
            self.vis[path].set_object(g.Box([1e-6, 1e-6, 1e-6]), placeholder)
            count = 0
        self._text[path] = (value, count + 1)
        self.vis[path].set_property(PROPERTY, value)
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

    def text(self, path: str, value: str) -> None:
        # a string track is discrete: keyed half a frame early, the text shown is the
        # nearest frame's (keyed on the frame, float rounding would show the one before)
        node = self.animation.at_frame(self.vis, max(self._frame - 0.5, 0.0))[path]
        node.set_property(PROPERTY, "string", value)
