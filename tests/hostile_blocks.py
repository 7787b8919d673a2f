"""Helpers of the hostile-input regression tests (``tests/test_hostile_*.py``):
the thesis line's poses as command-line words, the two-PUMA table scenario,
a snapshot of a folder, and the check that a command is refused cleanly
(exit 2, one line on stderr naming the error and the input).

The tests run one per family, with the family's own examples. Commands run
in-process through :func:`armduet.cli.main` (they cannot abort the session
once their input is checked) except the planner's families 1 and 2, which run
in a subprocess with a time limit, so that a regression to the aborts and
hangs they once caused fails one test instead of the session. Every refused
case is checked for the same three things: exit status 2, exactly one line on
stderr naming the error class and the input, and nothing changed on disk (no
output, no temporary file, no MUJOCO_LOG.TXT).
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from armduet import cli

START = ["-0.14", "0.56", "0.39", "0", "90", "90"]
END = ["0", "0.44", "0.48", "30", "60", "60"]
SHORT_END = ["-0.12", "0.56", "0.39", "0", "90", "90"]
SCENARIOS = Path(__file__).resolve().parents[1] / "scenarios"
TABLE = (SCENARIOS / "two_pumas_table.toml").read_text()


def tree(folder: Path) -> dict[str, bytes]:
    """Every file under ``folder`` with its bytes (to show that nothing changed)."""
    return {
        str(p.relative_to(folder)): p.read_bytes() if p.is_file() else b"<dir>"
        for p in sorted(folder.rglob("*"))
        if not p.is_fifo()
    }


def refused(capsys: pytest.CaptureFixture[str], argv: list[str], *words: str) -> str:
    """Runs a command that must be refused: exit 2, one line on stderr naming ``words``."""
    status = cli.main(argv)
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert status == 2, (argv, status, err)
    assert len(lines) == 1, err
    assert lines[0].startswith("armduet") and "Traceback" not in err and "internal error" not in err, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def scenario_text(name2: str = "robot2", extra: str = "") -> str:
    return TABLE.replace('name = "robot2"', f"name = {json.dumps(name2)}") + extra
