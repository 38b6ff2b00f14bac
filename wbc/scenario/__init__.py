"""Scenario files: validated models, ``--set`` overrides, exit conditions."""

from wbc.scenario.conditions import ExitCondition, PhaseStatus, evaluate
from wbc.scenario.load import apply_override, load_scenario
from wbc.scenario.model import Action, PhaseConfig, Scenario

__all__ = [
    "Action",
    "ExitCondition",
    "PhaseConfig",
    "PhaseStatus",
    "Scenario",
    "apply_override",
    "evaluate",
    "load_scenario",
]
