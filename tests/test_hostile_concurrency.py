"""Concurrent use. Eight ``armduet`` processes at once
writing the same ``--out`` leave one complete, valid file, byte for byte one
writer's (the last to finish wins) with its own sidecar, and none of them
crashes; eight writing different outputs leave files byte-identical to the
same commands run one after another. Real processes, started together.
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

import pytest
from fuzz_harness import START_DEG, cheap_scenario

N = 8
#: Eight different 2 cm to 4.8 cm lines from the thesis start (cheap to plan, distinct files).
ENDS = [[-0.12 + 0.004 * i, 0.56, 0.39, 0.0, 90.0, 90.0] for i in range(N)]


def _line(end: list[float], out: str) -> list[str]:
    return [
        sys.executable,
        "-m",
        "armduet.cli",
        "line",
        "--start",
        *map(str, START_DEG),
        "--end",
        *map(str, end),
        "--out",
        out,
    ]


def _run_together(commands: list[list[str]], cwd: Path) -> list[subprocess.CompletedProcess[str]]:
    procs = [
        subprocess.Popen(c, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        for c in commands
    ]
    done = []
    for p, c in zip(procs, commands):
        out, err = p.communicate(timeout=600)
        done.append(subprocess.CompletedProcess(c, p.returncode, out, err))
    return done


def _valid_csv(path: Path) -> list[list[str]]:
    rows = list(csv.reader(path.read_text().splitlines()))
    assert len(rows) > 2 and all(len(r) == len(rows[0]) == 54 for r in rows), f"{path}: damaged"
    return rows


@pytest.fixture(scope="module")
def sequential(tmp_path_factory: pytest.TempPathFactory) -> dict[int, tuple[bytes, bytes]]:
    """The eight lines written one after another: the reference bytes."""
    folder = tmp_path_factory.mktemp("seq")
    ref = {}
    for i, end in enumerate(ENDS):
        out = subprocess.run(
            _line(end, f"seq{i}.csv"), cwd=folder, capture_output=True, text=True, timeout=600
        )
        assert out.returncode == 0, out.stderr
        ref[i] = ((folder / f"seq{i}.csv").read_bytes(), (folder / f"seq{i}.csv.json").read_bytes())
    assert len({v[0] for v in ref.values()}) == N  # the eight files differ
    return ref


def test_eight_writers_of_one_file(tmp_path: Path, sequential: dict[int, tuple[bytes, bytes]]) -> None:
    results = _run_together([_line(end, "shared.csv") for end in ENDS], tmp_path)
    for r in results:
        assert r.returncode == 0, r.stderr
        assert "Traceback" not in r.stderr
    _valid_csv(tmp_path / "shared.csv")
    data = (tmp_path / "shared.csv").read_bytes()
    side = (tmp_path / "shared.csv.json").read_bytes()
    winners = [i for i, (c, _) in sequential.items() if c == data]
    assert len(winners) == 1, "the file is not any single writer's output"
    # The sidecar belongs to the same writer: the files of one command are committed together.
    assert side == sequential[winners[0]][1]
    json.loads(side)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["shared.csv", "shared.csv.json"]


def test_eight_writers_of_different_files(tmp_path: Path, sequential: dict[int, tuple[bytes, bytes]]) -> None:
    results = _run_together([_line(end, f"out{i}.csv") for i, end in enumerate(ENDS)], tmp_path)
    for r in results:
        assert r.returncode == 0, r.stderr
    for i in range(N):
        assert (tmp_path / f"out{i}.csv").read_bytes() == sequential[i][0]
        assert (tmp_path / f"out{i}.csv.json").read_bytes() == sequential[i][1]
    assert len(list(tmp_path.iterdir())) == 2 * N


def test_eight_plans_into_one_folder(tmp_path: Path) -> None:
    (tmp_path / "s.toml").write_text(cheap_scenario())
    cmd = [sys.executable, "-m", "armduet.cli", "plan", "s.toml", "--out", "o", "--no-plots"]
    results = _run_together([cmd] * N, tmp_path)
    for r in results:
        assert r.returncode == 0, r.stderr
    names = sorted(p.name for p in (tmp_path / "o").iterdir())
    assert names == ["decision.json", "robot1.csv", "robot1.csv.json", "robot2.csv", "robot2.csv.json"]
    json.loads((tmp_path / "o" / "decision.json").read_text())
    _valid_csv(tmp_path / "o" / "robot1.csv")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["o", "s.toml"]  # no staging folder left
