"""Python bindings of the collision geometry (armduet.collision): shapes,
closed forms, brute force, and error messages."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import armduet
from armduet import collision as col

# ---------------------------------------------------------------- helpers


def grid_union(n_a: int, t_a: float, s_a: float, n_b: int, t_b: float, s_b: float) -> np.ndarray:
    """Union of both sample-time sets, coincident within 1e-9 of the shorter period merged."""
    times = np.sort(np.concatenate([s_a + t_a * np.arange(n_a), s_b + t_b * np.arange(n_b)]))
    keep = np.concatenate([[True], np.diff(times) > 1e-9 * min(t_a, t_b)])
    return times[keep]


def interp_track(points: np.ndarray, period: float, start: float, times: np.ndarray) -> np.ndarray:
    """Linear between samples, at rest before the first and after the last (np.interp clamps)."""
    ts = start + period * np.arange(len(points))
    return np.stack([np.interp(times, ts, points[:, i]) for i in range(3)], axis=1)


def segment_point_distance(p0: np.ndarray, p1: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Distance from q to each segment p0[i]-p1[i]."""
    d = p1 - p0
    dd = np.einsum("ij,ij->i", d, d)
    lam = np.where(dd > 0, np.einsum("ij,ij->i", q - p0, d) / np.where(dd > 0, dd, 1.0), 0.0)
    lam = np.clip(lam, 0.0, 1.0)
    return np.linalg.norm(p0 + d * lam[:, None] - q, axis=1)


def line_sphere_interval(p0, p1, c, radius):
    """Eq. (4.29) by hand: lambda of |p0 + lambda (p1 - p0) - c| <= R, clipped to [0, 1], or None."""
    d = p1 - p0
    w = c - p0
    a = d @ d
    b = w @ d
    disc = b * b - a * (w @ w - radius * radius)
    if disc < 0:
        return None
    lo, hi = (b - math.sqrt(disc)) / a, (b + math.sqrt(disc)) / a
    if hi < 0 or lo > 1:
        return None
    return max(lo, 0.0), min(hi, 1.0)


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


# ---------------------------------------------------------------- stationary robot


def assert_outside(points: np.ndarray, centre: np.ndarray, radius: float) -> float:
    d = segment_point_distance(points[:-1], points[1:], centre)
    assert np.all(d >= radius - 1e-9), (d.min(), radius)
    return float(d.min())


@pytest.mark.parametrize("measure", ["curve", "path"])
def test_stationary_detour_clears_the_sphere(measure: str) -> None:
    rng = np.random.default_rng(7 if measure == "curve" else 8)
    done = 0
    while done < 40:
        centre = rng.uniform(-0.3, 0.3, size=3)
        radius = rng.uniform(0.1, 0.3)
        u = rng.normal(size=3)
        u /= np.linalg.norm(u)
        off = rng.normal(size=3)
        off -= u * (off @ u)
        off *= rng.uniform(0.0, 0.95) * radius / np.linalg.norm(off)
        start = centre + off - u * rng.uniform(1.05, 3.0) * radius
        end = centre + off + u * rng.uniform(1.05, 3.0) * radius
        if min(np.linalg.norm(start - centre), np.linalg.norm(end - centre)) < radius * 1.001:
            continue
        allowable = rng.uniform(0.002, 0.05)
        det = col.stationary_detour(start, end, centre, radius, measure, allowable)
        assert det["crosses"] and det["measure"] == measure
        pts = det["points"]
        assert pts.ndim == 2 and pts.shape[1] == 3
        np.testing.assert_allclose(pts[0], start)
        np.testing.assert_allclose(pts[-1], end)
        c = det["via_count"]
        assert det["via_points"].shape == (c, 3)
        assert det["tangent_points"].shape == (c + 1, 3)
        assert_outside(pts, centre, radius)
        assert det["deviation"] <= allowable * (1 + 1e-9)
        # A, B on the sphere and on the line; the planes tangent there.
        for key, lam in (("A", det["lambda_a"]), ("B", det["lambda_b"])):
            p = det[key]
            assert np.linalg.norm(p - centre) == pytest.approx(radius, abs=1e-9)
            np.testing.assert_allclose(p, start + lam * (end - start), atol=1e-12)
        for key, p in (("plane_a", det["A"]), ("plane_b", det["B"])):
            pl = det[key]
            assert pl["normal"] @ p - pl["offset"] == pytest.approx(0.0, abs=1e-12)
            assert pl["normal"] @ centre - pl["offset"] == pytest.approx(-radius, abs=1e-9)
        assert det["plane_q"]["normal"] @ centre == pytest.approx(det["plane_q"]["offset"], abs=1e-12)
        # Via-point count: eq. (4.20) for Measure 1 (over phi), eq. (4.25) for
        # Measure 2 (over the reduced arc).
        arc = det["phi"] if measure == "curve" else det["arc"]
        want = max(1, math.ceil((arc / 2) / math.acos(radius / (radius + allowable))))
        assert c == want
        assert col.via_count(measure, arc, radius, allowable) == c
        if measure == "curve":
            assert det["arc"] == pytest.approx(det["phi"])
        else:
            assert det["arc"] <= det["phi"] + 1e-12
        cr = col.stationary_crossing(start, end, centre, radius)
        assert cr is not None and cr["phi"] == pytest.approx(det["phi"])
        np.testing.assert_allclose(cr["A"], det["A"])
        done += 1


