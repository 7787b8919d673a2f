"""Data of the report's 3D view: both arms' link polylines, wrist spheres
and base frames in the world frame at every instant of a common time grid.

The links are drawn from each robot's chain by the core
(:meth:`armduet.Arm.skeleton`); this module places them in the world and
decimates; the viewer only draws it. Units: m and s.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import armduet
from armduet import collision

#: Most frames kept in the view; longer grids are decimated (colliding
#: instants and the ends are always kept) so the report stays small.
MAX_FRAMES = 1500


def link_points(robot: armduet.Arm, q: ArrayLike) -> NDArray[np.float64]:
    """Points of the link polyline of ``robot`` at ``q`` (N, 6) rad, in its
    base frame: the core's :meth:`armduet.Arm.skeleton` (the base origin,
    per joint its axis point and the foot of the next point on its axis,
    the hand origin), (N, 14, 3) m. The last point is the hand-frame origin,
    the wrist-sphere centre."""
    return np.asarray(robot.skeleton(np.atleast_2d(np.asarray(q, dtype=float))))


def _link_point_mask(robot: armduet.Arm) -> NDArray[np.bool_]:
    """Which of :func:`link_points`' 14 points differ from the one before
    for every q (segment lengths within a link are constant, so q = 0 tells);
    the base and the hand are kept."""
    pts = link_points(robot, np.zeros(6))[0]
    keep = np.concatenate([[True], np.linalg.norm(np.diff(pts, axis=0), axis=1) > 1e-12])
    keep[-1] = True
    return keep


def _plan_joints(plan: Any) -> NDArray[np.float64]:
    """Joint vectors (rad) of a workcell TimedPlan on the grid of its
    ``centres()``: the same joining (rests between moves) as the centres; a
    robot that holds still gets the IK solution of its pose (its flags, else
    the first in-range one)."""
    robot = plan.robot

    def per_move(i: int, traj: Any) -> Any:
        if hasattr(traj, "q"):
            return np.asarray(traj.q)
        pose = plan.moves[i].start
        flags = dict(zip(("arm", "elbow", "wrist"), robot.flags)) if robot.flags else {}
        sol = robot.placement.arm.ik(armduet.pose_from_euler(pose[:3], pose[3:]), **flags)[0]
        return np.asarray(sol.q)[None, :]

    return plan.joined("q_scene", per_move)


@dataclass
class SceneRun:
    """One animation of the workcell: a name ("original plan", "resolved"),
    times (F,) s, per robot link points (F, P, 3) m in the world frame, and
    the instants where the wrist spheres overlap."""

    name: str
    times: NDArray[np.float64]
    points: dict[str, NDArray[np.float64]]
    colliding: NDArray[np.bool_]
    distance: NDArray[np.float64]
    note: str = ""
    #: Whole-arm cells: per robot its parts' axes (F, P, 6) m in
    #: the world (a then b), which parts overlap a part of another robot
    #: (F, P) bool, and per frame the closest pair of parts between robots
    #: (robot, part index, robot, part index); ``distance`` is then that
    #: pair's signed distance (m) and ``colliding`` any overlap.
    capsules: dict[str, NDArray[np.float64]] | None = None
    hits: dict[str, NDArray[np.bool_]] | None = None
    closest: list[tuple[str, int, str, int]] | None = None


@dataclass
class Scene:
    """The 3D view's content: robots (name, base pose, sphere radius, path
    corners in the world frame) and one or more runs to play."""

    robots: list[dict[str, Any]] = field(default_factory=list)
    runs: list[SceneRun] = field(default_factory=list)
    radius_sum: float = 0.0
    highlight_run: int = 0
    #: Fixed obstacles to draw (whole-arm cells): boxes by their 8 corners,
    #: spheres and capsules; half-spaces are left to the floor grid.
    obstacles: list[dict[str, Any]] = field(default_factory=list)

    def to_json(self) -> dict[str, Any]:
        """Plain data for the viewer (coordinates rounded to 0.1 mm)."""
        return {
            "robots": self.robots,
            "radiusSum": self.radius_sum,
            "highlightRun": self.highlight_run,
            "obstacles": self.obstacles,
            "runs": [
                {
                    "name": r.name,
                    "note": r.note,
                    "times": np.round(r.times, 6).tolist(),
                    "points": {k: np.round(v, 4).tolist() for k, v in r.points.items()},
                    "colliding": [int(c) for c in r.colliding],
                    "distance": np.round(r.distance, 5).tolist(),
                    **(
                        {}
                        if r.capsules is None or r.hits is None
                        else {
                            "capsules": {k: np.round(v, 4).tolist() for k, v in r.capsules.items()},
                            "hits": {k: v.astype(int).tolist() for k, v in r.hits.items()},
                            "closest": [list(c) for c in r.closest or []],
                        }
                    ),
                }
                for r in self.runs
            ],
        }


def _decimate(n: int, keep: NDArray[np.bool_], limit: int) -> NDArray[np.int64]:
    """Indices 0..n-1 thinned to about ``limit`` evenly, always keeping the
    ends and every index where ``keep`` is true."""
    if n <= limit:
        return np.arange(n)
    step = int(np.ceil(n / limit))
    mask = np.zeros(n, dtype=bool)
    mask[::step] = True
    mask[[0, n - 1]] = True
    mask |= keep
    return np.flatnonzero(mask)


def run_from_plans(
    name: str,
    plans: dict[str, Any],
    note: str = "",
    max_frames: int = MAX_FRAMES,
    obstacles: list[Any] | None = None,
) -> SceneRun:
    """A run from timed plans (``workcell.TimedPlan`` by robot name) of one
    cell: the common grid runs from the earliest start to the latest end at
    the cell's period; a robot rests at its first pose before its start and
    at its last after its end. Collisions are judged at each instant from the
    wrist-sphere centres (hand-frame origins) against the radius sum, as
    :func:`armduet.collision.detect_spheres` does; the pairwise minimum
    distance is recorded (two or more robots)."""
    items = list(plans.items())
    period = items[0][1].period
    t0 = min(p.start for _, p in items)
    t1 = max(p.end for _, p in items)
    n = int(round((t1 - t0) / period)) + 1
    times = t0 + np.arange(n) * period
    points: dict[str, NDArray[np.float64]] = {}
    centres: dict[str, NDArray[np.float64]] = {}
    radii: dict[str, float] = {}
    for rname, plan in items:
        robot = plan.robot
        q = _plan_joints(plan)
        idx = np.clip(np.round((times - plan.start) / period).astype(int), 0, len(q) - 1)
        local = link_points(robot.placement.arm, q)[:, _link_point_mask(robot.placement.arm)]
        world = robot.placement.to_world(local)
        points[rname] = world[idx]
        centres[rname] = world[idx, -1]
        radii[rname] = robot.sphere_radius
    names = [k for k, _ in items]
    distance = np.full(n, np.inf)
    colliding = np.zeros(n, dtype=bool)
    if all(p.robot.collision == "whole_arm" for _, p in items) and len(items) > 1:
        caps, hits, closest, distance = _whole_arm_frames(items, times, period, obstacles or [])
        colliding = np.any([h.any(axis=1) for h in hits.values()], axis=0)
        keep = _decimate(n, colliding, max_frames)
        return SceneRun(
            name,
            times[keep],
            {k: v[keep] for k, v in points.items()},
            colliding[keep],
            distance[keep],
            note,
            {k: v[keep] for k, v in caps.items()},
            {k: v[keep] for k, v in hits.items()},
            [closest[i] for i in keep],
        )
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            # Both rows share one grid, so the core's common grid is that grid.
            d = np.asarray(
                collision.detect_spheres(
                    centres[a], period, 0.0, centres[b], period, 0.0, radii[a], radii[b]
                )["distances"]
            )
            colliding |= d < radii[a] + radii[b]
            distance = np.minimum(distance, d)
    keep = _decimate(n, colliding, max_frames)
    return SceneRun(
        name, times[keep], {k: v[keep] for k, v in points.items()}, colliding[keep], distance[keep], note
    )


def _whole_arm_frames(
    items: list[tuple[str, Any]], times: NDArray[np.float64], period: float, obstacles: list[Any]
) -> tuple[
    dict[str, NDArray[np.float64]],
    dict[str, NDArray[np.bool_]],
    list[tuple[str, int, str, int]],
    NDArray[np.float64],
]:
    """Every robot's parts (link capsules, tool) posed at ``times``, which
    of them overlap a part of another robot, and the closest pair of parts
    between robots with its signed distance, by the core's exact capsule
    distance (:func:`armduet._core.capsule_distance`) over every pair. A
    moving part (frame > 0) that overlaps a fixed obstacle is marked too."""
    from armduet import _core

    n = len(times)
    posed: dict[str, tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]] = {}
    for rname, plan in items:
        robot = plan.robot
        q = _plan_joints(plan)
        idx = np.clip(np.round((times - plan.start) / period).astype(int), 0, len(q) - 1)
        g = robot.collision_geometry()
        parts = g.pose(
            robot.placement.arm.link_frames(q[idx], check_range=False), robot.placement.base_matrix
        )
        radii = np.array([p["radius"] for p in g.parts])
        posed[rname] = (np.asarray(parts["a"]), np.asarray(parts["b"]), radii)
    hits = {k: np.zeros((n, len(v[2])), dtype=bool) for k, v in posed.items()}
    best = np.full(n, np.inf)
    closest: list[tuple[str, int, str, int]] = [("", 0, "", 0)] * n
    names = list(posed)
    for i, ra in enumerate(names):
        a0, a1, rad_a = posed[ra]
        for rb in names[i + 1 :]:
            b0, b1, rad_b = posed[rb]
            for pa in range(len(rad_a)):
                for pb in range(len(rad_b)):
                    d = np.asarray(
                        _core.capsule_distance(
                            a0[:, pa], a1[:, pa], rad_a[pa], b0[:, pb], b1[:, pb], rad_b[pb]
                        )["distance"]
                    )
                    hits[ra][:, pa] |= d < 0
                    hits[rb][:, pb] |= d < 0
                    better = np.flatnonzero(d < best)
                    best[better] = d[better]
                    for f in better:
                        closest[f] = (ra, pa, rb, pb)
    for rname, plan in items:
        a0, a1, rad = posed[rname]
        moving = [i for i, p in enumerate(plan.robot.collision_geometry().parts) if p["frame"] > 0]
        for ob in obstacles:
            for i in moving:
                hits[rname][:, i] |= _part_obstacle_distance(a0[:, i], a1[:, i], rad[i], ob) < 0
    caps = {k: np.concatenate([v[0], v[1]], axis=2) for k, v in posed.items()}
    return caps, hits, closest, best


def _part_obstacle_distance(
    a0: NDArray[np.float64], a1: NDArray[np.float64], radius: float, ob: Any
) -> NDArray[np.float64]:
    """Signed distances (m) of one part's capsules (N, 3) to a fixed obstacle (:class:`armduet.geometry.Obstacle`)."""
    from armduet import _core

    c = ob.to_core()
    if c["type"] == "box":
        out = _core.capsule_box_distance(a0, a1, radius, c["pose"], c["half_extents"])
    elif c["type"] == "sphere":
        out = _core.capsule_sphere_distance(a0, a1, radius, c["centre"], c["radius"])
    elif c["type"] == "capsule":
        out = _core.capsule_distance(a0, a1, radius, c["a"], c["b"], c["radius"])
    else:
        out = _core.capsule_half_space_distance(a0, a1, radius, c["normal"], c["offset"])
    return np.asarray(out["distance"])


