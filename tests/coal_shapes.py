"""Helpers of the collision tests against coal (the collision library of
Pinocchio, PyPI ``coal``): seeded random shapes, the same shapes in coal, and
the tolerance of the comparison. Importing it skips the module when coal is
not installed."""

from __future__ import annotations

import os

import numpy as np
import pytest

coal = pytest.importorskip("coal")


PAIRS = int(os.environ.get("ARMDUET_COLLIDE_PAIRS", "10000"))

# Both sides compute the same closed forms in f64 (coal: its specialised
# capsule-capsule, sphere-box, capsule-half-space and box-capsule routines,
# and GJK on the segment core for the rest, with its tolerance set to 1e-12
# below): they agree to ~1e-15 m on metre-scale inputs. 1e-9 m (the issue's
# figure) leaves six orders of magnitude for GJK's termination and is still
# a thousand times below any clearance a cell would ask for.
TOL = 1e-9


# ---------------------------------------------------------------- random shapes


def unit(rng: np.random.Generator, n: int) -> np.ndarray:
    v = rng.normal(size=(n, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


def rotations(rng: np.random.Generator, n: int) -> np.ndarray:
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], axis=1),
            np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], axis=1),
            np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], axis=1),
        ],
        axis=1,
    )


def random_capsules(rng: np.random.Generator, n: int, spheres: bool = False):
    """Axis ends (n, 3) x 2 and radii: lengths up to 0.6 m (a tenth of zero length), radii 1 mm to 0.15 m."""
    a0 = rng.uniform(-0.5, 0.5, size=(n, 3))
    length = rng.uniform(0.0, 0.6, size=n)
    length[rng.random(n) < 0.1] = 0.0
    if spheres:
        length[:] = 0.0
    a1 = a0 + unit(rng, n) * length[:, None]
    return a0, a1, rng.uniform(0.001, 0.15, size=n)


def coal_capsule(a0: np.ndarray, a1: np.ndarray, r: float):
    """coal's Capsule lies along its local z, centred; zero length is a coal Sphere."""
    d = a1 - a0
    length = float(np.linalg.norm(d))
    t = coal.Transform3s()
    t.setTranslation((a0 + a1) / 2)
    if length == 0.0:
        return coal.Sphere(r), t
    z = d / length
    x = np.cross(z, [1.0, 0.0, 0.0] if abs(z[0]) < 0.9 else [0.0, 1.0, 0.0])
    x /= np.linalg.norm(x)
    t.setRotation(np.column_stack([x, np.cross(z, x), z]))
    return coal.Capsule(r, length), t


def _request():
    req = coal.DistanceRequest()
    req.gjk_tolerance = 1e-12
    req.epa_tolerance = 1e-12
    req.gjk_max_iterations = 1000
    req.epa_max_iterations = 1000
    req.enable_signed_distance = True
    return req


REQUEST = _request()


def coal_distances(pairs) -> np.ndarray:
    out = np.empty(len(pairs))
    res = coal.DistanceResult()
    for i, (s1, t1, s2, t2) in enumerate(pairs):
        res.clear()
        out[i] = coal.distance(s1, t1, s2, t2, REQUEST, res)
    return out


def identity() -> coal.Transform3s:
    return coal.Transform3s()


def report(kind: str, ours: np.ndarray, theirs: np.ndarray) -> float:
    err = np.abs(ours - theirs)
    print(
        f"{kind}: {len(ours)} pairs, {np.sum(ours < 0)} overlapping, max |armduet - coal| = {err.max():.2e} m"
    )
    return float(err.max())
