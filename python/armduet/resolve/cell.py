"""The cell's robots handed to the core coordinator
(:func:`armduet._core.resolve_cell`) and its answer turned back into timed
plans, attempts and orders.

Units: s, m, rad; positions in the world frame unless a name says ``base``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from armduet import _core
from armduet.core_types import (
    CellFailure,
    CellResolution,
    CellRobotSpec,
    ConflictResolution,
    MoveResolution,
    Timeline,
)
from armduet.resolve.model import Alternative, Attempt, Failure, Order
from armduet.trajectory import Trajectory
from armduet.workcell import Move, StandStill, TimedPlan, Workcell


def preferred_order(cell: Workcell, names: list[str]) -> tuple[list[str], str]:
    """The order to try first (the first robot keeps its plan) and the search
    (``"first_solved"`` or ``"best"``) from ``[resolve].yield``: by priority,
    the higher first (on a tie the earlier-listed robot); ``"auto"`` searches
    the orders for the smallest makespan; a robot's name puts it last, so it
    yields to all others."""
    ranked = sorted(names, key=lambda n: (-cell.robot(n).priority, names.index(n)))
    mode = cell.resolve.yield_mode
    if mode == "auto":
        return ranked, "best"
    if mode == "priority":
        return ranked, "first_solved"
    return [n for n in ranked if n != mode] + [mode], "first_solved"


def core_robots(cell: Workcell, plans: dict[str, TimedPlan]) -> list[CellRobotSpec]:
    """One dict per robot for the core: pose, sphere, rules and every move
    that moves (with its dwell and, when a scenario fixes it, its earliest start)."""
    settings = cell.resolve
    out = []
    for r in cell.robots:
        plan = plans[r.name]
        moves = []
        first_start = None
        for i, (traj, start) in enumerate(zip(plan.trajectories, plan.start_times)):
            if isinstance(traj, StandStill):
                continue
            m = plan.moves[i]
            moves.append(
                {
                    "trajectory": traj.native,
                    "dwell": m.dwell,
                    "earliest_start": start if moves and m.start_time is not None else None,
                    "plan": i % len(r.moves),
                }
            )
            if first_start is None:
                first_start = start
        stands_at = None
        if not moves:
            stands_at = r.placement.to_world(plan.trajectories[0].p[0][:3])[0]
        out.append(
            {
                "name": r.name,
                "model": r.placement.arm,
                "base_position": r.placement.base_position,
                "base_rotation": r.placement.base_rotation,
                "radius": r.sphere_radius,
                "start_time": plan.start if first_start is None else first_start,
                "moves": moves,
                "stands_at": stands_at,
                "may_retime": r.may_retime,
                "may_change_path": r.may_change_path,
                "may_reduce_speed": r.may_reduce_speed,
                "max_start_delay": r.max_start_delay,
                "deadline": r.deadline,
                "max_segments": settings.max_segments,
                "bisections": settings.bisections,
                "detour_allowance": settings.detour_allowance,
            }
        )
    return out


def alternatives(raw: ConflictResolution | MoveResolution, like: Trajectory | None) -> list[Alternative]:
    """The candidates of a core resolution, trajectories wrapped like ``like``."""
    out = []
    for c in raw["candidates"]:
        native = c.pop("trajectory", None)
        wrapped = None
        if native is not None and like is not None:
            wrapped = _wrap(native, like)
        fields = {k: c.get(k) for k in c if k in Alternative.__dataclass_fields__}
        out.append(Alternative(trajectory=wrapped, **fields))
    return out


def _wrap(native: Any, like: Trajectory) -> Trajectory:
    return Trajectory(
        native,
        np.asarray(native.waypoints),
        like.limits,
        like.orientation,
        like.payload,
        like.robot_name,
        like.method,
        like.relaxation,
    )


def attempt(
    raw: ConflictResolution | MoveResolution, yielding: str, keeping: str | None, like: Trajectory | None
) -> Attempt:
    """An attempt from a core resolution of ``yielding``'s move."""
    return Attempt(
        yielding,
        keeping,
        raw["case"],
        raw["conflict"],
        raw["window"],
        raw["window_delay"],
        alternatives(raw, like),
        raw["chosen"],
        raw["reason"],
        raw["geometry"],
        move=raw.get("move", 0),
        obstacles=list(raw.get("obstacles", [] if keeping is None else [keeping])),
    )


def _failure(raw: CellFailure | None) -> Failure | None:
    if raw is None:
        return None
    return Failure(raw["robot"], raw["move"], raw["blocking"], raw["settled"], raw["kind"], raw["reason"])


def _moving_indices(plan: TimedPlan) -> list[int]:
    return [i for i, t in enumerate(plan.trajectories) if not isinstance(t, StandStill)]


def resolved_plan(plan: TimedPlan, timeline: Timeline) -> TimedPlan:
    """The timed plan of a robot's resolved timeline: each moving move's new
    trajectory and start, its move's corners as the new path."""
    idx = _moving_indices(plan)
    if not idx:
        return plan
    trajs, starts, moves = [], [], []
    for i, m in zip(idx, timeline["moves"]):
        old = plan.trajectories[i]
        traj = _wrap(m["trajectory"], old)
        wps = np.asarray(traj.native.waypoints)
        move = plan.moves[i]
        moves.append(Move(wps[0], wps[-1], list(wps[1:-1]), None, move.dwell))
        trajs.append(traj)
        starts.append(float(m["start"]))
    return TimedPlan(plan.robot, trajs, starts, plan.period, moves=moves)


def orders(raw: CellResolution, plans: dict[str, TimedPlan]) -> list[Order]:
    """Every order of the core's answer, with attempts; the kept (or first)
    order also with its timed plans."""
    shown = raw["kept"] if raw["kept"] is not None else 0
    out = []
    for k, o in enumerate(raw["orders"]):
        attempts: list[Attempt] = []
        final: dict[str, TimedPlan] = {}
        waits: dict[str, list[float]] = {}
        timelines: dict[str, list[dict[str, Any]]] = {}
        for oid in o["outcomes"]:
            oc = raw["outcomes"][oid]
            name = oc["robot"]
            plan = plans[name]
            idx = _moving_indices(plan)
            for res in oc["resolutions"]:
                like = plan.trajectories[idx[res["move"]]] if k == shown and idx else None
                a = attempt(res, name, res.get("blocking"), like)
                a.order = k
                attempts.append(a)
            if oc["timeline"] is not None:
                waits[name] = [float(m["wait"]) for m in oc["timeline"]["moves"]]
                timelines[name] = [
                    {k: v for k, v in m.items() if k != "trajectory"} for m in oc["timeline"]["moves"]
                ]
                if k == shown:
                    final[name] = resolved_plan(plan, oc["timeline"])
        if o["makespan"] is not None:
            for a in attempts:
                a.plans = final
        out.append(
            Order(
                list(o["order"]),
                attempts,
                o["makespan"],
                _failure(o["failure"]),
                final,
                waits,
                timelines,
                o.get("kind", "order"),
            )
        )
    return out


def coordinate(cell: Workcell, plans: dict[str, TimedPlan], baselines: bool = True) -> CellResolution:
    """The core's answer for the cell's robots (see :func:`armduet._core.resolve_cell`)."""
    names = [r.name for r in cell.robots]
    order, search = preferred_order(cell, names)
    return _core.resolve_cell(
        core_robots(cell, plans),
        order=[names.index(n) for n in order],
        search=search,
        clearance=cell.resolve.clearance,
        max_orders=cell.resolve.max_orders,
        baselines=baselines,
    )
