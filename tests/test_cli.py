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
from wbc.errors import ConfigError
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
    out = _wbc("run", "stand", "--set", "phases.stand.duration=0.3", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    runs = list((tmp_path / "runs").iterdir())
    assert len(runs) == 1 and "stand" in runs[0].name
    metrics = json.loads((runs[0] / "metrics.json").read_text())
    for key in ("success", "fell", "sim_time_s", "realtime_factor", "min_zmp_margin_m"):
        assert key in metrics
    assert metrics["robot_mass_kg"] == pytest.approx(90.272192, abs=1e-6)
    assert metrics["success"] is True and metrics["sim_time_s"] == pytest.approx(0.3, abs=0.006)
    assert "zmp margin" in out.stderr  # the progress line
    columns, meta = load_log(runs[0] / "log.npz")
    n = metrics["ticks"]
    assert abs(n - 60) <= 1 and columns["time"].shape == (n,) and columns["q"].shape == (n, 39)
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
    assert m["min_zmp_margin_m"] >= 0.025  # 3.0 cm measured (docs/results.md)
    # the last phase steps back from the place stand (the measured soles, x)
    log = np.load(runs[0] / "log.npz")
    names = json.loads(str(log["_meta"]))["phases"]
    back = log["phase"] == names.index("step_back")
    feet_x = 0.5 * (log["left_foot"][:, 0] + log["right_foot"][:, 0])
    assert feet_x[back][0] - feet_x[-1] >= 0.25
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
            "phases.stand.duration=0.2",
            "--out",
            str(tmp_path),
            "--quiet",
        ]
    )
    assert code == 0
    columns, meta = load_log(tmp_path / "log.npz")
    n = len(columns["time"])
    assert meta["robot"] == "g1" and columns["q"].shape == (n, 36) and abs(n - 40) <= 1
    assert np.all(columns["f_left_ankle"][:, 2] > 0)  # the ground pushes the robot up
    pytest.importorskip("pandas")
    df = to_dataframe(tmp_path / "log.npz")
    assert len(df) == n and {"time", "zmp_0", "f_left_ankle_2"} <= set(df.columns)
    assert np.all(df["f_left_ankle_2"] > 0)  # the ground pushes the robot up


def test_fall_is_exit_code_1(tmp_path):
    # a strong push backwards: the robot falls
    code = main(
        [
            "run",
            "stand",
            "--set",
            "phases.stand.duration=1.5",
            "--set",
            "faults.push={force: 900, start: 0.3, direction: backward}",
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
        (["stand", "--set", "phases.stand.duration=-1"], ["phases[0].duration", "stand.yaml"]),
        (["stand", "--set", "world.floor_fricton=0.5"], ["world.floor_fricton", "floor_friction"]),
        (["stand", "--set", "robot=nobot"], ["nobot", "talos", "g1", "key 'robot'"]),
        (["stand", "--set", "settle_time.x=1"], ["settle_time.x"]),
        (["stand", "--set", "settle_time"], ["key=value"]),
        (["--set", "world.object.mass=-5"], ["carry_box", "world.object.mass"]),
    ],
)
def test_bad_input_is_exit_code_2(args, words, tmp_path):
    out = _wbc("run", *args, "--out", str(tmp_path / "out"), "--quiet")
    assert out.returncode == 2, out.stderr
    for word in words:
        assert word in out.stderr, (word, out.stderr)


def test_overrides_reach_nested_keys_and_list_items():
    from wbc.scenario.load import load_scenario

    s = load_scenario(
        "stand",
        [
            "world.stands=[{name: a, size: [0.3, 0.3, 0.4], position: [0.6, 0, 0.2]}]",
            "world.stands.0.position=[0.7, 0.1, 0.2]",
            "world.stands[0].yaw=0.5",
            "world.object.mass=12.5",
            "faults.ft.force_std=0.5",
            "phases.stand.duration=3",
        ],
    )
    assert s.world.stands[0].position == (0.7, 0.1, 0.2) and s.world.stands[0].yaw == 0.5
    assert s.world.object is not None and s.world.object.mass == 12.5
    assert s.faults.ft.force_std == 0.5
    assert s.phases[0].duration == 3.0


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


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("", ["empty"]),
        ("- 1\n- 2\n", ["list"]),
        ("name: x\nrobot: talos\n", ["phases", "required"]),
        ("phases: []\n", ["phases", "at least 1"]),
        ("levels: [[{name: com, type: com}]]\n", ["phases", "required"]),  # a stack file
        ("name: talos\nurdf: talos.urdf\n", ["phases", "required"]),  # a robot file
        ("phases: [{name: s, action: stand, duration: .inf}]\n", ["phases[0].duration", "finite"]),
        ("phases: [{name: s, action: stand, duration: 1e400}]\n", ["phases[0].duration", "number"]),
        ("phases: [{name: s, action: stand, duration: '3'}]\n", ["phases[0].duration", "number"]),
        ("phases: [{name: s, action: stand, duration: true}]\n", ["phases[0].duration", "number"]),
        (
            "phases: [{name: s, action: stand, duration: 1}]\ncontroller: {identification: 1}\n",
            ["controller.identification", "boolean"],
        ),
        (
            "phases: [{name: s, action: stand, duration: 1}]\ncontroller: {rate_hz: 300}\n",
            ["controller.rate_hz", "multiple"],
        ),
        (
            "phases: [{name: s, action: stand, duration: 1}]\nfaults: {push: {phase: walk}}\n",
            ["faults.push.phase", "s"],
        ),
        (
            "world: {object: {mass: 1, size: [0.2, 0.2, 0.2], position: [0.6, 0, 0.5]}}\n"
            "phases: [{name: l, action: lift, duration: 1},"
            " {name: p, action: place, duration: 1}]\n",
            ["perception.place_position"],
        ),
        (
            "perception: {place_position: [1, 0, 0.5]}\n"
            "phases: [{name: p, action: place, duration: 1}]\n",
            ["world.object", "place"],
        ),
    ],
)
@pytest.mark.parametrize("command", ["validate", "run"])
def test_what_cannot_run_is_refused_before_any_output(command, text, words, tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    argv = [command, str(path)] + (["--out", str(out), "--quiet"] if command == "run" else [])
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("wbc: error: ") and "\n" not in err and "Traceback" not in err
    assert str(path) in err
    for word in words:
        assert word in err, (word, err)
    assert not out.exists()


def test_an_earlier_run_is_not_overwritten(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    (out / "metrics.json").write_text('{"success": true}')
    argv = ["run", "stand", "--set", "phases.stand.duration=0.1", "--out", str(out), "--quiet"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "--overwrite" in err and str(out) in err
    assert (out / "metrics.json").read_text() == '{"success": true}'
    assert sorted(p.name for p in out.iterdir()) == ["metrics.json"]
    assert main([*argv, "--overwrite"]) == 0
    assert json.loads((out / "metrics.json").read_text())["scenario"] == "stand"


def test_the_python_call_is_the_cli_run(tmp_path):
    from wbc.control import run

    result = run("stand", overrides=["phases.stand.duration=0.2"], out_dir=tmp_path / "a")
    assert result.success and result.min_zmp_margin_m is not None
    assert result.min_zmp_margin_m > 0.03 and result.out_dir == tmp_path / "a"
    assert (tmp_path / "a" / "metrics.json").is_file()
    with pytest.raises(ConfigError, match="--overwrite"):
        run("stand", out_dir=tmp_path / "a")
