"""The independent final check of resolved plans, in Python: every
trajectory by the planner's verifier, every pair of robots by the swept
sphere check between servo instants (recomputed here from the plans, not
taken from the resolver) or, in the whole-arm model, by the whole-arm swept
check of every pair and of every robot against the fixed obstacles, and
assumed windows by step TS4 at every instant.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from armduet.geometry import whole_arm_check
from armduet.workcell import StandStill, TimedPlan, Workcell, detect


def final_check(cell: Workcell, plans: dict[str, TimedPlan], windows_mode: bool) -> dict[str, Any]:
    """The independent check of final plans: every trajectory verified, and
    each pair of robots clear by the swept check."""
    out: dict[str, Any] = {"verified": {}, "pairs": []}
    for name, plan in plans.items():
        out["verified"][name] = all(
            isinstance(t, StandStill) or t.summary()["verification"]["passed"] for t in plan.trajectories
        )
    names = list(plans)
    if cell.whole_arm:
        return _check_whole_arm(cell, plans, out, windows_mode)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            det = detect(plans[a], plans[b])
            sw = det["swept"]
            out["pairs"].append(
                {
                    "robots": [a, b],
                    "collides_at_instants": bool(det["collides"]),
                    "min_margin_at_instants_m": det["min_margin"],
                    "swept_collides": bool(sw["collides"]),
                    "swept_min_margin_m": sw["min_margin"],
                    "swept_min_distance_m": sw["min_distance"],
                    "swept_min_distance_time_s": sw["min_distance_time"],
                    "chord_deviation_m": det["chord_deviation_m"],
                }
            )
    out["windows_only"] = windows_mode
    out["collision_free"] = all(not p["swept_collides"] for p in out["pairs"])
    out["passed"] = out["collision_free"] and all(out["verified"].values())
    return out


def _check_whole_arm(
    cell: Workcell, plans: dict[str, TimedPlan], out: dict[str, Any], windows_mode: bool
) -> dict[str, Any]:
    """The final check on whole arms: each pair of robots and each robot
    against the fixed obstacles by the whole-arm swept check with the
    required clearance (every capsule pair at every instant, a proven bound
    between instants)."""
    clearance = cell.resolve.clearance
    names = list(plans)
    out["collision"] = "whole_arm"
    out["required_clearance_m"] = clearance
    out["obstacles"] = []
    for i, a in enumerate(names):
        if cell.obstacles:
            sw = whole_arm_check(plans[a], None, cell.obstacles, clearance)["obstacles"]
            out["obstacles"].append(
                {
                    "robot": a,
                    "swept_collides": bool(sw["collides"]),
                    "min_distance_m": sw["min_distance"],
                    "min_distance_time_s": sw["min_distance_time"],
                    "closest": list(sw["closest_names"]),
                    "lower_bound_m": sw["lower_bound"],
                }
            )
        for b in names[i + 1 :]:
            sw = whole_arm_check(plans[a], plans[b], None, clearance)["pair"]
            out["pairs"].append(
                {
                    "robots": [a, b],
                    "swept_collides": bool(sw["collides"]),
                    "swept_min_margin_m": sw["min_margin"],
                    "swept_min_distance_m": sw["min_distance"],
                    "swept_min_distance_time_s": sw["min_distance_time"],
                    "closest": list(sw["closest_names"]),
                    "lower_bound_m": sw["lower_bound"],
                }
            )
    out["windows_only"] = windows_mode
    out["collision_free"] = all(not p["swept_collides"] for p in out["pairs"] + out["obstacles"])
    out["passed"] = out["collision_free"] and all(out["verified"].values())
    return out


def windows_clear(plan: TimedPlan, windows: list[tuple[float, float, float, float]]) -> bool:
    """Step TS4 checked here, independently of the core: at every servo
    instant on the plan's grid from the earliest window start to the latest
    window end, the robot's (time, traveled length) lies in no closed window;
    before its start it rests at length 0, after its end at its last length."""
    lengths = plan.traveled_length()
    t0 = min(min(w[0] for w in windows), plan.start)
    t1 = max(max(w[1] for w in windows), plan.end)
    k = np.arange(np.floor((t0 - plan.start) / plan.period) - 1, np.ceil((t1 - plan.start) / plan.period) + 2)
    t = plan.start + k * plan.period
    s = lengths[np.clip(k, 0, len(lengths) - 1).astype(int)]
    return not any(np.any((t >= a) & (t <= b) & (s >= lo) & (s <= hi)) for a, b, lo, hi in windows)
