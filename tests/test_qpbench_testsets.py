"""Recorded test sets: ``build_recorded`` runs the carry with a QP recorder, not the CLI."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

import wbc.control.runner
import wbc.qpbench.testsets as testsets
from wbc.qpbench import QPRecord, load_records


def test_build_recorded_runs_the_scenario_on_wbc_with_a_recorder(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    runs: list[dict[str, Any]] = []

    def fake_run_scenario(scenario: Any, out: Path, quiet: bool = False, **kw: Any) -> None:
        runs.append({"engine": scenario.controller.engine, "quiet": quiet, **kw})
        for tick in range(4):  # what the IK's cascade hands over, one level per tick
            kw["recorder"].add(QPRecord(P=np.eye(2), q=np.zeros(2), tick=tick, scenario="squat"))

    monkeypatch.setattr(testsets, "TESTSET_DIR", tmp_path)
    monkeypatch.setattr(wbc.control.runner, "run_scenario", fake_run_scenario)
    path = testsets.build_recorded("squat", every=2)
    assert path == tmp_path / "squat.npz"
    assert [(r["engine"], r["quiet"]) for r in runs] == [("wbc", True)]
    assert [r.tick for r in load_records(path)] == [0, 2]
