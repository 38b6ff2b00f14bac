"""Reading stack files (``tasks/*.yaml``): ``extends:``, overrides by name, validation.

A stack file::

    extends: stand                # optional parent stack (name or path)
    method: hierarchical          # hierarchical (one DAQP call) | cascade (exact, per level)
    solver: proxqp                # QP backend of the cascade's levels
    payload: {frame: left_hand, point: [0.3, -0.1, 0.0]}   # held-object model
    constraints:                  # hard constraints, each with a unique name
      - {name: contact, type: contact, frames: [left_sole, right_sole]}
    levels:                       # priority levels, highest first (replaces the parent's)
      - [{name: com, type: com, mask: [true, true, false]}]
    override:                     # merge keys into entries of the parent, by name
      com: {augmented: true}
    add:                          # new tasks, with their level
      - {level: 1, name: left_hand, type: pose, frame: left_hand}
    remove: [waist]               # drop entries of the parent, by name
    compensation:                 # how each held-object compensation mode is posed:
      none: {}                    #   overrides applied when a controller selects the mode
      augmented_com: {com: {augmented: true}}

Errors name the file that holds the faulty entry, its dotted key and the valid choices.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from wbc.config.loader import StrictModel, load_yaml, validate
from wbc.errors import ConfigError
from wbc.paths import resolve


class PayloadParams(StrictModel):
    frame: str | None = None  # frame role or name the object CoG is fixed to; None: world
    point: tuple[float, float, float] = (0.0, 0.0, 0.0)  # [m] CoG in that frame
    mass: float = Field(default=0.0, ge=0.0)  # [kg] initial estimate


class StackFile(StrictModel):
    """Top-level keys of a stack file (entries are validated per type later)."""

    name: str | None = None
    extends: str | None = None
    method: Literal["hierarchical", "cascade"] | None = None
    solver: str | None = None
    payload: PayloadParams | None = None
    constraints: list[dict[str, Any]] | None = None
    levels: list[list[dict[str, Any]]] | None = None
    override: dict[str, dict[str, Any]] = Field(default_factory=dict)
    add: list[dict[str, Any]] = Field(default_factory=list)
    remove: list[str] = Field(default_factory=list)
    #: compensation mode -> ``override:``-style changes (a child's mode replaces the parent's)
    compensation: dict[str, dict[str, dict[str, Any]]] = Field(default_factory=dict)


@dataclass
class Entry:
    """One task or constraint entry with where it was written."""

    data: dict[str, Any]
    file: str
    key: str


@dataclass
class MergedStack:
    """A stack file after ``extends:`` and overrides, before building."""

    name: str
    file: str
    solver: str
    payload: PayloadParams
    constraints: list[Entry]
    levels: list[list[Entry]]
    method: str = "hierarchical"
    compensation: dict[str, dict[str, dict[str, Any]]] = field(default_factory=dict)


def _entry_name(data: dict[str, Any], file: str, key: str) -> str:
    name = data.get("name")
    if not isinstance(name, str) or not name:
        raise ConfigError("every entry needs a 'name'", file=file, key=key)
    return name


def read_stack(path: Path, _chain: tuple[str, ...] = ()) -> MergedStack:
    """Read a stack file and its parents into a :class:`MergedStack`."""
    file = str(path)
    if file in _chain:
        raise ConfigError(
            f"'extends' cycle: {' -> '.join((*_chain, file))}", file=file, key="extends"
        )
    raw = validate(StackFile, load_yaml(path), file=file)
    if raw.extends is not None:
        parent_path = path.parent / raw.extends
        if not (parent_path.suffix in (".yaml", ".yml") and parent_path.is_file()):
            parent_path = resolve("tasks", raw.extends)
        base = read_stack(parent_path, (*_chain, file))
    else:
        base = MergedStack(path.stem, file, "proxqp", PayloadParams(), [], [])
        if raw.levels is None:
            raise ConfigError("a stack without 'extends' needs 'levels'", file=file, key="levels")
    stack = MergedStack(
        raw.name or path.stem,
        file,
        raw.solver or base.solver,
        raw.payload or base.payload,
        list(base.constraints),
        [list(level) for level in base.levels],
        raw.method or base.method,
        {**base.compensation, **raw.compensation},
    )
    if raw.constraints is not None:
        stack.constraints = [
            Entry(dict(c), file, f"constraints[{i}]") for i, c in enumerate(raw.constraints)
        ]
    if raw.levels is not None:
        stack.levels = [
            [Entry(dict(t), file, f"levels[{k}][{j}]") for j, t in enumerate(level)]
            for k, level in enumerate(raw.levels)
        ]
    apply_changes(stack, raw.override, raw.add, raw.remove, file)
    return stack


def apply_changes(
    stack: MergedStack,
    override: dict[str, dict[str, Any]],
    add: list[dict[str, Any]],
    remove: list[str],
    file: str,
) -> None:
    """Apply ``remove``, ``override`` (merge by name, ``level:`` moves a task) and ``add``."""
    names = _names(stack)
    for i, name in enumerate(remove):
        if name not in names:
            raise ConfigError(
                f"cannot remove '{name}'", file=file, key=f"remove[{i}]", choices=names
            )
        stack.constraints = [e for e in stack.constraints if e.data.get("name") != name]
        stack.levels = [[e for e in lv if e.data.get("name") != name] for lv in stack.levels]
    names = _names(stack)
    for name, changes in override.items():
        key = f"override.{name}"
        if name not in names:
            raise ConfigError(f"cannot override '{name}'", file=file, key=key, choices=names)
        changes = dict(changes)
        new_level = changes.pop("level", None)
        for entries in [stack.constraints, *stack.levels]:
            for idx, e in enumerate(entries):
                if e.data.get("name") == name:
                    entries[idx] = Entry({**e.data, **changes}, file, key)
                    if new_level is not None:
                        if entries is stack.constraints:
                            raise ConfigError(
                                "constraints have no level", file=file, key=f"{key}.level"
                            )
                        moved = entries.pop(idx)
                        _insert(stack, moved, new_level, file, f"{key}.level")
                    break
    for i, data in enumerate(add):
        key = f"add[{i}]"
        data = dict(data)
        name = _entry_name(data, file, key)
        if name in _names(stack):
            raise ConfigError(
                f"'{name}' exists already; use 'override'", file=file, key=f"{key}.name"
            )
        if "level" in data:
            level = data.pop("level")
            _insert(stack, Entry(data, file, key), level, file, f"{key}.level")
        else:
            stack.constraints.append(Entry(data, file, key))
    stack.levels = [lv for lv in stack.levels if lv]


def _insert(stack: MergedStack, entry: Entry, level: Any, file: str, key: str) -> None:
    if not isinstance(level, int) or not 0 <= level <= len(stack.levels):
        raise ConfigError(
            f"level must be an integer from 0 to {len(stack.levels)} (a new lowest level), "
            f"got {level!r}",
            file=file,
            key=key,
        )
    if level == len(stack.levels):
        stack.levels.append([])
    stack.levels[level].append(entry)


def _names(stack: MergedStack) -> list[str]:
    return [e.data.get("name", "") for e in stack.constraints] + [
        e.data.get("name", "") for lv in stack.levels for e in lv
    ]
