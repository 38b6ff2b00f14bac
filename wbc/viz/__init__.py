"""Seeing runs: live meshcat sessions, scrubbable replays (also as one HTML file), videos.

- :mod:`wbc.viz.frame`: :class:`VizFrame`, what is drawn at one instant.
- :mod:`wbc.viz.scene`, :mod:`wbc.viz.overlays`: the meshcat nodes (robot meshes,
  floor, stands, box; CoM, augmented CoM, ZMPs, support polygon, wrenches,
  footsteps, targets, phase).
- :mod:`wbc.viz.observer`: the hook runners call (``Observers``), ``frame_from_state``.
- :mod:`wbc.viz.live`: ``LiveViewer`` (``wbc run --viewer meshcat``).
- :mod:`wbc.viz.replay`, :mod:`wbc.viz.runlog`: ``wbc replay DIR [--html FILE]``.
- :mod:`wbc.viz.video`: MuJoCo offscreen MP4 (``--video FILE.mp4``).
- :mod:`wbc.viz.browser`: headless Chromium for tests and docs screenshots.

See ``docs/viewer.md``. Submodules are imported on use (meshcat, MuJoCo
rendering and multiprocessing stay out of ``import wbc``).
"""
