"""The first ticks of a run, as a fingerprint (``tests/test_scenario_keys.py``).

:func:`run_start` runs a scenario through the one runner
(:func:`wbc.control.runner.run_scenario`: faults, sensor guard, controller, simulation)
from one of its phases for a few control ticks and returns what the run depends on: the
MuJoCo model the world and the robot were built into, and for each tick the phase, the
actuator inputs (the joint command after the velocity cap, with the feed-forward), the
applied pushes and the state. Two runs of the same scenario give the same fingerprint
bit for bit (the run is deterministic); a key that changes nothing in them gives it too.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from wbc.control.runner import run_scenario
from wbc.scenario.load import load_scenario
from wbc.scenario.model import Scenario

#: the MuJoCo model's arrays a world or robot key can change
_MODEL_ARRAYS = (
    "body_mass", "body_pos", "body_quat", "body_inertia", "body_ipos", "geom_size",
    "geom_pos", "geom_quat", "geom_friction", "actuator_gainprm", "actuator_biasprm",
    "actuator_forcerange", "dof_armature", "jnt_range",
)  # fmt: skip


class _Enough(Exception):
    """Raised by the probe to stop the run after its ticks."""


class _Probe:
    """An observer of :func:`run_scenario` that records each tick and stops the run."""

    def __init__(self, ticks: int) -> None:
        self.ticks = ticks
        self.rows: list[Any] = []
        self.sim: Any = None

    def on_start(self, sim: Any) -> None:
        self.sim = sim
        m = sim.model
        self.rows.append([np.array(getattr(m, name)) for name in _MODEL_ARRAYS])
        self.rows.append(np.array([m.opt.timestep]))

    def tick(self, readings: Any, output: Any = None) -> None:
        d = self.sim.data
        self.rows.append(
            (
                output.phase,
                output.failed,
                np.array(d.ctrl),
                np.array(d.xfrc_applied),
                np.array(d.qpos),
            )
        )
        if len(self.rows) - 2 >= self.ticks:
            raise _Enough

    def on_close(self, wall_time_s: float | None = None) -> dict[str, Any]:
        return {}


def starting_at(scenario: Scenario, phase: str | None) -> Scenario:
    """``scenario`` with its phases from ``phase`` (by name) on (None: all)."""
    if phase is None:
        return scenario
    names = [p.name for p in scenario.phases]
    return scenario.model_copy(update={"phases": scenario.phases[names.index(phase) :]})


def run_start(
    scenario: str, overrides: Sequence[str] = (), phase: str | None = None, ticks: int = 8
) -> list[Any]:
    """The fingerprint of ``ticks`` control ticks of ``scenario`` (with ``--set``
    ``overrides``) run from its phase ``phase``; a run that ends earlier (a fall, a
    sensor-guard stop) ends it with its error."""
    task = starting_at(load_scenario(scenario, list(overrides)), phase)
    probe = _Probe(ticks)
    try:
        result = run_scenario(task, None, quiet=True, observers=probe)
    except _Enough:
        return probe.rows
    return [*probe.rows, ("ended", result.metrics.get("error"))]


def same(a: Any, b: Any) -> bool:
    """Bit-for-bit equality of two fingerprints."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (
            isinstance(a, np.ndarray)
            and isinstance(b, np.ndarray)
            and a.shape == b.shape
            and a.tobytes() == b.tobytes()
        )
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(x, y) for x, y in zip(a, b, strict=True))
    return bool(a == b)
