"""``wbc validate SCENARIO [--set key=value ...]``: check a scenario without running it.

Validates the file (keys, types, choices, references to robots and task stacks) and
loads the robot it names, so an unknown frame or joint is reported too. Exit code 0
when valid, 2 otherwise (the error names the file and the key).
"""

from __future__ import annotations

import argparse
from typing import Any


def add_parser(subparsers: Any) -> None:
    """Register the ``validate`` sub-command."""
    p = subparsers.add_parser(
        "validate",
        help="check a scenario file without running it",
        description="Validate a scenario (and the robot it names). Exit 0: valid, 2: invalid.",
    )
    p.add_argument("scenario", help="scenario name (scenarios/<name>.yaml) or path")
    p.add_argument(
        "--set",
        dest="overrides",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override a value by dotted key before validating; repeatable",
    )
    p.set_defaults(func=validate)


def validate(args: argparse.Namespace) -> int:
    """Validate; errors (a :class:`~wbc.errors.ConfigError`) propagate to exit code 2."""
    from wbc.control.carry_ik import check_scenario_stacks
    from wbc.errors import ConfigError
    from wbc.robot.model import load_robot
    from wbc.scenario.load import is_task_scenario, load_scenario
    from wbc.scenario.model import scenario_robot_config

    if is_task_scenario(args.scenario):
        scenario = load_scenario(args.scenario, args.overrides)
        robot = load_robot(scenario_robot_config(scenario))
        check_scenario_stacks(scenario, robot)  # every phase's stack, with its roles
        n = len(scenario.phases)
        print(f"{scenario.source}: valid ({robot.name}, {n} phases: "
              + ", ".join(p.name for p in scenario.phases) + ")")  # fmt: skip
        return 0
    from wbc.sim.scenario import load_scenario as load_plain

    plain = load_plain(args.scenario, args.overrides)
    try:
        load_robot(plain.robot)
    except ConfigError as exc:
        if exc.file is not None:  # the robot file itself is at fault: it is named
            raise
        raise ConfigError(exc.reason, file=plain.source, key="robot", choices=exc.choices) from None
    print(f"{plain.source}: valid ({plain.robot}, plain scenario)")
    return 0
