"""Collision-geometry timings through Python, in one process: armduet's
wrist-sphere detection per sphere pair beside the Coal collision library
(PyPI ``coal``, Python bindings of Coal, the successor of hpp-fcl) doing
sphere-sphere distance queries on the same pairs, and armduet's collision map
for about 200 set points; then whole arms: the exact capsule,
sphere, box and half-space distances on arrays beside Coal's, and the
whole-arm distance of two PUMA 560s (six capsules each) per state pair
beside Pinocchio + Coal (``pin.computeDistances``: forward kinematics and
all 36 capsule pairs in one C++ call).

    python bench/bench_collide.py [--repeats N] [--arms-only]

Inputs follow the core bench (``crates/armduet-core/benches/collide.rs``):
two straight-line trajectories with a smooth accelerate/decelerate law,
wrist spheres 0.1 m each. Each case runs once to warm up, then ``repeats``
timed runs; the table gives the median and the best run (the least disturbed
by other processes) per unit.

What is timed, per case:

- armduet ``detect_spheres``: one call for the whole pair of tracks (numpy in,
  dict of numpy arrays out); per pair = call time / grid instants.
- armduet ``detect_swept``: the same, per sub-interval between instants.
- coal ``distance`` loop: per pair, ``setTranslation`` on both transforms and
  one ``coal.distance(s1, T1, s2, T2, request, result)`` call, which is how a
  Python user drives Coal over a trajectory (it has no batch API for this).
- coal ``ComputeDistance`` loop: the same with the pre-built distance functor
  (Coal's fastest per-call path).
- numpy: ``np.linalg.norm(a - b, axis=1)`` on pre-aligned arrays (same
  period only), as a floor for a vectorised instant-only check.
"""

from __future__ import annotations

import argparse
import platform
import sys
from collections.abc import Callable

import numpy as np
from bench_collide_arms import whole_arms
from timing import timed

import armduet
from armduet import collision as col

RADIUS = 0.1


