"""Screenshot of the IK panel in a replay, for docs/viewer.md.

Runs a short squat (a few seconds), writes its replay as one HTML file, opens it in
headless Chromium, stops the animation at ``T`` and takes a screenshot::

    .venv/bin/python docs/tools/ik_panel_screenshot.py docs/img

The panel's text at that instant is printed too.
"""

from __future__ import annotations

import sys
import tempfile
import time
from pathlib import Path

from wbc.control.runner import run_scenario
from wbc.scenario.load import load_scenario
from wbc.viz.browser import Browser
from wbc.viz.replay import write_html
from wbc.viz.runlog import frames_from_run

#: the short squat of docs/viewer.md
OVERRIDES = [
    "phases.squat.duration=1.0",
    "phases.hold.duration=0.2",
    "phases.stand_up.duration=0.5",
]
#: [s] the instant shown: deep in the squat, arm joints on their limits
T = 1.34


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="wbc-ik-panel-") as tmp:
        run = Path(tmp) / "run"
        run_scenario(load_scenario("squat", OVERRIDES), run, quiet=True)
        robot, world, frames = frames_from_run(run, fps=30)
        html = write_html(Path(tmp) / "replay.html", robot, world, frames, fps=30)
        with Browser(width=1280, height=800) as browser:
            browser.open(html.as_uri(), settle=1.0)
            browser.evaluate(f"viewer.animator.pause(); viewer.animator.seek({T})")
            browser.evaluate("viewer.gui.close(); viewer.set_dirty()")
            browser.wait_frames(3)
            time.sleep(0.5)
            browser.screenshot(out / "ik_panel.png")
            print(browser.evaluate("document.getElementById('wbc-ik-panel').textContent"))


if __name__ == "__main__":
    main(Path(sys.argv[1] if len(sys.argv) > 1 else "docs/img"))
