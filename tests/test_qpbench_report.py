"""Aggregates, JSON summary schema, Markdown report, settings and known-issue data, the CLI."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import pytest

from wbc.cli.main import main
from wbc.errors import ConfigError
from wbc.qpbench.known_issues import load_known_issues
from wbc.qpbench.report import markdown_report, write_report
from wbc.qpbench.results import ResultRow
from wbc.qpbench.settings import load_settings, solver_options
from wbc.qpbench.stats import fastest_by_slice, shifted_geometric_mean, summarize
from wbc.qpbench.summary import summary_json
from wbc.qpbench.testsets import get_testset

PENALTY = 1e6


def row(solver: str, runtime: float, success: bool = True, **kw: object) -> ResultRow:
    base = ResultRow(
        testset="t",
        problem="p0",
        robot="talos",
        scenario="builtin",
        phase="stand",
        tick=0,
        level=0,
        n_levels=3,
        n=38,
        n_eq=12,
        n_ineq=6,
        solver=solver,
        settings="default",
        warm_start=False,
        status="success" if success else "not_found",
        success=success,
        found=success,
        runtime_us=runtime,
        primal_residual=1e-9 if success else math.inf,
        dual_residual=1e-9 if success else math.inf,
        duality_gap=1e-9 if success else math.inf,
        objective=0.0,
        known_issues="",
        message="",
    )
    return replace(base, **kw)  # type: ignore[arg-type]


def test_shifted_geometric_mean() -> None:
    assert shifted_geometric_mean([90.0, 90.0]) == pytest.approx(90.0)
    # (10 + 10) * (1000 + 10) -> sqrt = 142.13..., minus the shift
    assert shifted_geometric_mean([10.0, 1000.0]) == pytest.approx(math.sqrt(20 * 1010) - 10)
    assert math.isnan(shifted_geometric_mean([]))


def test_summary_counts_failures_at_the_time_limit() -> None:
    rows = [row("a", 100.0, problem="p0"), row("a", 50.0, False, problem="p1")]
    rows += [row("b", 200.0, problem="p0"), row("b", 200.0, problem="p1")]
    rows += [row("b", math.nan, False, problem="p2", status="no_warm_start")]  # not counted
    by_name = {s.name: s for s in summarize(rows, lambda _: PENALTY)}
    assert by_name["a"].success_rate == 0.5
    assert by_name["a"].shgeom_runtime_us == pytest.approx(math.sqrt(110 * (PENALTY + 10)) - 10)
    assert by_name["b"].n_problems == 2 and by_name["b"].success_rate == 1.0
    assert by_name["b"].shgeom_ratio == 1.0  # b ranks first: a fails half the time
    assert by_name["a"].shgeom_ratio > 1.0
    assert by_name["a"].p50_runtime_us == pytest.approx(75.0)
    assert by_name["a"].max_primal_residual == 1e-9  # over found solutions only


def test_fastest_per_robot_and_phase_with_ratios() -> None:
    rows = []
    for phase, (ta, tb) in {"stand": (100.0, 300.0), "squat": (400.0, 200.0)}.items():
        rows += [row("a", ta, phase=phase), row("b", tb, phase=phase)]
    entries = {e.phase: e for e in fastest_by_slice(rows, lambda _: PENALTY)}
    assert entries["stand"].fastest == "a" and entries["squat"].fastest == "b"
    # one problem per slice: the shgeom is the runtime itself
    assert entries["stand"].ratios == {"a": 1.0, "b": pytest.approx(3.0)}
    assert entries["squat"].ratios == {"a": pytest.approx(2.0), "b": 1.0}


@pytest.fixture(scope="module")
def cli_run(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("bench")
    code = main(
        [
            "bench",
            "solvers",
            "--testset",
            "tiny",
            "--solvers",
            "daqp,quadprog,osqp",
            "--results",
            str(out / "r.csv"),
            "--json",
            str(out / "s.json"),
            "--report",
            str(out / "report.md"),
            "--no-progress",
        ]
    )
    assert code == 0
    return out


def test_json_summary_schema(cli_run: Path) -> None:
    summary = json.loads((cli_run / "s.json").read_text())
    keys = {
        "name",
        "settings",
        "warm_start",
        "success_rate",
        "shgeom_runtime_us",
        "p50_runtime_us",
        "p99_runtime_us",
        "max_primal_residual",
    }
    assert len(summary["solvers"]) == 3 * 2 * 2  # solvers x groups x {cold, warm}
    for entry in summary["solvers"]:
        assert keys <= set(entry)
        assert 0.0 <= entry["success_rate"] <= 1.0
        assert entry["settings"] in ("default", "high_accuracy")
    assert {e["name"] for e in summary["solvers"]} == {"daqp", "quadprog", "osqp"}
    assert summary["machine"]["solvers"]["daqp"] not in ("?", "not installed")
    json.dumps(summary, allow_nan=False)  # strict JSON: no NaN / Infinity


def test_markdown_report_sections(cli_run: Path) -> None:
    text = (cli_run / "report.md").read_text()
    for heading in (
        "### Machine",
        "### Results: default, cold start",
        "### Results: high_accuracy, warm start",
        "### Fastest solver per robot and phase",
        "### Worst problems",
        "### Known solver issues",
    ):
        assert heading in text
    assert "wbc bench solvers --testset tiny" in text
    assert "| daqp |" in text


def test_write_report_keeps_the_text_around_the_markers(tmp_path: Path) -> None:
    path = tmp_path / "doc.md"
    path.write_text(
        "# Title\n\nintro\n\n<!-- qpbench-report:begin -->\nSTALE-TEXT\n"
        "<!-- qpbench-report:end -->\n\n## After\n"
    )
    rows = [row("a", 100.0), row("b", 120.0)]
    write_report(path, markdown_report(rows, [get_testset("tiny")], "cmd"))
    text = path.read_text()
    assert text.startswith("# Title\n\nintro\n") and text.endswith("## After\n")
    assert "STALE-TEXT" not in text and "| a |" in text
    assert summary_json(rows, [], "cmd")["solvers"][0]["name"] == "a"


def test_settings_map_tolerances_to_each_solver() -> None:
    osqp = solver_options("osqp", "high_accuracy")
    assert osqp["eps_abs"] == 1e-9 and osqp["eps_rel"] == 0.0 and osqp["time_limit"] == 1.0
    assert "eps_abs" not in solver_options("osqp", "default")
    assert solver_options("clarabel", "high_accuracy")["tol_feas"] == 1e-9
    assert solver_options("scs", "default")["time_limit_secs"] == 1.0
    assert solver_options("quadprog", "high_accuracy") == {}
    with pytest.raises(ConfigError, match="high_accuracy"):
        solver_options("osqp", "ultra")
    groups = load_settings().groups
    assert groups["high_accuracy"].tolerance.primal < groups["default"].tolerance.primal


def test_known_issues_data_is_valid(tmp_path: Path) -> None:
    issues = load_known_issues()
    assert any(i.solvers == ["quadprog"] and i.when == "P_not_positive_definite" for i in issues)
    bad = tmp_path / "issues.yaml"
    bad.write_text("issues:\n  - {solvers: [osqp], when: full_moon, action: note, reason: x}\n")
    with pytest.raises(ConfigError, match="issues"):
        load_known_issues(bad)


def test_cli_errors_name_the_choices(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert (
        main(["bench", "solvers", "--testset", "nope", "--results", str(tmp_path / "r.csv")]) == 2
    )
    assert "builtin" in capsys.readouterr().err
    assert main(
        ["bench", "solvers", "--testset", "carry_box", "--results", str(tmp_path / "r.csv")]
    ) in (0, 2)


def test_build_saves_a_builtin_set_that_loads_back(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import wbc.bench.solvers as bench
    import wbc.qpbench.testsets as testsets

    monkeypatch.setattr(bench, "TESTSET_DIR", tmp_path)
    monkeypatch.setattr(testsets, "TESTSET_DIR", tmp_path)
    assert main(["bench", "solvers", "--build", "g1_builtin"]) == 0
    saved = get_testset(str(tmp_path / "g1_builtin.npz"))
    fresh = get_testset("g1_builtin")
    assert len(saved) == len(fresh) == 192
    assert all(a.equals(b) for a, b in zip(saved, fresh, strict=True))
    assert main(["bench", "solvers", "--build", "nope"]) == 2


def test_named_report_blocks_are_replaced_or_appended(tmp_path: Path) -> None:
    path = tmp_path / "doc.md"
    path.write_text("# Doc\n\nhand-written\n")
    write_report(path, "first\n", block="ik")
    write_report(path, "main\n")
    write_report(path, "second\n", block="ik")
    text = path.read_text()
    assert text.startswith("# Doc\n\nhand-written\n")
    assert "first" not in text and text.count("second") == 1 and text.count("main") == 1
    assert "<!-- qpbench-report:ik:begin -->\nsecond\n<!-- qpbench-report:ik:end -->" in text
