"""The armduet command, run as a user runs it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import armduet


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "armduet.cli", *args], capture_output=True, text=True, timeout=300, cwd=cwd
    )


def test_help_and_version() -> None:
    out = run("--help")
    assert out.returncode == 0 and "demo" in out.stdout
    out = run("--version")
    assert out.returncode == 0 and armduet.__version__ in out.stdout


def test_demo_runs_the_thesis_scenario(tmp_path: Path) -> None:
    out = run("demo", "--out", "demo", cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert "-57.83   -99.07     6.91    86.57    32.23    94.05" in out.stdout
    assert "cond(J)" in out.stdout
    assert "optimal   162 set points, 1.61 s" in out.stdout and "verified yes" in out.stdout
    assert "collision map region 1" in out.stdout
    # End to end: the conflict resolved and re-checked, executed under control, the report written.
    assert "case 2: robot2 yields by" in out.stdout and "PASSED" in out.stdout
    assert "adaptive         robot1: hand error max" in out.stdout and "wrist-sphere clearance" in out.stdout
    assert "5. Report:" in out.stdout
    for name in (
        "line_optimal.csv",
        "line_thesis_summary.json",
        "map.png",
        "figures_thesis/joint4.png",
        "plan/decision.json",
        "plan/robot2.csv",
        "control/summary.json",
        "report.html",
    ):
        assert (tmp_path / "demo" / name).exists(), name
    html = (tmp_path / "demo" / "report.html").read_text()
    assert "Conflict resolution (Section 4.4)" in html and "Hand tracking errors" in html


def test_errors_exit_2_with_a_message() -> None:
    out = run("ik", "1.5", "0", "0", "0", "0", "0")
    assert out.returncode == 2
    assert "UnreachableError" in out.stderr and "beyond the arm's reach" in out.stderr
