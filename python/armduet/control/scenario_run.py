"""A scenario from file to execution: plan, resolve, simulate
(:func:`run_scenario`), and the executed whole-arm clearance and link
tracking error of a run."""

from __future__ import annotations

from typing import Any

from armduet.control.plans import ArmPlan, plans_from_workcell
from armduet.control.simulation import Simulation, clearance, simulate

#: The controllers whose executed whole-arm clearance ``armduet simulate``
#: judges (exit 1 when negative): the adaptive controller of Chapter 5, whose
#: measured link tracking error the whole-arm default clearance is derived
#: from (:data:`armduet.geometry.WHOLE_ARM_CLEARANCE`). The baselines are
#: reported beside it, not judged: computed torque and PD are the comparisons
#: of Chapter 5 (their errors are 2.5-4x the adaptive one's), and the
#: feed-forward baseline runs open loop and drifts by decimetres.
JUDGED_CONTROLLERS = ("adaptive",)


def run_scenario(
    path: str,
    controllers: list[str],
    *,
    payload_kg: float = 2.5,
    pick_time: float = 0.0,
    noise_q: float = 0.0,
    noise_qd: float = 0.0,
    delays: dict[str, float] | None = None,
    resolve: bool = True,
    options: dict[str, Any] | None = None,
) -> tuple[list[ArmPlan], list[Simulation], dict[str, Any]]:
    """Plans a scenario, coordinates its robots when their plans collide
    (:func:`armduet.resolve.resolve`, when ``resolve``; two to eight robots),
    and simulates the resulting plans once per controller kind, every robot at
    once. ``delays`` (s by robot name) shift robots' starts further, after
    resolution.

    Raises :class:`armduet.ConflictError` when the plans collide and no
    resolution exists under the scenario's rules."""
    from armduet import resolve as resolve_stage
    from armduet import scenario

    cell = scenario.load_scenario(scenario.scenario_path(path))
    # As `armduet plan`: a robot that may change its path goes around fixed obstacles.
    timed = cell.plan_all(avoid_obstacles=True)
    info: dict[str, Any] = {"scenario": str(path), "delays_s": {}}
    # A robot standing still is an obstacle the others are resolved around (Section 4.2).
    moving = [n for n, p in timed.items() if any(hasattr(t, "q") for t in p.trajectories)]
    if resolve and ((len(timed) >= 2 and moving) or cell.resolve.windows):
        res = resolve_stage.resolve(cell, timed, baselines=False)
        if any(a.conflict for a in res.attempts):
            res.require()
            d = res.decision
            alt = d.alternatives[d.chosen]
            info["resolution"] = {
                "yielding": d.yielding,
                "case": d.case,
                "strategy": alt.strategy,
                "start_delay_s": alt.start_delay,
                "arrival_s": alt.arrival,
                "order": res.order.robots if res.order else None,
                "waits_s": res.waits(),
                "makespan_s": res.makespan,
                "planned_swept_margin_m": [p["swept_min_margin_m"] for p in res.check["pairs"]],
            }
        timed = res.final
    plans = plans_from_workcell(timed)
    for name, d in (delays or {}).items():
        p = next(p for p in plans if p.name == name)
        p.start_time += d
        info["delays_s"][name] = d
    info["planned_clearance_m"] = clearance(plans) if len(plans) > 1 else None
    sims = [
        simulate(
            plans,
            c,
            payload_kg=payload_kg,
            pick_time=pick_time,
            noise_q=noise_q,
            noise_qd=noise_qd,
            options=options,
        )
        for c in controllers
    ]
    if cell.whole_arm:
        info["whole_arm_clearance"] = {s.controller: executed_whole_arm_clearance(cell, s) for s in sims}
    return plans, sims, info


def executed_whole_arm_clearance(cell: Any, sim: Simulation, planned: bool = False) -> dict[str, Any]:
    """The executed whole-arm clearance (m) of one run: the least
    exact distance between every pair of robots' capsules (and tools), and
    between each robot and each fixed obstacle, over the servo instants of
    the measured joint vectors, by the core's whole-arm swept check (the
    joints taken as moving linearly between the measured instants).
    ``negative`` lists what overlapped; ``link_tracking_error_m`` is
    :func:`link_tracking_error` by robot. With ``planned``, the same of the
    planned joint vectors on the same instants (what the executed figures
    are compared with)."""
    from armduet import _core

    runs = {r.name: r for r in sim.robots}
    joints = {r.name: r.q_n if planned else r.q for r in sim.robots}
    names = list(runs)
    out: dict[str, Any] = {"pairs": [], "obstacles": [], "units": "m"}
    for i, a in enumerate(names):
        ra = cell.robot(a)
        common = {"period": sim.period, "base_a": ra.placement.base_matrix, "start_a": float(runs[a].t[0])}
        if cell.obstacles:
            for ob in cell.obstacles:
                one = _core.detect_swept_whole_arm(
                    ra.placement.arm, ra.collision_geometry(), joints[a], obstacles=[ob.to_core()], **common
                )["obstacles"]
                out["obstacles"].append(
                    {
                        "robot": a,
                        "obstacle": ob.name,
                        "min_distance_m": one["min_distance"],
                        "time_s": one["min_distance_time"],
                        "closest_part": one["closest_names"][0],
                    }
                )
        for b in names[i + 1 :]:
            rb = cell.robot(b)
            d = _core.detect_swept_whole_arm(
                ra.placement.arm,
                ra.collision_geometry(),
                joints[a],
                arm_b=rb.placement.arm,
                geometry_b=rb.collision_geometry(),
                q_b=joints[b],
                base_b=rb.placement.base_matrix,
                start_b=float(runs[b].t[0]),
                **common,
            )["pair"]
            out["pairs"].append(
                {
                    "robots": [a, b],
                    "min_distance_m": d["min_distance"],
                    "time_s": d["min_distance_time"],
                    "closest": list(d["closest_names"]),
                }
            )
    out["negative"] = [
        e
        for e in out["pairs"] + out["obstacles"]
        if e["min_distance_m"] is not None and e["min_distance_m"] < 0
    ]
    if not planned:
        out["link_tracking_error_m"] = link_tracking_error(cell, sim)
        # Read through the package, so that a caller (or a test) that sets
        # armduet.control.JUDGED_CONTROLLERS changes this record as the CLI's verdict.
        from armduet import control

        out["judged"] = sim.controller in control.JUDGED_CONTROLLERS
    return out


def link_tracking_error(cell: Any, sim: Simulation) -> dict[str, float]:
    """Per robot, the largest distance (m) by which any end point of any of
    its collision parts (link capsules, tool; :meth:`Robot.collision_geometry`)
    lies from where the plan puts it, over every servo instant of the run:
    max over k, parts and ends of |p(q_k) - p(q_n,k)|, q measured and q_n
    planned.

    Why it is the number that matters: the distance between two capsules is
    1-Lipschitz in each end point of their axes (the closest points are convex
    combinations of the ends, so moving every end by at most e moves every
    point of the axis by at most e), hence every executed clearance is at least
    the planned one less the two robots' link tracking errors (less one
    robot's, against a fixed obstacle). The whole-arm default clearance
    (:data:`armduet.geometry.WHOLE_ARM_CLEARANCE`) is set from it. The core
    computes it (:func:`armduet._core.link_tracking_error`)."""
    from armduet import _core

    out = {}
    for run in sim.robots:
        robot = cell.robot(run.name)
        place = robot.placement
        out[run.name] = _core.link_tracking_error(
            place.arm, robot.collision_geometry(), run.q, run.q_n, base=place.base_matrix
        )
    return out
