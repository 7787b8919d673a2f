"""Whole arms, tools and fixed obstacles through the bindings: the PUMA 560
capsules against the link meshes of Robotics Toolbox for Python they were
fitted to, the arm geometry's pose against the thesis frames, and the
whole-arm and arm-obstacle distances against coal (the collision library of
Pinocchio, PyPI ``coal``), pair by pair. (Single shapes:
``test_collide_coal_shapes.py``.)
"""

from __future__ import annotations

import math
import struct
from pathlib import Path

import numpy as np
import pytest

from armduet import _core

coal = pytest.importorskip("coal")
from coal_shapes import TOL, coal_capsule, coal_distances, rotations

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
