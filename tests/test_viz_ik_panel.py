"""The IK's debugging panel (wbc.viz.ik_panel): text, log columns, live and replay paths."""

from __future__ import annotations

import os
import time
import urllib.request

import numpy as np
import pytest
from PIL import Image

from wbc.control.carry_ik import LOGGED_ROLES, LOGGED_UNITS, MAX_LEVELS
from wbc.control.runner import run_scenario
from wbc.robot import load_robot
from wbc.scenario.load import load_scenario
from wbc.sim.log import LogWriter
from wbc.viz.browser import Browser, chromium_path
from wbc.viz.frame import synthetic_frames
from wbc.viz.ik_panel import NODE, PROPERTY, IKDiagnostics, panel_text
from wbc.viz.live import LiveViewer
from wbc.viz.observer import Observers
from wbc.viz.replay import animate, load_scene, write_html
from wbc.viz.runlog import frames_from_run
from wbc.viz.server import index_page
from wbc.viz.sink import TEXT_RESET, LiveSink
from wbc.viz.static import static_visualizer

needs_chromium = pytest.mark.skipif(
    chromium_path() is None and not os.environ.get("CI"),
    reason="chromium not installed (CI installs it: apt-get install -y chromium)",
)
PANEL = "document.getElementById('wbc-ik-panel')"


def _diag(**kw):
    errors = np.full(len(LOGGED_ROLES), np.nan)
    errors[LOGGED_ROLES.index("com")] = 0.00123  # m
    errors[LOGGED_ROLES.index("left_palm")] = 0.25  # 1
    errors[LOGGED_ROLES.index("posture")] = 0.5  # rad
    args = dict(
        roles=LOGGED_ROLES,
        units=LOGGED_UNITS,
        errors=errors,
        residuals=np.array([1e-8, 0.3, np.nan]),
        active=["joint_limits[torso_2_joint upper]", "velocity_limits[knee lower]"],
        n_active=5,
        levels={"com": 0, "left_palm": 1, "posture": 1},
    )
    args.update(kw)
    return IKDiagnostics(**args)


def test_panel_lists_levels_roles_units_and_active_rows():
    lines = panel_text(_diag(), t=1.5, phase="squat").splitlines()
    assert lines[0] == "IK  t 1.500 s  squat"
    assert lines[1] == "level 0  residual 1.00e-08"
    assert lines[2].split() == ["com", "1.23", "mm"]  # metres shown in mm
    assert lines[3] == "level 1  residual 3.00e-01"
    assert lines[4].split() == ["left_palm", "0.2500"]  # a ratio: no unit
    assert lines[5].split() == ["posture", "0.5000", "rad"]
    # no level 2 (NaN residual, no role); absent roles (NaN) are not listed
    assert lines[6] == "active hard rows: 5"
    assert lines[7:9] == ["  joint_limits[torso_2_joint upper]", "  velocity_limits[knee lower]"]
    assert lines[9] == "  ... 3 more (not logged)"
    assert len(lines) == 10


def test_panel_without_levels_or_diagnostics():
    text = panel_text(_diag(levels={}))
    assert "roles (level unknown)" in text and "level 1  residual" in text
    empty = _diag(errors=np.full(11, np.nan), residuals=np.full(3, np.nan), n_active=0, active=[])
    assert panel_text(empty, t=0.0) == "IK  t 0.000 s\n(no IK diagnostics at this tick)"
    assert panel_text(None, t=1.0, phase="squat") == ""  # an old log: no panel


@pytest.fixture(scope="module")
def stand_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("stand")
    scenario = load_scenario("stand", ["phases.stand.duration=0.3", "controller.rate_hz=500"])
    run_scenario(scenario, out, quiet=True)
    return out


def test_replay_frames_carry_the_logged_columns(stand_run):
    _, _, frames = frames_from_run(stand_run, fps=20)
    ik = frames[3].ik
    assert ik is not None and list(ik.roles) == list(LOGGED_ROLES)
    assert ik.residuals.shape == (MAX_LEVELS,)
    # the stand stack weighs the CoM (level 0) and the posture: both logged, with levels
    assert np.isfinite(ik.errors[LOGGED_ROLES.index("com")])
    assert ik.levels["com"] == 0 and "posture" in ik.levels
    text = panel_text(ik, frames[3].t, frames[3].phase)
    assert "level 0  residual" in text and "\n  com " in text and "stand" in text.splitlines()[0]


def test_old_log_without_the_columns_replays_without_panel(tmp_path):
    robot = load_robot("talos")
    log = LogWriter({"robot": "talos"})
    for k in range(5):
        log.record(time=0.1 * k, q=robot.q_nominal)
    log.save(tmp_path / "log.npz")
    (tmp_path / "scenario.yaml").write_text("robot: talos\n")
    robot, world, frames = frames_from_run(tmp_path, fps=10)
    assert len(frames) == 5 and all(f.ik is None for f in frames)
    html = write_html(tmp_path / "old.html", robot, world, frames, fps=10)
    assert html.stat().st_size > 0


