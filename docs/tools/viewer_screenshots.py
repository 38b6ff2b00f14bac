"""Screenshots of a live meshcat session of ``carry_box`` for docs/viewer.md.

Runs the scenario with a live viewer, opens the session's URL in headless
Chromium and takes a screenshot when the run reaches given phases::

    .venv/bin/python docs/tools/viewer_screenshots.py docs/img
"""

from __future__ import annotations

import sys
import time
from pathlib import Path
from typing import Any

from wbc.control.runner import run_scenario
from wbc.scenario.load import load_scenario
from wbc.viz.browser import Browser
from wbc.viz.live import LiveViewer
from wbc.viz.observer import Observers

#: (simulated time [s], file, what to show)
SHOTS = [
    (5.5, "live_squeeze.png", "overview"),
    (9.5, "live_lift.png", "overview"),
    (10.0, "live_tree.png", "tree"),
    (12.0, "live_top.png", "top"),
]


class Shooter:
    """Observer that pauses the run to take screenshots of the live page."""

    def __init__(self, browser: Browser, viewer: LiveViewer, out: Path) -> None:
        self.browser, self.viewer, self.out = browser, viewer, out
        self.todo = list(SHOTS)

    def on_start(self, sim: Any) -> None:
        pass

    def on_tick(self, t: float, frame: Any) -> None:
        if not self.todo:
            return
        when, name, view = self.todo[0]
        if t < when:
            return
        f = frame()
        self.todo.pop(0)
        self.viewer.push(f)
        time.sleep(1.5)  # the worker draws, the browser renders
        x, y = float(f.q[0]), float(f.q[1])
        self.browser.evaluate("viewer.gui.close()")
        if view == "top":  # from above the feet, looking down
            self._camera([x + 0.2, y, 0.0], [x + 0.35, y - 0.25, 1.9])
        else:
            self._camera([x, y, 0.8], [x + 2.0, y - 1.3, 1.3])
        if view == "tree":
            js = "viewer.gui.open(); viewer.scene_tree.folder.open();"
            js += "viewer.scene_tree.find(['meshcat']).folder.open();"
            js += "viewer.scene_tree.find(['meshcat','overlays']).folder.open();"
            self.browser.evaluate(js)
        time.sleep(1.0)
        self.browser.screenshot(self.out / name)
        print(f"{name}: t = {t:.2f} s, phase {f.phase}", file=sys.stderr)

    def _camera(self, target: list[float], eye: list[float]) -> None:
        tx, ty, tz = target
        ex, ey, ez = eye
        js = "var c = viewer.scene_tree.find(['Cameras','default','rotated','<object>']);"
        js += f"c.object.position.set({ex}, {ez}, {-ey});"
        js += f"viewer.controls.target.set({tx}, {tz}, {-ty}); viewer.controls.update();"
        js += "viewer.set_dirty();"
        self.browser.evaluate(js)

    def on_close(self) -> dict[str, Any]:
        return {}


def _wait_for_scene(browser: Browser, timeout: float = 120.0) -> None:
    """Until the page has built the robot and the overlays (meshes take a while)."""
    js = "(() => { const m = viewer.scene_tree.find(['meshcat']).children;"
    js += " const ok = m.robot && m.overlays && m.world;"
    js += " return ok ? Object.keys(m.robot.children).length : 0; })()"
    deadline = time.monotonic() + timeout
    while browser.evaluate(js) < 40 and time.monotonic() < deadline:
        time.sleep(0.5)
    time.sleep(2.0)


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    scenario = load_scenario("carry_box")
    viewer = LiveViewer(scenario.robot, scenario.world)
    try:
        with Browser(width=1280, height=800) as browser:
            viewer.on_start(None)
            browser.open(viewer.url, settle=1.0)
            _wait_for_scene(browser)
            shooter = Shooter(browser, viewer, out)
            run_dir = out / ".." / ".." / "runs" / "docs-carry_box"
            run_scenario(scenario, run_dir, quiet=True, observers=Observers([viewer, shooter]))
    finally:
        viewer.close()


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs/img"))
