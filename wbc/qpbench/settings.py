"""Named solver-settings groups and their tolerances, read from ``settings.yaml``.

A group (``default``, ``high_accuracy``) states tolerances once; the per-solver
table of the same file says how each backend spells them, so adding a backend
or a group is an edit of data, not of code.
"""

from __future__ import annotations

from functools import cache
from pathlib import Path
from typing import Any, Literal

from pydantic import Field

from wbc.config.loader import StrictModel, load_yaml, validate
from wbc.errors import ConfigError

SETTINGS_FILE = Path(__file__).with_name("settings.yaml")


class Tolerance(StrictModel):
    """What a solution must meet to count as a success (absolute, unscaled)."""

    primal: float = Field(gt=0.0)
    dual: float = Field(gt=0.0)
    gap: float = Field(gt=0.0)


class SettingsGroup(StrictModel):
    """One named settings group: tolerances asked of the solvers and checked on results."""

    description: str = ""
    eps_abs: float | None = Field(default=None, ge=0.0)
    eps_rel: float | None = Field(default=None, ge=0.0)
    time_limit: float | None = Field(default=None, gt=0.0)  # [s] per problem
    tolerance: Tolerance


class SolverOptionNames(StrictModel):
    """How one backend spells the tolerance and time-limit options."""

    package: str | None = None  # distribution name, for the version in reports
    eps_abs: list[str] = Field(default_factory=list)
    eps_rel: list[str] = Field(default_factory=list)
    time_limit: str | None = None
    matrix: Literal["dense", "sparse"] = "dense"  # format handed to the backend
    fixed: dict[str, Any] = Field(default_factory=dict)
    group_options: dict[str, dict[str, Any]] = Field(default_factory=dict)


class SettingsFile(StrictModel):
    """The whole ``settings.yaml``."""

    groups: dict[str, SettingsGroup]
    solvers: dict[str, SolverOptionNames]


@cache
def load_settings(path: str | Path = SETTINGS_FILE) -> SettingsFile:
    """Parse and validate a settings file (the packaged one by default)."""
    return validate(SettingsFile, load_yaml(path), file=path)


def settings_group(name: str, settings: SettingsFile | None = None) -> SettingsGroup:
    """The group called ``name``; :class:`ConfigError` lists the groups that exist."""
    settings = settings or load_settings()
    if name not in settings.groups:
        raise ConfigError(f"unknown settings group '{name}'", key="groups", choices=settings.groups)
    return settings.groups[name]


def solver_options(
    solver: str, group_name: str, settings: SettingsFile | None = None
) -> dict[str, Any]:
    """Keyword arguments for ``qpsolvers.solve_problem(..., solver=solver)`` in one group.

    A solver absent from the table runs with its defaults (and no time limit).
    """
    settings = settings or load_settings()
    group = settings_group(group_name, settings)
    names = settings.solvers.get(solver, SolverOptionNames())
    options: dict[str, Any] = dict(names.fixed)
    if group.eps_abs is not None:
        options.update(dict.fromkeys(names.eps_abs, group.eps_abs))
    if group.eps_rel is not None:
        options.update(dict.fromkeys(names.eps_rel, group.eps_rel))
    if group.time_limit is not None and names.time_limit:
        options[names.time_limit] = group.time_limit
    options.update(names.group_options.get(group_name, {}))
    return options


def has_time_limit(solver: str, settings: SettingsFile | None = None) -> bool:
    """True if the backend accepts a time-limit option (per the table)."""
    settings = settings or load_settings()
    names = settings.solvers.get(solver)
    return bool(names and names.time_limit)


def matrix_format(solver: str, settings: SettingsFile | None = None) -> str:
    """``"dense"`` or ``"sparse"``: the matrix format the backend is given."""
    settings = settings or load_settings()
    names = settings.solvers.get(solver)
    return names.matrix if names else "dense"
