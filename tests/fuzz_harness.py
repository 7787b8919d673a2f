"""The fuzz harness: hostile cases per family, run in a sandboxed
worker process (:mod:`fuzz_worker`), each classified as one of

- ``ok`` / ``clean_error``: the acceptable outcomes (a result with every number
  finite and every written file complete, or an :class:`armduet.Error`: one
  line on stderr and exit status 2 for a command);
- ``panic``: the worker died (SIGABRT from Rust, a failed allocation) or a
  Rust panic crossed into Python;
- ``traceback``: another exception escaped (or a command printed one);
- ``hang``: no answer within the case's time limit;
- ``wrong_success``: input that must be refused was accepted, or a result
  holds NaN/infinity;
- ``refused_valid``: valid input was refused (``-1e-3`` read as an option);
- ``half_written``: after an error an output path changed, a temporary or
  staging file was left, or a written file is incomplete;
- ``escape``: a file was written outside the declared outputs.

Sizes: ``ARMDUET_FUZZ_SCALE`` multiplies every family's CI count (default 1,
about 2,700 cases in all). ``ARMDUET_FUZZ_TALLY=FILE.json`` records every
outcome instead of failing the tests (what RELIABILITY.md's table is made
from: ``python bench/reliability.py``). Generation is seeded (hypothesis's
``derandomize``), so a run is reproducible.
"""

from __future__ import annotations

import atexit
import collections
import json
import os
import pickle
import struct
import subprocess
import sys
import threading
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, Phase, settings

HERE = Path(__file__).resolve().parent
SCALE = float(os.environ.get("ARMDUET_FUZZ_SCALE", "1"))
TALLY_FILE = os.environ.get("ARMDUET_FUZZ_TALLY")

#: Worse outcomes first: a case's outcome is the worst that applies.
OUTCOMES = (
    "escape",
    "half_written",
    "panic",
    "hang",
    "traceback",
    "wrong_success",
    "refused_valid",
    "clean_error",
    "ok",
)
ACCEPTABLE = {"ok", "clean_error"}

#: The thesis start pose (m, deg) and the end of a 2 cm line from it: cheap to plan.
START_DEG = [-0.14, 0.56, 0.39, 0.0, 90.0, 90.0]
SHORT_END_DEG = [-0.12, 0.56, 0.39, 0.0, 90.0, 90.0]


def _pose_text(p: list[float]) -> str:
    return "[" + ", ".join(repr(float(x)) for x in p) + "]"


def cheap_scenario(name1: str = "robot1", name2: str = "robot2", extra: str = "") -> str:
    """Two robots 3 m apart with 2 cm moves: no conflict, planned in well under a second."""
    robots = []
    for name, x in ((name1, 0.0), (name2, 3.0)):
        robots.append(
            f"[[robot]]\nname = {json.dumps(name)}\nbase = {{ position = [{x}, 0.0, 0.0], euler_deg = [0.0, 0.0, 0.0] }}\n"
            f'sphere_radius = 0.10\nlimits = "table_6_2"\n\n[[robot.move]]\nstart = {_pose_text(START_DEG)}\n'
            f"end = {_pose_text(SHORT_END_DEG)}\n"
        )
    return '[scenario]\nname = "cheap"\nperiod = 0.01\n\n' + "\n".join(robots) + extra


_tally: collections.Counter[tuple[str, str]] = collections.Counter()
_examples: dict[tuple[str, str], list[str]] = collections.defaultdict(list)
_net: collections.Counter[str] = collections.Counter()


def examples(base: int) -> int:
    """A family's example count: its CI count times ARMDUET_FUZZ_SCALE."""
    return max(1, int(round(base * SCALE)))


def fuzz_settings(base: int, shrink: bool = True) -> settings:
    """Seeded hypothesis settings for ``base`` examples (times the scale).
    ``shrink=False`` for families whose failures are hangs or aborts, so that a
    failure costs one time limit, not a shrinking search of them."""
    phases = (Phase.explicit, Phase.generate, Phase.shrink) if shrink else (Phase.explicit, Phase.generate)
    return settings(
        max_examples=examples(base),
        derandomize=True,
        database=None,
        deadline=None,
        phases=phases,
        report_multiple_bugs=False,
        suppress_health_check=list(HealthCheck),
    )


