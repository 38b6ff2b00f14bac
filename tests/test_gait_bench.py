"""``wbc bench gait`` runs end to end on short walks and writes its JSON schema."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pytest

from wbc.bench import gait


def _args(tmp_path: Path, *extra: str) -> argparse.Namespace:
    parser = argparse.ArgumentParser()
    gait.add_arguments(parser)
    return parser.parse_args(
        ["--steps", "3", "--repeats", "1", "--json", str(tmp_path / "g.json"), *extra]
    )


def test_bench_gait_ours(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert gait.run(_args(tmp_path, "--generators", "analytic", "preview", "--turn", "0.1")) == 0
    data = json.loads((tmp_path / "g.json").read_text())
    rows = {r["generator"]: r for r in data["results"]}
    assert set(rows) == {"analytic", "preview"}
    assert rows["analytic"]["zmp_error_max_mm"] < 1e-6
    assert rows["analytic"]["excursion_max_mm"] == 0.0
    assert 0.0 < rows["preview"]["zmp_error_max_mm"] < 5.0
    assert "plan [ms]" in capsys.readouterr().out


def test_bench_gait_placo_and_skip(tmp_path: Path) -> None:
    pytest.importorskip("placo")
    args = _args(tmp_path, "--generators", "placo", "--placo-max-steps", "2")
    gait.run(args)
    row = json.loads((tmp_path / "g.json").read_text())["results"][0]
    assert row["status"].startswith("skipped")
    gait.run(_args(tmp_path, "--generators", "placo"))
    row = json.loads((tmp_path / "g.json").read_text())["results"][0]
    assert row["status"] == "ok" and row["plan_ms"] > 0
    assert row["zmp_error_max_mm"] > 0
