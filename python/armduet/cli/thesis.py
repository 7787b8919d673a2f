"""``armduet thesis``: Chapter 6 of the thesis reproduced whole, in one report."""

from __future__ import annotations

import argparse
from typing import Any


def add(sub: Any) -> None:
    from armduet import thesis

    thesis.add_cli_parser(sub)
    sub.choices["thesis"].set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from armduet import thesis

    return thesis.cli_main(args)
