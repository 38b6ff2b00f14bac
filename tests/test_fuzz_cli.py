"""Bad input on the command line: exit code 2, one paragraph naming file and key, no traceback."""

from __future__ import annotations

import contextlib
import io
import itertools
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from _fuzz import FUZZ, dump, mutated, yaml_text
from hypothesis import given
from hypothesis import strategies as st

from wbc.cli.main import SUBCOMMANDS, main
from wbc.paths import data_dir

_counter = itertools.count()


def _has(command: str) -> bool:
    import importlib

    try:
        importlib.import_module(f"wbc.cli.{command}")
    except ModuleNotFoundError:
        return False
    return f"wbc.cli.{command}" in SUBCOMMANDS


def _cli(*argv: str) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(list(argv))
    return code, err.getvalue()


def _check_message(stderr: str, path: Path | None) -> None:
    assert "Traceback" not in stderr
    text = stderr.strip()
    assert text.startswith("wbc: error: "), text
    assert "\n\n" not in text, f"one paragraph expected: {text}"
    if path is not None:
        assert str(path) in text or path.name in text, f"the message must name the file: {text}"


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / f"bad_{next(_counter)}.yaml"
    path.write_text(text)
    return path


def _carry_box() -> dict:
    return yaml.safe_load((data_dir("scenarios") / "carry_box.yaml").read_text())


@pytest.mark.parametrize("command", ["validate", "run"])
@FUZZ
@given(text=yaml_text())
def test_malformed_files(tmp_path: Path, command: str, text: str) -> None:
    if not _has(command):
        pytest.skip(f"wbc {command} not written yet")
    # A top-level unknown key guarantees the file is invalid (run must not start).
    path = _write(tmp_path, text if command == "validate" else text + "\nzz_not_a_key: 1\n")
    code, stderr = _cli(command, str(path))
    if code != 0:
        assert code == 2, stderr
        _check_message(stderr, path)


@pytest.mark.parametrize("command", ["validate", "run"])
@FUZZ
@given(blob=st.binary(max_size=64))
def test_binary_files(tmp_path: Path, command: str, blob: bytes) -> None:
    """Whatever the bytes, never a traceback: a file that is no scenario is exit code 2."""
    path = tmp_path / f"blob_{next(_counter)}.yaml"
    path.write_bytes(blob)
    out = tmp_path / f"out_{next(_counter)}"
    code, stderr = _cli(command, str(path), *(["--out", str(out)] if command == "run" else []))
    assert code == 2, stderr
    _check_message(stderr, path)
    assert not out.exists()


@FUZZ
@given(data=st.data())
def test_validate_mutated_carry_box(tmp_path: Path, data: st.DataObject) -> None:
    if not _has("validate") or not (data_dir("scenarios") / "carry_box.yaml").is_file():
        pytest.skip("wbc validate or carry_box not there yet")
    path = _write(tmp_path, dump(data.draw(mutated(_carry_box()))))
    code, stderr = _cli("validate", str(path))
    assert code in (0, 2), stderr
    if code == 2:
        _check_message(stderr, None)


def _phase_key(scenario: str, phase: str) -> str:
    """``phases[i]`` of a named phase in a shipped scenario (messages name the index)."""
    data = yaml.safe_load((data_dir("scenarios") / f"{scenario}.yaml").read_text())
    names = [p.get("name") for p in data.get("phases", [])]
    return f"phases[{names.index(phase)}]" if phase in names else f"phases.{phase}"


WALK, SQUAT = _phase_key("carry_box", "walk"), _phase_key("carry_box", "squat")

#: (scenario, override, words the message must contain): file, key, what is wrong, choices.
BAD_OVERRIDES = [
    ("stand", "world.floor_friction=-1", ["stand.yaml", "world.floor_friction", "greater than"]),
    ("stand", "phases.stand.duration=long", ["stand.yaml", "phases[0].duration", "number"]),
    ("stand", "settle_tme=3", ["stand.yaml", "settle_tme", "unknown key", "settle_time"]),
    ("stand", "phases.stand.duration=.inf", ["stand.yaml", "phases[0].duration", "finite"]),
    ("stand", "controller.rate_hz=300", ["stand.yaml", "controller.rate_hz", "multiple"]),
    ("stand", "phases.stand.action=place", ["stand.yaml", "world.object"]),
    ("stand", "robot=asimo", ["stand.yaml", "robot", "talos", "g1"]),
    ("stand", "faults.push.force=-5", ["faults.push.force", "greater than"]),
    ("stand", "faults.push.direction=sideways", ["faults.push.direction", "forward", "left"]),
    ("stand", "faults.push.body=hand", ["faults.push.body", "unknown push body", "base_link"]),
    ("stand", "faults.ft.sensors=[knee]", ["faults.ft.sensors[0]", "left_wrist_ft"]),
    ("stand", "faults.ft.dropout=2", ["faults.ft.dropout", "less than"]),
    ("carry_box", "world.object.mass=-5", ["carry_box", "world.object.mass", "greater than"]),
    ("carry_box", "world.object.mass=heavy", ["world.object.mass", "number"]),
    ("carry_box", "controller.compensation=magic", ["controller.compensation", "augmented_com"]),
    ("carry_box", "controller.solvr=osqp", ["controller.solvr", "unknown key", "compensation"]),
    ("carry_box", "robot=asimo", ["robot", "talos"]),
    ("carry_box", "phases.walk.targets.steps=-1", ["steps"]),
    ("carry_box", "phases.nope.duration=1", ["phases", "walk"]),
    ("carry_box", "world.object.com_offset=[0.1]", ["world.object.com_offset"]),
    ("carry_box", "controller.solver=fastest", ["controller.solver", "proxqp"]),
    ("carry_box", "controller.weights.com=1", ["controller.weights", "stack_override"]),
    ("carry_box", "phases.walk.stack_override.elbow.weight=1", ["stack_override", "posture"]),
    ("carry_box", "phases.walk.stack_override.com.weight=-1", ["stack_override", "greater than"]),
    ("carry_box", "phases.squat.stack=nostack", [f"{SQUAT}.stack", "carry", "squat"]),
]


