"""The ``wbc`` command: help, ``wbc run`` default and overrides, exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from wbc.cli.main import main
from wbc.cli.run import DEFAULT_SCENARIO
from wbc.sim.log import load_log, to_dataframe


def _wbc(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "wbc.cli.main", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        timeout=300,
    )


def test_help():
    out = _wbc("--help")
    assert out.returncode == 0 and "run" in out.stdout
    out = _wbc("run", "--help")
    assert out.returncode == 0
    for word in ("--set", "--out", "--quiet", "SCENARIO".lower()):
        assert word in out.stdout.lower()


def test_run_stand_writes_outputs(tmp_path):
    out = _wbc("run", "stand", "--set", "duration=0.3", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    runs = list((tmp_path / "runs").iterdir())
    assert len(runs) == 1 and "stand" in runs[0].name
    metrics = json.loads((runs[0] / "metrics.json").read_text())
    for key in ("success", "fell", "sim_time_s", "realtime_factor", "min_zmp_margin_m"):
        assert key in metrics
    assert metrics["robot_mass_kg"] == pytest.approx(90.272192, abs=1e-6)
    assert metrics["success"] is True and metrics["sim_time_s"] == pytest.approx(0.3)
    assert "realtime" in out.stderr  # the progress line
    columns, meta = load_log(runs[0] / "log.npz")
    assert columns["time"].shape == (300,) and columns["q"].shape == (300, 39)
    assert meta["robot"] == "talos" and len(meta["joint_names"]) == 32
    assert "duration: 0.3" in (runs[0] / "scenario.yaml").read_text()


def test_run_default_is_the_whole_carry_task(tmp_path):
    """`wbc run` alone: Talos carries the 10 kg box from one stand to the other."""
    assert DEFAULT_SCENARIO == "carry_box"
    out = _wbc("run", "--quiet", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    runs = list((tmp_path / "runs").iterdir())
    assert len(runs) == 1 and "carry_box" in runs[0].name
    m = json.loads((runs[0] / "metrics.json").read_text())
    assert m["success"] is True and not m["fell"] and not m["object_dropped"]
    assert m["true_object_mass_kg"] == 10.0 and m["mass_error_pct"] < 3.0
    assert m["walked_distance_m"] >= 1.0
    assert m["place_error_m"] < 0.05
    assert m["object_slip_m"] < 0.01
    assert m["phases_completed"][-1] == "step_back"
    for fig in ("fig6_wrist_forces", "fig7_zmp_support", "fig9_walk", "fig10_identification"):
        assert (runs[0] / "plots" / f"{fig}.png").is_file()


def test_run_g1(tmp_path):
    code = main(
        [
            "run",
            "stand",
            "--set",
            "robot=g1",
            "--set",
            "duration=0.2",
            "--out",
            str(tmp_path),
            "--quiet",
        ]
    )
    assert code == 0
    columns, meta = load_log(tmp_path / "log.npz")
    assert meta["robot"] == "g1" and columns["q"].shape == (200, 36)
    assert np.all(columns["f_left_ankle"][:, 2] > 0)  # the ground pushes the robot up
    pytest.importorskip("pandas")
    df = to_dataframe(tmp_path / "log.npz")
    assert len(df) == 200 and {"time", "zmp_0", "f_left_ankle_2"} <= set(df.columns)
    assert np.all(df["f_left_ankle_2"] > 0)  # the ground pushes the robot up


def test_fall_is_exit_code_1(tmp_path):
    # a fall threshold above the standing height: the robot counts as fallen at once
    code = main(
        [
            "run",
            "stand",
            "--set",
            "duration=0.2",
            "--set",
            "fall.min_height_ratio=0.999",
            "--out",
            str(tmp_path),
            "--quiet",
        ]
    )
    assert code == 1
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert metrics["fell"] is True and metrics["success"] is False


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["no_such_scenario"], ["stand"]),
        (["stand", "--set", "duration=-1"], ["duration", "stand.yaml"]),
        (["stand", "--set", "world.floor_fricton=0.5"], ["world.floor_fricton", "floor_friction"]),
        (["stand", "--set", "robot=nobot"], ["nobot", "talos", "g1", "key 'robot'"]),
        (["stand", "--set", "duration.x=1"], ["duration.x"]),
        (["stand", "--set", "duration"], ["dotted.key=value"]),
        (["--set", "world.object.mass=-5"], ["carry_box", "world.object.mass"]),
    ],
)
def test_bad_input_is_exit_code_2(args, words, tmp_path):
    out = _wbc("run", *args, "--out", str(tmp_path / "out"), "--quiet")
    assert out.returncode == 2, out.stderr
    for word in words:
        assert word in out.stderr, (word, out.stderr)


def test_overrides_reach_nested_keys_and_list_items():
    from wbc.sim.scenario import load_scenario

    s = load_scenario(
        "stand",
        [
            "world.stands=[{name: a, size: [0.3, 0.3, 0.4], position: [0.6, 0, 0.2]}]",
            "world.stands.0.position=[0.7, 0.1, 0.2]",
            "world.object.mass=12.5",
            "sensors.force_std=0.5",
        ],
    )
    assert s.world.stands[0].position == (0.7, 0.1, 0.2)
    assert s.world.object is not None and s.world.object.mass == 12.5
    assert s.sensors.force_std == 0.5


def test_log_and_metrics_files(tmp_path):
    from wbc.errors import SimulationError
    from wbc.sim.log import LogWriter, write_metrics

    log = LogWriter({"robot": "x"})
    log.record(time=0.0, zmp=np.array([1.0, 2.0, 0.0]))
    log.record(time=0.001, zmp=np.array([1.5, 2.5, 0.0]))
    with pytest.raises(SimulationError, match="columns"):
        log.record(time=0.002)
    log.save(tmp_path / "log.npz")
    columns, meta = load_log(tmp_path / "log.npz")
    assert columns["zmp"].shape == (2, 3) and columns["zmp"][1, 1] == 2.5
    assert meta["robot"] == "x" and meta["columns"]["zmp"] == [3]
    write_metrics(tmp_path / "m.json", {"a": float("inf"), "b": np.float64(2.0), "c": [np.nan]})
    assert json.loads((tmp_path / "m.json").read_text()) == {"a": None, "b": 2.0, "c": [None]}
