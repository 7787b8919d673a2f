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


def test_04_section_6_4(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / "04_section_6_4.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "TS curve inside the box at 0 servo instants; TS verified: True; delay verified: True" in text
    assert "pure delay arrives earlier than speed reduction" in text
    # Conclusion (2): for region C the thesis and we find the delay earlier.
    assert "region C:" in text and text.split("region C:")[1].split("\n")[0].endswith("delay is earlier")
    assert (tmp_path / "section_6_4_collision_map.svg").exists()


def test_05_conflict_resolution(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / "05_conflict_resolution.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert out.returncode == 0, out.stderr
    assert out.stdout.count("-> PASSED") == 2
    assert "chosen: delay_at_start" in out.stdout and "chosen: path_modification" in out.stdout
    assert (tmp_path / "case1_delay" / "decision.json").exists()


def test_06_robot_cell(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, str(EXAMPLES / "06_robot_cell.py"), str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=1200,
    )
    assert out.returncode == 0, out.stderr
    text = out.stdout
    assert "-> PASSED" in text and text.count("final check") == 3
    # Six orders of three robots, and the moves interleaved.
    assert text.count(" > ") >= 6 and "first come, first served" in text
    assert (tmp_path / "schedule.svg").exists() and (tmp_path / "decision.json").exists()