def _accepts(command: str, scenario: str) -> bool:
    """Whether ``wbc COMMAND SCENARIO`` runs that scenario's format (it validates cleanly)."""
    if not _has(command) or not (data_dir("scenarios") / f"{scenario}.yaml").is_file():
        return False
    # A probe key: the loader of the right format complains about it and nothing else.
    code, stderr = _cli(command, scenario, "--set", "zz_probe=1")
    return code == 2 and "zz_probe" in stderr


@pytest.mark.parametrize("command", ["validate", "run"])
@pytest.mark.parametrize(("scenario", "override", "words"), BAD_OVERRIDES)
def test_bad_overrides_name_key_and_choices(
    command: str, scenario: str, override: str, words: list[str]
) -> None:
    if not _accepts(command, scenario):
        pytest.skip(f"wbc {command} does not take {scenario} yet")
    code, stderr = _cli(command, scenario, "--set", override)
    assert code == 2, stderr
    _check_message(stderr, None)
    for word in words:
        assert word in stderr, f"{override}: '{word}' missing from: {stderr}"


@pytest.mark.parametrize("command", ["validate", "run"])
def test_missing_file(tmp_path: Path, command: str) -> None:
    if not _has(command):
        pytest.skip(f"wbc {command} not written yet")
    code, stderr = _cli(command, str(tmp_path / "missing.yaml"))
    assert code == 2
    _check_message(stderr, None)
    assert "missing" in stderr and "stand" in stderr  # lists the scenarios that exist


def test_a_real_process_prints_no_traceback(tmp_path: Path) -> None:
    if not _has("run"):
        pytest.skip("wbc run not written yet")
    path = _write(tmp_path, "robot: [talos\nworld: {object: {mass: -1}}\n")
    proc = subprocess.run(
        [sys.executable, "-m", "wbc.cli.main", "run", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 2
    _check_message(proc.stderr, path)
    assert "line 1" in proc.stderr or "line 2" in proc.stderr  # where the YAML breaks


def _stand() -> dict:
    return yaml.safe_load((data_dir("scenarios") / "stand.yaml").read_text())


@FUZZ
@given(data=st.data())
def test_run_refuses_mutated_scenarios_before_writing(tmp_path: Path, data: st.DataObject) -> None:
    """A mutated scenario that validate refuses: run refuses it too, with exit code 2, and
    creates no output folder (runs that validate are not started: they take seconds)."""
    path = _write(tmp_path, dump(data.draw(mutated(_stand()))))
    code, stderr = _cli("validate", str(path))
    assert code in (0, 2), stderr
    if code == 0:
        return
    out = tmp_path / f"out_{next(_counter)}"
    code, stderr = _cli("run", str(path), "--out", str(out), "--quiet")
    assert code == 2, stderr
    _check_message(stderr, None)
    assert not out.exists()


def _stack(name: str) -> dict:
    return yaml.safe_load((data_dir("tasks") / f"{name}.yaml").read_text())


def _validate_on_stack(tmp_path: Path, stack_text: str) -> None:
    """``wbc validate`` of ``stand`` whose phase solves the stack ``stack_text``: 0 or 2."""
    stack = _write(tmp_path, stack_text)
    scenario = _stand()
    scenario["phases"][0]["stack"] = str(stack)
    code, stderr = _cli("validate", str(_write(tmp_path, dump(scenario))))
    assert code in (0, 2), stderr
    if code == 2:
        _check_message(stderr, None)


@FUZZ
@given(data=st.data())
def test_validate_a_scenario_on_a_mutated_stack_file(tmp_path: Path, data: st.DataObject) -> None:
    """A phase's stack file, mutated: validate loads it with the phase's roles."""
    _validate_on_stack(tmp_path, dump(data.draw(mutated(_stack("carry")))))


@FUZZ
@given(text=yaml_text())
def test_validate_a_scenario_on_a_malformed_stack_file(tmp_path: Path, text: str) -> None:
    _validate_on_stack(tmp_path, text)
