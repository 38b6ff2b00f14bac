"""Fuzzing the scenario loaders and ``--set`` overrides: only WbcError, never another exception.

Covers the one scenario format (:mod:`wbc.scenario`) on every file of ``scenarios/``.
"""

from __future__ import annotations

import importlib
import itertools
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
import yaml
from _fuzz import FUZZ, assert_only_wbc_errors, dump, junk_values, mutated, yaml_text
from hypothesis import given
from hypothesis import strategies as st

from wbc.errors import ConfigError
from wbc.paths import data_dir

_counter = itertools.count()


def _loader(module: str) -> Callable[..., Any]:
    mod = pytest.importorskip(module)
    return mod.load_scenario  # type: ignore[no-any-return]


def _scenario_files() -> list[Path]:
    try:
        return sorted(data_dir("scenarios").glob("*.yaml"))
    except ConfigError:
        return []


SCENARIOS = [pytest.param(p, id=p.stem) for p in _scenario_files()]
LOADERS = ["wbc.scenario"]


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / f"scenario_{next(_counter)}.yaml"
    path.write_text(text)
    return path


@pytest.mark.parametrize("module", LOADERS)
@FUZZ
@given(text=yaml_text())
def test_malformed_scenario_text(tmp_path: Path, module: str, text: str) -> None:
    load = _loader(module)
    path = _write(tmp_path, text)
    assert_only_wbc_errors(lambda: load(path))


@pytest.mark.parametrize("path", SCENARIOS)
@FUZZ
@given(data=st.data())
def test_mutated_scenarios(tmp_path: Path, path: Path, data: st.DataObject) -> None:
    load = _loader("wbc.scenario")
    doc = data.draw(mutated(yaml.safe_load(path.read_text())))
    bad = _write(tmp_path, dump(doc))
    error = assert_only_wbc_errors(lambda: load(bad))
    if error is not None and isinstance(error, ConfigError) and error.file is not None:
        assert error.file == str(bad)


_key_part = st.one_of(
    st.sampled_from(
        ["world", "object", "mass", "com_offset", "controller", "phases", "0", "7", "[0]",
         "walk", "targets", "steps", "stands", "robot", "faults", "push", "force", "", "²", "٣"]
    ),
    st.text(max_size=5),
)  # fmt: skip


@pytest.mark.parametrize("path", SCENARIOS)
@FUZZ
@given(
    keys=st.lists(_key_part, min_size=1, max_size=4),
    value=st.one_of(junk_values.map(lambda v: yaml.safe_dump(v).strip()), st.text(max_size=10)),
)
def test_random_overrides(path: Path, keys: list[str], value: str) -> None:
    load = _loader("wbc.scenario")
    assignment = f"{'.'.join(keys)}={value}"
    assert_only_wbc_errors(lambda: load(path, [assignment]))


@pytest.mark.parametrize("module", LOADERS)
def test_missing_scenario_lists_the_available_ones(module: str) -> None:
    load = _loader(module)
    with pytest.raises(ConfigError) as info:
        load("no_such_scenario")
    assert info.value.choices, "the error must list the scenarios that exist"


def test_modules_import() -> None:
    for module in LOADERS:
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise
