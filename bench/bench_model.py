"""Time the PUMA 560 model from Python: armduet against pinocchio and Robotics Toolbox.

Run from the repository root after ``pip install ".[test]"``:

    python bench/bench_model.py [--states N] [--repeats R]

Everything runs in this one process on the same seeded states (q uniform in
armduet's joint ranges, qd within +-2 rad/s, qdd within +-5 rad/s^2). Each
figure is the best of R runs (time.perf_counter), divided by the number of
states, in microseconds per state.

- armduet batch: one call on all N states (the intended way from Python).
- armduet per call: a Python loop of single-state calls, for a like-for-like
  comparison with the peers.
- pinocchio per call: a Python loop (pinocchio has no batch API); its model is
  built from armduet's parameters as in tests/test_crosscheck.py. FK is
  framesForwardKinematics (all frames, hand included), the Jacobian
  computeFrameJacobian(LOCAL_WORLD_ALIGNED), which does its own FK. pinocchio
  has no analytic inverse kinematics.
- Robotics Toolbox per call: rtb.models.DH.Puma560, its fkine, jacob0, rne,
  inertia; IK is ikine_a, which returns one configuration per call, so the
  "all 8 branches" figure is the sum over its eight configuration strings.
  "rtb batch" is rne and fkine given all states at once (rne then loops in C).
  The toolbox is slow per call, so it runs on a subset of the states.

The ratios are peer / armduet batch: above 1 means armduet is faster.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

import armduet

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from test_crosscheck import pinocchio_model

RTB_CONFIGS = [a + e + w for a in "lr" for e in "ud" for w in "nf"]


def best_seconds(fn: Callable[[], object], repeats: int) -> float:
    fn()  # warm-up
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def per_state_us(fn: Callable[[], object], states: int, repeats: int) -> float:
    return best_seconds(fn, repeats) / states * 1e6


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--states", type=int, default=10_000, help="states per armduet batch call (default 10,000)"
    )
    parser.add_argument(
        "--repeats", type=int, default=7, help="runs per figure; the best is kept (default 7)"
    )
    parser.add_argument(
        "--peer-states", type=int, default=1000, help="states for the per-call loops (default 1,000)"
    )
    parser.add_argument(
        "--rtb-states", type=int, default=200, help="states for Robotics Toolbox's loops (default 200)"
    )
    args = parser.parse_args()

    import pinocchio as pin
    import roboticstoolbox as rtb

    robot = armduet.Puma560()
    rng = np.random.default_rng(20261213)
    lim = robot.joint_limits
    n = args.states
    q = rng.uniform(lim[:, 0], lim[:, 1], size=(n, 6))
    qd = rng.uniform(-2.0, 2.0, size=(n, 6))
    qdd = rng.uniform(-5.0, 5.0, size=(n, 6))
    poses = robot.fk(q)
    reps = args.repeats
    n_peer = min(args.peer_states, n)
    n_rtb = min(args.rtb_states, n)
    n_ik_rtb = max(1, n_rtb // 4)

    # --- armduet, batch and per call -------------------------------------
    batch = {
        "fk": per_state_us(lambda: robot.fk(q), n, reps),
        "ik_branches": per_state_us(lambda: robot.ik_branches(poses), n, reps),
        "jacobian": per_state_us(lambda: robot.jacobian(q), n, reps),
        "inverse_dynamics": per_state_us(lambda: robot.inverse_dynamics(q, qd, qdd), n, reps),
        "mass_matrix": per_state_us(lambda: robot.mass_matrix(q), n, reps),
    }
    qs, qds, qdds, ps = q[:n_peer], qd[:n_peer], qdd[:n_peer], poses[:n_peer]
    single = {
        "fk": per_state_us(lambda: [robot.fk(x) for x in qs], n_peer, reps),
        "ik_branches": per_state_us(lambda: [robot.ik_branches(p) for p in ps], n_peer, reps),
        "jacobian": per_state_us(lambda: [robot.jacobian(x) for x in qs], n_peer, reps),
        "inverse_dynamics": per_state_us(
            lambda: [robot.inverse_dynamics(a, b, c) for a, b, c in zip(qs, qds, qdds)], n_peer, reps
        ),
        "mass_matrix": per_state_us(lambda: [robot.mass_matrix(x) for x in qs], n_peer, reps),
    }

    # --- pinocchio, per call ----------------------------------------------
    model, hand = pinocchio_model(robot)
    data = model.createData()
    world = pin.LOCAL_WORLD_ALIGNED

    def pin_fk() -> None:
        for x in qs:
            pin.framesForwardKinematics(model, data, x)
            data.oMf[hand].homogeneous

    pinocchio = {
        "fk": per_state_us(pin_fk, n_peer, reps),
        "ik_branches": None,
        "jacobian": per_state_us(
            lambda: [pin.computeFrameJacobian(model, data, x, hand, world) for x in qs], n_peer, reps
        ),
        "inverse_dynamics": per_state_us(
            lambda: [pin.rnea(model, data, a, b, c) for a, b, c in zip(qs, qds, qdds)], n_peer, reps
        ),
        "mass_matrix": per_state_us(lambda: [pin.crba(model, data, x) for x in qs], n_peer, reps),
    }

    # --- Robotics Toolbox, per call and batch -----------------------------
    tb = rtb.models.DH.Puma560()
    offset = np.radians([0.0, 180.0, -180.0, 0.0, 0.0, 0.0])  # its joint zero, see test_crosscheck
    qt, qdt, qddt = q[:n_rtb] + offset, qd[:n_rtb], qdd[:n_rtb]
    tb_poses = [tb.fkine(x) for x in qt[:n_ik_rtb]]

    def rtb_ik_all() -> None:
        for t in tb_poses:
            for c in RTB_CONFIGS:
                tb.ikine_a(t, c)

    toolbox = {
        "fk": per_state_us(lambda: [tb.fkine(x) for x in qt], n_rtb, reps),
        "ik_branches": per_state_us(rtb_ik_all, n_ik_rtb, reps),
        "jacobian": per_state_us(lambda: [tb.jacob0(x) for x in qt], n_rtb, reps),
        "inverse_dynamics": per_state_us(
            lambda: [tb.rne(a, b, c) for a, b, c in zip(qt, qdt, qddt)], n_rtb, reps
        ),
        "mass_matrix": per_state_us(lambda: [tb.inertia(x) for x in qt], n_rtb, reps),
    }
    q_all = q + offset
    toolbox_batch = {
        "fk": per_state_us(lambda: tb.fkine(q_all[:n_peer]), n_peer, reps),
        "inverse_dynamics": per_state_us(lambda: tb.rne(q_all, qd, qdd), n, reps),
    }

    # --- report -------------------------------------------------------------
    print(f"machine: {os.cpu_count()} CPUs, {cpu_model()}; Python {platform.python_version()}")
    print(
        f"armduet {armduet.__version__}, pinocchio {pin.__version__}, roboticstoolbox {rtb.__version__}, "
        f"numpy {np.__version__}; OPENBLAS_CORETYPE={os.environ.get('OPENBLAS_CORETYPE', '(unset)')}"
    )
    print(
        f"states: armduet batch {n}, per-call loops {n_peer}, toolbox {n_rtb} "
        f"(its IK {n_ik_rtb} poses x 8 configurations); best of {reps} runs; us per state"
    )
    labels = {
        "fk": "FK (hand pose)",
        "ik_branches": "IK, all 8 branches",
        "jacobian": "Jacobian (6x6)",
        "inverse_dynamics": "inverse dynamics (RNE)",
        "mass_matrix": "mass matrix",
    }
    head = (
        f"{'operation':<24}{'armduet batch':>14}{'armduet call':>14}{'pinocchio':>11}{'pin/ad':>8}"
        f"{'rtb call':>11}{'rtb/ad':>9}{'rtb batch':>11}{'rtbB/ad':>9}"
    )
    print(head)
    print("-" * len(head))

    def cell(v: float | None, width: int, fmt: str = ".3f") -> str:
        return f"{'n/a':>{width}}" if v is None else f"{v:>{width}{fmt}}"

    for key, label in labels.items():
        b = batch[key]
        p, t, tb_b = pinocchio[key], toolbox[key], toolbox_batch.get(key)
        print(
            f"{label:<24}{b:>14.3f}{single[key]:>14.3f}{cell(p, 11, '.2f')}"
            f"{cell(None if p is None else p / b, 8, '.1f')}{cell(t, 11, '.1f')}{cell(t / b, 9, '.0f')}"
            f"{cell(tb_b, 11, '.2f')}{cell(None if tb_b is None else tb_b / b, 9, '.1f')}"
        )
    print("pin/ad, rtb/ad, rtbB/ad: peer time / armduet batch time (above 1: armduet is faster).")

    # --- every built-in arm beside pinocchio built from the same URDF --------
    import tempfile

    print()
    print(
        "built-in arms (general chain; pinocchio reads armduet's URDF export of the same arm), us per state"
    )
    head = f"{'arm':<16}{'op':<10}{'armduet batch':>14}{'pinocchio':>11}{'pin/ad':>8}"
    print(head)
    print("-" * len(head))
    for name in armduet.arm_names():
        arm = armduet.arm(name)
        lim = np.clip(arm.joint_limits, -np.pi, np.pi)
        qa = rng.uniform(lim[:, 0], lim[:, 1], size=(n, 6))
        with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as fh:
            fh.write(arm.to_urdf())
        pm = pin.buildModelFromUrdf(fh.name)
        pm.armature[:] = arm.reflected_inertias
        pd = pm.createData()
        tool = pm.getFrameId("tool0")
        qa_s, qd_s, qdd_s = qa[:n_peer], qd[:n_peer], qdd[:n_peer]
        pa = arm.fk(qa)

        def pin_fk_arm() -> None:
            for x in qa_s:
                pin.framesForwardKinematics(pm, pd, x)
                pd.oMf[tool].homogeneous

        rows = {
            "fk": (per_state_us(lambda: arm.fk(qa), n, reps), per_state_us(pin_fk_arm, n_peer, reps)),
            "RNE": (
                per_state_us(lambda: arm.inverse_dynamics(qa, qd, qdd), n, reps),
                per_state_us(
                    lambda: [pin.rnea(pm, pd, a, b, c) for a, b, c in zip(qa_s, qd_s, qdd_s)], n_peer, reps
                ),
            ),
            "M (CRBA)": (
                per_state_us(lambda: arm.mass_matrix(qa), n, reps),
                per_state_us(lambda: [pin.crba(pm, pd, x) for x in qa_s], n_peer, reps),
            ),
            "IK all": (per_state_us(lambda: arm.ik_branches(pa), n, reps), None),
        }
        for op, (a, b) in rows.items():
            print(
                f"{name:<16}{op:<10}{a:>14.3f}{cell(b, 11, '.2f')}{cell(None if b is None else b / a, 8, '.1f')}"
            )


if __name__ == "__main__":
    main()
