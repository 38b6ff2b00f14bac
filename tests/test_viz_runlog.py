"""Frames of a run folder (wbc.viz.runlog): the columns the replay reads."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.control.runner import run_scenario
from wbc.errors import ConfigError
from wbc.scenario.load import load_scenario
from wbc.sim.log import LogWriter
from wbc.viz.runlog import footholds, frames_from_run


@pytest.fixture(scope="module")
def stand_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("stand")
    run_scenario(
        load_scenario("stand", ["phases.stand.duration=0.3", "controller.rate_hz=500"]),
        out,
        quiet=True,
    )
    return out


def test_frames_of_a_real_run(stand_run):
    robot, world, frames = frames_from_run(stand_run, fps=20)
    assert robot.name == "talos" and world.object is None
    assert len(frames) == 7  # 0.3 s at 20 Hz, both ends
    f = frames[-1]
    assert f.q.shape == (robot.model.nq,)
    weight = robot.mass * 9.81
    fz = f.wrenches["left_ankle"][2] + f.wrenches["right_ankle"][2]
    assert 0.8 * weight < fz < 1.05 * weight
    # both feet down: the polygon spans both soles, and holds the measured ZMP
    poly = f.support_polygon
    assert np.ptp(poly[:, 1]) > robot.config.sole.width
    assert np.all(f.zmp_measured[:2] > poly.min(axis=0))
    assert np.all(f.zmp_measured[:2] < poly.max(axis=0))


def test_log_without_q_is_refused(tmp_path):
    log = LogWriter({"robot": "talos"})
    log.record(time=0.0, zmp=np.zeros(3))
    log.save(tmp_path / "log.npz")
    (tmp_path / "scenario.yaml").write_text("robot: talos\n")
    with pytest.raises(ConfigError, match="'q'"):
        frames_from_run(tmp_path)


def test_not_a_run_folder(tmp_path):
    with pytest.raises(ConfigError, match="not a run folder"):
        frames_from_run(tmp_path)


def test_footholds_are_where_a_foot_target_rests():
    t = np.arange(0.0, 3.0, 0.01)
    x = np.clip((t - 1.0) / 0.5, 0.0, 1.0) * 0.2  # rest at 0, swing 0.5 s, rest at 0.2
    p = np.stack([x, np.full_like(x, 0.1), np.zeros_like(x)], axis=1)
    steps = footholds(p, t, "left")
    assert [round(float(s.position[0]), 3) for s in steps] == [0.0, 0.2]
    assert all(s.side == "left" for s in steps)
