"""A meshcat scene written to one self-contained HTML file, with no server.

:class:`StaticWindow` stands in for meshcat's ZMQ window: a
:class:`meshcat.Visualizer` built on it records every command, keeping (as the
meshcat server does) the last object, transform and animation of each path
and every property. :meth:`StaticWindow.html` packs the viewer's JavaScript and
the commands, in order, into one page that plays the scene from a file, with the
script of the IK panel (:mod:`wbc.viz.ik_panel`).
"""

from __future__ import annotations

import base64
import os
from pathlib import Path
from typing import Any

import meshcat
import umsgpack

from wbc.viz.ik_panel import PAGE_SCRIPT

_VIEWER_JS = Path(meshcat.__file__).parent / "viewer" / "dist" / "main.min.js"

_PAGE = """<!DOCTYPE html>
<html>
<head><meta charset="utf-8"><title>{title}</title>
<style>body {{margin: 0;}} #meshcat-pane {{width: 100vw; height: 100vh; overflow: hidden;}}</style>
</head>
<body>
<div id="meshcat-pane"></div>
<script>{viewer_js}</script>
<script>
var viewer = new MeshCat.Viewer(document.getElementById("meshcat-pane"));
var commands = [{commands}];
for (const c of commands) {{
  const bytes = Uint8Array.from(atob(c), ch => ch.charCodeAt(0));
  viewer.handle_command_bytearray(bytes);
}}
{camera}
</script>
<script>{panel_js}</script>
</body>
</html>
"""


class StaticWindow:
    """Records meshcat commands instead of sending them (``meshcat.Visualizer(window=...)``)."""

    def __init__(self) -> None:
        self._objects: dict[str, bytes] = {}
        self._transforms: dict[str, bytes] = {}
        self._properties: list[bytes] = []
        self._animation: bytes | None = None
        self.web_url = ""
        #: orbit centre of the camera [m], world axes, shape (3,); None leaves meshcat's
        self.camera_target: Any = None

    def send(self, command: Any) -> None:
        data = command.lower()
        packed = umsgpack.packb(data)
        kind, path = data["type"], data["path"]
        if kind == "set_object":
            self._objects[path] = packed
        elif kind == "set_transform":
            self._transforms[path] = packed
        elif kind == "set_property":
            self._properties.append(packed)
        elif kind == "set_animation":
            self._animation = packed
        elif kind == "delete":
            self._objects = {p: v for p, v in self._objects.items() if not p.startswith(path)}

    def paths(self) -> list[str]:
        """Paths that hold an object, in creation order."""
        return list(self._objects)

    def html(self, title: str = "wbc replay") -> str:
        """The whole page: objects, then properties, transforms and the animation last."""
        packed = [*self._objects.values(), *self._properties, *self._transforms.values()]
        if self._animation is not None:
            packed.append(self._animation)
        commands = ",\n".join('"' + base64.b64encode(p).decode("ascii") + '"' for p in packed)
        camera = ""
        if self.camera_target is not None:
            x, y, z = (float(c) for c in self.camera_target)
            # three.js is y-up: world (x, y, z) is (x, z, -y) there
            camera = f"viewer.controls.target.set({x}, {z}, {-y}); viewer.controls.update();"
        return _PAGE.format(
            title=title,
            viewer_js=_VIEWER_JS.read_text(),
            commands=commands,
            camera=camera,
            panel_js=PAGE_SCRIPT,
        )

    def write(self, path: str | os.PathLike[str], title: str = "wbc replay") -> Path:
        out = Path(path)
        out.parent.mkdir(parents=True, exist_ok=True)
        out.write_text(self.html(title), encoding="utf-8")
        return out


def static_visualizer() -> tuple[meshcat.Visualizer, StaticWindow]:
    """A visualizer whose commands go to a new :class:`StaticWindow`."""
    window = StaticWindow()
    return meshcat.Visualizer(window=window), window
