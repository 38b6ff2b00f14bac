"""MP4 videos of runs: MuJoCo offscreen rendering with a tracking camera, at real-time speed.

Rendering uses MuJoCo's EGL back-end on machines without a display (set
``MUJOCO_GL=egl`` before MuJoCo is imported; :func:`ensure_gl` does it when
nothing is set). Frames are taken every ``1 / fps`` seconds of *simulated*
time and written at ``fps`` frames per second, so the video plays at real-time
speed. MP4 (H.264) encoding uses the ``ffmpeg`` binary that the
``imageio-ffmpeg`` wheel ships.

- :class:`VideoRecorder`: an :class:`~wbc.viz.observer.Observer` of a live run
  (``wbc run ... --video FILE.mp4``); it renders a copy of the simulation's state
  in a visual twin of the MuJoCo model (the simulation itself is built without
  meshes).
- :func:`render_frames`: a video of a finished run's frames (``wbc replay DIR --video``).
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import numpy as np

from wbc.errors import WbcError
from wbc.robot.model import Robot
from wbc.robot.world import WorldConfig
from wbc.viz.frame import VizFrame, nearest_rows
from wbc.viz.observer import FrameFn


def ensure_gl() -> None:
    """Use EGL (headless) unless the user chose a MuJoCo GL back-end.

    MuJoCo picks its GL back-end when it is first imported; when that already
    happened without ``MUJOCO_GL`` and there is no display, the renderer's
    context class is switched to EGL (GLFW cannot open a window here).
    """
    if "MUJOCO_GL" in os.environ:
        return
    os.environ["MUJOCO_GL"] = "egl"
    if "mujoco" in sys.modules and not os.environ.get("DISPLAY"):
        from mujoco.egl import GLContext
        from mujoco.rendering.classic import gl_context

        gl_context.GLContext = GLContext  # type: ignore[attr-defined]


class TrackingCamera:
    """A free camera that follows the robot's base in x, y, smoothed (no jerky cuts).

    Args:
        distance: from the look-at point [m].
        azimuth: [deg], 0 looks along +x; 150 looks at the robot's front-left.
        elevation: [deg], negative looks down.
        height: look-at height [m].
        smoothing: fraction of the gap closed per frame, in (0, 1].
    """

    def __init__(
        self,
        distance: float = 3.2,
        azimuth: float = 150.0,
        elevation: float = -15.0,
        height: float = 0.8,
        smoothing: float = 0.2,
    ) -> None:
        import mujoco

        self.cam = mujoco.MjvCamera()
        self.cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        self.cam.distance, self.cam.azimuth, self.cam.elevation = distance, azimuth, elevation
        self.height, self.smoothing = height, smoothing
        self._lookat: np.ndarray | None = None

    def follow(self, base_xy: np.ndarray) -> Any:
        """Move towards the base position [m] shape (2,); returns the ``MjvCamera``."""
        target = np.array([base_xy[0], base_xy[1], self.height])
        if self._lookat is None:
            self._lookat = target
        else:
            self._lookat = self._lookat + self.smoothing * (target - self._lookat)
        self.cam.lookat[:] = self._lookat
        return self.cam


class Mp4Writer:
    """H.264 MP4 from RGB frames, shape (height, width, 3) uint8, at ``fps`` [Hz]."""

    def __init__(self, path: str | os.PathLike[str], width: int, height: int, fps: float) -> None:
        try:
            import imageio_ffmpeg
        except ImportError as exc:  # pragma: no cover - a declared dependency
            raise WbcError("video needs imageio-ffmpeg: pip install imageio-ffmpeg") from exc
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.frames = 0
        self._gen = imageio_ffmpeg.write_frames(
            str(self.path),
            (width, height),
            fps=fps,
            codec="libx264",
            pix_fmt_out="yuv420p",
            macro_block_size=1,
            output_params=["-crf", "23"],
        )
        self._gen.send(None)

    def write(self, rgb: np.ndarray) -> None:
        self._gen.send(np.ascontiguousarray(rgb, dtype=np.uint8))
        self.frames += 1

    def close(self) -> None:
        self._gen.close()


class _Renderer:
    """A visual MuJoCo twin of the robot's world and an offscreen renderer."""

    def __init__(self, robot: Robot, world: WorldConfig | None, width: int, height: int) -> None:
        ensure_gl()
        import mujoco

        from wbc.robot.mujoco_model import build_mujoco

        self.mm = build_mujoco(robot, world, visual=True)
        self.data = mujoco.MjData(self.mm.model)
        # brighter than the default headlight: the scene has one sun only
        self.mm.model.vis.headlight.ambient[:] = 0.35
        self.mm.model.vis.headlight.diffuse[:] = 0.6
        self.renderer = mujoco.Renderer(self.mm.model, height=height, width=width)
        self.camera = TrackingCamera()
        self._mujoco = mujoco

    def render(self) -> np.ndarray:
        mj = self._mujoco
        mj.mj_kinematics(self.mm.model, self.data)
        base = self.data.xpos[self.mm.root_body_id]
        self.renderer.update_scene(self.data, camera=self.camera.follow(base[:2]))
        # without a GPU, EGL renders in software: shadows and reflections halve the speed
        self.renderer.scene.flags[mj.mjtRndFlag.mjRND_SHADOW] = 0
        self.renderer.scene.flags[mj.mjtRndFlag.mjRND_REFLECTION] = 0
        return np.asarray(self.renderer.render())

    def set_frame(self, frame: VizFrame) -> None:
        """Robot configuration and box pose of a frame into the twin's ``qpos``."""
        self.mm.qpos_from_pin(frame.q, self.data.qpos)
        body = self.mm.object_body
        if body is not None and frame.box_pose is not None:
            adr = self.mm.model.jnt_qposadr[self.mm.model.body_jntadr[body]]
            quat = np.zeros(4)
            self._mujoco.mju_mat2Quat(quat, np.ascontiguousarray(frame.box_pose[:3, :3]).ravel())
            self.data.qpos[adr : adr + 3] = frame.box_pose[:3, 3]
            self.data.qpos[adr + 3 : adr + 7] = quat

    def close(self) -> None:
        self.renderer.close()


