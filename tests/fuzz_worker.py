"""The fuzz harness's sandbox: a worker process that runs one hostile case at a
time (a Python API call or a command line) in a fresh folder, and reports how
it ended. It runs apart from pytest so that an abort (SIGABRT from a failed
allocation), a hang or a leak cannot take the test session with it; its
address space is capped (``ARMDUET_FUZZ_MEMORY_MB``, default 2048) so that an
allocation sized from a bad float fails at once instead of swapping.

Protocol: length-prefixed pickles over the stdout it was started with (fd 1
is then pointed at /dev/null, so that C code printing cannot corrupt it).
Started by :mod:`fuzz_harness`; not a test module.
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import pickle
import re
import resource
import shutil
import struct
import sys
import traceback
from pathlib import Path
from typing import Any

_ROOT = Path(sys.argv[1])
_LIMIT = int(os.environ.get("ARMDUET_FUZZ_MEMORY_MB", "2048")) * 2**20
resource.setrlimit(resource.RLIMIT_AS, (_LIMIT, _LIMIT))

_proto_out = os.fdopen(os.dup(1), "wb")
_proto_in = os.fdopen(os.dup(0), "rb")
_devnull = os.open(os.devnull, os.O_RDWR)
os.dup2(_devnull, 0)
os.dup2(_devnull, 1)
os.environ["ARMDUET_QUIET"] = "1"
os.environ["MPLBACKEND"] = "Agg"

import numpy as np

import armduet
import armduet.cli
from armduet import scenario as scenario_reader

#: Temporary and staging files that must never be left behind.
_LEFTOVER = re.compile(r"(\.tmp$|^\.armduet-stage-|MUJOCO_LOG\.TXT$)")


def _robot() -> Any:
    return armduet.Puma560()


#: The public functions a case may call, by name (the robot is supplied here).
TARGETS = {
    "plan_line": lambda *a, **k: armduet.plan_line(_robot(), *a, **k),
    "plan_path": lambda *a, **k: armduet.plan_path(_robot(), *a, **k),
    "check": lambda *a, **k: armduet.check(_robot(), *a, **k),
    "read_csv": armduet.read_csv,
    "Limits": armduet.Limits,
    "Limits.from_file": armduet.Limits.from_file,
    "Limits.from_mapping": armduet.Limits.from_mapping,
    "pose_from_euler": armduet.pose_from_euler,
    "pose_from_euler_deg": armduet.pose_from_euler_deg,
    "euler_deg": armduet.euler_deg,
    "load_scenario": scenario_reader.load_scenario,
    "scenario_from_mapping": scenario_reader.scenario_from_mapping,
    "inverse_dynamics": lambda *a, **k: _robot().inverse_dynamics(*a, **k),
    "plan_line_to_csv": lambda path, *a, **k: armduet.plan_line(_robot(), *a, **k).to_csv(path),
    "plan_scenario_and_write": lambda path, out: (
        __import__("armduet.resolve")
        .resolve.resolve(scenario_reader.load_scenario(path))
        .write(out, plots=False)
    ),
}


def _send(obj: Any) -> None:
    data = pickle.dumps(obj)
    _proto_out.write(struct.pack("<Q", len(data)) + data)
    _proto_out.flush()


def _recv() -> Any:
    head = _proto_in.read(8)
    if len(head) < 8:
        return None
    (n,) = struct.unpack("<Q", head)
    return pickle.loads(_proto_in.read(n))


def _snapshot(root: Path) -> dict[str, tuple[int, int, int]]:
    out = {}
    for dirpath, dirs, files in os.walk(root):
        for name in files + [d for d in dirs if os.path.islink(os.path.join(dirpath, d))]:
            p = os.path.join(dirpath, name)
            try:
                st = os.lstat(p)
            except OSError:
                continue
            out[os.path.relpath(p, root)] = (st.st_ino, st.st_size, st.st_mtime_ns)
    return out


def _finite(value: Any, depth: int = 0) -> bool:
    """Whether every number in a result is finite (NaN must not leave armduet)."""
    if depth > 6:
        return True
    if isinstance(value, float):
        return math.isfinite(value)
    if isinstance(value, np.ndarray):
        return value.dtype.kind not in "fc" or bool(np.all(np.isfinite(value)))
    if isinstance(value, dict):
        return all(_finite(v, depth + 1) for v in value.values())
    if isinstance(value, (list, tuple)):
        return all(_finite(v, depth + 1) for v in value[:10000])
    if isinstance(value, armduet.Trajectory):
        return all(_finite(getattr(value, n), depth + 1) for n in ("q", "qd", "qdd", "jerk", "tau", "p", "t"))
    return True


def _strict_json(text: str) -> None:
    def bad(name: str) -> None:
        raise ValueError(f"{name} in JSON output")

    json.loads(text, parse_constant=bad)


def _check_output_file(path: Path) -> str | None:
    """Why a written output is not a complete, valid file (None if it is)."""
    try:
        if path.suffix == ".json":
            _strict_json(path.read_text())
        elif path.suffix == ".csv":
            import csv

            rows = list(csv.reader(path.read_text().splitlines()))
            if not rows or any(len(r) != len(rows[0]) for r in rows if r):
                return f"{path.name}: rows of different lengths"
            if any(
                c.strip().lower() in ("nan", "inf", "-inf", "infinity", "-infinity") for r in rows for c in r
            ):
                return f"{path.name}: a NaN or infinite cell"
    except Exception as err:  # noqa: BLE001
        return f"{path.name}: {type(err).__name__}: {err}"
    return None


def _inside(rel: str, outputs: list[str]) -> bool:
    return any(rel == o or rel.startswith(o.rstrip("/") + "/") or rel == o + ".json" for o in outputs)


def _files_report(case: Path, before: dict[str, Any], outputs: list[str], failed: bool) -> dict[str, Any]:
    after = _snapshot(case)
    changed = sorted(k for k in set(after) | set(before) if after.get(k) != before.get(k))
    leftovers = sorted(
        k for k in after if _LEFTOVER.search(os.path.basename(k)) or "/.armduet-stage-" in "/" + k
    )
    escaped = sorted(k for k in changed if not _inside(k, outputs) and k not in leftovers)
    touched_outputs = [k for k in changed if _inside(k, outputs)] if failed else []
    invalid = []
    if not failed:
        for k in changed:
            if k in after and _inside(k, outputs):
                why = _check_output_file(case / k)
                if why:
                    invalid.append(why)
    return {
        "changed": changed,
        "leftovers": leftovers,
        "escaped": escaped,
        "half": touched_outputs,
        "invalid": invalid,
    }


def _prepare(req: dict[str, Any]) -> tuple[Path, Path]:
    case = _ROOT / f"case{req['id']}"
    shutil.rmtree(case, ignore_errors=True)
    cwd = case / "work" / "cwd"
    cwd.mkdir(parents=True)
    for rel in req.get("dirs", []):
        (case / rel).mkdir(parents=True, exist_ok=True)
    for rel, data in req.get("files", {}).items():
        p = case / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        # {CASE} stands for this case's folder: "absolute" paths stay in the sandbox.
        p.write_bytes(data.replace(b"{CASE}", str(case).encode()))
    for rel in req.get("fifos", []):
        os.mkfifo(case / rel)
    os.chdir(cwd)
    return case, cwd


def _classify_error(err: BaseException) -> tuple[str, str]:
    if isinstance(err, armduet.Error):
        if "Rust panic" in str(err):
            return ("panic", f"{type(err).__name__}: {err}")
        net = "bad input (" in str(err)
        return ("clean_error", ("[net] " if net else "") + f"{type(err).__name__}: {err}")
    if isinstance(err, Exception):
        return ("traceback", "".join(traceback.format_exception_only(type(err), err)).strip())
    return ("panic", f"{type(err).__name__}: {err}")


def run_api(req: dict[str, Any]) -> dict[str, Any]:
    case, _cwd = _prepare(req)
    outputs = [os.path.normpath(f"work/cwd/{o}") for o in req.get("outputs", [])]
    before = _snapshot(case)
    fn = TARGETS[req["target"]]
    rep: dict[str, Any] = {}
    try:
        result = fn(*req.get("args", ()), **req.get("kwargs", {}))
        rep["outcome"] = "ok" if _finite(result) else "wrong_success"
        rep["detail"] = "" if rep["outcome"] == "ok" else "a NaN or infinite number in the result"
    except KeyboardInterrupt:
        raise
    except BaseException as err:  # noqa: BLE001
        rep["outcome"], rep["detail"] = _classify_error(err)
    os.chdir(_ROOT)
    rep.update(_files_report(case, before, outputs, rep["outcome"] != "ok"))
    shutil.rmtree(case, ignore_errors=True)
    return rep


def run_cli(req: dict[str, Any]) -> dict[str, Any]:
    case, _cwd = _prepare(req)
    argv = [a.replace("{CASE}", str(case)) for a in req["argv"]]
    outputs = [
        o.replace("{CASE}/", "") if o.startswith("{CASE}/") else os.path.normpath(f"work/cwd/{o}")
        for o in req.get("outputs", [])
    ]
    before = _snapshot(case)
    out, err = io.StringIO(), io.StringIO()
    rep: dict[str, Any] = {"status": None}
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                rep["status"] = armduet.cli.main(argv)
            except SystemExit as e:
                rep["status"] = e.code if isinstance(e.code, int) else (0 if e.code is None else 2)
    except KeyboardInterrupt:
        raise
    except BaseException as e:  # noqa: BLE001
        rep["outcome"], rep["detail"] = _classify_error(e)
        if isinstance(e, armduet.Error):
            rep["outcome"] = "traceback"  # an armduet.Error escaping main() is still a traceback to a user
    os.chdir(_ROOT)
    stderr = err.getvalue()
    rep["stderr"] = stderr[-2000:]
    rep["stdout"] = out.getvalue()[-2000:]
    if "outcome" not in rep:
        status = rep["status"]
        lines = [line for line in stderr.splitlines() if line.strip()]
        if status in (0, 1, 3):
            rep["outcome"], rep["detail"] = "ok", f"exit {status}"
        elif "Rust panic" in stderr or "internal error in the core" in stderr:
            rep["outcome"], rep["detail"] = "panic", stderr.strip()[-600:]
        elif "Traceback" in stderr or "internal error" in stderr:
            rep["outcome"], rep["detail"] = "traceback", stderr.strip()[-600:]
        elif status == 2 and lines and lines[-1].startswith("armduet"):
            # A usage message above the error line is argparse's style, not a
            # traceback; the harness asserts one line separately (rep["lines"]).
            rep["outcome"], rep["detail"] = "clean_error", lines[-1]
            rep["lines"] = len(lines)
        elif status == 2:
            rep["outcome"], rep["detail"] = (
                "traceback",
                f"exit 2 with {len(lines)} lines on stderr: {stderr[-600:]}",
            )
        else:
            rep["outcome"], rep["detail"] = "traceback", f"exit {status}: {stderr[-600:]}"
    rep.update(_files_report(case, before, outputs, rep["outcome"] != "ok"))
    shutil.rmtree(case, ignore_errors=True)
    return rep


def run_parse(req: dict[str, Any]) -> dict[str, Any]:
    err = io.StringIO()
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
            ns = armduet.cli.build_parser().parse_args(req["argv"])
        values = {k: v for k, v in vars(ns).items() if k != "run"}
        return {"outcome": "ok", "values": values, "stderr": ""}
    except SystemExit as e:
        lines = [line for line in err.getvalue().splitlines() if line.strip()]
        if e.code in (0, None):
            return {"outcome": "ok", "values": {}, "stderr": ""}  # --help, --version
        if e.code == 2 and lines and lines[-1].startswith("armduet") and "Traceback" not in err.getvalue():
            return {
                "outcome": "clean_error",
                "detail": lines[-1],
                "stderr": err.getvalue(),
                "lines": len(lines),
            }
        return {
            "outcome": "traceback",
            "detail": f"exit {e.code}: {err.getvalue()[-600:]}",
            "stderr": err.getvalue(),
        }
    except BaseException as e:  # noqa: BLE001
        outcome, detail = _classify_error(e)
        return {"outcome": "traceback" if outcome == "clean_error" else outcome, "detail": detail}


def main() -> None:
    _ROOT.mkdir(parents=True, exist_ok=True)
    _send({"ready": os.getpid()})
    while True:
        req = _recv()
        if req is None:
            return
        op = req["op"]
        try:
            rep = {"api": run_api, "cli": run_cli, "parse": run_parse}[op](req)
        except MemoryError:
            rep = {"outcome": "panic", "detail": "MemoryError in the worker"}
        with open("/proc/self/statm") as statm:
            rep["rss_kb"] = int(statm.read().split()[1]) * (os.sysconf("SC_PAGE_SIZE") // 1024)
        _send(rep)


if __name__ == "__main__":
    main()