def test_stationary_through_centre_and_miss() -> None:
    centre = np.zeros(3)
    det = col.stationary_detour([-1.0, 0, 0], [1.0, 0, 0], centre, 0.2, "curve", 0.01, side=[0, 1.0, 0])
    assert det["through_centre"] and det["tangent_meet"] is None
    assert det["phi"] == pytest.approx(math.pi)
    assert det["via_count"] >= 2
    assert np.all(det["via_points"][:, 1] > 0)  # bulges toward +y
    assert_outside(det["points"], centre, 0.2)
    miss = col.stationary_detour([-1.0, 0.5, 0], [1.0, 0.5, 0], centre, 0.2, "path", 0.01)
    assert not miss["crosses"] and miss["via_count"] == 0 and miss["A"] is None
    assert miss["points"].shape == (2, 3) and miss["via_points"].shape == (0, 3)
    assert col.stationary_crossing([-1.0, 0.5, 0], [1.0, 0.5, 0], centre, 0.2) is None
    assert col.corner_angle(0.2, 0.01) == pytest.approx(math.acos(0.19 / 0.2))


# ---------------------------------------------------------------- errors


def test_errors_name_the_argument() -> None:
    good = np.zeros((5, 3))
    far = good + 1.0
    bad = good.copy()
    bad[2, 1] = np.nan
    with pytest.raises(armduet.InvalidInputError, match=r"row 2: centres_a\[1\] is NaN"):
        col.detect_spheres(bad, 0.01, 0, far, 0.01, 0, 0.1, 0.1)
    with pytest.raises(armduet.InvalidInputError, match=r"row 2: centres_b\[1\] is NaN"):
        col.detect_swept(far, 0.01, 0, bad, 0.01, 0, 0.1, 0.1)
    with pytest.raises(armduet.InvalidInputError, match=r"centres_a has shape \[5, 2\]; expected \(N, 3\)"):
        col.detect_spheres(np.zeros((5, 2)), 0.01, 0, far, 0.01, 0, 0.1, 0.1)
    with pytest.raises(armduet.InvalidInputError, match=r"centres_b has shape \[3\]"):
        col.detect_spheres(good, 0.01, 0, np.zeros(3), 0.01, 0, 0.1, 0.1)
    with pytest.raises(armduet.ParameterError, match=r"radius_a: -1e-1 m; it must be positive"):
        col.detect_spheres(good, 0.01, 0, far, 0.01, 0, -0.1, 0.1)
    with pytest.raises(armduet.ParameterError, match=r"radius_b"):
        col.detect_swept(good, 0.01, 0, far, 0.01, 0, 0.1, 0.0)
    with pytest.raises(armduet.ParameterError, match=r"deviation_b"):
        col.detect_swept(good, 0.01, 0, far, 0.01, 0, 0.1, 0.1, 0.0, -1e-3)
    with pytest.raises(armduet.InvalidInputError, match=r"radius_a\[0\] is NaN"):
        col.detect_spheres(good, 0.01, 0, far, 0.01, 0, np.nan, 0.1)
    with pytest.raises(armduet.ParameterError, match=r"period_b"):
        col.detect_spheres(good, 0.01, 0, far, 0.0, 0, 0.1, 0.1)
    with pytest.raises(armduet.InvalidInputError, match=r"start_a"):
        col.detect_spheres(good, 0.01, np.inf, far, 0.01, 0, 0.1, 0.1)
    with pytest.raises(armduet.ParameterError, match=r"centres_a: is empty"):
        col.detect_spheres(np.zeros((0, 3)), 0.01, 0, far, 0.01, 0, 0.1, 0.1)
    with pytest.raises(armduet.ParameterError, match=r"centres_b\[0\]\[2\]"):
        col.detect_spheres(good, 0.01, 0, np.array([[0, 0, 1e7]]), 0.01, 0, 0.1, 0.1)
    with pytest.raises(armduet.ParameterError, match=r"max_accel"):
        col.chord_deviation(0.01, -1.0)
    with pytest.raises(armduet.InvalidInputError, match=r"row 0: accelerations\[0\] is inf"):
        col.chord_deviation_from_samples(0.01, [[np.inf, 0, 0]], 0.0)

    with pytest.raises(armduet.InvalidInputError, match=r"row 5: centres\[0\] is NaN"):
        col.collision_map(np.vstack([good, [[np.nan, 0, 0]]]), far[:2], 0.2)
    with pytest.raises(armduet.InvalidInputError, match=r"path_vertices has shape"):
        col.collision_map(good, np.zeros((2, 4)), 0.2)
    with pytest.raises(armduet.ParameterError, match=r"path_vertices: is empty"):
        col.collision_map(good, np.zeros((0, 3)), 0.2)
    with pytest.raises(armduet.ParameterError, match=r"radius_sum: -2e-1 m"):
        col.collision_map(good, far[:2], -0.2)
    cmap = col.collision_map(good, far[:2], 0.2)
    with pytest.raises(armduet.InvalidInputError, match=r"lengths has shape \[2, 2\]"):
        cmap.check_curve(np.zeros((2, 2)))
    with pytest.raises(armduet.InvalidInputError, match=r"lengths\[1\] is NaN"):
        cmap.check_curve([0.0, np.nan])

    w, z, q = [-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 0.0]
    with pytest.raises(armduet.InvalidInputError, match=r"measure must be 'curve'.*got .both."):
        col.stationary_detour(w, z, q, 0.2, "both", 0.01)
    with pytest.raises(armduet.ParameterError, match=r"allowable"):
        col.stationary_detour(w, z, q, 0.2, "curve", 0.0)
    with pytest.raises(armduet.ParameterError, match=r"invalid parameter start: lies"):
        col.stationary_detour([0.1, 0, 0], z, q, 0.2, "curve", 0.01)
    with pytest.raises(armduet.InvalidInputError, match=r"centre\[2\] is NaN"):
        col.stationary_crossing(w, z, [0, 0, np.nan], 0.2)
    with pytest.raises(armduet.InvalidInputError, match=r"side must have shape \(3,\)"):
        col.stationary_detour(w, z, q, 0.2, "curve", 0.01, side=np.zeros((2, 3)))
    with pytest.raises(armduet.ParameterError, match=r"invalid parameter phi:"):
        col.via_count("path", 7.0, 0.2, 0.01)
    with pytest.raises(armduet.ParameterError, match=r"allowable"):
        col.via_count("curve", 1.0, 0.2, 1e-30)
    # Every error is an armduet.Error.
    with pytest.raises(armduet.Error):
        col.via_count("curve", 1.0, -0.2, 0.01)
