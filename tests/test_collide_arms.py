"""Whole arms, tools and fixed obstacles through the bindings:
the exact distances against coal (the collision library of Pinocchio, PyPI
``coal``) on 10,000 seeded random pairs of each kind, the PUMA 560 capsules
against the link meshes of Robotics Toolbox for Python they were fitted to,
and the whole-arm distance against coal, pair by pair.

``ARMDUET_COLLIDE_PAIRS`` changes the number of random pairs per kind
(default 10,000, the issue's count; about 2 s in all).
"""

from __future__ import annotations

import math
import os
import struct
from pathlib import Path

import numpy as np
import pytest

from armduet import _core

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


# ---------------------------------------------------------------- the PUMA 560's frames and meshes

A2, D2, A3, D4, D6 = 0.432, 0.1485, -0.02032, 0.432, 0.0585  # thesis Appendix A
H = math.pi / 2


def dh(a: float, alpha: float, d: float, theta: float) -> np.ndarray:
    ct, st, ca, sa = math.cos(theta), math.sin(theta), math.cos(alpha), math.sin(alpha)
    return np.array(
        [[ct, -st * ca, st * sa, a * ct], [st, ct * ca, -ct * sa, a * st], [0, sa, ca, d], [0, 0, 0, 1]]
    )


def thesis_frames(q: np.ndarray, lengths=(A2, D2, A3, D4, D6)) -> np.ndarray:
    """Frames 0..6 of the Appendix A chain (7, 4, 4), written here independently of the core."""
    a2, d2, a3, d4, d6 = lengths
    table = [(0, -H, 0), (a2, 0, d2), (a3, H, 0), (0, -H, d4), (0, H, 0), (0, 0, d6)]
    out = [np.eye(4)]
    for (a, alpha, d), theta in zip(table, q):
        out.append(out[-1] @ dh(a, alpha, d, theta))
    return np.array(out)


def point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    dd = d @ d
    t = np.clip(((p - a) @ d) / dd, 0.0, 1.0) if dd > 0 else np.zeros(len(p))
    return np.linalg.norm(a + t[:, None] * d - p, axis=1)


def read_stl(path: Path) -> np.ndarray:
    """Vertices of an STL file (binary or ASCII)."""
    raw = path.read_bytes()
    if raw[:5] == b"solid" and b"facet" in raw[:400]:
        rows = [
            line.split()[1:4]
            for line in raw.decode(errors="ignore").splitlines()
            if line.strip().startswith("vertex")
        ]
        return np.array(rows, dtype=float)
    (count,) = struct.unpack("<I", raw[80:84])
    rec = np.frombuffer(
        raw[84 : 84 + 50 * count], dtype=np.dtype([("n", "<3f4"), ("v", "<9f4"), ("a", "<u2")])
    )
    return np.unique(rec["v"].reshape(-1, 3).astype(float), axis=0)


def test_puma560_capsules_enclose_the_toolbox_meshes() -> None:
    """The capsules of ArmGeometry.puma560() hold every vertex of the PUMA 560 link meshes that Robotics
    Toolbox for Python ships (rtb-data, meshes/UNIMATE/puma560), posed by the toolbox's own DH model at
    random joint vectors and brought into the thesis's world frame, with at least 3 mm to spare (the 5 mm
    fitting margin less the toolbox's up to 1.6 mm different link lengths)."""
    rtb = pytest.importorskip("roboticstoolbox")
    rtbdata = pytest.importorskip("rtbdata")
    meshdir = Path(rtbdata.__file__).parent / "meshes" / "UNIMATE" / "puma560"
    if not meshdir.is_dir():
        pytest.skip(f"no toolbox meshes at {meshdir}")
    robot = rtb.models.DH.Puma560()
    meshes = [read_stl(meshdir / f"link{i}.stl") for i in range(1, 7)]
    # Link 6's mesh carries a gripper beyond z6 = 0.03 m of the thesis's hand
    # frame (0.0885 m in the toolbox's frame 6, which has no d6): not the arm's.
    meshes[5] = meshes[5][meshes[5][:, 2] - D6 < 0.03]
    geom = _core.ArmGeometry.puma560()
    assert [p["kind"] for p in geom.parts] == [f"link{i}" for i in range(1, 7)]
    # PUMA560.md: q_toolbox = q_thesis + (0, 180, -180, 0, 0, 0) deg; the
    # toolbox's world is the thesis's turned 180 deg about z, with its origin
    # on the mounting surface 26.45 in below the shoulder.
    offset = np.radians([0, 180, -180, 0, 0, 0])
    world = np.diag([-1.0, -1.0, 1.0, 1.0])
    world[2, 3] = robot.links[0].d
    thesis_from_toolbox = np.linalg.inv(world)
    rng = np.random.default_rng(1405)
    least = np.inf
    for _ in range(20):
        q = rng.uniform(-math.pi, math.pi, size=6)
        frames = robot.fkine_all(q + offset)
        posed = geom.pose(thesis_frames(q))
        for i, verts in enumerate(meshes):
            t = thesis_from_toolbox @ frames[i + 1].A
            p = verts @ t[:3, :3].T + t[:3, 3]
            slack = posed["radius"][i] - point_segment(p, posed["a"][i], posed["b"][i])
            least = min(least, slack.min())
            assert slack.min() >= 0.003, (
                f"link {i + 1}: a vertex lies {-slack.min():.4f} m outside at q = {q}"
            )
    print(f"least slack of a mesh vertex inside its capsule: {least * 1000:.2f} mm")


