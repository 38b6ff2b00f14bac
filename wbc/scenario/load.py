"""Loading a scenario file with ``--set dotted.key=value`` overrides."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from wbc.config.loader import load_yaml, validate
from wbc.errors import ConfigError
from wbc.paths import available, resolve
from wbc.scenario.model import Scenario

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


def is_task_scenario(name_or_path: str | Path) -> bool:
    """Whether a scenario file is a task scenario (it has ``phases:``).

    Raises:
        ConfigError: no such file, or bad YAML.
    """
    data = load_yaml(resolve("scenarios", name_or_path))
    return isinstance(data, dict) and "phases" in data


def load_scenario(name_or_path: str | Path, overrides: list[str] | None = None) -> Scenario:
    """Read, override and validate a scenario (by name in ``scenarios/`` or by path).

    Raises:
        ConfigError: missing file, bad YAML, bad override, or invalid content (file + key).
    """
    path = resolve("scenarios", name_or_path)
    data = load_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError("a scenario is a mapping", file=path)
    for assignment in overrides or []:
        apply_override(data, assignment, file=str(path))
    scenario = validate(Scenario, data, file=path)
    scenario.source = str(path)
    check_references(scenario)
    return scenario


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
