"""``wbc validate SCENARIO [--set key=value ...]``: check a scenario without running it.

Validates the file as ``wbc run`` does before it runs (keys, types, signs and ranges,
choices, combinations that cannot run, references to robots and task stacks), loads the
robot it names and every phase's stack, so an unknown frame or joint is reported too,
and resolves push bodies on the MuJoCo model. Exit code 0 when valid, 2 otherwise (one
line naming the file, the key and what is allowed).
"""

from __future__ import annotations

import argparse
from typing import Any

from wbc.cli.options import add_set_option


def add_parser(subparsers: Any) -> None:
    """Register the ``validate`` sub-command."""
    p = subparsers.add_parser(
        "validate",
        help="check a scenario file without running it",
        description="Validate a scenario (and the robot it names). Exit 0: valid, 2: invalid.",
    )
    p.add_argument("scenario", help="scenario name (scenarios/<name>.yaml) or path")
    add_set_option(p)
    p.set_defaults(func=validate)


def validate(args: argparse.Namespace) -> int:
    """Validate; errors (a :class:`~wbc.errors.ConfigError`) propagate to exit code 2."""
    from wbc.control.carry_ik import check_scenario_stacks
    from wbc.control.runner import load_scenario_robot
    from wbc.scenario.load import load_scenario

    scenario = load_scenario(args.scenario, args.overrides)
    robot = load_scenario_robot(scenario)
    check_scenario_stacks(scenario, robot)  # every phase's stack, with its roles
    if scenario.faults.all_pushes():  # push bodies are names of the MuJoCo model
        from wbc.robot.mujoco_model import build_mujoco
        from wbc.sim.faults import FaultHooks

        mm = build_mujoco(robot, scenario.world, scenario.controller.physics_dt)
        FaultHooks.build(scenario.faults, mm, file=scenario.source)
    n = len(scenario.phases)
    print(f"{scenario.source}: valid ({robot.name}, {n} phases: "
          + ", ".join(p.name for p in scenario.phases) + ")")  # fmt: skip
    return 0
