"""Loading a scenario file with ``--set dotted.key=value`` overrides."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from wbc.config.loader import load_yaml, validate
from wbc.errors import ConfigError
from wbc.paths import available, resolve
from wbc.scenario.model import ACTION_TARGETS, PhaseConfig, Scenario

_INDEX = re.compile(r"^(?P<key>[^\[\]]*)(?P<idx>(\[\d+\])*)$")


def _parts(dotted: str) -> list[str | int]:
    """``phases[2].exit.timeout`` or ``phases.2.exit.timeout`` -> list of keys and indices."""
    out: list[str | int] = []
    for token in dotted.split("."):
        m = _INDEX.match(token)
        if not token or m is None:
            raise ConfigError(f"malformed key '{dotted}'", key=dotted)
        key = m.group("key")
        if key:
            out.append(int(key) if key.isdecimal() else key)
        out.extend(int(i) for i in re.findall(r"\[(\d+)\]", m.group("idx")))
    return out


def apply_override(data: dict[str, Any], assignment: str, *, file: str | None = None) -> None:
    """Apply one ``dotted.key=value`` (value parsed as YAML) to ``data`` in place.

    A list element may also be named by its ``name`` (``phases.walk.targets.steps=8``).

    Raises:
        ConfigError: no ``=``, or a path through a missing list element / non-mapping.
    """
    if "=" not in assignment:
        raise ConfigError(f"override '{assignment}' is not of the form key=value", file=file)
    dotted, raw = assignment.split("=", 1)
    dotted = dotted.strip()
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError:
        value = raw
    parts = _parts(dotted)
    node: Any = data
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        where = ".".join(str(p) for p in parts[: i + 1])
        if isinstance(node, list):
            if isinstance(part, str):
                names = [e.get("name") if isinstance(e, dict) else None for e in node]
                if part not in names:
                    raise ConfigError("no list element of that name", file=file, key=where,
                                      choices=[str(n) for n in names if n is not None])  # fmt: skip
                part = names.index(part)
            if not 0 <= part < len(node):
                raise ConfigError(
                    f"index out of range (list has {len(node)})", file=file, key=where
                )
        elif isinstance(node, dict):
            if isinstance(part, int):
                part = str(part)
            if not last and node.get(part) is None:
                node[part] = {}
        else:
            raise ConfigError("cannot set a key inside a value", file=file, key=where)
        if last:
            node[part] = value
        else:
            node = node[part]


#: Files of a run in its output folder: a folder holding one of them holds a run.
RUN_FILES = ("metrics.json", "log.npz", "scenario.yaml")


def scenario_path(name_or_path: str | Path) -> Path:
    """The file of a scenario given by name (``stand``: ``scenarios/stand.yaml``) or path.

    Raises:
        ConfigError: a path that is no file (a folder, a missing file), or an unknown name
            (the message lists the scenarios that exist).
    """
    path = Path(name_or_path)
    if path.is_file():
        return path
    if path.is_dir():
        raise ConfigError("is a folder, not a scenario file", file=path,
                          choices=available("scenarios"))  # fmt: skip
    if path.suffix and path.parent != Path(".") and path.parent.name != "scenarios":
        raise ConfigError("file not found", file=path, choices=available("scenarios"))
    return resolve("scenarios", name_or_path)


def _check_finite(node: Any, path: Path, key: str = "") -> None:
    """Every number of a scenario is finite (``.inf`` and ``.nan`` run no simulation)."""
    if isinstance(node, dict):
        for k, v in node.items():
            _check_finite(v, path, f"{key}.{k}" if key else str(k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            _check_finite(v, path, f"{key}[{i}]")
    elif isinstance(node, float) and not math.isfinite(node):
        raise ConfigError(f"{node} is not a finite number", file=path, key=key)


def load_scenario(name_or_path: str | Path, overrides: Sequence[str] | None = None) -> Scenario:
    """Read, override and validate a scenario (by name in ``scenarios/`` or by path).

    Raises:
        ConfigError: missing file, bad YAML, bad override, invalid content or a combination
            that cannot run (file + key + what is allowed).
    """
    path = scenario_path(name_or_path)
    data = load_yaml(path)
    if not isinstance(data, dict):
        kind = "empty" if data is None else f"a {type(data).__name__}"
        raise ConfigError(f"a scenario is a mapping with phases:, this file is {kind}",
                          file=path)  # fmt: skip
    scenario = _validated(data, path)
    # on the resolved scenario, defaults filled in: an element of a list the file does not
    # write (world.object.com_offset.0=0.04) is set like one it writes
    return override_scenario(scenario, overrides) if overrides else scenario


def _validated(data: dict[str, Any], path: Path | str) -> Scenario:
    if isinstance(data, dict) and isinstance(path, Path):
        data.setdefault("name", path.stem)
    _check_finite(data, Path(path))
    scenario = validate(Scenario, data, file=path, strict=True)
    scenario.source = str(path)
    check_references(scenario)
    return scenario


def override_scenario(scenario: Scenario, overrides: Sequence[str]) -> Scenario:
    """A copy of ``scenario`` with ``--set`` assignments applied, validated again.

    Raises:
        ConfigError: as :func:`load_scenario`.
    """
    data = scenario.model_dump(mode="json")
    source = scenario.source or "<scenario>"
    for assignment in overrides:
        apply_override(data, assignment, file=source)
    return _validated(data, source)


def check_output_dir(out: str | Path, *, overwrite: bool = False) -> Path:
    """Refuse an output folder that is a file, or that holds a run unless ``overwrite``.

    Nothing is created or changed here.

    Raises:
        ConfigError: naming the folder and ``--out`` / ``--overwrite``.
    """
    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ConfigError("is a file, not an output folder", file=out, key="--out")
    held = [f for f in RUN_FILES if (out / f).exists()] if out.is_dir() else []
    if held and not overwrite:
        raise ConfigError(
            f"already holds a run ({', '.join(held)}): choose another --out folder, or pass "
            "--overwrite to write over it",
            file=out,
            key="--out",
        )
    return out


def _unread_targets(phase: PhaseConfig) -> list[str]:
    """The targets of ``phase`` set away from their defaults that its action does not read
    (a resolved scenario, ``DIR/scenario.yaml``, writes every target of every phase: those
    at their defaults are not refused)."""
    read = ACTION_TARGETS[phase.action]
    fields = type(phase.targets).model_fields
    return [name for name, field in fields.items()
            if name not in read and getattr(phase.targets, name) != field.get_default(
                call_default_factory=True)]  # fmt: skip


def check_references(scenario: Scenario) -> None:
    """Names a scenario refers to (robot file, task stacks, QP solver) exist; the stacks'
    content (their roles, the overrides) is checked when the controller loads them
    (:func:`wbc.control.carry_ik.check_scenario_stacks`)."""
    from wbc.ik.solvers import available_solvers

    solvers = available_solvers()
    if scenario.controller.solver not in solvers:
        raise ConfigError(
            f"QP solver '{scenario.controller.solver}' is not installed",
            file=scenario.source,
            key="controller.solver",
            choices=solvers,
        )
    robots = available("robots")
    if scenario.robot not in robots and not Path(scenario.robot).is_file():
        raise ConfigError(f"unknown robot '{scenario.robot}'", file=scenario.source, key="robot",
                          choices=robots)  # fmt: skip
    try:
        stacks = available("tasks")
    except ConfigError:
        stacks = []
    for i, phase in enumerate(scenario.phases):
        if stacks and phase.stack not in stacks and not Path(phase.stack).is_file():
            raise ConfigError(f"unknown task stack '{phase.stack}'", file=scenario.source,
                              key=f"phases[{i}].stack", choices=stacks)  # fmt: skip
        unread = _unread_targets(phase)
        if unread:
            read = ACTION_TARGETS[phase.action]
            none = "" if read else " (it reads no targets)"
            raise ConfigError(f"an action '{phase.action.value}' phase does not read this "
                              f"target{none}", file=scenario.source,
                              key=f"phases[{i}].targets.{unread[0]}",
                              choices=list(read) or None)  # fmt: skip
        if phase.duration is None and phase.exit is None:
            raise ConfigError("a phase needs a duration or an exit condition",
                              file=scenario.source, key=f"phases[{i}]")  # fmt: skip
    names = [p.name for p in scenario.phases]
    dup = {n for n in names if names.count(n) > 1}
    if dup:
        raise ConfigError(f"duplicate phase names {sorted(dup)}", file=scenario.source,
                          key="phases")  # fmt: skip
    if scenario.world.object is None and any(
        p.action.value in ("approach", "squeeze", "lift") for p in scenario.phases
    ):
        raise ConfigError("grasp phases need a world.object", file=scenario.source,
                          key="world.object")  # fmt: skip
    check_combinations(scenario)


#: [s] largest physics step a scenario may ask for (MuJoCo contacts go unstable above)
MAX_PHYSICS_DT = 0.01


def check_combinations(scenario: Scenario) -> None:
    """Values that are each valid but cannot run together.

    Raises:
        ConfigError: naming the file, the key and what is allowed.
    """
    src, cfg = scenario.source, scenario.controller
    if cfg.physics_dt > MAX_PHYSICS_DT:
        raise ConfigError(f"physics step {cfg.physics_dt} s is above {MAX_PHYSICS_DT} s",
                          file=src, key="controller.physics_dt")  # fmt: skip
    period = 1.0 / cfg.rate_hz
    substeps = round(period / cfg.physics_dt)
    if substeps < 1 or abs(substeps * cfg.physics_dt - period) > 1e-9:
        raise ConfigError(
            f"the control period 1/rate_hz = {period:g} s must be a whole multiple of "
            f"controller.physics_dt = {cfg.physics_dt:g} s",
            file=src,
            key="controller.rate_hz",
        )
    actions = {p.action.value for p in scenario.phases}
    for i, phase in enumerate(scenario.phases):
        if phase.action.value != "place":
            continue
        if scenario.world.object is None:
            raise ConfigError("a place phase needs a world.object to place", file=src,
                              key=f"phases[{i}]")  # fmt: skip
        if scenario.perception.place_position is None:
            raise ConfigError("a place phase needs perception.place_position [x, y, z] (m)",
                              file=src, key="perception.place_position")  # fmt: skip
    if "place" in actions and "lift" not in actions:
        raise ConfigError("a place phase needs a lift phase before it (nothing is held)",
                          file=src, key="phases")  # fmt: skip
    names = [p.name for p in scenario.phases]
    f = scenario.faults
    for key, push in zip(f.push_keys(), f.all_pushes(), strict=True):
        if push.phase is not None and push.phase not in names:
            raise ConfigError(f"unknown phase '{push.phase}'", file=src, key=f"{key}.phase",
                              choices=names)  # fmt: skip
    if f.ft.end is not None and f.ft.end < f.ft.start:
        raise ConfigError(f"ends before it starts ({f.ft.start} s)", file=src,
                          key="faults.ft.end")  # fmt: skip
