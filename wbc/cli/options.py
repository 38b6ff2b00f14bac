"""Command-line options shared by the sub-commands that take a scenario."""

from __future__ import annotations

from typing import Any

#: The one ``--set`` syntax (:func:`wbc.scenario.load.apply_override`), as help text.
SET_HELP = (
    "override a scenario value by dotted key, the value parsed as YAML; list items by index "
    "or by name (e.g. --set robot=g1 --set phases.stand.duration=2 --set phases[0].duration=2 "
    "--set world.floor_friction=0.6); repeatable"
)


def add_set_option(parser: Any) -> None:
    """Add ``--set KEY=VALUE`` (repeatable, into ``args.overrides``)."""
    parser.add_argument(
        "--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE", help=SET_HELP
    )
