"""Planning around a stationary robot (Section 4.2): the detour's poses and
the planned, checked move."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet import _core, collision
from armduet.planning import plan_path
from armduet.workcell.detection import chord_deviation
from armduet.workcell.robot import Move, Robot


def detour_poses(
    start: NDArray[np.float64], end: NDArray[np.float64], points: NDArray[np.float64]
) -> list[NDArray[np.float64]]:
    """Full poses for a detour's corner points: positions from ``points`` (from the
    move's start to its end), Euler angles from ``start`` to ``end`` by the fraction
    of the detour's length travelled (so the orientation still arrives with the
    position). The core's one detour construction (``path::via_orientations``,
    rule ``ByLength``); the resolver's detour around a settled robot uses the same
    construction with the rule ``ByProjection``."""
    pts = np.asarray(points, dtype=float)
    s, e = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    eulers = np.asarray(_core.detour_orientations(s, e, pts, "length")).reshape(-1, 3)
    poses = [np.concatenate([p, a]) for p, a in zip(pts, eulers)]
    poses[0], poses[-1] = s.copy(), e.copy()
    return poses


def avoid_stationary(
    robot: Robot,
    move: Move,
    obstacle_world: ArrayLike,
    obstacle_radius: float,
    *,
    measure: collision.Measure = "curve",
    allowable: float = 0.005,
    period: float = 0.01,
    clearance: float = 0.001,
) -> dict[str, Any]:
    """Plans ``robot``'s straight ``move`` around a stationary robot whose wrist
    sphere (centre in the world frame, radius m) sits in the way (Section 4.2):
    the collision start and end points A and B, the tangent planes, via points
    by Measure (1) ``"curve"`` (eqs. 4.12-4.20) or Measure (2) ``"path"``
    (eqs. 4.21-4.25) for the ``allowable`` deviation (m), then the connected
    segments through them planned and verified by the planner, and the swept
    check of the result against the stationary sphere.

    Returns the detour, the trajectory, the via-point count, the traveling
    time and the swept-check margin. The detour is built for the radius sum
    plus ``clearance`` (m): its tangent segments touch that enlarged sphere, so
    the swept check, which also allows for the hand's deviation from the chord
    between servo instants, keeps a positive margin."""
    centre_world = np.asarray(obstacle_world, dtype=float)
    centre_base = robot.placement.to_base(centre_world)
    radius_sum = robot.sphere_radius + obstacle_radius
    detour = collision.stationary_detour(
        move.start[:3], move.end[:3], centre_base, radius_sum + clearance, measure, allowable
    )
    if not detour["crosses"]:
        poses = move.poses()
    else:
        poses = detour_poses(move.start, move.end, detour["points"])
    traj = plan_path(
        robot.placement.arm,
        poses,
        period=period,
        limits=robot.limits,
        method=robot.method,
        payload=robot.payload(),
        flags=robot.flags,
    )
    centres = robot.placement.to_world(traj.p)
    dev = chord_deviation(period, traj.vdot)
    swept = collision.detect_swept(
        centres,
        period,
        0.0,
        centre_world[None, :],
        period,
        0.0,
        robot.sphere_radius,
        obstacle_radius,
        deviation_a=dev,
        deviation_b=0.0,
    )
    at_instants = collision.detect_spheres(
        centres, period, 0.0, centre_world[None, :], period, 0.0, robot.sphere_radius, obstacle_radius
    )
    return {
        "measure": measure,
        "allowable_m": allowable,
        "detour": detour,
        "via_count": int(detour["via_count"]) if detour["crosses"] else 0,
        "poses": poses,
        "trajectory": traj,
        "traveling_time_s": traj.duration,
        "verified": traj.summary()["verification"]["passed"],
        "min_margin_at_instants_m": at_instants["min_margin"],
        "swept": swept,
        "obstacle": {
            "centre_world_m": centre_world.tolist(),
            "radius_m": obstacle_radius,
            "radius_sum_m": radius_sum,
            "clearance_m": clearance,
        },
        "robot": robot.describe(),
    }
