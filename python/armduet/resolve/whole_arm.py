"""Conflict resolution on whole arms: two robots with one move
each, every alternative of the resolver (delays, Procedure TS, C2, Procedure
PM, via points around the settled robot) judged in the core on both arms'
capsules, their tools and the cell's fixed obstacles
(:func:`armduet._core.resolve_pair` with the whole-arm keywords, the
core's ``WholeArmOccupancy``).

The cell coordinator (:func:`armduet._core.resolve_cell`: three to eight
robots, tasks of several moves) still judges wrist spheres; a whole-arm cell
beyond two robots with one move each is refused with a :class:`ScenarioError`
that says so.

Units: s, m, rad; positions in the world frame unless a name says ``base``.
"""

from __future__ import annotations

import numpy as np

from armduet import _core
from armduet.errors import ScenarioError
from armduet.resolve import cell as cell_step
from armduet.resolve.model import Attempt, Failure, Order
from armduet.workcell import Move, StandStill, TimedPlan, Workcell, chord_deviation


def supported(cell: Workcell, plans: dict[str, TimedPlan]) -> None:
    """Raises :class:`ScenarioError` unless the whole-arm resolver covers the
    cell: two robots, each with at most one move that moves."""
    moving = {n: sum(not isinstance(t, StandStill) for t in p.trajectories) for n, p in plans.items()}
    many = {n: k for n, k in moving.items() if k > 1}
    if len(plans) != 2 or many:
        what = (
            f"{len(plans)} robots"
            if len(plans) != 2
            else ", ".join(f"{n!r} has {k} moves" for n, k in many.items())
        )
        raise ScenarioError(
            f'{cell.name}: collision = "whole_arm" resolves two robots with one move each ({what}); '
            "the cell coordinator of several robots and moves judges wrist spheres: set collision = "
            '"wrist_sphere" in [scenario] for this cell'
        )


def _attempt(cell: Workcell, plans: dict[str, TimedPlan], yielding: str, keeping: str) -> Attempt:
    """``yielding``'s move resolved against ``keeping``'s timed plan and the
    fixed obstacles, on whole arms."""
    robot = cell.robot(yielding)
    plan = plans[yielding]
    moving = [i for i, t in enumerate(plan.trajectories) if not isinstance(t, StandStill)]
    if not moving:
        reason = f"robot {yielding!r} cannot yield: it stands still"
        return Attempt(yielding, keeping, 0, True, None, None, [], None, reason, None, obstacles=[keeping])
    index = moving[0]
    traj = plan.trajectories[index]
    settings = cell.resolve
    other = plans[keeping]
    oq = other.joints()
    raw = _core.resolve_pair(
        robot.placement.arm,
        traj.native,
        base_position=robot.placement.base_position,
        base_rotation=robot.placement.base_rotation,
        start_time=plan.start_times[index],
        radius=robot.sphere_radius,
        clearance=settings.clearance,
        may_retime=robot.may_retime,
        may_change_path=robot.may_change_path,
        max_start_delay=robot.max_start_delay,
        deadline=robot.deadline,
        max_segments=settings.max_segments,
        bisections=settings.bisections,
        detour_allowance=settings.detour_allowance,
        obstacle_centres=other.centres(),
        obstacle_period=other.period,
        obstacle_start=other.start,
        obstacle_path=other.path_vertices(),
        obstacle_radius=cell.robot(keeping).sphere_radius,
        obstacle_deviation=chord_deviation(other.period, np.vstack([t.vdot for t in other.trajectories])),
        geometry=robot.collision_geometry(),
        obstacle_arm=other.robot.placement.arm,
        obstacle_geometry=other.robot.collision_geometry(),
        obstacle_base=other.robot.placement.base_matrix,
        obstacle_q=oq[0],
        obstacle_qd=oq[1],
        obstacle_qdd=oq[2],
        obstacle_jerk=oq[3],
        fixed_obstacles=[o.to_core() for o in cell.obstacles],
    )
    a = cell_step.attempt(raw, yielding, keeping, traj)
    if a.solved:
        alt = a.alternatives[a.chosen]
        wps = np.asarray(alt.trajectory.native.waypoints)
        move = plan.moves[index]
        new = dict(plans)
        # The path may have changed: the new plan runs through the chosen corners.
        new[yielding] = TimedPlan(
            robot,
            [alt.trajectory],
            [alt.start_time],
            cell.period,
            moves=[Move(wps[0], wps[-1], list(wps[1:-1]), None, move.dwell)],
        )
        a.plans = new
    return a


def orders(cell: Workcell, plans: dict[str, TimedPlan]) -> tuple[list[Order], int | None]:
    """The orders tried (the first robot keeps its plan, the second yields)
    and the index of the one kept: by ``[resolve].yield`` as the cell
    coordinator orders robots (:func:`armduet.resolve.cell.preferred_order`);
    the other order is tried when the first cannot be completed, or always
    with ``"auto"``, which keeps the smaller makespan."""
    supported(cell, plans)
    first, search = cell_step.preferred_order(cell, list(plans))
    out: list[Order] = []
    for keeping, yielding in ((first[0], first[1]), (first[1], first[0])):
        a = _attempt(cell, plans, yielding, keeping)
        a.order = len(out)
        waits: dict[str, list[float]] = {}
        failure = None
        if a.solved:
            alt = a.alternatives[a.chosen]
            waits = {keeping: [0.0], yielding: [float(alt.start_delay or 0.0)]}
        else:
            failure = Failure(
                yielding, 0, keeping, False, "unresolved", a.reason or "no admissible alternative"
            )
        out.append(Order([keeping, yielding], [a], a.makespan if a.solved else None, failure, a.plans, waits))
        if not a.conflict or (a.solved and search != "best"):
            break
    solved = [i for i, o in enumerate(out) if o.solved]
    kept = min(solved, key=lambda i: out[i].makespan or float("inf")) if solved else None
    return out, kept


__all__ = ["orders", "supported"]
