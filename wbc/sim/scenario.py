"""Scenario files (``scenarios/*.yaml``): validated, with dotted command-line overrides.

This is the simple scenario of the foundation (robot, duration, rates, world,
sensors, fall thresholds); the full format of the task scenarios (controller,
phases) extends :class:`Scenario` with more sections.

Overrides ``--set dotted.key=value`` are applied to the parsed YAML *before*
validation, with the value parsed as YAML (``--set world.object.mass=5``,
``--set robot=g1``, ``--set world.object.com_offset=[0.02,0,0]``); list items
are addressed by index (``world.stands.0.position=[0.6,0,0.2]``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from pydantic import Field

from wbc.config.loader import StrictModel, load_yaml, validate
from wbc.errors import ConfigError
from wbc.paths import resolve
from wbc.robot.world import WorldConfig
from wbc.sim.fall import FallConfig
from wbc.sim.faults.config import FaultsConfig
from wbc.sim.faults.guard import SensorGuardConfig
from wbc.sim.sensors import SensorNoise


class Scenario(StrictModel):
    """One scenario file.

    Attributes:
        name: scenario name (used in the default output folder name).
        description: one line on what it shows.
        robot: robot name (``robots/<robot>.yaml``) or path of a robot file.
        duration: simulated time [s].
        control_rate: controller rate [Hz]; the control period must be a multiple of
            ``physics_dt``.
        physics_dt: MuJoCo time step [s].
        world: floor, stands, object (the truth, hidden from the controller).
        sensors: sensor noise, bias and dropout (default off).
        fall: fall-detection thresholds.
        log_every: log one tick in this many control ticks.
        faults: pushes, F/T faults, joint velocity cap (see :mod:`wbc.sim.faults.config`).
        sensor_guard: the controller-side rejection of non-finite or absurd readings.
    """

    name: str = "unnamed"
    description: str = ""
    robot: str = "talos"
    duration: float = Field(default=10.0, gt=0.0)
    control_rate: float = Field(default=1000.0, gt=0.0)
    physics_dt: float = Field(default=0.001, gt=0.0, le=0.01)
    world: WorldConfig = Field(default_factory=WorldConfig)
    sensors: SensorNoise = Field(default_factory=SensorNoise)
    fall: FallConfig = Field(default_factory=FallConfig)
    log_every: int = Field(default=1, ge=1)
    faults: FaultsConfig = Field(default_factory=FaultsConfig)
    sensor_guard: SensorGuardConfig = Field(default_factory=SensorGuardConfig)
    source: str | None = Field(default=None, exclude=True)

    @property
    def control_dt(self) -> float:
        """Control period [s]."""
        return 1.0 / self.control_rate


def parse_override(text: str) -> tuple[str, Any]:
    """Split ``"dotted.key=value"``; the value is parsed as YAML.

    Raises:
        ConfigError: no ``=``, an empty key, or a value that is not valid YAML.
    """
    key, sep, raw = text.partition("=")
    key = key.strip()
    if not sep or not key:
        raise ConfigError(f"--set expects dotted.key=value, got '{text}'")
    try:
        value = yaml.safe_load(raw) if raw.strip() else None
    except yaml.YAMLError as exc:
        raise ConfigError(f"--set {key}: value is not valid YAML: {exc}", key=key) from None
    return key, value


def apply_override(data: dict[str, Any], key: str, value: Any, file: str | None = None) -> None:
    """Set ``data[k1][k2]... = value`` for ``key = "k1.k2..."`` (in place).

    Missing dictionaries on the way are created (validation then rejects unknown keys).

    Raises:
        ConfigError: the path goes through a value that is neither a mapping nor a list,
            or a list index is out of range.
    """
    parts = key.split(".")
    node: Any = data
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        where = ".".join(parts[: i + 1])
        if isinstance(node, list):
            if not part.isdecimal() or int(part) >= len(node):
                raise ConfigError(
                    f"--set {key}: '{where}' needs a list index below {len(node)}",
                    file=file,
                    key=key,
                )
            if last:
                node[int(part)] = value
            else:
                node = node[int(part)]
        elif isinstance(node, dict):
            if last:
                node[part] = value
            else:
                if node.get(part) is None:
                    node[part] = {}
                node = node[part]
        else:
            parent = ".".join(parts[:i])
            raise ConfigError(
                f"--set {key}: '{parent}' is a value ({node!r}), not a section",
                file=file,
                key=key,
            )


def load_scenario_data(
    name_or_path: str | Path, overrides: list[str] | tuple[str, ...] = ()
) -> tuple[dict[str, Any], Path]:
    """The parsed YAML of a scenario with overrides applied, and its file.

    Raises:
        ConfigError: no such scenario (lists the available ones), malformed YAML, bad override.
    """
    path = resolve("scenarios", name_or_path)
    data = load_yaml(path)
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError("a scenario file must be a mapping of keys", file=path)
    for text in overrides:
        key, value = parse_override(text)
        apply_override(data, key, value, file=str(path))
    data.setdefault("name", path.stem)
    return data, path


def load_scenario(
    name_or_path: str | Path, overrides: list[str] | tuple[str, ...] = ()
) -> Scenario:
    """Load and validate a scenario by name (``"stand"``) or path, with ``--set`` overrides.

    Raises:
        ConfigError: names the file and the dotted key at fault, and the valid choices.
    """
    data, path = load_scenario_data(name_or_path, overrides)
    scenario = validate(Scenario, data, file=path)
    scenario.source = str(path)
    return scenario


def dump_scenario(scenario: Scenario) -> str:
    """The resolved scenario (every default filled in) as YAML."""
    return yaml.safe_dump(scenario.model_dump(mode="json"), sort_keys=False)
