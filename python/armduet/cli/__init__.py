"""The ``armduet`` command line: one module per command.

Each command module has ``add(subparsers)``, which registers its parser and
sets ``run``, a function of the parsed arguments returning the exit status.
Commands are thin layers over the Python API; numbers are computed in the
Rust core. Units: metres and degrees on the command line (as the thesis's
tables give them), SI and radians in files unless a column name says ``_deg``.
"""

from __future__ import annotations

import argparse
import signal
import sys
from collections.abc import Sequence

import armduet
from armduet.cli import arm, check, collision_map, demo, kinematics, line, report, resolve, simulate, thesis
from armduet.cli.common import ArgumentParser

#: In the order ``armduet --help`` lists them.
COMMANDS = (demo, line, check, collision_map, resolve, report, simulate, thesis, kinematics, arm)


def build_parser() -> argparse.ArgumentParser:
    """The parser of every command."""
    parser = ArgumentParser(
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


def _one_line(text: str, limit: int = 2000) -> str:
    text = " ".join(str(text).split())
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _terminate(signum: int, frame: object) -> None:
    # SIGTERM unwinds like Ctrl-C, so that an output transaction is aborted
    # (its staging folder removed) instead of left behind.
    raise SystemExit(128 + signum)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``armduet`` command; returns the exit status.

    Errors never end in a traceback: an :class:`armduet.Error` (bad input, an
    unreadable file, an output that cannot be written) is one line on stderr
    naming its class, and exit status 2; so is any unexpected exception (with
    "internal error", a bug to report). Ctrl-C exits 130, SIGTERM 143, and in
    every case nothing at the output paths has changed (see
    :mod:`armduet.outputs`)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    previous = None
    try:
        previous = signal.signal(signal.SIGTERM, _terminate)
    except ValueError:
        pass  # not the main thread: leave signals alone
    prefix = f"armduet {args.command}"
    try:
        return int(args.run(args))
    except armduet.Error as err:
        print(f"{prefix}: {type(err).__name__}: {_one_line(err)}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"{prefix}: interrupted; no output was changed", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 141
    except MemoryError:
        print(f"{prefix}: out of memory; no output was changed", file=sys.stderr)
        return 2
    except Exception as err:  # noqa: BLE001  (the last line of defence: one line, exit 2)
        print(
            f"{prefix}: internal error: {type(err).__name__}: {_one_line(err)} (a bug in armduet; please report "
            "it with the command line)",
            file=sys.stderr,
        )
        return 2
    except BaseException as err:
        if type(err).__name__ != "PanicException":
            raise
        print(
            f"{prefix}: internal error in the core: {_one_line(err)} (a bug in armduet; please report it)",
            file=sys.stderr,
        )
        return 2
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)
