"""Viewer and video hooks of a real run (wbc.viz.observer, wbc.viz.video, wbc run --video)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import wbc.viz.observer as observer_module
from wbc.cli.main import main
from wbc.control.runner import run_scenario
from wbc.scenario.load import load_scenario
from wbc.viz.observer import Observers

# a push makes the standing robot sway, so consecutive video frames differ
PUSH = [
    "--set",
    "faults.push={body: torso, force: 60, direction: forward, start: 0.1, duration: 0.1}",
]


class Recorder:
    """Counts ticks and keeps the frames it asked for."""

    def __init__(self, every: int = 10) -> None:
        self.every, self.ticks, self.frames, self.started, self.closed = every, 0, [], False, False

    def on_start(self, sim):
        self.started = True

    def on_tick(self, t, frame):
        if self.ticks % self.every == 0:
            self.frames.append(frame())
        self.ticks += 1

    def on_close(self):
        self.closed = True
        return {"recorder_frames": len(self.frames)}


def _scenario(duration: float):
    return load_scenario("stand", [f"phases.stand.duration={duration}", "controller.rate_hz=500"])


def test_viewer_off_builds_no_frames(monkeypatch):
    def forbidden(*args, **kwargs):
        raise AssertionError("a frame was built with no observer")

    monkeypatch.setattr(observer_module, "frame_from_state", forbidden)
    result = run_scenario(_scenario(0.1), quiet=True)
    assert result.success
    assert not any(k.startswith("viewer_") for k in result.metrics)


def test_viewer_on_reports_its_overhead_and_sees_every_tick():
    rec = Recorder()
    result = run_scenario(_scenario(0.2), quiet=True, observers=Observers([rec]))
    m = result.metrics
    assert rec.started and rec.closed
    # every tick, the one that ends the phase included
    assert rec.ticks == m["ticks"] and abs(rec.ticks - round(0.2 * 500)) <= 1
    assert m["recorder_frames"] == len(rec.frames) == -(-rec.ticks // 10)
    assert m["viewer_overhead_s"] > 0.0
    assert m["viewer_overhead_per_tick_us"] == pytest.approx(
        1e6 * m["viewer_overhead_s"] / rec.ticks
    )
    assert 0.0 < m["viewer_overhead_fraction"] < 1.0
    frame = rec.frames[-1]
    # the live frame carries the sensors: both feet loaded, ZMP inside the support polygon
    weight = 9.81 * m["robot_mass_kg"]
    fz = frame.wrenches["left_ankle"][2] + frame.wrenches["right_ankle"][2]
    assert 0.8 * weight < fz < 1.05 * weight
    assert frame.zmp_measured is not None and len(frame.support_polygon) >= 4
    lo, hi = frame.support_polygon.min(axis=0), frame.support_polygon.max(axis=0)
    assert np.all(frame.zmp_measured[:2] > lo) and np.all(frame.zmp_measured[:2] < hi)


@pytest.mark.slow
def test_run_video_has_expected_frames_and_motion(tmp_path):
    import imageio_ffmpeg

    out, video = tmp_path / "run", tmp_path / "stand.mp4"
    duration, fps = 0.6, 20.0
    argv = [
        "run",
        "stand",
        "--quiet",
        "--out",
        str(out),
        "--set",
        f"phases.stand.duration={duration}",
    ]
    argv += [
        "--set",
        "controller.rate_hz=500",
        *PUSH,
        "--video",
        str(video),
        "--video-fps",
        str(fps),
    ]
    assert main(argv) in (0, 1)  # the video does not depend on the run's success
    metrics = json.loads((out / "metrics.json").read_text())
    expected = int(np.floor(duration * fps + 1e-6)) + 1  # a frame at t = 0, 1/fps, ..., duration
    assert metrics["video_frames"] == expected
    n_frames, _ = imageio_ffmpeg.count_frames_and_secs(str(video))
    assert n_frames == expected
    reader = imageio_ffmpeg.read_frames(str(video))
    meta = next(reader)
    w, h = meta["size"]
    images = [np.frombuffer(b, np.uint8).reshape(h, w, 3).astype(float) for b in reader]
    assert len(images) == expected
    assert all(img.std() > 10.0 for img in images)  # not blank
    # the robot sways: some frame differs from the first by more than codec noise in
    # a hundred pixels or more (a constant video differs in none)
    changed = [int((np.abs(img - images[0]).max(axis=2) > 30).sum()) for img in images]
    assert max(changed) > 100, changed
    assert "viewer_overhead_s" in metrics


@pytest.mark.slow
def test_replay_video_of_a_run_folder(tmp_path):
    import imageio_ffmpeg

    out, video = tmp_path / "run", tmp_path / "replay.mp4"
    argv = ["run", "stand", "--quiet", "--out", str(out), "--set", "phases.stand.duration=0.4"]
    assert main([*argv, "--set", "controller.rate_hz=500", *PUSH]) in (0, 1)
    assert main(["replay", str(out), "--video", str(video), "--fps", "25"]) == 0
    n_frames, _ = imageio_ffmpeg.count_frames_and_secs(str(video))
    assert n_frames == int(np.floor(0.4 * 25 + 1e-6)) + 1


def _frames(video):
    import imageio_ffmpeg

    reader = imageio_ffmpeg.read_frames(str(video))
    w, h = next(reader)["size"]
    return [np.frombuffer(b, np.uint8).reshape(h, w, 3).astype(float) for b in reader]


@pytest.mark.slow
def test_carry_box_video(tmp_path):
    """`wbc run carry_box --video`, shortened to its first phases (stand, squat)."""
    out, video = tmp_path / "run", tmp_path / "carry_box.mp4"
    phases = (
        "phases=[{name: stand, action: stand, stack: carry, duration: 0.4},"
        " {name: squat, action: squat, duration: 0.6, targets: {com_drop: 0.1}}]"
    )
    argv = ["run", "carry_box", "--quiet", "--out", str(out), "--set", phases]
    argv += ["--set", "settle_time=0.1", "--video", str(video)]
    assert main(argv) in (0, 1)
    metrics = json.loads((out / "metrics.json").read_text())
    expected = int(np.floor(metrics["sim_time_s"] * 30.0 + 1e-6)) + 1
    assert metrics["video_frames"] == expected
    images = _frames(video)
    assert len(images) == expected
    assert all(img.std() > 10.0 for img in images)
    # the robot squats towards the box: late frames differ from the first in many pixels
    changed = int((np.abs(images[-1] - images[0]).max(axis=2) > 30).sum())
    assert changed > 1000, changed


class Pacer(Recorder):
    """Sleeps on purpose (like real-time pacing) and says so in ``paced_s``."""

    paced_s = 0.0

    def on_tick(self, t, frame):
        if self.ticks % 20 == 0:
            import time

            t0 = time.perf_counter()
            time.sleep(0.005)
            self.paced_s += time.perf_counter() - t0
        self.ticks += 1


def test_pacing_sleep_is_not_counted_as_overhead():
    pacer = Pacer()
    m = run_scenario(_scenario(0.2), quiet=True, observers=Observers([pacer])).metrics
    assert pacer.paced_s >= 5 * 0.005
    assert 0.0 <= m["viewer_overhead_s"] < 0.5 * pacer.paced_s
