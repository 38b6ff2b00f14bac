"""The phases' stack files are what the carry controller solves, and a run explains an IK
that cannot do what a phase asks (the IK's debugging output in log.npz and metrics.json)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from wbc.control.carry_ik import LOGGED_ROLES
from wbc.control.runner import run_scenario
from wbc.scenario.load import load_scenario

SHORT = ["phases.squat.duration=1.0", "phases.hold.duration=0.2", "phases.stand_up.duration=0.5"]


def _squat(tmp: Path, *overrides: str) -> dict[str, np.ndarray]:
    run_scenario(load_scenario("squat", [*SHORT, *overrides]), tmp, quiet=True)
    with np.load(tmp / "log.npz") as log:
        return {k: log[k] for k in log.files}


def test_a_phase_stack_is_what_is_solved(tmp_path: Path) -> None:
    """Two runs that differ only in the squat phase's stack move differently: a stack file
    that extends carry with a stiff posture keeps the joints nearer their nominal angles."""
    stiff = tmp_path / "stiff.yaml"
    stiff.write_text("extends: carry\noverride:\n  posture: {weight: 10.0}\n")
    base = _squat(tmp_path / "base")
    changed = _squat(tmp_path / "stiff", f"phases.squat.stack={stiff}")
    squat = 1  # phase index
    rows = base["phase"] == squat
    assert rows.any() and (changed["phase"] == squat).any()
    n = min(rows.sum(), (changed["phase"] == squat).sum())
    gap = np.abs(base["q"][rows][:n] - changed["q"][changed["phase"] == squat][:n]).max()
    assert gap > 1e-2  # [rad]
    # before the squat both are the same run
    first = base["phase"] == 0
    np.testing.assert_allclose(base["q"][first], changed["q"][changed["phase"] == 0], atol=1e-9)


def test_the_log_keeps_the_ik_levels(tmp_path: Path) -> None:
    log = _squat(tmp_path)
    assert log["ik_error"].shape[1] == len(LOGGED_ROLES)
    com = log["ik_error"][:, LOGGED_ROLES.index("com")]
    # level 0, strict: each tick starts within what the target moved since the last one
    # (the squat lowers it by up to 1 mm per tick)
    assert np.isfinite(com[1:]).all() and com.max() < 5e-3  # [m]
    assert log["ik_residual"].shape[1] == 3
    assert log["ik_active"].dtype.kind == "U"


def test_an_unreachable_place_target_fails_and_names_the_rows(tmp_path: Path) -> None:
    """The place stand perceived 0.7 m higher than it is: the hands cannot reach, the run
    fails (metrics written) and says how far off the IK's hands stayed and which hard rows
    held them."""
    scenario = load_scenario("carry_box", ["perception.place_position=[1.55,0.5,1.25]"])
    result = run_scenario(scenario, tmp_path, quiet=True)
    m = result.metrics
    assert m["success"] is False
    assert (tmp_path / "metrics.json").is_file()
    reason = m["failure_reason"]
    assert "IK's hands stayed" in reason and "joint_limits[" in reason, reason
