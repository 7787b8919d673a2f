"""Time the straight-line planner from Python: armduet beside TOPP-RA and Ruckig.

The peers are not armduet dependencies; install them first:

    pip install toppra ruckig

Then, from the repository root (after ``pip install -e .``):

    python bench/bench_planner.py [--period 0.01] [--repeats 3] [--gridpoints 300]

Everything runs in this one process on the same work: the thesis line
(Table 6.1: (-0.14, 0.56, 0.39) m, (0, 90, 90) deg to (0, 0.44, 0.48) m,
(30, 60, 60) deg) with the bounds of Table 6.2, torque bounds off, on the
branch armduet chooses (ARM, ELBOW, WRIST = +1, +1, +1; q_start
(-57.83, -99.07, 6.91, 86.57, 32.23, 94.05) deg).

- armduet "thesis" and "optimal": ``armduet.plan_line``. Planning time is the
  core's ``summary()["compute_time_s"]``; the wall-clock time of the Python
  call is shown beside it.
- TOPP-RA: the joint path q(s), s = lambda in [0, 1], from armduet's own IK at
  N gridpoints of lambda (nearest-solution continuation on the same branch),
  a ``toppra.SplineInterpolator`` through them, joint velocity and
  acceleration constraints only (VB, AB: TOPP-RA has no jerk bound), TOPPRA on
  N gridpoints with the seidel solver, ``compute_trajectory(0, 0)``. Planning
  time is the constraints + TOPPRA + compute_trajectory; building the path
  (N IK calls and the spline) is shown separately.
- Ruckig: rest-to-rest in joint space from armduet's q_start to q_end with
  VB, AB, JB (``Ruckig.calculate``, offline). It does not follow the line.

Every result is sampled every T (TOPP-RA and Ruckig at t = k T, the last
sample clamped to their end time), and the same code then measures all of
them: the distance of the FK hand position from the line segment (mm), and
the finite-difference velocity, acceleration and jerk of eqs. (3.5)-(3.7),
with rest before k = 0 and after the end, as ratios max_k |x_ki| / bound_i
over joints i (above 1 means a bound is broken). Times are the best of
``--repeats`` runs after one warm-up (time.perf_counter).
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import logging
import math
import os
import platform
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

import armduet

START = np.array([-0.14, 0.56, 0.39, 0.0, math.radians(90), math.radians(90)])
END = np.array([0.0, 0.44, 0.48, math.radians(30), math.radians(60), math.radians(60)])
FLAGS = (1, 1, 1)


def best_of(fn: Callable[[], Any], repeats: int) -> tuple[float, Any]:
    """Best wall-clock seconds of ``repeats`` calls after one warm-up, and the last result."""
    out = fn()
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def line_pose(lam: float) -> np.ndarray:
    """The hand pose at path ratio lam: position and Euler angles linear in lam (eqs. 3.1-3.2)."""
    w = START + lam * (END - START)
    return armduet.pose_from_euler(w[:3], w[3:])


def line_deviation_mm(robot: armduet.Arm, q: np.ndarray) -> float:
    """Largest distance (mm) of the FK hand positions of q (N, 6) from the line segment."""
    p = robot.fk(q)[:, :3, 3]
    a, d = START[:3], END[:3] - START[:3]
    lam = np.clip((p - a) @ d / (d @ d), 0.0, 1.0)
    return float(np.max(np.linalg.norm(p - (a + lam[:, None] * d), axis=1)) * 1e3)


def difference_ratios(q: np.ndarray, period: float, limits: armduet.Limits) -> tuple[float, float, float]:
    """max_k |.| / bound over joints of the finite-difference velocity,
    acceleration and jerk (eqs. 3.5-3.7), at rest before and after."""
    padded = np.vstack([np.repeat(q[:1], 3, axis=0), q, np.repeat(q[-1:], 3, axis=0)])
    v = np.diff(padded, axis=0) / period
    a = np.diff(v, axis=0) / period
    j = np.diff(a, axis=0) / period
    return (
        float(np.max(np.abs(v) / limits.velocity)),
        float(np.max(np.abs(a) / limits.acceleration)),
        float(np.max(np.abs(j) / limits.jerk)),
    )


def sample_times(duration: float, period: float) -> np.ndarray:
    n = int(math.ceil(duration / period - 1e-9)) + 1
    return np.minimum(np.arange(n) * period, duration)


def ik_path(robot: armduet.Arm, q_start: np.ndarray, n: int) -> np.ndarray:
    """q at n equally spaced lambda on the line, continuing from q_start on its branch."""
    qs = np.empty((n, 6))
    q = np.asarray(q_start, dtype=float)
    for i, lam in enumerate(np.linspace(0.0, 1.0, n)):
        q = robot.ik(line_pose(lam), arm=FLAGS[0], elbow=FLAGS[1], wrist=FLAGS[2], nearest=q)[0].q
        qs[i] = q
    return qs


def git_commit() -> str:
    try:
        root = Path(__file__).resolve().parents[1]
        sha = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
        return sha + (" (with uncommitted changes)" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--period", type=float, default=0.01, help="servo period T (s); default 0.01")
    parser.add_argument(
        "--repeats", type=int, default=3, help="timed runs per planner (best is kept); default 3"
    )
    parser.add_argument(
        "--gridpoints", type=int, default=300, help="TOPP-RA gridpoints and IK samples; default 300"
    )
    parser.add_argument("--json", type=Path, help="also write the results to this file")
    args = parser.parse_args()

    try:
        import ruckig
        import toppra
        import toppra.algorithm
        import toppra.constraint
    except ImportError as err:
        print(f"{err}: run `pip install toppra ruckig` first", file=sys.stderr)
        return 2
    logging.getLogger("toppra").setLevel(logging.WARNING)

    T = args.period
    robot = armduet.Puma560()
    limits = armduet.Limits.table_6_2()
    versions = {
        "python": platform.python_version(),
        "numpy": np.__version__,
        "armduet": armduet.__version__,
        "toppra": importlib.metadata.version("toppra"),
        "ruckig": importlib.metadata.version("ruckig"),
    }
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    print(f"machine: {os.cpu_count()} CPUs, {cpu_model()}, {platform.system()} {platform.release()}")
    print(f"armduet commit {git_commit()}; " + ", ".join(f"{k} {v}" for k, v in versions.items()))
    if load:
        print("load average before the run: " + " ".join(f"{x:.2f}" for x in load))
    print(f"thesis line, Table 6.2 bounds, T = {T * 1e3:g} ms, best of {args.repeats} runs after a warm-up\n")

    rows: list[dict[str, Any]] = []

    def record(
        name: str,
        plan_s: float,
        duration: float,
        q: np.ndarray,
        note: str,
        wall_s: float | None = None,
        extra_s: float | None = None,
    ) -> None:
        vr, ar, jr = difference_ratios(q, T, limits)
        rows.append(
            {
                "planner": name,
                "plan_ms": plan_s * 1e3,
                "wall_ms": None if wall_s is None else wall_s * 1e3,
                "extra_ms": None if extra_s is None else extra_s * 1e3,
                "duration_s": duration,
                "samples": len(q),
                "line_dev_mm": line_deviation_mm(robot, q),
                "v_ratio": vr,
                "a_ratio": ar,
                "jerk_ratio": jr,
                "note": note,
            }
        )

    # armduet, both methods.
    trajs = {}
    for method in ("thesis", "optimal"):
        cores: list[float] = []

        def run(method: str = method, cores: list[float] = cores) -> Any:
            tr = armduet.plan_line(robot, START, END, period=T, method=method, limits=limits)
            cores.append(tr.summary()["compute_time_s"])
            return tr

        wall, tr = best_of(run, args.repeats)
        core = min(cores[1:])  # the first call is the warm-up
        s = tr.summary()
        trajs[method] = tr
        jerk_native = float(np.max(np.abs(tr.jerk) / limits.jerk))
        on_line = np.array([p != "relaxation" for p in tr.phase])
        note = (
            f"{s['set_points']} set points, verified {s['verification']['passed']}, "
            f"{s['relaxation_points']} relaxation points, line dev without them "
            f"{line_deviation_mm(robot, tr.q[on_line]):.2g} mm, own jerk ratio {jerk_native:.3f}, "
            f"q_start {np.round(np.degrees(tr.q[0]), 2).tolist()} deg"
        )
        record(f"armduet {method}", core, tr.duration, tr.q, note, wall_s=wall)
    q_start, q_end = trajs["optimal"].q[0], trajs["optimal"].q[-1]

    # TOPP-RA on the IK path of the same branch.
    n = args.gridpoints
    vb, ab = limits.velocity, limits.acceleration

    def build_path() -> Any:
        return toppra.SplineInterpolator(np.linspace(0.0, 1.0, n), ik_path(robot, q_start, n))

    path_s, path = best_of(build_path, args.repeats)

    def solve() -> Any:
        constraints = [
            toppra.constraint.JointVelocityConstraint(np.column_stack([-vb, vb])),
            toppra.constraint.JointAccelerationConstraint(np.column_stack([-ab, ab])),
        ]
        instance = toppra.algorithm.TOPPRA(
            constraints, path, gridpoints=np.linspace(0.0, 1.0, n), solver_wrapper="seidel"
        )
        return instance.compute_trajectory(0.0, 0.0)

    solve_s, jt = best_of(solve, args.repeats)
    if jt is None:
        print("TOPP-RA found no parametrisation", file=sys.stderr)
    else:
        ts = sample_times(jt.duration, T)
        record(
            "TOPP-RA",
            solve_s,
            float(jt.duration),
            jt(ts),
            f"{n} gridpoints, seidel, velocity + acceleration only; path (IK + spline) {path_s * 1e3:.1f} ms extra",
            extra_s=path_s,
        )

    # Ruckig, joint space, rest to rest, jerk-limited.
    def ruckig_plan() -> Any:
        inp = ruckig.InputParameter(6)
        inp.current_position = q_start.tolist()
        inp.current_velocity = [0.0] * 6
        inp.current_acceleration = [0.0] * 6
        inp.target_position = q_end.tolist()
        inp.target_velocity = [0.0] * 6
        inp.target_acceleration = [0.0] * 6
        inp.max_velocity = vb.tolist()
        inp.max_acceleration = ab.tolist()
        inp.max_jerk = limits.jerk.tolist()
        out = ruckig.Trajectory(6)
        result = ruckig.Ruckig(6).calculate(inp, out)
        if result != ruckig.Result.Working and result != ruckig.Result.Finished:
            raise RuntimeError(f"Ruckig: {result}")
        return out

    rk_s, rk = best_of(ruckig_plan, max(args.repeats, 20))
    ts = sample_times(rk.duration, T)
    q_rk = np.array([rk.at_time(t)[0] for t in ts])
    record("Ruckig", rk_s, float(rk.duration), q_rk, "joint space, VB/AB/JB, off the line")

    ref_opt = rows[1]
    ref_th = rows[0]
    head = (
        f"{'planner':<17} {'plan ms':>9} {'/ optimal':>9} {'/ thesis':>9} {'wall ms':>9} "
        f"{'duration s':>10} {'/ optimal':>9} {'line dev mm':>11} {'v ratio':>8} {'a ratio':>8} {'jerk ratio':>10}"
    )
    print(head)
    for r in rows:
        wall = "" if r["wall_ms"] is None else f"{r['wall_ms']:.2f}"
        print(
            f"{r['planner']:<17} {r['plan_ms']:>9.3f} {r['plan_ms'] / ref_opt['plan_ms']:>9.3g} "
            f"{r['plan_ms'] / ref_th['plan_ms']:>9.3g} {wall:>9} {r['duration_s']:>10.3f} "
            f"{r['duration_s'] / ref_opt['duration_s']:>9.3f} {r['line_dev_mm']:>11.3g} {r['v_ratio']:>8.3f} "
            f"{r['a_ratio']:>8.3f} {r['jerk_ratio']:>10.3f}"
        )
    print()
    for r in rows:
        print(f"{r['planner']}: {r['note']}")
    print(
        "\nratios: '/ optimal' and '/ thesis' divide by armduet's; v/a/jerk ratio = max |finite difference| / bound (> 1 breaks it)"
    )
    if args.json:
        args.json.write_text(
            json.dumps({"versions": versions, "commit": git_commit(), "period_s": T, "rows": rows}, indent=2)
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
