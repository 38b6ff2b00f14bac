"""The viewer and video options shared by ``wbc run`` and ``wbc replay``.

``--viewer meshcat`` opens a live meshcat session (loopback only by default,
its URL printed); ``--video FILE.mp4`` renders the run offscreen with MuJoCo.
Both are :class:`~wbc.viz.observer.Observer` objects that a runner calls after
each control tick; the loop time they take is reported in ``metrics.json`` as
``viewer_overhead_s``, ``viewer_overhead_per_tick_us`` and
``viewer_overhead_fraction`` (of the run's wall time).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from wbc.viz.live import DEFAULT_HOST


def add_arguments(p: argparse.ArgumentParser, *, live: bool = True) -> None:
    """Add ``--viewer``, ``--viewer-rate``, ``--host`` (if ``live``) and ``--video`` options."""
    if live:
        p.add_argument(
            "--viewer",
            choices=["meshcat"],
            default=None,
            help="open a live meshcat session while the run goes (URL printed)",
        )
        p.add_argument(
            "--viewer-rate",
            type=float,
            default=30.0,
            metavar="HZ",
            help="largest live update rate, wall clock (default 30)",
        )
        p.add_argument(
            "--viewer-host",
            default=DEFAULT_HOST,
            metavar="ADDRESS",
            help=f"address the meshcat server listens on (default {DEFAULT_HOST}, this "
            "machine only; anything else exposes the session to the network)",
        )
        p.add_argument(
            "--realtime",
            action="store_true",
            help="with --viewer: hold the simulation back to real time when it runs faster",
        )
        p.add_argument(
            "--viewer-wait",
            action="store_true",
            help="keep the live session open after the run until Enter is pressed",
        )
    p.add_argument("--video", type=Path, default=None, metavar="FILE.mp4",
                   help="render an MP4 at real-time speed (MuJoCo offscreen, EGL)")  # fmt: skip
    p.add_argument("--video-fps", type=float, default=30.0, metavar="FPS",
                   help="video frames per second (default 30)")  # fmt: skip


def build_observers(args: argparse.Namespace, robot_name: str, world: Any) -> Any:
    """The :class:`~wbc.viz.observer.Observers` the options ask for, or None for none."""
    from wbc.viz.observer import Observers

    observers: list[Any] = []
    if getattr(args, "viewer", None) == "meshcat":
        from wbc.viz.live import LiveViewer

        host = getattr(args, "viewer_host", DEFAULT_HOST)
        realtime = bool(getattr(args, "realtime", False))
        live = LiveViewer(robot_name, world, rate_hz=args.viewer_rate, host=host, realtime=realtime)
        observers.append(live)
    if getattr(args, "video", None) is not None:
        from wbc.viz.video import VideoRecorder

        observers.append(VideoRecorder(args.video, robot_name, world, args.video_fps))
    return Observers(observers) if observers else None


def close_observers(args: argparse.Namespace, observers: Any) -> None:
    """After the run: keep the live session open if asked, then stop its processes."""
    if observers is None:
        return
    from wbc.viz.live import LiveViewer

    for o in observers.observers:
        if isinstance(o, LiveViewer):
            if getattr(args, "viewer_wait", False) and sys.stdin.isatty():
                input(f"viewer open at {o.url} - press Enter to close it ")
            o.close()
