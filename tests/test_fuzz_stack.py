"""Fuzzing the task-stack loader (``tasks/*.yaml``): only WbcError, never another exception."""

from __future__ import annotations

import itertools
import shutil
from pathlib import Path

import pytest
import yaml
from _fuzz import FUZZ, assert_only_wbc_errors, dump, mutated, yaml_text
from hypothesis import given
from hypothesis import strategies as st

from wbc.errors import ConfigError
from wbc.paths import data_dir

stack_module = pytest.importorskip("wbc.ik.stack")
load_stack = stack_module.load_stack

STACKS = sorted(p.stem for p in data_dir("tasks").glob("*.yaml"))
_counter = itertools.count()


@pytest.fixture(scope="module")
def talos():
    from wbc.robot import load_robot

    return load_robot("talos")


def _write(folder: Path, text: str) -> Path:
    path = folder / f"stack_{next(_counter)}.yaml"
    path.write_text(text)
    return path


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    # Parents (extends: stand) resolve next to the file first: copy the real stacks there.
    for p in data_dir("tasks").glob("*.yaml"):
        shutil.copy(p, tmp_path / p.name)
    return tmp_path


@FUZZ
@given(text=yaml_text())
def test_malformed_stack_text(folder: Path, talos, text: str) -> None:
    path = _write(folder, text)
    assert_only_wbc_errors(lambda: load_stack(path, talos))


@pytest.mark.parametrize("name", STACKS)
@FUZZ
@given(data=st.data())
def test_mutated_stacks(folder: Path, talos, name: str, data: st.DataObject) -> None:
    doc = data.draw(mutated(yaml.safe_load((data_dir("tasks") / f"{name}.yaml").read_text())))
    path = _write(folder, dump(doc))
    error = assert_only_wbc_errors(lambda: load_stack(path, talos))
    if isinstance(error, ConfigError) and error.file is not None:
        assert Path(error.file).parent == folder  # the faulty file, here or its parent


#: (entry edit, words of the message): unknown types, frames, joints, solvers, negative weights.
BAD_ENTRIES = [
    ({"type": "teleport"}, ["levels[0][0].type", "com"]),
    ({"frame": "no_such_frame", "type": "orientation"}, ["frame", "no_such_frame"]),
    ({"weight": -1.0}, ["levels[0][0].weight"]),
    ({"gain": "fast"}, ["levels[0][0].gain"]),
    ({"mask": [True]}, ["levels[0][0].mask"]),
    ({"color": "red"}, ["levels[0][0].color", "unknown key"]),
]


@pytest.mark.parametrize(("edit", "words"), BAD_ENTRIES)
def test_bad_entries_name_file_key_and_choices(folder: Path, talos, edit, words) -> None:
    doc = yaml.safe_load((data_dir("tasks") / "stand.yaml").read_text())
    doc["levels"][0][0].update(edit)
    path = _write(folder, dump(doc))
    with pytest.raises(ConfigError) as info:
        load_stack(path, talos)
    text = str(info.value)
    assert str(path) in text
    for word in words:
        assert word in text, f"'{word}' missing from: {text}"


@pytest.mark.parametrize(
    ("top", "words"),
    [
        ({"solver": "no_such_solver"}, ["solver", "proxqp"]),
        ({"extends": "no_such_stack"}, ["no_such_stack", "stand"]),
        ({"payload": {"mass": -3.0}}, ["payload.mass"]),
        ({"remove": ["no_such_task"]}, ["no_such_task"]),
    ],
)
def test_bad_top_level_keys(folder: Path, talos, top, words) -> None:
    doc = yaml.safe_load((data_dir("tasks") / "stand.yaml").read_text())
    doc.update(top)
    path = _write(folder, dump(doc))
    with pytest.raises(ConfigError) as info:
        load_stack(path, talos)
    for word in words:
        assert word in str(info.value), f"'{word}' missing from: {info.value}"


def test_extends_cycle(folder: Path, talos) -> None:
    a, b = folder / "cyc_a.yaml", folder / "cyc_b.yaml"
    a.write_text("extends: cyc_b.yaml\n")
    b.write_text("extends: cyc_a.yaml\n")
    with pytest.raises(ConfigError, match="cycle"):
        load_stack(a, talos)
