"""Live meshcat session of a running controller: ``wbc run SCENARIO --viewer meshcat``.

The meshcat server runs in its own process and listens on loopback only
(127.0.0.1) unless told otherwise; its URL is printed. The meshes are sent, and
each update is computed (forward kinematics, overlays) and sent, by a *worker
process*, so the control loop only pays for handing over one small
:class:`~wbc.viz.frame.VizFrame`:

- updates are decimated by wall-clock time to ``rate_hz`` (default 30 Hz);
- a frame is handed over only when the worker has taken the previous one
  (a one-slot queue, never blocking): a slow browser or server drops frames,
  it does not slow the controller.

``LiveViewer`` is an :class:`~wbc.viz.observer.Observer`; :class:`~wbc.viz.observer.Observers`
measures the loop time it takes (``viewer_overhead_*`` metrics).
"""

from __future__ import annotations

import atexit
import contextlib
import io
import multiprocessing as mp
import queue
import subprocess
import sys
import time
from typing import Any, TextIO

import meshcat

from wbc.errors import WbcError
from wbc.robot.world import WorldConfig
from wbc.viz.observer import FrameFn

#: Loopback only, unless the user asks otherwise.
DEFAULT_HOST = "127.0.0.1"


class MeshcatServer:
    """A meshcat server process (web + ZMQ) bound to ``host``; stopped by :meth:`close`.

    Runs :mod:`wbc.viz.server` (meshcat's server with its web port bound to
    ``host`` as well: meshcat 0.3 alone listens on every interface).
    """

    def __init__(self, host: str = DEFAULT_HOST, timeout: float = 30.0) -> None:
        cmd = [sys.executable, "-u", "-m", "wbc.viz.server", "--host", host]
        self.proc = subprocess.Popen(
            cmd, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, start_new_session=True
        )
        atexit.register(self.close)
        urls: dict[str, str] = {}
        deadline = time.monotonic() + timeout
        assert self.proc.stdout is not None  # stdout=PIPE
        while len(urls) < 2 and time.monotonic() < deadline:
            line = self.proc.stdout.readline().decode().strip()
            if not line and self.proc.poll() is not None:
                break
            key, _, value = line.partition("=")
            if key in ("zmq_url", "web_url"):
                urls[key] = value
        if len(urls) < 2:
            self.close()
            raise WbcError(f"the meshcat server did not start on {host}")
        self.zmq_url, self.web_url = urls["zmq_url"], urls["web_url"]

    def visualizer(self) -> meshcat.Visualizer:
        """A visualizer connected to this server (meshcat's own URL banner silenced)."""
        with contextlib.redirect_stdout(io.StringIO()):
            return meshcat.Visualizer(zmq_url=self.zmq_url)

    @property
    def ws_url(self) -> str:
        """The websocket a browser connects to (``ws://127.0.0.1:PORT/``)."""
        return self.web_url.replace("http://", "ws://").replace("/static/", "/")

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(timeout=5)
            except Exception:  # pragma: no cover - a stuck server is killed
                self.proc.kill()
                self.proc.wait()


def _worker(
    zmq_url: str, robot_name: str, world: dict[str, Any] | None, frames: Any, ready: Any
) -> None:
    """Worker process: load the scene, then draw each frame received; ``None`` stops."""
    from wbc.robot.model import load_robot
    from wbc.viz.frame import VizFrame
    from wbc.viz.replay import load_scene
    from wbc.viz.sink import LiveSink

    robot = load_robot(robot_name)
    with contextlib.redirect_stdout(io.StringIO()):  # meshcat prints its URL banner
        vis = meshcat.Visualizer(zmq_url=zmq_url)
    world_cfg = WorldConfig.model_validate(world) if world is not None else None
    # the scene is loaded before the run starts (nominal posture); pools of overlay
    # nodes (targets, footsteps, phase labels) grow as frames need them
    scene = load_scene(vis, robot, world_cfg, [VizFrame(t=0.0, q=robot.q_nominal)])
    sink = LiveSink(vis)
    ready.set()
    while True:
        frame = frames.get()
        if frame is None:
            break
        scene.update(sink, frame)


class LiveViewer:
    """Observer that streams frames to a meshcat server.

    Args:
        robot_name: robot file name (the worker loads the model itself).
        world: the scenario's world (stands, box) or None.
        rate_hz: largest update rate [Hz] (wall clock).
        host: address the server listens on (loopback by default).
        stream: where the URL is printed (default stderr).
        realtime: hold the loop back to real time when it runs faster (to watch it);
            the time slept is reported as ``viewer_paced_s``, not as overhead.
    """

    def __init__(
        self,
        robot_name: str,
        world: WorldConfig | None = None,
        rate_hz: float = 30.0,
        host: str = DEFAULT_HOST,
        stream: TextIO | None = None,
        realtime: bool = False,
    ) -> None:
        self.realtime = realtime
        self.paced_s = 0.0
        self._t0: tuple[float, float] | None = None  # (sim time, wall time) of the first tick
        self.server = MeshcatServer(host)
        print(f"meshcat viewer: {self.server.web_url}", file=stream or sys.stderr, flush=True)
        self.period = 1.0 / rate_hz
        ctx = mp.get_context("spawn")  # no fork of a process that holds MuJoCo/threads
        self._frames: Any = ctx.Queue(maxsize=1)
        self._ready = ctx.Event()
        world_dict = world.model_dump(mode="json") if world is not None else None
        self._proc = ctx.Process(
            target=_worker,
            args=(self.server.zmq_url, robot_name, world_dict, self._frames, self._ready),
            daemon=True,
        )
        self._proc.start()
        self._last = -float("inf")
        self.sent = 0
        self.dropped = 0

    @property
    def url(self) -> str:
        return self.server.web_url

    def wait_ready(self, timeout: float = 120.0) -> bool:
        """Block until the worker has loaded the scene."""
        return bool(self._ready.wait(timeout))

    def on_start(self, sim: Any) -> None:
        # loading meshes takes seconds of CPU: done before the control loop starts
        if not self.wait_ready():
            raise WbcError("the meshcat viewer did not load its scene within 120 s")

    def on_tick(self, t: float, frame: FrameFn) -> None:
        now = time.perf_counter()
        if self.realtime:
            if self._t0 is None:
                self._t0 = (t, now)
            ahead = (t - self._t0[0]) - (now - self._t0[1])
            if ahead > 0.0:  # the simulation runs faster than the clock: wait for it
                time.sleep(ahead)
                later = time.perf_counter()
                self.paced_s += later - now  # as slept, oversleep included
                now = later
        if now - self._last < self.period:
            return
        self._last = now
        try:
            self._frames.put_nowait(frame())
            self.sent += 1
        except queue.Full:
            self.dropped += 1  # the worker is still drawing the previous frame

    def push(self, frame: Any) -> bool:
        """Hand one frame over now (no rate limit); False if the worker was busy."""
        try:
            self._frames.put_nowait(frame)
            self.sent += 1
            return True
        except queue.Full:
            self.dropped += 1
            return False

    def on_close(self) -> dict[str, Any]:
        metrics: dict[str, Any] = {"viewer_frames_sent": self.sent}
        metrics["viewer_frames_dropped"] = self.dropped
        if self.realtime:
            metrics["viewer_paced_s"] = self.paced_s
        return metrics

    def close(self, timeout: float = 10.0) -> None:
        """Stop the worker and the server."""
        try:
            self._frames.put(None, timeout=timeout)
        except queue.Full:
            pass
        self._proc.join(timeout)
        if self._proc.is_alive():
            self._proc.terminate()
            self._proc.join(5)
        self.server.close()
