"""The ``armduet`` command line: one module per command.

Each command module has ``add(subparsers)``, which registers its parser and
sets ``run``, a function of the parsed arguments returning the exit status.
Commands are thin layers over the Python API; numbers are computed in the
Rust core. Units: metres and degrees on the command line (as the thesis's
tables give them), SI and radians in files unless a column name says ``_deg``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import armduet
from armduet.cli import arm, check, collision_map, demo, kinematics, line, report, resolve, simulate, thesis

#: In the order ``armduet --help`` lists them.
COMMANDS = (demo, line, check, collision_map, resolve, report, simulate, thesis, kinematics, arm)


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command."""
    parser = argparse.ArgumentParser(
        prog="armduet",
        description=(
            "Industrial arms in one workspace: straight-line planning, collision "
            "scheduling and adaptive control after B. H. Lee (1985). The default robot is "
            "the thesis's PUMA 560."
        ),
    )
    parser.add_argument("--version", action="version", version=f"armduet {armduet.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in COMMANDS:
        command.add(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``armduet`` command; returns the exit status."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        return int(args.run(args))
    except armduet.Error as err:
        print(f"armduet {args.command}: {type(err).__name__}: {err}", file=sys.stderr)
        return 2
