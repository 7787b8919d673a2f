"""A soak and a kill.

- ``plan_line`` on seeded random lines (and lines that fail), in a fresh
  process: resident memory stays flat, within 5 MB of its level after a
  warm-up. The CI default is 400 calls; ``ARMDUET_SOAK_CALLS=10000`` is the
  issue's run (RELIABILITY.md records it).
- A SIGKILL in the middle of ``armduet plan`` (while it writes its files)
  leaves the previous contents of ``--out`` byte for byte, and the next run
  removes the staging folder the killed one left beside it.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from fuzz_harness import cheap_scenario

CALLS = int(os.environ.get("ARMDUET_SOAK_CALLS", "400"))

SOAK = r"""
import json, sys
import numpy as np
import armduet

def rss_kb():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * (__import__("os").sysconf("SC_PAGE_SIZE") // 1024)

calls, warmup = int(sys.argv[1]), int(sys.argv[2])
robot = armduet.Puma560()
rng = np.random.default_rng(20261217)
base = armduet.THESIS_START.copy()
samples, ok, errors = [], 0, 0
for i in range(calls):
    start = base + np.concatenate([rng.uniform(-0.05, 0.05, 3), rng.uniform(-0.1, 0.1, 3)])
    # One line in ten leaves the workspace: the error path must not leak either.
    reach = 1.5 if i % 10 == 9 else 0.03
    end = start + np.concatenate([rng.uniform(-reach, reach, 3), rng.uniform(-0.05, 0.05, 3)])
    try:
        traj = armduet.plan_line(robot, start, end, period=float(rng.choice([0.01, 0.02])))
        traj.summary()
        ok += 1
    except armduet.Error:
        errors += 1
    if i + 1 >= warmup and (i + 1 - warmup) % max(1, (calls - warmup) // 40) == 0:
        samples.append(rss_kb())
print(json.dumps({"samples_kb": samples, "ok": ok, "errors": errors}))
"""


def test_plan_line_soak_keeps_memory_flat(tmp_path: Path) -> None:
    warmup = min(100, CALLS // 4)
    out = subprocess.run(
        [sys.executable, "-c", SOAK, str(CALLS), str(warmup)],
        capture_output=True,
        text=True,
        timeout=7200,
        cwd=tmp_path,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    res = json.loads(out.stdout)
    s = res["samples_kb"]
    assert len(s) >= 5 and res["ok"] > CALLS // 2 and res["errors"] > 0, res
    growth_mb = (max(s) - s[0]) / 1024
    # 5 MB: the bound; a leak of one trajectory per call (tens of kB) over
    # 10,000 calls would be hundreds of MB.
    assert growth_mb <= 5.0, f"resident memory grew {growth_mb:.1f} MB after warm-up over {CALLS} calls: {s}"
    print(
        f"soak: {CALLS} calls ({res['ok']} planned, {res['errors']} refused), RSS {s[0] / 1024:.1f} MB after "
        f"warm-up, growth {growth_mb:.2f} MB"
    )


def _tree(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in sorted(folder.rglob("*")) if p.is_file()}


def test_sigkill_in_the_middle_of_plan_leaves_out_intact(tmp_path: Path) -> None:
    (tmp_path / "s.toml").write_text(cheap_scenario())
    cmd = [sys.executable, "-m", "armduet.cli", "plan"]
    first = subprocess.run(
        [*cmd, "s.toml", "--out", "o"], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert first.returncode == 0, first.stderr
    (tmp_path / "o" / "notes.txt").write_text("the user's own file")
    before = _tree(tmp_path / "o")
    assert "decision.json" in before and "robot1.csv" in before
    # The built-in conflicting cell: seconds of planning, resolution and writing to kill into.
    proc = subprocess.Popen(
        [*cmd, "two_pumas_table", "--out", "o"],
        cwd=tmp_path,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    stage = None
    deadline = time.monotonic() + 600
    while time.monotonic() < deadline and proc.poll() is None:
        stages = [p for p in tmp_path.iterdir() if p.name.startswith(".armduet-stage-")]
        # Kill while it writes: once the staging folder holds its first file.
        if stages and any(stages[0].iterdir()):
            stage = stages[0]
            break
        time.sleep(0.005)
    assert proc.poll() is None, "the plan ended before it could be killed while writing"
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert proc.returncode == -signal.SIGKILL
    assert _tree(tmp_path / "o") == before  # byte for byte, the user's file too
    assert stage is not None and stage.exists()  # what a SIGKILL cannot clean up, beside --out
    again = subprocess.run(
        [*cmd, "s.toml", "--out", "o", "--no-plots"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert again.returncode == 0, again.stderr
    assert not stage.exists()  # removed by the next run: its process is gone
    assert (tmp_path / "o" / "notes.txt").read_text() == "the user's own file"
