"""Sweeps: grid parsing, resumable parallel runs, crash isolation, CSV and plot, Dask backend.

The runs use a small fake ``wbc run`` (a script that writes metrics.json from
its --set values), so these tests check the sweep machinery, not the controller.
"""

from __future__ import annotations

import csv
import json
import sys
import textwrap
from pathlib import Path

import pytest

from wbc.errors import ConfigError
from wbc.sweep import SweepSpec, grid_points, parse_axis, random_points, run_id, run_sweep

FAKE_RUN = textwrap.dedent(
    """
    import json, os, sys, time
    args = sys.argv[1:]
    sets = {}
    out = None
    i = 1
    while i < len(args):
        if args[i] == "--set":
            k, v = args[i + 1].split("=", 1); sets[k] = v; i += 2
        elif args[i] == "--out":
            out = args[i + 1]; i += 2
        else:
            i += 1
    mass = float(sets.get("world.object.mass", 0))
    os.makedirs(out, exist_ok=True)
    with open(os.path.join(out, "calls.txt"), "a") as f:
        f.write("x")
    if mass == 99:
        os.abort()  # a hard crash, no metrics
    if mass == 77:
        time.sleep(60)
    if mass == 55:
        print("bad.yaml: key 'x': unknown key", file=sys.stderr); sys.exit(2)
    ok = mass <= 10 or sets.get("controller.compensation") == "augmented_com"
    metrics = {"success": ok, "fell": not ok, "phases_completed": ["squat", "lift"],
               "solve_time_us": {"median": 100.0 + mass, "p99": 300.0}, "scenario": args[0]}
    with open(os.path.join(out, "metrics.json"), "w") as f:
        json.dump(metrics, f)
    sys.exit(0 if ok else 1)
    """
)


@pytest.fixture
def fake_command(tmp_path: Path) -> tuple[str, ...]:
    script = tmp_path / "fake_run.py"
    script.write_text(FAKE_RUN)
    return (sys.executable, str(script))


@pytest.mark.parametrize(
    ("spec", "values"),
    [
        ("world.object.mass=0:20:5", (0, 5, 10, 15, 20)),
        ("a.b=0:0.3:0.1", (0.0, 0.1, 0.2, 0.3)),
        ("a.b=-0.05:0.05:0.05", (-0.05, 0.0, 0.05)),
        ("a.b=5:0:-2.5", (5.0, 2.5, 0.0)),
        ("controller.compensation=augmented_com,none", ("augmented_com", "none")),
        ("x=1,2.5,true", (1, 2.5, True)),
        ("world.object.com_offset=[0.05,0,0];[0,0,0]", ("[0.05,0,0]", "[0,0,0]")),
        ("world.object.com_offset.0=-0.05:0.05:0.05", (-0.05, 0.0, 0.05)),
    ],
)
def test_parse_axis_values(spec: str, values: tuple) -> None:
    assert parse_axis(spec).values == values


@pytest.mark.parametrize(
    "spec", ["mass", "=1:2:1", "m=1:2:0", "m=2:1:1", "m=a:2:1", "m=1:2:3:4", "m=", "m=2:1", "1x=3"]
)
def test_parse_axis_rejects(spec: str) -> None:
    with pytest.raises(ConfigError):
        parse_axis(spec)


def test_grid_and_random_points() -> None:
    axes = [parse_axis("m=0:10:5"), parse_axis("c=a,b")]
    points = grid_points(axes)
    assert len(points) == 6 and points[1] == {"m": 0, "c": "b"}
    draws = [parse_axis("m=0:10"), parse_axis("c=a,b")]
    one = random_points(draws, 8, seed=3)
    assert one == random_points(draws, 8, seed=3)
    assert one != random_points(draws, 8, seed=4)
    assert all(0.0 <= p["m"] <= 10.0 and p["c"] in ("a", "b") for p in one)
    with pytest.raises(ConfigError):
        grid_points(draws)  # an interval is not a grid
    with pytest.raises(ConfigError):
        grid_points([parse_axis("m=1,2"), parse_axis("m=3,4")])


