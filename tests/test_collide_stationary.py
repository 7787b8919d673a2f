"""Python bindings of the collision geometry (armduet.collision): the detour around a stationary robot (Section 4.2), and the error messages.
Shapes, closed forms, brute force (helpers in :mod:`collide_helpers`)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from collide_helpers import segment_point_distance

import armduet
from armduet import collision as col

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