def test_arm_geometry_pose_matches_the_frames() -> None:
    geom = _core.ArmGeometry.puma560().with_tool_capsule([0, 0, 0.02], [0, 0, 0.15], 0.03)
    assert len(geom) == 7 and geom.parts[6]["kind"] == "tool" and geom.parts[6]["frame"] == 6
    rng = np.random.default_rng(1406)
    qs = rng.uniform(-2, 2, size=(30, 6))
    frames = np.array([thesis_frames(q) for q in qs])
    base = np.eye(4)
    base[:3, :3] = rotations(rng, 1)[0]
    base[:3, 3] = [1.0, -0.2, 0.3]
    posed = geom.pose(frames, base)
    assert posed["a"].shape == (30, 7, 3)
    for n in range(30):
        for k, part in enumerate(geom.parts):
            w = base @ frames[n][part["frame"]]
            assert np.allclose(posed["a"][n, k], w[:3, :3] @ part["a"] + w[:3, 3], atol=1e-14)
            assert np.allclose(posed["b"][n, k], w[:3, :3] @ part["b"] + w[:3, 3], atol=1e-14)
    wrist = _core.ArmGeometry.wrist_sphere(0.07)
    assert wrist.parts[0]["kind"] == "wrist_sphere"
    assert np.allclose(wrist.pose(frames[0])["a"][0], frames[0][6][:3, 3])
    pedestal = _core.ArmGeometry.puma560_pedestal()
    assert pedestal["frame"] == 0 and pedestal["kind"] == "link0"
    with pytest.raises(_core.InvalidInputError, match=r"expected \(7, 4, 4\)"):
        geom.pose(frames[0][:6])
    bad = frames.copy()
    bad[3, 2, 0, 3] = np.nan
    with pytest.raises(_core.InvalidInputError, match="row 3"):
        geom.pose(bad)
    with pytest.raises(_core.ParameterError, match=r"parts\[0\] \(link 9\)\.frame"):
        _core.ArmGeometry([{"frame": 9, "a": [0, 0, 0], "b": [0, 0, 1], "radius": 0.1}])
    with pytest.raises(_core.InvalidInputError, match="kind"):
        _core.ArmGeometry([{"frame": 1, "a": [0, 0, 0], "b": [0, 0, 1], "radius": 0.1, "kind": "elbow"}])


def two_pumas(rng: np.random.Generator, n: int):
    geom = _core.ArmGeometry.puma560().with_tool_sphere([0, 0, 0.06], 0.05)
    base_b = np.eye(4)
    base_b[:3, :3] = np.diag([-1.0, -1.0, 1.0])  # facing arm a
    base_b[:3, 3] = [1.2, 0.1, 0.0]
    qa = rng.uniform([-1.3, -1.0, 0.5, -1, -1, -1], [0.3, 0.0, 2.0, 1, 1, 1], size=(n, 6))
    qb = rng.uniform([-1.3, -1.0, 0.5, -1, -1, -1], [0.3, 0.0, 2.0, 1, 1, 1], size=(n, 6))
    fa = np.array([thesis_frames(q) for q in qa])
    fb = np.array([thesis_frames(q) for q in qb])
    return geom, base_b, fa, fb


