"""The armduet command, run as a user runs it."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import armduet


def run(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "armduet.cli", *args], capture_output=True, text=True, timeout=300, cwd=cwd)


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
    for name in ("line_optimal.csv", "line_thesis_summary.json", "map.png", "figures_thesis/joint4.png"):
        assert (tmp_path / "demo" / name).exists(), name


def test_errors_exit_2_with_a_message() -> None:
    out = run("ik", "1.5", "0", "0", "0", "0", "0")
    assert out.returncode == 2
    assert "UnreachableError" in out.stderr and "beyond the arm's reach" in out.stderr
