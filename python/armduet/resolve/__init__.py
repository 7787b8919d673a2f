"""Conflict resolution in a workcell (thesis Sections 2.5, 4.3.2, 4.4 and
6.4), for two to eight robots, each with a task of one or more moves.

The robots go in an order (from their priorities, or searched for the
smallest makespan with ``[resolve].yield = "auto"``): the first keeps its
plan, each later one yields to all before it. A yielding robot keeps its
start and end poses but may wait before any move, slow down or change its
path, according to its rules (``may_retime``, ``may_change_path``,
``may_reduce_speed``, ``max_start_delay``, ``deadline``), which put it in
one of the thesis's four cases. Every alternative is planned and verified
in the Rust core (:func:`armduet._core.resolve_cell`, and
:func:`armduet._core.resolve_pair` for assumed windows); the earliest
admissible arrival of each move wins. The same run gives two baselines
(one robot at a time; interference zones with interlocks). The result is
checked once more here, independently (:func:`final_check`): every final
trajectory by the planner's verifier, and every pair by the swept sphere
check between servo instants. With ``collision = "whole_arm"``
two robots are resolved on whole arms, tools and fixed obstacles
(:mod:`armduet.resolve.whole_arm`) and checked the same way.

Units: s, m, rad; positions in the world frame unless a name says ``base``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from armduet import _core
from armduet.errors import ScenarioError
from armduet.resolve import cell as cell_step
from armduet.resolve import whole_arm as whole_arm_step
from armduet.resolve.check import final_check, windows_clear
from armduet.resolve.model import Alternative, Attempt, Failure, Order
from armduet.resolve.result import ConflictError, Resolution
from armduet.workcell import StandStill, TimedPlan, Workcell


def _moving(plans: dict[str, TimedPlan]) -> list[str]:
    return [n for n, p in plans.items() if any(not isinstance(t, StandStill) for t in p.trajectories)]


def _against_windows(cell: Workcell, plans: dict[str, TimedPlan], name: str) -> Order:
    """Section 6.4: the one moving robot against the assumed windows."""
    robot = cell.robot(name)
    plan = plans[name]
    if len(plan.trajectories) != 1:
        raise ScenarioError(
            f"{cell.name}: [resolve].windows is for one move of one robot; {name!r} has {len(plan.trajectories)}"
        )
    traj = plan.trajectories[0]
    s = cell.resolve
    raw = _core.resolve_pair(
        robot.placement.arm,
        traj.native,
        base_position=robot.placement.base_position,
        base_rotation=robot.placement.base_rotation,
        start_time=plan.start,
        radius=robot.sphere_radius,
        clearance=s.clearance,
        may_retime=robot.may_retime,
        may_change_path=robot.may_change_path,
        max_start_delay=robot.max_start_delay,
        deadline=robot.deadline,
        max_segments=s.max_segments,
        bisections=s.bisections,
        detour_allowance=s.detour_allowance,
        windows=s.windows,
    )
    a = cell_step.attempt(raw, name, None, traj)
    final = dict(plans)
    if a.solved:
        alt = a.alternatives[a.chosen]
        wps = np.asarray(alt.trajectory.native.waypoints)
        move = plan.moves[0]
        moves = [type(move)(wps[0], wps[-1], list(wps[1:-1]), None, move.dwell)]
        final[name] = TimedPlan(robot, [alt.trajectory], [alt.start_time], cell.period, moves=moves)
        a.plans = final
    makespan = max(p.end for p in final.values()) if a.solved else None
    return Order([name], [a], makespan, None, final if a.solved else {})


def resolve(cell: Workcell, plans: dict[str, TimedPlan] | None = None, baselines: bool = True) -> Resolution:
    """Plans every robot (unless ``plans`` are given) and coordinates them:
    the robots in order, each resolved against all before it, move by move
    (or, in a one-robot scenario, the robot against the workcell's assumed
    collision windows).

    The order follows ``cell.resolve.yield_mode``: by priority (the lower
    yields to the higher; if that order cannot be completed, the others are
    tried until one can), ``"auto"`` (every order up to four robots, a local
    search above; the smallest makespan kept), or a robot's name (it yields
    to all the others). With ``baselines``, the same run also schedules the
    robots one at a time and by interference zones with interlocks. Returns a
    :class:`Resolution` whether or not a solution exists;
    :meth:`Resolution.require` raises when it does not."""
    # In the whole-arm model a robot whose line hits a fixed obstacle and
    # that may change its path goes around it first (via points).
    plans = dict(plans) if plans is not None else cell.plan_all(avoid_obstacles=True)
    moving = _moving(plans)
    windows_mode = bool(cell.resolve.windows)
    if windows_mode:
        if len(moving) != 1:
            raise ScenarioError(
                f"{cell.name}: [resolve].windows is for a scenario with one moving robot; it has {len(moving)}"
            )
        order = _against_windows(cell, plans, moving[0])
        res = Resolution(cell, plans, [order], 0 if order.solved else None, {})
    else:
        if len(plans) < 2:
            raise ScenarioError(
                f"{cell.name}: conflict resolution needs two robots or more (or [resolve].windows for one)"
            )
        if len(plans) > 8:
            raise ScenarioError(
                f"{cell.name}: conflict resolution handles 2 to 8 robots; the workcell has {len(plans)}"
            )
        if cell.whole_arm:
            # Two robots on whole arms: the pair resolver of the core (whole_arm.py).
            found, kept = whole_arm_step.orders(cell, plans)
            res = Resolution(cell, plans, found, kept, {})
            res.check = final_check(cell, res.final, windows_mode)
            return res
        raw = cell_step.coordinate(cell, plans, baselines)
        orders = cell_step.orders(raw, plans)
        res = Resolution(
            cell,
            plans,
            orders,
            raw["kept"],
            {},
            {"sequential": raw["sequential"], "interlocks": raw["interlocks"]} if baselines else {},
            raw["lower_bound"],
            raw["deadlock"],
        )
    res.check = final_check(cell, res.final, windows_mode)
    if windows_mode:
        clear = windows_clear(res.final[moving[0]], cell.resolve.windows)
        res.check["windows_clear"] = clear
        res.check["passed"] = res.check["passed"] and clear
    return res


def curve_against_windows(plan: TimedPlan) -> NDArray[np.float64]:
    """(t, traveled length) rows of a one-robot plan, for drawing it over assumed windows."""
    t = plan.start + np.arange(len(plan.traveled_length())) * plan.period
    return np.column_stack([t, plan.traveled_length()])


__all__ = [
    "Alternative",
    "Attempt",
    "ConflictError",
    "Failure",
    "Order",
    "Resolution",
    "curve_against_windows",
    "final_check",
    "resolve",
]
