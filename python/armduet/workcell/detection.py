"""Detection between two timed plans of a cell (wrist spheres at the
instants and swept), the collision map and the traveled-length curve on it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from armduet import _core, collision
from armduet.workcell.timed_plan import TimedPlan

if TYPE_CHECKING:
    from armduet.workcell.cell import Workcell


def chord_deviation(period: float, hand_acceleration: NDArray[np.float64]) -> float:
    """Bound (m) on the hand's distance from the chord between servo instants,
    from its accelerations (N, 3) and their largest finite-difference jerk (the
    core's, as conflict resolution bounds a planned hand)."""
    return _core.chord_deviation_of_accelerations(period, np.atleast_2d(hand_acceleration))


def detect(a: TimedPlan, b: TimedPlan) -> dict[str, Any]:
    """Sphere-centre distances of two timed plans at every instant of their
    common time grid, the first and last colliding instants and the minimum
    margin (:func:`armduet.collision.detect_spheres`), plus the swept check
    between instants with chord-deviation bounds from each plan's hand accelerations."""
    ca, cb = a.centres(), b.centres()
    at = collision.detect_spheres(
        ca, a.period, a.start, cb, b.period, b.start, a.robot.sphere_radius, b.robot.sphere_radius
    )
    dev = [chord_deviation(plan.period, np.vstack([t.vdot for t in plan.trajectories])) for plan in (a, b)]
    swept = collision.detect_swept(
        ca,
        a.period,
        a.start,
        cb,
        b.period,
        b.start,
        a.robot.sphere_radius,
        b.robot.sphere_radius,
        deviation_a=dev[0],
        deviation_b=dev[1],
    )
    at["swept"] = swept
    at["chord_deviation_m"] = dev
    return at


def collision_map(moving: TimedPlan, other: TimedPlan) -> collision.CollisionMap:
    """The collision map (Section 4.3.3) of ``moving``'s timed trajectory
    against ``other``'s path: at every servo instant of ``moving``, the
    traveled-length intervals of ``other``'s path within r1 + r2 (eq. 4.29)."""
    return collision.collision_map(
        moving.centres(), other.path_vertices(), moving.robot.sphere_radius + other.robot.sphere_radius
    )


def curve_on_grid(moving: TimedPlan, other: TimedPlan) -> NDArray[np.float64]:
    """``other``'s traveled length at each servo instant of ``moving`` (resting before and after its own span)."""
    return np.asarray(
        _core.resample_lengths(
            other.traveled_length(),
            other.period,
            other.start,
            moving.period,
            moving.start,
            len(moving.centres()),
        )
    )


def map_report(cell: Workcell, moving: str, other: str) -> dict[str, Any]:
    """Plans both robots, detects, builds the map of ``moving`` against
    ``other``'s path, and checks ``other``'s traveled-length curve."""
    a, b = cell.plan(moving), cell.plan(other)
    det = detect(a, b)
    cmap = collision_map(a, b)
    curve = curve_on_grid(a, b)
    check = cmap.check_curve(curve)
    return {"plans": (a, b), "detection": det, "map": cmap, "curve": curve, "curve_check": check}
