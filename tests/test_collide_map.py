"""Python bindings of the collision geometry (armduet.collision): the collision map (Section 4.3.3) against closed forms.
Shapes, closed forms, brute force (helpers in :mod:`collide_helpers`)."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
from collide_helpers import line_sphere_interval

from armduet import collision as col

# ---------------------------------------------------------------- collision map


def expected_map_intervals(centres: np.ndarray, p0: np.ndarray, p1: np.ndarray, radius: float):
    length = np.linalg.norm(p1 - p0)
    out = []
    for k, c in enumerate(centres):
        iv = line_sphere_interval(p0, p1, c, radius)
        if iv is not None:
            out.append((k, iv[0] * length, iv[1] * length))
    return out


def test_map_closed_form_line_past_line() -> None:
    # Robot 2's straight path, 1.2 m, not axis-aligned; robot 1's centre moves
    # on another line that passes 7 cm from it (non-coplanar), 150 instants.
    p0 = np.array([0.1, -0.2, 0.3])
    p1 = np.array([0.9, 0.6, 0.7])
    u = (p1 - p0) / np.linalg.norm(p1 - p0)
    n = np.cross(u, [0.0, 0.0, 1.0])
    n /= np.linalg.norm(n)
    m = np.cross(u, n)
    mid = p0 + 0.45 * (p1 - p0) + 0.07 * n
    v = 0.8 * m + 0.3 * u
    centres = mid + np.linspace(-0.5, 0.5, 150)[:, None] * v
    radius = 0.15
    cmap = col.collision_map(centres, np.stack([p0, p1]), radius)
    assert isinstance(cmap, col.CollisionMap)
    assert cmap.path_length == pytest.approx(np.linalg.norm(p1 - p0), abs=1e-15)
    assert cmap.radius_sum == radius and cmap.steps == 150
    want = expected_map_intervals(centres, p0, p1, radius)
    got = cmap.intervals
    assert got.shape == (len(want), 4) and len(cmap) == len(want)
    assert len(want) > 10
    np.testing.assert_array_equal(got[:, 0], [w[0] for w in want])
    np.testing.assert_allclose(got[:, 1], [w[1] for w in want], atol=1e-9)
    np.testing.assert_allclose(got[:, 2], [w[2] for w in want], atol=1e-9)
    # One region (consecutive instants), and its window bounds every interval.
    assert np.all(got[:, 3] == 0)
    regions = cmap.regions
    assert len(regions) == 1
    r = regions[0]
    assert (r["k_start"], r["k_end"]) == (want[0][0], want[-1][0])
    assert r["length_start"] == pytest.approx(min(w[1] for w in want), abs=1e-9)
    assert r["length_end"] == pytest.approx(max(w[2] for w in want), abs=1e-9)
    assert r["intervals"] == len(want)
    w = cmap.windows
    assert w.shape == (1, 4)
    np.testing.assert_allclose(w[0], [r["k_start"], r["k_end"], r["length_start"], r["length_end"]])

    # Robot 2 moving along its path at constant speed: the curve meets the
    # region iff its length at k lies in some interval.
    lengths = np.linspace(0.0, cmap.path_length, 150)
    chk = cmap.check_curve(lengths)
    inside = [k for (k, lo, hi) in want if lo <= lengths[k] <= hi]
    assert chk["touches"] == bool(inside)
    assert chk["contacts"].shape == (len(inside), 4)
    if inside:
        assert chk["first_contact_k"] == inside[0]
        assert chk["first_contact_length"] == pytest.approx(lengths[inside[0]])
        assert chk["enters"]
        assert chk["regions"] == [0]
    # Robot 2 waiting at the start never touches.
    clear = cmap.check_curve(np.zeros(150))
    assert not clear["touches"] and not clear["enters"]
    assert clear["first_contact_k"] is None and clear["first_contact_length"] is None
    assert clear["contacts"].shape == (0, 4)

    d = cmap.to_dict()
    text = json.dumps(d)
    back = json.loads(text)
    assert back["steps"] == 150 and len(back["intervals"]) == len(want)
    assert isinstance(back["intervals"][0][0], int) and isinstance(back["intervals"][0][3], int)
    assert back["windows"][0][:2] == [r["k_start"], r["k_end"]]


def test_map_two_regions_and_polyline_lengths() -> None:
    # Robot 1 approaches robot 2's x-axis path, leaves, comes back further on:
    # two regions. Robot 2's path has two segments (an L); lengths run over both.
    verts = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [1.0, 1.0, 0.0]])
    k = np.arange(100)
    x = np.where(k < 50, 0.3, 1.05)
    y = np.where(k < 50, 0.1, 0.5) + 0.0 * k
    z = 0.4 * np.abs(np.cos(np.pi * k / 50.0))  # z = 0.4 at k = 0, 50, 100; 0 at 25, 75
    centres = np.stack([x, y, z], axis=1)
    radius = 0.2
    cmap = col.collision_map(centres, verts, radius)
    assert cmap.path_length == pytest.approx(2.0)
    assert len(cmap.regions) == 2
    iv = cmap.intervals
    for kk, lo, hi, reg in iv:
        kk = int(kk)
        c = centres[kk]
        if kk < 50:
            # On the first segment, distance to the x-axis line sqrt(y^2 + z^2).
            h2 = c[1] ** 2 + c[2] ** 2
            half = math.sqrt(radius**2 - h2)
            assert (lo, hi) == pytest.approx((c[0] - half, c[0] + half), abs=1e-9)
            assert reg == 0
        else:
            # On the second segment (x = 1), length 1 + y along it.
            h2 = (c[0] - 1.0) ** 2 + c[2] ** 2
            half = math.sqrt(radius**2 - h2)
            assert (lo, hi) == pytest.approx((1.0 + c[1] - half, 1.0 + c[1] + half), abs=1e-9)
            assert reg == 1
    pts = col.point_at_length(verts, [0.5, 1.0, 1.5, 5.0])
    np.testing.assert_allclose(pts, [[0.5, 0, 0], [1, 0, 0], [1, 0.5, 0], [1, 1, 0]])
    np.testing.assert_allclose(col.path_lengths(verts), [0.0, 1.0, 2.0])
