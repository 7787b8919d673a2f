"""The numbered examples run as a user runs them (and print what they claim)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def run(name: str) -> str:
    out = subprocess.run([sys.executable, str(EXAMPLES / name)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_01_thesis_line() -> None:
    text = run("01_thesis_line.py")
    assert "T = 10 ms optimal  1.61 s, verified yes" in text
    assert "the 84th set point (thesis: 84th)" in text


def test_02_stationary_robot() -> None:
    text = run("02_stationary_robot.py")
    assert text.count(" yes ") == 6 and " NO " not in text