def test_the_live_frame_has_the_controllers_diagnostics():
    """A real run's observer: the frame built from the controller carries its IK values."""
    seen = []

    class Grab:
        def on_start(self, sim):
            pass

        def on_tick(self, t, frame):
            if len(seen) < 3 and t > 0.05 * (len(seen) + 1):
                seen.append(frame())

        def on_close(self):
            return {}

    scenario = load_scenario("stand", ["phases.stand.duration=0.2", "controller.rate_hz=500"])
    run_scenario(scenario, None, quiet=True, observers=Observers([Grab()]))
    assert len(seen) == 3
    for f in seen:
        assert f.ik is not None and f.ik.levels["com"] == 0
        assert np.isfinite(f.ik.errors[LOGGED_ROLES.index("com")])
        assert "level 0  residual" in panel_text(f.ik, f.t, f.phase)


def test_sinks_send_the_text():
    robot = load_robot("talos")
    frames = synthetic_frames(robot, duration=1.0, rate_hz=10)
    vis, _ = static_visualizer()
    scene = load_scene(vis, robot, None, frames)
    sink = animate(vis, scene, frames, fps=10)
    clip = sink.animation.clips[vis[NODE].path]
    track = clip.tracks[PROPERTY]
    assert track.jstype == "string" and len(track.values) == len(frames)
    assert track.values[0] == panel_text(frames[0].ik, frames[0].t, frames[0].phase)
    assert len(set(track.values)) > 1  # the text follows the frames

    sent = []
    live = LiveSink(vis)
    vis.window.send = sent.append  # type: ignore[method-assign]
    for k in range(2 * TEXT_RESET + 1):
        live.text(NODE, f"text {k}")
        live.text(NODE, f"text {k}")  # unchanged: not re-sent
    kinds = [c.lower()["type"] for c in sent]
    assert kinds.count("set_property") == 2 * TEXT_RESET + 1
    # the placeholder object bounds the server's stored properties of the node
    assert kinds.count("set_object") == 3 and kinds[0] == "set_object"


def test_server_index_page_has_the_panel_script():
    page = index_page()
    assert "wbc-ik-panel" in page and page.index("wbc-ik-panel") < page.rindex("</body>")
    assert "main.min.js" in page  # meshcat's own page


def _panel(browser):
    return browser.evaluate(f"[{PANEL}.textContent, {PANEL}.style.display]")


@needs_chromium
def test_html_replay_panel_follows_the_time_slider(tmp_path):
    robot = load_robot("talos")
    frames = synthetic_frames(robot, duration=1.0, rate_hz=10)
    html = write_html(tmp_path / "replay.html", robot, None, frames, fps=10)
    with Browser(width=1024, height=768) as browser:
        browser.open(html.as_uri(), settle=0.5)
        for k in (2, 8):
            browser.evaluate(f"viewer.animator.pause(); viewer.animator.seek({frames[k].t})")
            browser.wait_frames(3)
            text, display = _panel(browser)
            assert text == panel_text(frames[k].ik, frames[k].t, frames[k].phase)
            assert display == "block"
        browser.wait_frames(3)
        time.sleep(0.2)
        shown = np.asarray(Image.open(browser.screenshot(tmp_path / "on.png")).convert("L"))
        # unticking overlays/ik in the tree hides the panel
        node = ["meshcat", *NODE.split("/")]
        browser.evaluate(f"viewer.scene_tree.find({node!r}).object.visible = false")
        browser.wait_frames(3)
        assert _panel(browser)[1] == "none"
        time.sleep(0.2)
        hidden = np.asarray(Image.open(browser.screenshot(tmp_path / "off.png")).convert("L"))
        # the panel's corner: dark box with light text, gone once hidden
        corner = (slice(10, 150), slice(10, 250))
        assert np.abs(shown[corner].astype(float) - hidden[corner]).mean() > 20.0


@needs_chromium
def test_live_session_page_shows_the_last_frames_panel():
    robot = load_robot("talos")
    viewer = LiveViewer("talos", None, rate_hz=1000.0)
    try:
        viewer.on_start(None)
        with urllib.request.urlopen(viewer.url, timeout=10) as r:
            assert "wbc-ik-panel" in r.read().decode()
        frames = synthetic_frames(robot, duration=1.0, rate_hz=10)
        with Browser(width=1024, height=768) as browser:
            browser.open(viewer.url, settle=1.0)
            for frame in frames:
                deadline = time.monotonic() + 10.0
                while not viewer.push(frame) and time.monotonic() < deadline:
                    time.sleep(0.01)
            last = panel_text(frames[-1].ik, frames[-1].t, frames[-1].phase)
            deadline = time.monotonic() + 30.0
            while _panel(browser)[0] != last and time.monotonic() < deadline:
                time.sleep(0.2)
            assert _panel(browser) == [last, "block"]
            # a browser that connects later gets the same text (the server kept it)
            browser.open(viewer.url, settle=1.0)
            deadline = time.monotonic() + 60.0
            while _panel(browser)[0] != last and time.monotonic() < deadline:
                time.sleep(0.5)
            assert _panel(browser) == [last, "block"]
    finally:
        viewer.close()
