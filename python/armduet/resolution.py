"""Conflict resolution between two robots of a workcell (thesis Sections 2.5,
4.3.2, 4.4 and 6.4).

One robot yields: it keeps its start and end poses but may wait, slow down
or change its path, according to its rules (``may_retime``,
``may_change_path``, ``max_start_delay``, ``deadline``), which put it in one
of the thesis's four cases. The other keeps its plan. Every alternative the
case admits is planned and verified in the Rust core
(:func:`armduet._core.resolve_conflict`); the earliest admissible arrival
wins. The result is checked once more here, independently: both final
trajectories by the planner's verifier, and the pair by the swept sphere
check between servo instants.

Units: s, m, rad; positions in the world frame unless a name says ``base``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from armduet import _core
from armduet.errors import ScenarioError
from armduet.geometry import base_matrix, whole_arm_check
from armduet.outputs import write_json
from armduet.planning import Trajectory
from armduet.workcell import (
    StandStill,
    TimedPlan,
    Workcell,
    _chord_deviation,
    collision_map,
    curve_on_grid,
    detect,
)

# No collision-free plan under the constraints; raised by the core for a
# construction that does not exist, and by :meth:`Resolution.require`.
ConflictError = _core.ConflictError


@dataclass
class Alternative:
    """One alternative of Fig. 4.12 or Section 4.4.2, planned and judged.

    ``strategy`` names it (``delay_at_start``, ``speed_reduction_2``,
    ``speed_reduction_1_wait_at_ls``, ``detour_c2``, ``path_modification``,
    ``around_settled_robot``, ...). When ``ok``: the new trajectory (base
    frame), its start time and start delay (s), any wait at an intermediate
    point (s) and the traveled length there (m), the arrival time (s), the
    corner of a modified path (world, m) and its deviation from the original
    path (m), the swept margin beyond the required clearance (m), and whether
    the rules' limits hold (``admissible``, else ``inadmissible`` says why).
    Otherwise ``error`` says why there is no such plan."""

    strategy: str
    ok: bool
    error: str | None = None
    trajectory: Trajectory | None = None
    start_time: float | None = None
    start_delay: float | None = None
    wait: float | None = None
    wait_length: float | None = None
    arrival: float | None = None
    via: list[float] | None = None
    deviation: float = 0.0
    clear: bool = False
    margin: float | None = None
    min_distance: float | None = None
    verified: bool = False
    admissible: bool = False
    inadmissible: str | None = None

    def describe(self) -> dict[str, Any]:
        d = {
            k: getattr(self, k)
            for k in (
                "strategy",
                "ok",
                "error",
                "start_time",
                "start_delay",
                "wait",
                "wait_length",
                "arrival",
                "via",
                "deviation",
                "clear",
                "margin",
                "min_distance",
                "verified",
                "admissible",
                "inadmissible",
            )
        }
        d["units"] = "s, m (world frame)"
        if self.trajectory is not None:
            d["duration"] = self.trajectory.duration
            d["set_points"] = len(self.trajectory)
        return d


@dataclass
class Attempt:
    """The resolution with one particular robot yielding."""

    yielding: str
    keeping: str | None
    case: int
    conflict: bool
    window: dict[str, float] | None
    window_delay: float | None
    alternatives: list[Alternative]
    chosen: int | None
    reason: str | None
    geometry: dict[str, Any] | None
    plans: dict[str, TimedPlan] = field(default_factory=dict)

    @property
    def solved(self) -> bool:
        return self.chosen is not None

    @property
    def makespan(self) -> float:
        """The later arrival of the two robots (s); infinite when unsolved."""
        if not self.solved:
            return float("inf")
        return max(p.end for p in self.plans.values())

    def describe(self) -> dict[str, Any]:
        return {
            "yielding": self.yielding,
            "keeping": self.keeping,
            "case": self.case,
            "conflict": self.conflict,
            "window": self.window,
            "window_delay_s": self.window_delay,
            "chosen": None if self.chosen is None else self.alternatives[self.chosen].strategy,
            "reason": self.reason,
            "makespan_s": self.makespan if self.solved else None,
            "geometry": self.geometry,
            "alternatives": [a.describe() for a in self.alternatives],
        }


@dataclass
class Resolution:
    """The decision for a workcell: the attempt kept (``attempts[kept]``),
    every attempt made (one per robot tried as the yielding one), the plans
    before and after, and the independent check of the final plans."""

    cell: Workcell
    original: dict[str, TimedPlan]
    attempts: list[Attempt]
    kept: int | None
    check: dict[str, Any]

    @property
    def solved(self) -> bool:
        return self.kept is not None

    @property
    def decision(self) -> Attempt | None:
        return None if self.kept is None else self.attempts[self.kept]

    @property
    def final(self) -> dict[str, TimedPlan]:
        """The plans to run: the kept attempt's, or the originals when unsolved."""
        return self.decision.plans if self.decision is not None else self.original

    @property
    def reason(self) -> str | None:
        if self.solved:
            return None
        return (
            "; ".join(f"with {a.yielding!r} yielding: {a.reason}" for a in self.attempts)
            or "no robot may yield"
        )

    def require(self) -> Resolution:
        """Self, or :class:`ConflictError` when there is no solution."""
        if not self.solved:
            raise ConflictError(f"no collision-free plan for {self.cell.name!r}: {self.reason}")
        return self

    def account(self) -> str:
        """A short account for a terminal: the decision, the alternatives that
        worked, and the final check of each pair."""
        lines = []
        d = self.decision
        first = self.attempts[0] if self.attempts else None
        if first is not None and not first.conflict:
            lines.append(
                "no conflict: the planned trajectories are clear (swept check)"
                if self.solved
                else f"NO SOLUTION under the constraints: {self.reason}"
            )
        elif d is None:
            lines.append(f"NO SOLUTION under the constraints: {self.reason}")
        else:
            alt = d.alternatives[d.chosen]
            how = alt.strategy
            extra = []
            if alt.start_delay:
                extra.append(f"start delay {alt.start_delay:.2f} s")
            if alt.wait:
                extra.append(f"wait {alt.wait:.2f} s at {alt.wait_length * 100:.1f} cm")
            if alt.deviation:
                extra.append(f"path deviation {alt.deviation * 100:.1f} cm")
            lines.append(
                f"case {d.case}: {d.yielding} yields by {how}"
                + (f" ({', '.join(extra)})" if extra else "")
                + f"; arrives {alt.arrival:.2f} s; makespan {d.makespan:.2f} s"
            )
            ok = [a for a in d.alternatives[1:] if a.ok]
            lines.append(
                "alternatives: "
                + ", ".join(
                    f"{a.strategy} {a.arrival:.2f} s{'' if a.admissible else ' (inadmissible)'}" for a in ok
                )
            )
        chk = self.check
        if chk.get("collision") == "whole_arm":
            for pair in chk["pairs"]:
                lines.append(
                    f"final check {pair['robots'][0]}-{pair['robots'][1]} (whole arms): closest "
                    f"{pair['swept_min_distance_m'] * 1e3:.1f} mm ({pair['closest'][0]} - {pair['closest'][1]}) at "
                    f"{pair['swept_min_distance_time_s']:.2f} s, required {chk['required_clearance_m'] * 1e3:.1f} mm; "
                    f"{'PASSED' if not pair['swept_collides'] else 'FAILED'}"
                )
            for ob in chk["obstacles"]:
                lines.append(
                    f"final check {ob['robot']}-obstacles: closest {ob['min_distance_m'] * 1e3:.1f} mm "
                    f"({ob['closest'][0]} - {ob['closest'][1]}) at {ob['min_distance_time_s']:.2f} s; "
                    f"{'PASSED' if not ob['swept_collides'] else 'FAILED'}"
                )
            lines.append(
                f"verified {all(chk['verified'].values())}; {'PASSED' if chk['passed'] else 'FAILED'}"
            )
            return "\n".join(lines)
        for pair in chk["pairs"]:
            lines.append(
                f"final check {pair['robots'][0]}-{pair['robots'][1]}: swept margin {pair['swept_min_margin_m'] * 1e3:.2f} mm, "
                f"closest {pair['swept_min_distance_m'] * 1e3:.1f} mm at {pair['swept_min_distance_time_s']:.2f} s; "
                f"verified {all(chk['verified'].values())}; {'PASSED' if chk['passed'] else 'FAILED'}"
            )
        return "\n".join(lines)

    def summary(self) -> dict[str, Any]:
        """Everything recorded in decision.json: the workcell (base poses,
        sphere radii, rules), each attempt with every alternative, the choice,
        durations before and after, and the final check."""
        before = {n: {"start_s": p.start, "end_s": p.end} for n, p in self.original.items()}
        after = {n: {"start_s": p.start, "end_s": p.end} for n, p in self.final.items()}
        return {
            "workcell": self.cell.describe(),
            "solved": self.solved,
            "reason": self.reason,
            "decision": None if self.decision is None else self.decision.describe(),
            "attempts": [a.describe() for a in self.attempts],
            "before": before,
            "after": after,
            "makespan_before_s": max(p.end for p in self.original.values()),
            "makespan_after_s": max(p.end for p in self.final.values()),
            "check": self.check,
        }

    def write(self, out_dir: str | Path, plots: bool = True) -> list[Path]:
        """Writes ``<robot>.csv`` (with ``.json`` sidecars) for each final
        trajectory, ``decision.json``, and the collision maps before and after
        (PNG and SVG) when ``plots``. Files are written to a temporary name
        first, so a failure leaves no half-written file."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        written: list[Path] = []
        for name, plan in self.final.items():
            for i, (traj, start) in enumerate(zip(plan.trajectories, plan.start_times)):
                if isinstance(traj, StandStill):
                    continue
                suffix = "" if len(plan.trajectories) == 1 else f"_move{i + 1}"
                written.append(traj.to_csv(out / f"{name}{suffix}.csv"))
                sidecar = out / f"{name}{suffix}.csv.json"
                meta = __import__("json").loads(sidecar.read_text())
                meta["start_time_s"] = start
                meta["note"] = (
                    "t is the time within the move; the move starts at start_time_s on the workcell clock"
                )
                write_json(sidecar, meta)
        decision = out / "decision.json"
        tmp = decision.with_name("decision.json.tmp")
        write_json(tmp, self.summary())
        tmp.replace(decision)
        written.append(decision)
        if plots:
            written += self.map_figures(out)
        return written

    def maps(self) -> dict[str, Any]:
        """The collision map of the keeping robot's timed trajectory against
        the yielding robot's path, with the yielder's traveled-length curve,
        before and after (``None`` for a one-robot scenario with windows)."""
        d = self.decision or (self.attempts[0] if self.attempts else None)
        if d is None or d.keeping is None or self.cell.whole_arm:
            # The figures draw the wrist-sphere map (eq. 4.29); the whole-arm
            # map is not drawn yet.
            return {}
        out = {}
        for label, plans in (("before", self.original), ("after", self.final)):
            keep, move = plans[d.keeping], plans[d.yielding]
            out[label] = {
                "map": collision_map(keep, move),
                "curve": curve_on_grid(keep, move),
                "start": keep.start,
                "period": keep.period,
            }
        return out

    def map_figures(self, out: Path) -> list[Path]:
        from armduet import plots

        paths: list[Path] = []
        for label, m in self.maps().items():
            title = (
                f"Collision map {label} resolution ({self.decision.yielding if self.decision else ''} yields)"
            )
            paths += plots.collision_map_figure(
                m["map"],
                m["period"],
                out,
                curve=m["curve"],
                name=f"map_{label}",
                title=title,
                start=m["start"],
            )
        return paths


def _moving(plans: dict[str, TimedPlan]) -> list[str]:
    return [n for n, p in plans.items() if any(not isinstance(t, StandStill) for t in p.trajectories)]


def _order(cell: Workcell, names: list[str]) -> list[str]:
    """Which robots to try as the yielding one, in order."""
    mode = cell.resolve.yield_mode
    if mode == "auto":
        return names
    if mode != "priority":
        return [mode] + [n for n in names if n != mode]
    # The lower priority yields; on a tie the later-listed robot does.
    ranked = sorted(names, key=lambda n: (cell.robot(n).priority, -names.index(n)))
    return ranked


def _attempt(cell: Workcell, plans: dict[str, TimedPlan], yielding: str, keeping: str | None) -> Attempt:
    robot = cell.robot(yielding)
    plan = plans[yielding]
    if len(plan.trajectories) != 1 or isinstance(plan.trajectories[0], StandStill):
        what = (
            "it stands still"
            if all(isinstance(t, StandStill) for t in plan.trajectories)
            else f"it has {len(plan.trajectories)} moves"
        )
        reason = (
            f"robot {yielding!r} cannot yield: conflict resolution changes a robot with one move (connected "
            f"segments allowed), and {what}"
        )
        return Attempt(yielding, keeping, 0, True, None, None, [], None, reason, None)
    traj: Trajectory = plan.trajectories[0]
    settings = cell.resolve
    kwargs: dict[str, Any] = dict(
        base_position=robot.base_position,
        base_rotation=robot.base_rotation,
        start_time=plan.start,
        radius=robot.sphere_radius,
        clearance=settings.clearance,
        may_retime=robot.may_retime,
        may_change_path=robot.may_change_path,
        max_start_delay=robot.max_start_delay,
        deadline=robot.deadline,
        max_segments=settings.max_segments,
        bisections=settings.bisections,
        detour_allowance=settings.detour_allowance,
    )
    if keeping is None:
        kwargs["windows"] = settings.windows
    else:
        other = plans[keeping]
        acc = [t.vdot for t in other.trajectories]
        kwargs.update(
            obstacle_centres=other.centres(),
            obstacle_period=other.period,
            obstacle_start=other.start,
            obstacle_path=other.path_vertices(),
            obstacle_radius=cell.robot(keeping).sphere_radius,
            obstacle_deviation=_chord_deviation(other.period, np.vstack(acc)),
        )
        if cell.whole_arm:
            # Whole arms (issue 14): every alternative judged on both arms'
            # capsules and the fixed obstacles.
            oq = other.joints()
            kwargs.update(
                geometry=robot.collision_geometry(),
                obstacle_arm=other.robot.model,
                obstacle_geometry=other.robot.collision_geometry(),
                obstacle_base=base_matrix(other.robot),
                obstacle_q=oq[0],
                obstacle_qd=oq[1],
                obstacle_qdd=oq[2],
                obstacle_jerk=oq[3],
                fixed_obstacles=[o.to_core() for o in cell.obstacles],
            )
    raw = _core.resolve_conflict(robot.model, traj.native, **kwargs)
    alternatives = []
    for c in raw["candidates"]:
        native = c.pop("trajectory", None)
        wrapped = None
        if native is not None:
            wrapped = Trajectory(
                native,
                np.asarray(native.waypoints),
                traj.limits,
                traj.orientation,
                traj.payload,
                traj.robot_name,
                traj.method,
                traj.relaxation,
            )
        alternatives.append(
            Alternative(
                trajectory=wrapped, **{k: c.get(k) for k in c if k in Alternative.__dataclass_fields__}
            )
        )
    attempt = Attempt(
        yielding,
        keeping,
        raw["case"],
        raw["conflict"],
        raw["window"],
        raw["window_delay"],
        alternatives,
        raw["chosen"],
        raw["reason"],
        raw["geometry"],
    )
    if attempt.solved:
        alt = alternatives[attempt.chosen]
        new = dict(plans)
        # The path may have changed: the map after resolution is drawn on the new one.
        new[yielding] = TimedPlan(
            robot,
            [alt.trajectory],
            [alt.start_time],
            cell.period,
            path_override=np.asarray(alt.trajectory.native.waypoints)[:, :3],
        )
        attempt.plans = new
    return attempt


def _check(cell: Workcell, plans: dict[str, TimedPlan], windows_mode: bool) -> dict[str, Any]:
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


def _windows_clear(plan: TimedPlan, windows: list[tuple[float, float, float, float]]) -> bool:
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


def resolve(cell: Workcell, plans: dict[str, TimedPlan] | None = None) -> Resolution:
    """Plans every robot (unless ``plans`` are given), and resolves the
    conflict between the two moving robots (or, in a one-robot scenario, of
    the robot with the workcell's assumed collision windows).

    Who yields follows ``cell.resolve.yield_mode``: by priority (the lower
    yields; if it may change neither its timing nor its path, case 4, the
    other yields), ``"auto"`` (both tried, the smaller makespan kept), or a
    robot's name. Returns a :class:`Resolution` whether or not a solution
    exists; :meth:`Resolution.require` raises when it does not."""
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
        order: list[tuple[str, str | None]] = [(moving[0], None)]
    else:
        if len(moving) > 2 or len(plans) > 2:
            raise ScenarioError(
                f"{cell.name}: conflict resolution handles two robots; the workcell has {len(plans)}"
            )
        if len(plans) < 2:
            raise ScenarioError(
                f"{cell.name}: conflict resolution needs two robots (or [resolve].windows for one)"
            )
        names = list(plans)
        order = [
            (n, next(m for m in names if m != n)) for n in _order(cell, [n for n in names if n in moving])
        ]
    attempts: list[Attempt] = []
    for yielding, keeping in order:
        attempt = _attempt(cell, plans, yielding, keeping)
        attempts.append(attempt)
        if not attempt.conflict:
            break
        if attempt.solved and cell.resolve.yield_mode != "auto":
            break
    solved = [i for i, a in enumerate(attempts) if a.solved]
    kept = min(solved, key=lambda i: attempts[i].makespan) if solved else None
    final = attempts[kept].plans if kept is not None else plans
    check = _check(cell, final, windows_mode)
    if windows_mode:
        clear = _windows_clear(final[moving[0]], cell.resolve.windows)
        check["windows_clear"] = clear
        check["passed"] = check["passed"] and clear
    return Resolution(cell, plans, attempts, kept, check)


def curve_against_windows(plan: TimedPlan) -> NDArray[np.float64]:
    """(t, traveled length) rows of a one-robot plan, for drawing it over assumed windows."""
    t = plan.start + np.arange(len(plan.traveled_length())) * plan.period
    return np.column_stack([t, plan.traveled_length()])


__all__ = ["Alternative", "Attempt", "ConflictError", "Resolution", "curve_against_windows", "resolve"]
