"""``wbc run --record-qp``: the IK's QPs of a real run, tagged, loadable by the benchmark."""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest

from wbc.cli.main import main
from wbc.qpbench import load_records

SHORT = [
    "--set", "controller.engine=wbc",
    "--set", "phases.squat.duration=0.3",
    "--set", "phases.hold.duration=0.1",
    "--set", "phases.stand_up.duration=0.3",
    "--set", "settle_time=0.1",
]  # fmt: skip


def test_records_every_level_of_kept_ticks(tmp_path):
    path = tmp_path / "qp.npz"
    argv = ["run", "squat", *SHORT, "--record-qp", str(path), "--record-every", "5"]
    assert main([*argv, "--out", str(tmp_path / "run"), "--quiet"]) == 0
    records = load_records(path)
    assert records, "no QP recorded"
    assert {r.robot for r in records} == {"talos"}
    assert {r.scenario for r in records} == {"squat"}
    phases = Counter(r.phase for r in records)
    assert {"stand", "squat", "stand_up"} <= set(phases)
    assert all(r.tick % 5 == 0 for r in records)
    for r in records:
        n = r.q.shape[0]
        assert r.P.shape == (n, n) and np.all(np.isfinite(r.P))
        assert 0 <= r.level < r.n_levels


def test_refused_without_wbc_engine(tmp_path, capsys):
    argv = ["run", "squat", "--set", "controller.engine=placo", "--record-qp", str(tmp_path / "q")]
    assert main([*argv, "--out", str(tmp_path / "run"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "controller.engine" in err and "wbc" in err


@pytest.mark.parametrize("every", ["0", "-3"])
def test_bad_record_every(tmp_path, every, capsys):
    argv = ["run", "squat", *SHORT, "--record-qp", str(tmp_path / "q"), "--record-every", every]
    assert main([*argv, "--out", str(tmp_path / "run"), "--quiet"]) == 2
    assert "--record-every" in capsys.readouterr().err


def test_stand_records_its_qps_too(tmp_path):
    """``stand`` is one stand phase on the carry stack now: its QPs are recorded like any
    scenario's (there is no plain scenario without an IK left)."""
    path = tmp_path / "q"
    argv = ["run", "stand", "--set", "phases.0.duration=0.1", "--record-qp", str(path)]
    assert main([*argv, "--out", str(tmp_path / "r"), "--quiet"]) == 0
    records = load_records(path)
    assert records and {r.scenario for r in records} == {"stand"}