def _obstacle_drawing(ob: Any) -> dict[str, Any] | None:
    """What the viewer draws of a fixed obstacle (world frame, m)."""
    p = ob.params
    if ob.kind == "box":
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)], dtype=float)
        corners = (signs * np.asarray(p["half_extents"])) @ np.asarray(p["rotation"]).T + np.asarray(
            p["position"]
        )
        return {"name": ob.name, "type": "box", "corners": np.round(corners, 5).tolist()}
    if ob.kind == "sphere":
        return {
            "name": ob.name,
            "type": "sphere",
            "centre": list(map(float, p["centre"])),
            "radius": float(p["radius"]),
        }
    if ob.kind == "capsule":
        return {
            "name": ob.name,
            "type": "capsule",
            "a": list(map(float, p["a"])),
            "b": list(map(float, p["b"])),
            "radius": float(p["radius"]),
        }
    return None


def scene_from_plans(
    plans: dict[str, Any],
    resolved: dict[str, Any] | None = None,
    max_frames: int = MAX_FRAMES,
    obstacles: list[Any] | None = None,
) -> Scene:
    """The scene of a workcell's original timed plans (whose colliding
    instants the viewer highlights) and, when given, the resolved plans as a
    second run. ``obstacles`` (a whole-arm cell's :class:`armduet.geometry.Obstacle`
    list) are drawn, and parts that overlap them marked."""
    robots = []
    for rname, plan in plans.items():
        r = plan.robot
        robots.append(
            {
                "name": rname,
                "basePosition": np.round(r.placement.base_position, 6).tolist(),
                "baseRotation": np.round(r.placement.base_rotation, 9).tolist(),
                "sphereRadius": r.sphere_radius,
                "path": np.round(plan.path_vertices(), 5).tolist(),
                **(
                    {
                        "capsuleRadii": [p["radius"] for p in r.collision_geometry().parts],
                        "partNames": [p["kind"] for p in r.collision_geometry().parts],
                    }
                    if r.collision == "whole_arm"
                    else {}
                ),
            }
        )
    radius_sum = sum(sorted(p.robot.sphere_radius for p in plans.values())[-2:])
    obstacles = obstacles or []
    scene = Scene(
        robots,
        [run_from_plans("original plan", plans, max_frames=max_frames, obstacles=obstacles)],
        float(radius_sum),
        obstacles=[d for d in (_obstacle_drawing(o) for o in obstacles) if d is not None],
    )
    if resolved is not None:
        scene.runs.append(
            run_from_plans("resolved plan", resolved, max_frames=max_frames, obstacles=obstacles)
        )
    return scene