def test_run_id_is_stable_and_distinct() -> None:
    a = run_id({"world.object.mass": 5, "controller.compensation": "none"})
    assert a == run_id({"controller.compensation": "none", "world.object.mass": 5})
    assert a != run_id({"world.object.mass": 5.5, "controller.compensation": "none"})
    assert "/" not in run_id({"x": "a/b"})
    both = run_id({"world.object.com_offset.0": -0.05, "world.object.mass": 5})
    assert both.startswith("com_offset.0=-0.05_mass=5_")


def _spec(tmp_path: Path, command: tuple[str, ...], grid: list[str], **kw) -> SweepSpec:
    return SweepSpec(
        scenario="carry_box",
        axes=[parse_axis(g) for g in grid],
        out_dir=tmp_path / "sweep",
        command=command,
        **kw,
    )


def _rows(path: Path) -> list[dict[str, str]]:
    with path.open() as f:
        return list(csv.DictReader(f))


def test_sweep_writes_table_plot_and_resumes(tmp_path: Path, fake_command, capsys) -> None:
    grid = ["world.object.mass=0:20:10", "controller.compensation=augmented_com,none"]
    spec = _spec(tmp_path, fake_command, grid, jobs=2, fixed={"controller.rate": 500})
    outcome = run_sweep(spec, quiet=True)
    assert outcome.complete and len(outcome.results) == 6
    rows = _rows(outcome.csv_path)
    assert len(rows) == 6
    by_key = {(r["world.object.mass"], r["controller.compensation"]): r for r in rows}
    assert by_key[("20", "none")]["success"] == "false"
    assert by_key[("20", "none")]["status"] == "failed"
    assert by_key[("20", "augmented_com")]["success"] == "true"
    assert by_key[("10", "none")]["solve_time_us.median"] == "110"
    assert by_key[("0", "none")]["phases_completed"] == "squat|lift"
    assert outcome.plot_path is not None and outcome.plot_path.read_bytes()[:4] == b"\x89PNG"
    summary = json.loads((spec.out_dir / "sweep.json").read_text())
    assert summary["counts"] == {"succeeded": 5, "failed": 1}

    # Resume: a second sweep runs nothing again, and the table is identical.
    again = run_sweep(spec, quiet=True)
    assert all(r.resumed for r in again.results)
    for new, old in zip(_rows(again.csv_path), rows, strict=True):
        assert (new["run_id"], new["status"], new["success"]) == (
            old["run_id"],
            old["status"],
            old["success"],
        )
    calls = sorted((spec.out_dir / r.run_id / "calls.txt").read_text() for r in again.results)
    assert calls == ["x"] * 6


def test_a_crash_or_hang_does_not_stop_the_sweep(tmp_path: Path, fake_command) -> None:
    spec = _spec(tmp_path, fake_command, ["world.object.mass=0,99,77,55,5"], jobs=2, timeout_s=6.0)
    outcome = run_sweep(spec, quiet=True)
    status = {r.run_id.split("_")[0]: r.status for r in outcome.results}
    assert status == {
        "mass=0": "succeeded",
        "mass=99": "crashed",
        "mass=77": "timeout",
        "mass=55": "bad_input",
        "mass=5": "succeeded",
    }
    assert not outcome.complete
    bad = next(r for r in outcome.results if r.status == "bad_input")
    assert "unknown key" in bad.message
    # Runs without metrics are retried on resume; the finished ones are not.
    again = run_sweep(_spec(tmp_path, fake_command, ["world.object.mass=0,99"]), quiet=True)
    assert [r.resumed for r in again.results] == [True, False]


def test_progress_bar_goes_to_stderr(tmp_path: Path, fake_command, capsys) -> None:
    import io

    stream = io.StringIO()
    run_sweep(_spec(tmp_path, fake_command, ["world.object.mass=0,5"]), progress_stream=stream)
    lines = stream.getvalue().splitlines()
    assert len(lines) == 2 and lines[-1].startswith("[" + "#" * 24 + "] 2/2")


