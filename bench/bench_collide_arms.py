"""Whole arms through Python, in one process: the exact capsule, sphere, box
and half-space distances on arrays beside Coal's, and the whole-arm distance
of two PUMA 560s (six capsules each) per state pair beside Pinocchio + Coal
(``pin.computeDistances``: forward kinematics and all 36 capsule pairs in one
C++ call). ``python bench/bench_collide.py --arms-only`` runs the same.

    python bench/bench_collide_arms.py [--repeats N]
"""

from __future__ import annotations

import argparse
from collections.abc import Callable

import numpy as np
from timing import timed

import armduet

A2, D2, A3, D4, D6 = 0.432, 0.1485, -0.02032, 0.432, 0.0585  # thesis Appendix A
DH_TABLE = [
    (0.0, -np.pi / 2, 0.0),
    (A2, 0.0, D2),
    (A3, np.pi / 2, 0.0),
    (0.0, -np.pi / 2, D4),
    (0.0, np.pi / 2, 0.0),
    (0.0, 0.0, D6),
]


def dh_frames(q: np.ndarray) -> np.ndarray:
    """Frames 0..6 (N, 7, 4, 4) of the Appendix A chain at joint vectors q (N, 6), vectorised in numpy."""
    n = len(q)
    out = np.zeros((n, 7, 4, 4))
    out[:, 0] = np.eye(4)
    for i, (a, alpha, d) in enumerate(DH_TABLE):
        ct, st = np.cos(q[:, i]), np.sin(q[:, i])
        ca, sa = np.cos(alpha), np.sin(alpha)
        m = np.zeros((n, 4, 4))
        m[:, 0, 0], m[:, 0, 1], m[:, 0, 2], m[:, 0, 3] = ct, -st * ca, st * sa, a * ct
        m[:, 1, 0], m[:, 1, 1], m[:, 1, 2], m[:, 1, 3] = st, ct * ca, -ct * sa, a * st
        m[:, 2, 1], m[:, 2, 2], m[:, 2, 3] = sa, ca, d
        m[:, 3, 3] = 1.0
        out[:, i + 1] = out[:, i] @ m
    return out


def capsule_frame(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """Rotation taking z to the axis a-b, its midpoint, its length (coal's capsules lie along z)."""
    d = b - a
    length = float(np.linalg.norm(d))
    if length == 0.0:
        return np.eye(3), (a + b) / 2, 0.0
    z = d / length
    x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z]), (a + b) / 2, length


def pinocchio_two_pumas(pin, coal, parts: list[dict], base_b: np.ndarray):
    """Two thesis PUMAs in one Pinocchio model (12 revolute joints), each link carrying armduet's capsule as
    a Coal capsule, and the 36 pairs between the arms: forward kinematics and every distance in one call."""
    model = pin.Model()
    gmodel = pin.GeometryModel()
    ids: list[list[int]] = [[], []]
    for arm, base in enumerate((np.eye(4), base_b)):
        parent, placement = 0, pin.SE3(base[:3, :3], base[:3, 3])
        for i, (a, alpha, d) in enumerate(DH_TABLE):
            joint = model.addJoint(parent, pin.JointModelRZ(), placement, f"arm{arm}_joint{i + 1}")
            ca, sa = np.cos(alpha), np.sin(alpha)
            tail = pin.SE3(np.array([[1.0, 0, 0], [0, ca, -sa], [0, sa, ca]]), np.array([a, 0.0, d]))
            for k, part in enumerate(parts):
                if part["frame"] != i + 1:
                    continue
                rot, mid, length = capsule_frame(np.asarray(part["a"]), np.asarray(part["b"]))
                shape = coal.Capsule(part["radius"], length)
                local = tail * pin.SE3(rot, mid)
                ids[arm].append(
                    gmodel.addGeometryObject(pin.GeometryObject(f"arm{arm}_part{k}", joint, local, shape))
                )
            parent, placement = joint, tail
    for i in ids[0]:
        for j in ids[1]:
            gmodel.addCollisionPair(pin.CollisionPair(i, j))
    return model, model.createData(), gmodel, pin.GeometryData(gmodel)