class Sandbox:
    """One worker process and the folder it works in; restarted after a death or a hang."""

    def __init__(self, root: Path, pythonpath: str | None = None) -> None:
        self.root = root
        self.pythonpath = pythonpath or os.environ.get("ARMDUET_FUZZ_PYTHONPATH")
        self.proc: subprocess.Popen[bytes] | None = None
        self.count = 0
        self.rss_kb: list[int] = []

    def _start(self) -> None:
        env = dict(os.environ)
        if self.pythonpath:
            env["PYTHONPATH"] = self.pythonpath
        self.proc = subprocess.Popen(
            [sys.executable, str(HERE / "fuzz_worker.py"), str(self.root)],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            env=env,
        )
        ready = self._read(120.0)
        if not (isinstance(ready, dict) and "ready" in ready):
            raise RuntimeError(f"the fuzz worker did not start: {ready!r}")

    def _read(self, timeout: float) -> Any:
        assert self.proc is not None and self.proc.stdout is not None
        box: dict[str, Any] = {}

        def read() -> None:
            try:
                head = self.proc.stdout.read(8)  # type: ignore[union-attr]
                if len(head) < 8:
                    box["dead"] = True
                    return
                (n,) = struct.unpack("<Q", head)
                box["value"] = pickle.loads(self.proc.stdout.read(n))  # type: ignore[union-attr]
            except Exception as err:  # noqa: BLE001
                box["dead"] = repr(err)

        t = threading.Thread(target=read, daemon=True)
        t.start()
        t.join(timeout)
        if t.is_alive():
            return {"__hang__": True}
        if "dead" in box:
            return {"__dead__": True}
        return box["value"]

    def kill(self) -> None:
        if self.proc is not None:
            self.proc.kill()
            self.proc.wait()
            self.proc = None

    def run(self, request: dict[str, Any], timeout: float) -> dict[str, Any]:
        if self.proc is None:
            self._start()
        assert self.proc is not None and self.proc.stdin is not None
        self.count += 1
        request = {**request, "id": self.count}
        data = pickle.dumps(request)
        try:
            self.proc.stdin.write(struct.pack("<Q", len(data)) + data)
            self.proc.stdin.flush()
        except BrokenPipeError:
            self.kill()
            return {"outcome": "panic", "detail": "the worker had died"}
        rep = self._read(timeout)
        if "__hang__" in rep:
            self.kill()
            return {"outcome": "hang", "detail": f"no answer in {timeout:.0f} s"}
        if "__dead__" in rep:
            code = self.proc.wait()
            self.proc = None
            return {
                "outcome": "panic",
                "detail": f"the process died (exit status {code}; a negative value is a signal)",
            }
        if "rss_kb" in rep:
            self.rss_kb.append(rep["rss_kb"])
        return rep

    def close(self) -> None:
        if self.proc is not None:
            assert self.proc.stdin is not None
            self.proc.stdin.close()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.kill()
            self.proc = None


def outcome_of(rep: dict[str, Any], expect: str) -> str:
    """The worst outcome that applies to a worker report, given what was expected
    (``"error"``: the input must be refused; ``"ok"``: it must be accepted; ``"any"``)."""
    found = {rep["outcome"]}
    if rep.get("escaped"):
        found.add("escape")
    if rep.get("leftovers") or rep.get("half") or rep.get("invalid"):
        found.add("half_written")
    if rep["outcome"] == "ok" and expect == "error":
        found.add("wrong_success")
    if rep["outcome"] == "clean_error" and expect == "ok":
        found.add("refused_valid")
    return min(found, key=OUTCOMES.index)


def record(family: str, case: str, rep: dict[str, Any], expect: str = "any") -> str:
    """Tallies one case and, unless tallying, fails the test when its outcome is not acceptable."""
    outcome = outcome_of(rep, expect)
    _tally[(family, outcome)] += 1
    net = outcome == "clean_error" and str(rep.get("detail", "")).startswith("[net]")
    if net:
        _net[family] += 1
    detail = f"{case}\n  -> {rep.get('detail', '')}" + "".join(
        f"\n  {k}: {rep[k]}" for k in ("escaped", "leftovers", "half", "invalid") if rep.get(k)
    )
    # Examples: of every unacceptable outcome, and of the clean errors that only
    # the safety net (armduet.inputs.boundary) gave, to find checks still missing.
    key = (family, "clean_error by the safety net" if net else outcome)
    if (net or outcome not in ACCEPTABLE) and len(_examples[key]) < 3:
        _examples[key].append(detail[:1500])
    if TALLY_FILE is None:
        assert outcome in ACCEPTABLE, f"family {family}: {outcome}: {detail}"
        # The contract for a refused command: one line on stderr.
        assert rep.get("lines", 1) == 1, (
            f"family {family}: {rep.get('lines')} lines on stderr: {rep.get('stderr')}"
        )
    return outcome


def _write_tally() -> None:
    if TALLY_FILE is None or not _tally:
        return
    path = Path(TALLY_FILE)
    old = json.loads(path.read_text()) if path.exists() else {"counts": {}, "examples": {}, "net": {}}
    for (family, outcome), n in _tally.items():
        fam = old["counts"].setdefault(family, {})
        fam[outcome] = fam.get(outcome, 0) + n
    for (family, outcome), ex in _examples.items():
        old["examples"].setdefault(f"{family}/{outcome}", []).extend(ex)
    for family, n in _net.items():
        old["net"][family] = old["net"].get(family, 0) + n
    path.write_text(json.dumps(old, indent=1))


atexit.register(_write_tally)
