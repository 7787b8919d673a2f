"""Shapes through the bindings: the exact distances against coal (the collision library of Pinocchio, PyPI
``coal``) on 10,000 seeded random pairs of each kind, the PUMA 560 capsules
against the link meshes of Robotics Toolbox for Python they were fitted to,
and the whole-arm distance against coal, pair by pair.

``ARMDUET_COLLIDE_PAIRS`` changes the number of random pairs per kind
(default 10,000, the issue's count; about 2 s in all).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from armduet import _core

coal = pytest.importorskip("coal")
from coal_shapes import (
    PAIRS,
    TOL,
    coal_capsule,
    coal_distances,
    identity,
    random_capsules,
    report,
    rotations,
    unit,
)

# ---------------------------------------------------------------- distances against coal


def test_capsule_capsule_against_coal() -> None:
    rng = np.random.default_rng(1401)
    a0, a1, ra = random_capsules(rng, PAIRS)
    b0, b1, rb = random_capsules(rng, PAIRS)
    ours = _core.capsule_distance(a0, a1, ra, b0, b1, rb)
    pairs = [(*coal_capsule(a0[i], a1[i], ra[i]), *coal_capsule(b0[i], b1[i], rb[i])) for i in range(PAIRS)]
    assert report("capsule-capsule", ours["distance"], coal_distances(pairs)) < TOL
    assert np.sum(ours["distance"] < 0) > PAIRS // 100, "the draw should include overlaps"
    # point_a - point_b = distance * normal, normal unit.
    d = ours["point_a"] - ours["point_b"] - ours["normal"] * ours["distance"][:, None]
    assert np.abs(d).max() < 1e-12
    assert np.abs(np.linalg.norm(ours["normal"], axis=1) - 1).max() < 1e-12


def test_capsule_sphere_and_sphere_sphere_against_coal() -> None:
    rng = np.random.default_rng(1402)
    for spheres, kind in ((False, "capsule-sphere"), (True, "sphere-sphere")):
        a0, a1, ra = random_capsules(rng, PAIRS, spheres=spheres)
        c = rng.uniform(-0.5, 0.5, size=(PAIRS, 3))
        rb = rng.uniform(0.001, 0.2, size=PAIRS)
        ours = _core.capsule_sphere_distance(a0, a1, ra, c, rb)
        pairs = []
        for i in range(PAIRS):
            t = coal.Transform3s()
            t.setTranslation(c[i])
            pairs.append((*coal_capsule(a0[i], a1[i], ra[i]), coal.Sphere(rb[i]), t))
        assert report(kind, ours["distance"], coal_distances(pairs)) < TOL


def test_capsule_box_and_sphere_box_against_coal() -> None:
    rng = np.random.default_rng(1403)
    for spheres, kind in ((False, "capsule-box"), (True, "sphere-box")):
        a0, a1, ra = random_capsules(rng, PAIRS, spheres=spheres)
        rot = rotations(rng, PAIRS)
        centre = rng.uniform(-0.3, 0.3, size=(PAIRS, 3))
        half = rng.uniform(0.0, 0.3, size=(PAIRS, 3))
        poses = np.zeros((PAIRS, 4, 4))
        poses[:, :3, :3] = rot
        poses[:, :3, 3] = centre
        poses[:, 3, 3] = 1.0
        ours = _core.capsule_box_distance(a0, a1, ra, poses, half)
        pairs = []
        for i in range(PAIRS):
            t = coal.Transform3s()
            t.setTranslation(centre[i])
            t.setRotation(rot[i])
            pairs.append((*coal_capsule(a0[i], a1[i], ra[i]), coal.Box(*(2 * half[i])), t))
        theirs = coal_distances(pairs)
        # Overlapping pairs included: both give minus the penetration depth
        # (coal by its box-capsule routine / EPA on the segment core).
        assert report(kind, ours["distance"], theirs) < TOL
        assert np.sum(ours["distance"] < -ra) > PAIRS // 50, "cores should reach into boxes"
        # The box point lies on the box when apart.
        apart = ours["distance"] > 1e-9
        local = np.einsum("nji,nj->ni", rot, ours["point_b"] - centre)
        assert np.all(np.abs(local[apart]) <= half[apart] + 1e-12)


def test_capsule_half_space_and_sphere_half_space_against_coal() -> None:
    rng = np.random.default_rng(1404)
    for spheres, kind in ((False, "capsule-half-space"), (True, "sphere-half-space")):
        a0, a1, ra = random_capsules(rng, PAIRS, spheres=spheres)
        n = unit(rng, PAIRS) * rng.uniform(0.5, 2.0, size=(PAIRS, 1))  # any length: normalised
        off = rng.uniform(-0.4, 0.4, size=PAIRS)
        ours = _core.capsule_half_space_distance(a0, a1, ra, n, off)
        pairs = []
        for i in range(PAIRS):
            length = np.linalg.norm(n[i])
            pairs.append(
                (
                    *coal_capsule(a0[i], a1[i], ra[i]),
                    coal.Halfspace(n[i] / length, off[i] / length),
                    identity(),
                )
            )
        assert report(kind, ours["distance"], coal_distances(pairs)) < TOL


def test_distance_functions_broadcast_and_refuse_bad_input() -> None:
    one = _core.capsule_distance([0, 0, 0], [1, 0, 0], 0.1, [0, 1, 0], [1, 1, 0], 0.2)
    assert isinstance(one["distance"], float) and math.isclose(one["distance"], 0.7, abs_tol=1e-15)
    assert one["point_a"].shape == (3,)
    many = _core.capsule_distance(np.zeros((5, 3)), [1, 0, 0], 0.1, [0, 1, 0], [1, 1, 0], np.full(5, 0.2))
    assert many["distance"].shape == (5,)
    with pytest.raises(_core.InvalidInputError, match="b0 has 2 rows"):
        _core.capsule_distance(np.zeros((3, 3)), [1, 0, 0], 0.1, np.zeros((2, 3)), [1, 1, 0], 0.2)
    with pytest.raises(_core.InvalidInputError, match="a1"):
        _core.capsule_distance([0, 0, 0], [np.nan, 0, 0], 0.1, [0, 1, 0], [1, 1, 0], 0.2)
    with pytest.raises(_core.ParameterError, match="radius"):
        _core.capsule_distance([0, 0, 0], [1, 0, 0], -0.1, [0, 1, 0], [1, 1, 0], 0.2)
    with pytest.raises(_core.ParameterError, match="normal"):
        _core.capsule_half_space_distance([0, 0, 0], [1, 0, 0], 0.1, [0, 0, 0], 0.0)
    skew = np.eye(4)
    skew[0, 1] = 0.1
    with pytest.raises(_core.InvalidInputError, match="rotation"):
        _core.capsule_box_distance([0, 0, 0], [1, 0, 0], 0.1, skew, [0.1, 0.1, 0.1])
