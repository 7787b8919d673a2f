"""Python bindings of the collision geometry (armduet.collision): detection at the servo instants and swept between them, and the chord deviation.
Shapes, closed forms, brute force (helpers in :mod:`collide_helpers`)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from collide_helpers import grid_union, interp_track

from armduet import collision as col

# ---------------------------------------------------------------- detection


def test_detect_spheres_shapes_and_brute_force() -> None:
    rng = np.random.default_rng(4)
    for trial in range(20):
        n_a, n_b = rng.integers(1, 60, size=2)
        t_a, t_b = rng.choice([0.01, 0.014, 0.02, 0.007], size=2)
        s_a, s_b = rng.uniform(-0.1, 0.1, size=2)
        a = np.cumsum(rng.normal(scale=0.02, size=(n_a, 3)), axis=0)
        b = np.cumsum(rng.normal(scale=0.02, size=(n_b, 3)), axis=0) + rng.normal(scale=0.05, size=3)
        r_a, r_b = 0.03, 0.04
        det = col.detect_spheres(a, t_a, s_a, b, t_b, s_b, r_a, r_b)
        times = grid_union(n_a, t_a, s_a, n_b, t_b, s_b)
        g = len(times)
        for key in ("times", "distances", "index_a", "index_b"):
            assert det[key].shape == (g,), key
        np.testing.assert_allclose(det["times"], times, atol=1e-12)
        dist = np.linalg.norm(interp_track(a, t_a, s_a, times) - interp_track(b, t_b, s_b, times), axis=1)
        np.testing.assert_allclose(det["distances"], dist, atol=1e-12)
        assert det["radius_sum"] == pytest.approx(r_a + r_b)
        hit = np.flatnonzero(dist < r_a + r_b)
        assert det["collides"] == (len(hit) > 0)
        if len(hit):
            assert det["first_collision_index"] == hit[0]
            assert det["last_collision_index"] == hit[-1]
            assert det["first_collision_time"] == pytest.approx(times[hit[0]], abs=1e-12)
            assert det["last_collision_time"] == pytest.approx(times[hit[-1]], abs=1e-12)
        else:
            assert det["first_collision_index"] is None and det["first_collision_time"] is None
            assert det["last_collision_index"] is None and det["last_collision_time"] is None
        assert det["min_margin"] == pytest.approx(dist.min() - (r_a + r_b), abs=1e-12)
        assert det["min_margin_time"] == pytest.approx(times[np.argmin(dist)], abs=1e-12)
        own_a = det["index_a"]
        assert own_a.dtype.kind == "i"
        mask = own_a >= 0
        np.testing.assert_allclose(det["times"][mask], s_a + t_a * own_a[mask], atol=1e-12)


def test_swept_finds_collision_between_instants() -> None:
    # Robot A jumps from x = -1 to x = 1 in one 10 ms period past a resting B
    # 5 cm off its line: both instants are far apart, the chord passes within 5 cm.
    a = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    b = np.array([[0.0, 0.05, 0.0]])
    det = col.detect_spheres(a, 0.01, 0.0, b, 0.01, 0.0, 0.1, 0.1)
    assert not det["collides"] and det["min_margin"] > 0.5
    sw = col.detect_swept(a, 0.01, 0.0, b, 0.01, 0.0, 0.1, 0.1)
    assert sw["collides"]
    assert sw["contacts"].shape == (1, 2)
    # |(-1 + 2 tau, -0.05)| < 0.2  <=>  (2 tau - 1)^2 < 0.04 - 0.0025
    half = math.sqrt(0.0375) / 2
    np.testing.assert_allclose(sw["contacts"][0], [0.01 * (0.5 - half), 0.01 * (0.5 + half)], atol=1e-14)
    assert sw["min_distance"] == pytest.approx(0.05, abs=1e-14)
    assert sw["min_distance_time"] == pytest.approx(0.005, abs=1e-14)
    assert sw["clearance"] == pytest.approx(0.2)
    assert sw["min_margin"] == pytest.approx(-0.15, abs=1e-14)
    # The deviations widen the clearance.
    sw2 = col.detect_swept(a, 0.01, 0.0, b, 0.01, 0.0, 0.1, 0.1, 0.01, 0.02)
    assert sw2["clearance"] == pytest.approx(0.23)


def test_swept_agrees_with_fine_sampling() -> None:
    rng = np.random.default_rng(11)
    for _ in range(30):
        a = np.cumsum(rng.normal(scale=0.05, size=(15, 3)), axis=0)
        b = np.cumsum(rng.normal(scale=0.05, size=(11, 3)), axis=0) + rng.normal(scale=0.1, size=3)
        t_a, t_b, s_b = 0.01, 0.013, 0.004
        sw = col.detect_swept(a, t_a, 0.0, b, t_b, s_b, 0.05, 0.05)
        end = max(t_a * 14, s_b + t_b * 10)
        times = np.linspace(0.0, end, 200_001)
        dist = np.linalg.norm(interp_track(a, t_a, 0.0, times) - interp_track(b, t_b, s_b, times), axis=1)
        assert sw["min_distance"] <= dist.min() + 1e-12
        # (sampling misses a V-shaped minimum at a grid corner by up to v dt ~ 1e-5 m)
        assert sw["min_distance"] == pytest.approx(dist.min(), abs=2e-5)
        inside = dist < 0.1
        assert sw["collides"] == bool(inside.any()) or abs(dist.min() - 0.1) < 1e-6
        c = sw["contacts"]
        assert c.ndim == 2 and c.shape[1] == 2
        # Every finely sampled colliding time lies in a reported contact interval.
        for t in times[inside][::97]:
            assert np.any((c[:, 0] - 1e-12 <= t) & (t <= c[:, 1] + 1e-12))


def test_chord_deviation() -> None:
    assert col.chord_deviation(0.01, 8.0) == pytest.approx(1e-4)
    acc = np.array([[3.0, 4.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])
    # max over windows of (|a_i| + |a_i+1| + J T) / 2 = (5 + 1 + 10 * 0.01) / 2
    assert col.chord_deviation_from_samples(0.01, acc, 10.0) == pytest.approx(1e-4 / 8 * 3.05)
    assert col.chord_deviation_from_samples(0.01, acc[:1], 0.0) == pytest.approx(1e-4 / 8 * 5.0)