def test_sweep_rejects_bad_options(tmp_path: Path, fake_command) -> None:
    with pytest.raises(ConfigError, match="backend"):
        run_sweep(_spec(tmp_path, fake_command, ["m=1,2"], backend="ray"), quiet=True)
    with pytest.raises(ConfigError, match="swept and fixed"):
        run_sweep(_spec(tmp_path, fake_command, ["m=1,2"], fixed={"m": 3}), quiet=True)
    with pytest.raises(ConfigError, match="plot key"):
        run_sweep(_spec(tmp_path, fake_command, ["m=1,2"], plot_keys=["q"]), quiet=True)


def test_dask_backend_on_a_loopback_local_cluster(tmp_path: Path, fake_command) -> None:
    pytest.importorskip("dask.distributed")
    grid = ["world.object.mass=0,20", "controller.compensation=augmented_com,none"]
    spec = _spec(tmp_path, fake_command, grid, jobs=2, backend="dask")
    outcome = run_sweep(spec, quiet=True)
    assert outcome.complete
    assert sorted(r.status for r in outcome.results) == ["failed"] + ["succeeded"] * 3
    assert len(_rows(outcome.csv_path)) == 4


def test_thresholds_and_cli_report(tmp_path: Path, fake_command, capsys) -> None:
    from wbc.sweep.summary import read_rows, thresholds

    grid = ["world.object.mass=0:20:5", "controller.compensation=augmented_com,none"]
    spec = _spec(tmp_path, fake_command, grid, jobs=2)
    outcome = run_sweep(spec, quiet=True)
    edges = {
        t.group[0][1]: t
        for t in thresholds(
            read_rows(outcome.csv_path), "world.object.mass", ["controller.compensation"]
        )
    }
    assert edges["none"].largest_success == 10 and edges["none"].first_failure == 15
    assert (
        edges["augmented_com"].all_success_up_to == 20
        and edges["augmented_com"].first_failure is None
    )

    # The same through the command line: every run is found finished, none runs again.
    from wbc.cli.main import main

    code = main(
        [
            "sweep",
            "carry_box",
            "--out",
            str(spec.out_dir),
            "--quiet",
            "--report",
            "world.object.mass",
        ]
        + [f"--grid={g}" for g in grid]
    )
    out = capsys.readouterr().out
    assert code == 0
    assert "| none | 10 | 10 | 15 | 5 |" in out
    assert "| augmented_com | 20 | 20 | - | 5 |" in out


def test_thresholds_on_a_negated_column() -> None:
    from wbc.sweep.summary import format_thresholds, thresholds

    rows = [
        {"f": "0", "success": "true", "fell": "false", "status": "succeeded"},
        {"f": "100", "success": "false", "fell": "false", "status": "failed"},
        {"f": "200", "success": "false", "fell": "true", "status": "failed"},
        {"f": "300", "success": "", "fell": "", "status": "crashed"},
    ]
    (edge,) = thresholds(rows, "f", [], ok="not:fell")
    assert (edge.all_success_up_to, edge.first_failure) == (100.0, 200.0)
    (edge,) = thresholds(rows, "f", [])
    assert (edge.all_success_up_to, edge.first_failure) == (0.0, 100.0)
    assert "passed (not:fell)" in format_thresholds("f", [edge], ok="not:fell")
    with pytest.raises(ConfigError):
        thresholds(rows, "f", [], ok="not:flew")


def test_a_misspelt_key_fails_the_sweep_before_any_run(tmp_path: Path) -> None:
    import importlib.util

    if importlib.util.find_spec("wbc.cli.validate") is None:
        pytest.skip("wbc validate not written yet")
    spec = SweepSpec(scenario="stand", axes=[parse_axis("durtion=1,2")], out_dir=tmp_path / "s")
    with pytest.raises(ConfigError, match="durtion"):
        run_sweep(spec, quiet=True)
    assert not any((tmp_path / "s").glob("*/sweep_params.json"))
