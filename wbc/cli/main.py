"""Entry point of the ``wbc`` command: sub-commands register here."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence

from wbc.errors import WbcError

#: Sub-command modules; each exposes ``add_parser(subparsers) -> None`` and sets
#: ``func`` on its parser, a callable ``(args) -> int`` returning the exit code.
SUBCOMMANDS = (
    "wbc.cli.run",
    "wbc.cli.validate",
    "wbc.cli.bench",
    "wbc.cli.sweep",
    "wbc.cli.replay",
)


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser, with every sub-command that imports."""
    import importlib

    parser = argparse.ArgumentParser(
        prog="wbc",
        description="Whole-body control of humanoids carrying heavy objects of unknown mass.",
    )
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in SUBCOMMANDS:
        try:
            module = importlib.import_module(name)
        except ModuleNotFoundError as exc:
            if exc.name == name:
                continue  # sub-command not written yet
            raise
        module.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``wbc`` command; returns the process exit code (2 for bad input)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    func: Callable[[argparse.Namespace], int] | None = getattr(args, "func", None)
    if func is None:
        parser.print_help()
        return 0
    try:
        return int(func(args))
    except WbcError as exc:
        print(f"wbc: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("wbc: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())