def straight(a: np.ndarray, b: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    u = np.linspace(0.0, 1.0, n)
    lam = u * u * (3.0 - 2.0 * u)
    return a + (b - a) * lam[:, None], lam * np.linalg.norm(b - a)


def coal_setup():
    try:
        import coal
    except ImportError as e:  # pragma: no cover - reported, not hidden
        return None, f"coal not importable: {e}"
    return coal, getattr(coal, "__version__", "?")


def coal_distance_loop(coal, pa: np.ndarray, pb: np.ndarray) -> Callable[[], np.ndarray]:
    s1, s2 = coal.Sphere(RADIUS), coal.Sphere(RADIUS)
    t1, t2 = coal.Transform3s(), coal.Transform3s()
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    n = len(pa)

    def run() -> np.ndarray:
        out = np.empty(n)
        for i in range(n):
            t1.setTranslation(pa[i])
            t2.setTranslation(pb[i])
            res.clear()
            out[i] = coal.distance(s1, t1, s2, t2, req, res)
        return out

    return run


def coal_functor_loop(coal, pa: np.ndarray, pb: np.ndarray) -> Callable[[], np.ndarray]:
    s1, s2 = coal.Sphere(RADIUS), coal.Sphere(RADIUS)
    fn = coal.ComputeDistance(s1, s2)
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    t1s, t2s = [], []
    for p, q in zip(pa, pb):
        t1, t2 = coal.Transform3s(), coal.Transform3s()
        t1.setTranslation(p)
        t2.setTranslation(q)
        t1s.append(t1)
        t2s.append(t2)
    n = len(pa)

    def run() -> np.ndarray:
        out = np.empty(n)
        for i in range(n):
            res.clear()
            out[i] = fn(t1s[i], t2s[i], req, res)
        return out

    return run


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=200)
    ap.add_argument("--arms-only", action="store_true", help="only the whole-arm cases")
    args = ap.parse_args()
    reps = args.repeats
    if args.arms_only:
        return whole_arms(reps)

    coal, coal_version = coal_setup()
    print(
        f"armduet {armduet.__version__}, coal {coal_version}, numpy {np.__version__}, Python {sys.version.split()[0]}"
    )
    print(f"{platform.machine()} {platform.processor() or platform.platform()}, {reps} timed runs per case")
    print()

    rows: list[tuple[str, str, float, float, float]] = []  # case, unit, per, median, best

    def add(case: str, per: float, f: Callable[[], object], unit: str = "ns", r: int = reps) -> float:
        med, best = timed(r, f)
        rows.append((case, unit, per, med, best))
        return med / per

    results: dict[str, float] = {}
    for n in (200, 10_000):
        pa, _ = straight(np.array([-0.5, 0.3, 0.4]), np.array([0.5, 0.7, 0.35]), n)
        pb, _ = straight(np.array([0.4, -0.2, 0.3]), np.array([0.0, 0.8, 0.45]), n)
        r = reps if n <= 200 else max(5, reps // 20)
        det = col.detect_spheres(pa, 0.01, 0.0, pb, 0.01, 0.0, RADIUS, RADIUS)
        g = len(det["times"])
        assert g == n
        results[f"armduet_{n}"] = add(
            f"armduet detect_spheres, {n} x {n} samples, same period (per pair)",
            g,
            lambda: col.detect_spheres(pa, 0.01, 0.0, pb, 0.01, 0.0, RADIUS, RADIUS),
            r=r,
        )
        g2 = len(col.detect_spheres(pa, 0.01, 0.0, pb, 0.013, 0.004, RADIUS, RADIUS)["times"])
        add(
            f"armduet detect_spheres, {n} x {n}, 10 ms vs 13 ms + 4 ms (per pair, {g2} instants)",
            g2,
            lambda: col.detect_spheres(pa, 0.01, 0.0, pb, 0.013, 0.004, RADIUS, RADIUS),
            r=r,
        )
        add(
            f"armduet detect_swept, {n} x {n}, same period (per sub-interval)",
            g - 1,
            lambda: col.detect_swept(pa, 0.01, 0.0, pb, 0.01, 0.0, RADIUS, RADIUS, 1e-4, 1e-4),
            r=r,
        )
        add(f"numpy norm(a - b), {n} pairs (per pair)", n, lambda: np.linalg.norm(pa - pb, axis=1), r=r)
        if coal is not None:
            loop = coal_distance_loop(coal, pa, pb)
            functor = coal_functor_loop(coal, pa, pb)
            # Same answers: coal's distance is centre distance - r1 - r2 while
            # separated (it reports penetration as a negative value).
            want = det["distances"] - 2 * RADIUS
            got = loop()
            sep = want > 0
            assert np.allclose(got[sep], want[sep], atol=1e-9), "coal and armduet disagree"
            assert np.allclose(functor()[sep], want[sep], atol=1e-9)
            rc = max(3, r // 10)
            results[f"coal_{n}"] = add(f"coal distance() loop, {n} pairs (per pair)", n, loop, r=rc)
            results[f"coalf_{n}"] = add(f"coal ComputeDistance loop, {n} pairs (per pair)", n, functor, r=rc)

    # The collision map, ~200 set points (Section 4.3.3), through Python.
    c1, _ = straight(np.array([-0.1, 0.3, 0.4]), np.array([0.5, 0.7, 0.35]), 200)
    _, s2 = straight(np.array([0.4, 0.2, 0.3]), np.array([0.0, 0.8, 0.45]), 200)
    line2 = np.array([[0.4, 0.2, 0.3], [0.0, 0.8, 0.45]])
    zig = np.array(
        [
            [0.4, 0.2, 0.3],
            [0.3, 0.4, 0.35],
            [0.25, 0.5, 0.4],
            [0.15, 0.6, 0.38],
            [0.05, 0.7, 0.42],
            [0.0, 0.8, 0.45],
        ]
    )
    cmap = col.collision_map(c1, line2, 0.2)
    chk = cmap.check_curve(s2)
    info = f"{len(cmap)} intervals, {len(cmap.regions)} region(s), {len(chk['contacts'])} curve contacts"
    add(
        "armduet collision_map, 200 set points vs a line",
        1,
        lambda: col.collision_map(c1, line2, 0.2),
        unit="us",
    )
    add(
        "armduet collision_map + check_curve, 200 vs 200",
        1,
        lambda: col.collision_map(c1, line2, 0.2).check_curve(s2),
        unit="us",
    )
    add(
        "armduet collision_map + intervals + windows arrays",
        1,
        lambda: (lambda m: (m.intervals, m.windows))(col.collision_map(c1, line2, 0.2)),
        unit="us",
    )
    add(
        "armduet collision_map, 200 set points vs 5 segments",
        1,
        lambda: col.collision_map(c1, zig, 0.2),
        unit="us",
    )
    add("armduet CollisionMap.to_dict (JSON-ready)", 1, lambda: cmap.to_dict(), unit="us")
    add(
        "armduet stationary_detour, Measure (1), d = 5 mm",
        1,
        lambda: col.stationary_detour(
            [-0.5, 0.5, 0.4], [0.5, 0.5, 0.4], [0.0, 0.55, 0.42], 0.2, "curve", 0.005
        ),
        unit="us",
    )

    w = max(len(r[0]) for r in rows)
    print(f"{'case':<{w}}  {'median':>12}  {'best':>12}")
    for case, unit, per, med, best in rows:
        s = 1e9 if unit == "ns" else 1e6
        print(f"{case:<{w}}  {med / per * s:>9.2f} {unit}  {best / per * s:>9.2f} {unit}")
    print(f"\nmap of 200 x 200: {info}")
    if coal is not None:
        print("\nratio per sphere pair (coal / armduet detect_spheres, medians):")
        for n in (200, 10_000):
            a = results[f"armduet_{n}"]
            print(
                f"  {n:>6} pairs: coal distance() {results[f'coal_{n}'] / a:8.1f}x   "
                f"coal ComputeDistance {results[f'coalf_{n}'] / a:8.1f}x"
            )
    else:
        print(f"\ncoal: {coal_version}")
    print()
    return whole_arms(reps)


if __name__ == "__main__":
    raise SystemExit(main())