def _render_worker(
    path: str, robot_name: str, world: dict[str, Any] | None, fps: float, size: tuple[int, int],
    states: Any, result: Any,
) -> None:  # fmt: skip
    """Worker process of :class:`VideoRecorder`: render each ``(q, box_pose)``; None ends."""
    from wbc.robot.model import load_robot

    world_cfg = WorldConfig.model_validate(world) if world is not None else None
    renderer = _Renderer(load_robot(robot_name), world_cfg, *size)
    writer = Mp4Writer(path, size[0], size[1], fps)
    try:
        while (state := states.get()) is not None:
            q, box_pose = state
            renderer.set_frame(VizFrame(t=0.0, q=q, box_pose=box_pose))
            writer.write(renderer.render())
    finally:
        writer.close()
        renderer.close()
        result.put(writer.frames)


class VideoRecorder:
    """Observer writing an MP4 of a live run, one frame per ``1 / fps`` of simulated time.

    The control loop only queues the state (configuration, box pose) of each video
    frame; a worker process renders and encodes them, so the recording does not
    slow the controller down (it may finish after the run: :meth:`on_close` waits).
    No frame is dropped.

    Args:
        path: the ``.mp4`` file.
        robot_name: robot file name; ``world``: its world (stands, box).
        fps: frames per second of the video [Hz] (and per simulated second).
        width, height: image size [px].
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        robot_name: str,
        world: WorldConfig | None = None,
        fps: float = 30.0,
        width: int = 640,
        height: int = 480,
    ) -> None:
        import multiprocessing as mp

        self.path, self.fps = Path(path), fps
        ctx = mp.get_context("spawn")  # no fork of a process that holds MuJoCo/threads
        self._states: Any = ctx.Queue()
        self._result: Any = ctx.Queue()
        world_dict = world.model_dump(mode="json") if world is not None else None
        self._proc = ctx.Process(
            target=_render_worker,
            args=(str(self.path), robot_name, world_dict, fps, (width, height),
                  self._states, self._result),
            daemon=True,
        )  # fmt: skip
        self._proc.start()
        self._sim: Any = None
        self._next_t = 0.0
        self.queued = 0

    def on_start(self, sim: Any) -> None:
        self._sim = sim
        self._next_t = float(sim.time) if sim is not None else 0.0

    def on_tick(self, t: float, frame: FrameFn) -> None:
        if t + 1e-9 < self._next_t:
            return
        self._next_t += 1.0 / self.fps
        sim = self._sim
        if sim is not None:
            q = sim.mm.q_from_qpos(sim.data.qpos)
            box_pose = None
            pose = sim.ground_truth.object_pose()
            if pose is not None:
                box_pose = np.eye(4)
                box_pose[:3, 3], box_pose[:3, :3] = pose
        else:
            f = frame()
            q, box_pose = f.q, f.box_pose
        if not self._proc.is_alive():
            raise WbcError(f"the video worker stopped (exit code {self._proc.exitcode})")
        self._states.put((q, box_pose))
        self.queued += 1

    def on_close(self) -> dict[str, Any]:
        """Wait for the worker to encode every queued frame."""
        import queue

        self._states.put(None)
        while True:
            try:
                frames = int(self._result.get(timeout=1.0))
                break
            except queue.Empty:
                if not self._proc.is_alive():
                    raise WbcError(
                        f"the video worker stopped (exit code {self._proc.exitcode})"
                    ) from None
        self._proc.join(30)
        return {"video_file": str(self.path), "video_frames": frames, "video_fps": self.fps}


def render_frames(
    path: str | os.PathLike[str],
    robot: Robot,
    world: WorldConfig | None,
    frames: list[VizFrame],
    fps: float = 30.0,
    width: int = 640,
    height: int = 480,
) -> int:
    """Write an MP4 of ``frames`` (nearest frame every ``1 / fps`` [s]); returns the frame count."""
    renderer = _Renderer(robot, world, width, height)
    writer = Mp4Writer(path, width, height, fps)
    try:
        for i in nearest_rows(np.array([f.t for f in frames]), fps):
            renderer.set_frame(frames[i])
            writer.write(renderer.render())
    finally:
        writer.close()
        renderer.close()
    return writer.frames
