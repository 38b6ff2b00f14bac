"""A live meshcat session on loopback: the scene a browser receives (wbc.viz.live)."""

from __future__ import annotations

import asyncio
import time
from pathlib import Path
from urllib.parse import urlparse

import pinocchio as pin
import pytest
import umsgpack
import websockets

from wbc.robot import load_robot
from wbc.robot.assets import package_dirs
from wbc.robot.world import ObjectConfig, StandConfig, WorldConfig
from wbc.viz.browser import Browser, chromium_path
from wbc.viz.frame import synthetic_frames
from wbc.viz.live import LiveViewer
from wbc.viz.overlays import OVERLAY_NODES

WORLD = WorldConfig(
    stands=[StandConfig(name="pick", size=(0.3, 0.3, 0.4), position=(0.6, 0.0, 0.2))],
    object=ObjectConfig(position=(0.6, 0.0, 0.55)),
)


async def _scene(url: str, quiet_s: float = 2.0) -> list[dict]:
    """Connect as a browser does and collect the commands the server replays."""
    commands = []
    async with websockets.connect(url, max_size=None) as ws:
        try:
            while True:
                commands.append(umsgpack.unpackb(await asyncio.wait_for(ws.recv(), quiet_s)))
        except asyncio.TimeoutError:
            pass
    return commands


@pytest.fixture(scope="module")
def session():
    robot = load_robot("talos")
    viewer = LiveViewer("talos", WORLD, rate_hz=1000.0)
    try:
        viewer.on_start(None)  # waits until the worker has loaded the scene
        for frame in synthetic_frames(robot, duration=1.0, rate_hz=20):
            deadline = time.monotonic() + 10.0
            while not viewer.push(frame) and time.monotonic() < deadline:
                time.sleep(0.01)
        time.sleep(1.0)  # let the worker draw the last frame
        yield robot, viewer, asyncio.run(_scene(viewer.server.ws_url))
    finally:
        viewer.close()


def _listening(port: int) -> set[str]:
    """Local addresses (hex, as /proc/net/tcp{,6} write them) listening on ``port``."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            local, state = line.split()[1], line.split()[3]
            address, _, hex_port = local.partition(":")
            if state == "0A" and int(hex_port, 16) == port:
                found.add(address)
    return found


def test_server_listens_on_loopback_only(session):
    _, viewer, _ = session
    web, zmq = urlparse(viewer.url), urlparse(viewer.server.zmq_url)
    assert web.hostname == "127.0.0.1" and zmq.hostname == "127.0.0.1"
    if Path("/proc/net/tcp").exists():  # the sockets themselves: 127.0.0.1, not 0.0.0.0
        for port in (web.port, zmq.port):
            assert _listening(port) == {"0100007F"}, port


def test_scene_tree_holds_robot_world_and_every_overlay(session):
    robot, _, commands = session
    objects = {c["path"] for c in commands if c["type"] == "set_object"}
    touched = {c["path"] for c in commands}
    geometry = pin.buildGeomFromUrdf(
        robot.model, str(robot.urdf_path), pin.GeometryType.VISUAL, package_dirs=package_dirs()
    )
    for g in geometry.geometryObjects:
        assert f"/meshcat/robot/{g.name}/shape" in objects, g.name
    for node in ("world/floor", "world/stands/pick", "world/box"):
        assert f"/meshcat/{node}" in objects
    for overlay in OVERLAY_NODES:
        assert any(p.startswith(f"/meshcat/overlays/{overlay}") for p in touched), overlay
    # the frames' pools were created on the fly: both phase labels, three footsteps, targets
    for node in ("phase/squat", "phase/stand_up", "footsteps/2/left", "targets/left_hand"):
        assert any(p.startswith(f"/meshcat/overlays/{node}/") for p in objects), node


def test_frames_reached_the_server(session):
    _, viewer, commands = session
    assert viewer.sent >= 2
    poses = {c["path"] for c in commands if c["type"] == "set_transform"}
    assert "/meshcat/robot/base_link_0" in poses
    assert "/meshcat/overlays/com" in poses


@pytest.mark.skipif(chromium_path() is None, reason="chromium not installed")
def test_live_replay_has_animation_controls_in_a_browser():
    """`wbc replay DIR` serves an animation a browser can play, pause and scrub."""
    from wbc.viz.live import MeshcatServer
    from wbc.viz.replay import animate, load_scene

    robot = load_robot("talos")
    frames = synthetic_frames(robot, duration=1.0, rate_hz=20)
    server = MeshcatServer()
    try:
        vis = server.visualizer()
        animate(vis, load_scene(vis, robot, WORLD, frames), frames, fps=20)  # as wbc replay
        with Browser() as browser:
            browser.open(server.web_url, settle=1.0)
            deadline = time.monotonic() + 60.0
            while not browser.evaluate("viewer.animator.duration") and time.monotonic() < deadline:
                time.sleep(0.5)
            assert browser.evaluate("viewer.animator.duration") == pytest.approx(1.0, abs=0.06)
            com = "viewer.scene_tree.find(['meshcat','overlays','com']).object.position.x"
            browser.evaluate("viewer.animator.pause(); viewer.animator.seek(0.25)")
            x_quarter = browser.evaluate(com)
            browser.evaluate("viewer.animator.seek(0.75)")
            x_three_quarters = browser.evaluate(com)
            # the synthetic base sways +3 cm at 1/4 and -3 cm at 3/4 of the motion
            assert x_quarter - x_three_quarters > 0.04
    finally:
        server.close()