def whole_arms(reps: int) -> int:
    from armduet import _core

    try:
        import coal
    except ImportError as e:  # pragma: no cover - reported, not hidden
        print(f"whole arms: coal not importable ({e}); skipped")
        return 0
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
    print(
        f"whole arms: armduet {armduet.__version__}, coal {getattr(coal, '__version__', '?')}, "
        f"pinocchio {getattr(pin, '__version__', 'not installed')}"
    )
    rows: list[tuple[str, float, float]] = []  # case, ns per item (median), best

    def add(case: str, per: int, f: Callable[[], object], r: int) -> float:
        med, best = timed(r, f)
        rows.append((case, med / per * 1e9, best / per * 1e9))
        return med / per * 1e9

    rng = np.random.default_rng(14)
    n = 10_000
    a0 = rng.uniform(-0.5, 0.5, size=(n, 3))
    a1 = a0 + rng.normal(size=(n, 3)) * 0.2
    b0 = rng.uniform(-0.5, 0.5, size=(n, 3))
    b1 = b0 + rng.normal(size=(n, 3)) * 0.2
    ra, rb = rng.uniform(0.01, 0.1, size=n), rng.uniform(0.01, 0.1, size=n)
    r_small = max(3, reps // 20)
    ours = add(
        "armduet capsule_distance, 10,000 pairs (per pair)",
        n,
        lambda: _core.capsule_distance(a0, a1, ra, b0, b1, rb),
        r_small,
    )
    shapes = []
    for i in range(n):
        ta, tb = coal.Transform3s(), coal.Transform3s()
        rot, mid, length = capsule_frame(a0[i], a1[i])
        ta.setRotation(rot)
        ta.setTranslation(mid)
        sa = coal.Capsule(ra[i], length)
        rot, mid, length = capsule_frame(b0[i], b1[i])
        tb.setRotation(rot)
        tb.setTranslation(mid)
        shapes.append((sa, ta, coal.Capsule(rb[i], length), tb))
    req = coal.DistanceRequest()
    res = coal.DistanceResult()

    def coal_loop() -> np.ndarray:
        out = np.empty(n)
        for i, (s1, t1, s2, t2) in enumerate(shapes):
            res.clear()
            out[i] = coal.distance(s1, t1, s2, t2, req, res)
        return out

    functors = [coal.ComputeDistance(s1, s2) for s1, _, s2, _ in shapes]

    def coal_functors() -> np.ndarray:
        out = np.empty(n)
        for i, (f, (_, t1, _, t2)) in enumerate(zip(functors, shapes)):
            res.clear()
            out[i] = f(t1, t2, req, res)
        return out

    assert np.abs(coal_loop() - _core.capsule_distance(a0, a1, ra, b0, b1, rb)["distance"]).max() < 1e-9
    theirs = add("coal distance() loop, 10,000 capsule pairs (per pair)", n, coal_loop, 3)
    theirs_f = add("coal ComputeDistance loop, 10,000 capsule pairs (per pair)", n, coal_functors, 3)

    # Box and half-space on arrays (armduet only; coal as above per call).
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, 3] = rng.uniform(-0.3, 0.3, size=(n, 3))
    half = rng.uniform(0.05, 0.3, size=(n, 3))
    add(
        "armduet capsule_box_distance, 10,000 pairs (per pair)",
        n,
        lambda: _core.capsule_box_distance(a0, a1, ra, poses, half),
        r_small,
    )
    normals = rng.normal(size=(n, 3))
    add(
        "armduet capsule_half_space_distance, 10,000 pairs (per pair)",
        n,
        lambda: _core.capsule_half_space_distance(a0, a1, ra, normals, np.zeros(n)),
        r_small,
    )

    # Two PUMAs, 1,000 state pairs (as the core bench: arm a swings in front of arm b).
    geom = _core.ArmGeometry.puma560()
    base_b = np.eye(4)
    base_b[:3, :3] = np.diag([-1.0, -1.0, 1.0])
    base_b[:3, 3] = [1.3, 0.0, 0.0]
    m = 1000
    lo, hi = [-1.3, -1.0, 0.5, -1, -1, -1], [0.3, 0.0, 2.0, 1, 1, 1]
    qa, qb = rng.uniform(lo, hi, size=(m, 6)), rng.uniform(lo, hi, size=(m, 6))
    fa, fb = dh_frames(qa), dh_frames(qb)
    got = _core.arm_distance(geom, fa, geom, fb, base_b=base_b)
    print(f"  two PUMAs: {m} state pairs, {np.sum(got['distance'] < 0)} colliding")
    fk = add(
        "numpy batch FK of both arms, frames (N, 7, 4, 4) (per state pair)",
        m,
        lambda: (dh_frames(qa), dh_frames(qb)),
        r_small,
    )
    wa = add(
        "armduet arm_distance on given frames, 36 pairs (per state pair)",
        m,
        lambda: _core.arm_distance(geom, fa, geom, fb, base_b=base_b),
        r_small,
    )
    if pin is not None:
        model, data, gmodel, gdata = pinocchio_two_pumas(pin, coal, geom.parts, base_b)
        q12 = np.hstack([qa, qb])

        def pin_min() -> np.ndarray:
            out = np.empty(m)
            for k in range(m):
                pin.computeDistances(model, data, gmodel, gdata, q12[k])
                out[k] = min(r.min_distance for r in gdata.distanceResults)
            return out

        def pin_loop() -> None:
            # The C++ call alone (the minimum over its 36 results read from
            # Python would cost as much again).
            for k in range(m):
                pin.computeDistances(model, data, gmodel, gdata, q12[k])

        ref = pin_min()
        assert np.abs(ref - got["distance"]).max() < 1e-9, np.abs(ref - got["distance"]).max()
        pc = add("pinocchio computeDistances: FK + 36 coal pairs (per state pair)", m, pin_loop, 3)
    w = max(len(r[0]) for r in rows)
    print(f"{'case':<{w}}  {'median':>12}  {'best':>12}")
    for case, med, best in rows:
        print(f"{case:<{w}}  {med:>9.1f} ns  {best:>9.1f} ns")
    print("\nratios (medians):")
    print(
        f"  capsule pair: coal distance() / armduet {theirs / ours:.1f}x, coal ComputeDistance / armduet {theirs_f / ours:.1f}x"
    )
    if pin is not None:
        print(
            f"  whole arms per state pair: pinocchio+coal / armduet (numpy FK + arm_distance) {pc / (fk + wa):.1f}x, "
            f"/ armduet arm_distance alone {pc / wa:.1f}x"
        )
    return 0


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=200)
    raise SystemExit(whole_arms(ap.parse_args().repeats))