def test_whole_arm_distance_is_the_least_pair_and_agrees_with_coal() -> None:
    rng = np.random.default_rng(1407)
    geom, base_b, fa, fb = two_pumas(rng, 150)
    got = _core.arm_distance(geom, fa, geom, fb, base_b=base_b)
    pa, pb = geom.pose(fa), geom.pose(fb, base_b)
    r = geom.pose(fa[0])["radius"]
    assert np.sum(got["distance"] < 0) > 10 and np.sum(got["distance"] > 0.05) > 10
    for n in range(len(fa)):
        best, pair = np.inf, None
        for i in range(len(geom)):
            for j in range(len(geom)):
                s1, t1 = coal_capsule(pa["a"][n, i], pa["b"][n, i], r[i])
                s2, t2 = coal_capsule(pb["a"][n, j], pb["b"][n, j], r[j])
                d = coal_distances([(s1, t1, s2, t2)])[0]
                if d < best:
                    best, pair = d, (i, j)
        assert abs(got["distance"][n] - best) < TOL, n
        if abs(got["distance"][n] - best) < TOL and pair != (got["part_a"][n], got["part_b"][n]):
            # A different pair only on a tie.
            i, j = got["part_a"][n], got["part_b"][n]
            s1, t1 = coal_capsule(pa["a"][n, i], pa["b"][n, i], r[i])
            s2, t2 = coal_capsule(pb["a"][n, j], pb["b"][n, j], r[j])
            assert abs(coal_distances([(s1, t1, s2, t2)])[0] - best) < TOL
    one = _core.arm_distance(geom, fa[0], geom, fb[0], base_b=base_b)
    assert isinstance(one["part_a"], int) and one["distance"] == got["distance"][0]
    # One frame set of arm a against all of arm b's.
    against = _core.arm_distance(geom, fa[0], geom, fb, base_b=base_b)
    assert against["distance"].shape == (150,) and against["distance"][0] == got["distance"][0]


def test_arm_obstacle_distance_agrees_with_coal() -> None:
    rng = np.random.default_rng(1408)
    geom, _, fa, _ = two_pumas(rng, 100)
    table = np.eye(4)
    table[:3, 3] = [0.6, 0.0, -0.45]
    obstacles = [
        {"type": "half_space", "normal": [0, 0, 1], "offset": -0.6},
        {"type": "box", "pose": table, "half_extents": [0.3, 0.4, 0.05]},
        {"type": "capsule", "a": [0.6, 0.3, -0.4], "b": [0.6, 0.3, 0.2], "radius": 0.04},
        {"type": "sphere", "centre": [0.5, -0.3, 0.1], "radius": 0.05},
    ]
    got = _core.arm_obstacle_distance(geom, fa, obstacles)
    posed = geom.pose(fa)
    r = posed["radius"]

    def coal_obstacle(o):
        t = coal.Transform3s()
        if o["type"] == "half_space":
            return coal.Halfspace(np.array(o["normal"], float), o["offset"]), t
        if o["type"] == "box":
            t.setTranslation(o["pose"][:3, 3])
            return coal.Box(*(2 * np.array(o["half_extents"]))), t
        if o["type"] == "capsule":
            return coal_capsule(np.array(o["a"], float), np.array(o["b"], float), o["radius"])
        t.setTranslation(np.array(o["centre"], float))
        return coal.Sphere(o["radius"]), t

    shapes = [coal_obstacle(o) for o in obstacles]
    for n in range(len(fa)):
        pairs = [
            (*coal_capsule(posed["a"][n, i], posed["b"][n, i], r[i]), *shapes[j])
            for i in range(len(geom))
            for j in range(len(obstacles))
        ]
        best = coal_distances(pairs).min()
        assert abs(got["distance"][n] - best) < TOL, n
    with pytest.raises(_core.InvalidInputError, match="type"):
        _core.arm_obstacle_distance(geom, fa[0], [{"type": "cone"}])
