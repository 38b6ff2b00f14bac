"""The static HTML replay of a short real run, opened in headless Chromium (wbc replay --html)."""

from __future__ import annotations

import os
import time

import numpy as np
import pytest
from PIL import Image

from wbc.cli.main import main
from wbc.viz.browser import Browser, chromium_path

pytestmark = pytest.mark.skipif(
    chromium_path() is None and not os.environ.get("CI"),
    reason="chromium not installed (CI installs it: apt-get install -y chromium)",
)


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("html")
    run = tmp / "run"
    # carry_box cut to its first phases: robot, box, stands, targets, phase labels
    phases = (
        "phases=[{name: stand, action: stand, stack: carry, duration: 0.3},"
        " {name: squat, action: squat, duration: 0.3, targets: {com_drop: 0.1}}]"
    )
    argv = ["run", "carry_box", "--quiet", "--out", str(run), "--set", phases]
    assert main([*argv, "--set", "settle_time=0.0"]) in (0, 1)
    html = tmp / "replay.html"
    assert main(["replay", str(run), "--html", str(html), "--fps", "20"]) == 0
    with Browser(width=1024, height=768) as browser:
        browser.open(html.as_uri(), settle=0.5)
        yield browser, tmp


def _shot(browser, path, hide=()):
    """Screenshot at t = 0.3 s with some top-level nodes hidden, as float RGB."""
    browser.evaluate("viewer.animator.pause(); viewer.animator.seek(0.3)")
    for node in ("robot", "overlays"):
        visible = "false" if node in hide else "true"
        find = f"viewer.scene_tree.find(['meshcat', '{node}'])"
        browser.evaluate(f"{find}.object.visible = {visible}")
    browser.evaluate("viewer.set_dirty()")
    browser.wait_frames(3)  # the change is drawn before the screenshot
    time.sleep(0.2)
    browser.screenshot(path)
    return np.asarray(Image.open(path).convert("RGB"), dtype=float)


def test_page_plays_the_run(page):
    browser, _ = page
    # the animation covers the run (0.6 s: two phases of 0.3 s) and has a track per
    # robot mesh and overlay
    assert browser.evaluate("viewer.animator.duration") == pytest.approx(0.6, abs=0.1)
    assert browser.evaluate("viewer.animator.actions.length") > 50
    names = browser.evaluate("Object.keys(viewer.scene_tree.find(['meshcat','overlays']).children)")
    for overlay in ("com", "zmp_measured", "zmp_reference", "support_polygon", "wrenches"):
        assert overlay in names
    phases = browser.evaluate(
        "Object.keys(viewer.scene_tree.find(['meshcat','overlays','phase']).children)"
    )
    assert phases == ["stand", "squat"]
    targets = browser.evaluate(
        "Object.keys(viewer.scene_tree.find(['meshcat','overlays','targets']).children)"
    )
    assert {"left_foot", "right_foot", "left_hand", "right_hand", "com"} <= set(targets)


def test_robot_and_overlays_are_drawn(page):
    browser, tmp = page
    full = _shot(browser, tmp / "full.png")
    no_robot = _shot(browser, tmp / "no_robot.png", hide=("robot",))
    no_overlays = _shot(browser, tmp / "no_overlays.png", hide=("overlays",))
    empty = _shot(browser, tmp / "empty.png", hide=("robot", "overlays"))
    h, w, _ = full.shape
    # the camera looks at the robot: it stands in the middle third of the image
    region = (slice(int(0.1 * h), int(0.9 * h)), slice(int(0.3 * w), int(0.7 * w)))

    def changed(a, b):
        return int((np.abs(a[region] - b[region]).max(axis=2) > 40).sum())

    assert full[region].std() > 20.0  # not a blank or single-colour error page
    assert changed(full, empty) > 0.05 * full[region].shape[0] * full[region].shape[1]
    assert changed(full, no_robot) > 5000  # the robot's meshes cover thousands of pixels
    assert changed(full, no_overlays) > 300  # arrows, CoM, ZMP, support polygon
    assert changed(no_robot, empty) > 300  # overlays are drawn by themselves too
