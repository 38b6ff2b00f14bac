"""``wbc replay DIR [--html FILE] [--video FILE.mp4]``: look at a finished run again.

Without options, serves a meshcat scene (loopback only) that plays the run with
all overlays; meshcat's "Animations" panel has play / pause / reset, a time
slider to scrub and a speed setting. ``--html FILE`` writes the same as one
self-contained HTML file (no server needed to open it); ``--video FILE.mp4``
renders an MP4 at real-time speed with MuJoCo (offscreen, EGL).
Exit code 0, or 2 for bad input (not a run folder, log without ``q``).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register the ``replay`` sub-command."""
    p = subparsers.add_parser(
        "replay",
        help="replay a run folder in meshcat, as static HTML, or as a video",
        description=__doc__.split("\n\n")[1] if __doc__ else None,
    )
    p.add_argument("run_dir", type=Path, metavar="DIR", help="output folder of `wbc run`")
    p.add_argument("--html", type=Path, default=None, metavar="FILE",
                   help="write a single static HTML file instead of serving")  # fmt: skip
    p.add_argument("--video", type=Path, default=None, metavar="FILE.mp4",
                   help="render an MP4 (MuJoCo offscreen) instead of serving")  # fmt: skip
    p.add_argument("--fps", type=float, default=30.0,
                   help="animation / video frames per second (default 30)")  # fmt: skip
    p.add_argument("--no-wait", action="store_true",
                   help="live replay: return once the animation is loaded")  # fmt: skip
    p.set_defaults(func=replay)


def replay(args: argparse.Namespace) -> int:
    from wbc.viz.runlog import frames_from_run

    robot, world, frames = frames_from_run(args.run_dir, fps=args.fps)
    if args.html is not None or args.video is not None:
        if args.html is not None:
            from wbc.viz.replay import write_html

            out = write_html(
                args.html, robot, world, frames, args.fps, f"wbc replay {args.run_dir}"
            )
            print(f"wrote {out} ({out.stat().st_size / 1e6:.1f} MB, {len(frames)} frames)")
        if args.video is not None:
            from wbc.viz.video import render_frames

            n = render_frames(args.video, robot, world, frames, args.fps)
            print(f"wrote {args.video} ({n} frames at {args.fps:g} fps)")
        return 0
    return _serve(args, robot, world, frames)


def _serve(args: argparse.Namespace, robot: Any, world: Any, frames: list[Any]) -> int:
    from wbc.viz.live import MeshcatServer
    from wbc.viz.replay import animate, load_scene

    server = MeshcatServer()
    try:
        vis = server.visualizer()
        scene = load_scene(vis, robot, world, frames)
        # playing once on connect: meshcat only scrubs actions that have been started
        animate(vis, scene, frames, args.fps, play=True)
        print(f"replay of {args.run_dir} at {server.web_url} (Open Controls > Animations)")
        sys.stdout.flush()
        if args.no_wait:
            return 0
        if sys.stdin.isatty():
            input("press Enter to stop the server ")
        else:
            while True:  # until interrupted
                time.sleep(1.0)
    finally:
        server.close()
    return 0
