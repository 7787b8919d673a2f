"""The whole scenario report that ``armduet report`` (and ``armduet demo``) write."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from armduet.progress import Progress
from armduet.report.builder import Report
from armduet.report.scene import scene_from_plans
from armduet.report.sections import add_collision_map, add_torques, add_trajectory, map_rows
from armduet.report.thesis_tables import add_thesis_tables


def _planned_moves(robot: Any, plans: dict[str, Any]) -> list[tuple[str, Any]]:
    """A robot's planned moves with their labels, each distinct move once (a
    repeated cycle runs the same plans); moves that stand still are left out."""
    trajs = plans[robot.name].trajectories[: len(robot.moves)]
    return [
        (robot.name if len(robot.moves) == 1 else f"{robot.name} move {i + 1}", traj)
        for i, traj in enumerate(trajs)
        if hasattr(traj, "q")
    ]


def _detection_rows(det: dict[str, Any]) -> list[list[Any]]:
    sw = det["swept"]
    return [
        ["wrist spheres collide at a servo instant", det["collides"]],
        ["first colliding instant (s)", det["first_collision_time"]],
        ["last colliding instant (s)", det["last_collision_time"]],
        ["minimum margin at the instants (mm)", det["min_margin"] * 1e3],
        ["at (s)", det["min_margin_time"]],
        ["swept check: collides between instants", sw["collides"]],
        ["swept check: minimum margin (mm)", sw["min_margin"] * 1e3],
        ["chord-deviation bounds (mm)", ", ".join(f"{d * 1e3:.3f}" for d in det["chord_deviation_m"])],
    ]


def scenario_report(
    cell: Any,
    *,
    moving: str | None = None,
    other: str | None = None,
    resolved: dict[str, Any] | None = None,
    resolved_note: str = "",
    thesis_tables: bool = True,
    title: str | None = None,
    quiet: bool | None = None,
) -> Report:
    """The report of a workcell (``workcell.Workcell``): every robot planned
    and verified, the detection between ``moving`` and ``other`` (default:
    the first two robots), the collision map before (and, with
    ``resolved``, a dict of resolved ``TimedPlan`` by robot name, after)
    conflict resolution, each robot's joint figures and torques, the
    thesis's tables beside ours, and the 3D view of the original plan (and
    the resolved one). Add further sections to the returned Report, then
    :meth:`Report.write` it."""
    from armduet import workcell

    names = [r.name for r in cell.robots]
    steps = len(cell.robots) * 2 + 3 + (2 if resolved else 0) + (1 if thesis_tables else 0)
    bar = Progress(steps, "report", quiet=quiet)
    plans = {}
    for r in cell.robots:
        # As `armduet plan`: a robot that may change its path goes around fixed obstacles.
        plans[r.name] = cell.plan(r, avoid_obstacles=True)
        bar.update(1, f"planned {r.name}")
    rep = Report(
        title or f"armduet report: {cell.name}",
        subtitle=f"{len(cell.robots)} robot(s), servo period {cell.period * 1e3:g} ms",
    )
    rep.add_section(
        "Workcell",
        "Base poses in the world frame, wrist-sphere radii and the planned tasks. "
        "Every trajectory below was checked by armduet's independent verifier (bounds, path, end points).",
    )
    rows = []
    for r in cell.robots:
        plan = plans[r.name]
        verified = all(
            t.summary()["verification"]["passed"] for t in plan.trajectories if hasattr(t, "summary")
        )
        rows.append(
            [
                r.name,
                ", ".join(f"{v:.3f}" for v in r.placement.base_position),
                ", ".join(f"{v:.1f}" for v in np.degrees(r.placement.base_euler)),
                r.sphere_radius,
                len(r.moves),
                plan.start,
                plan.end,
                verified,
            ]
        )
    rep.add_table(
        "Robots and plans",
        [
            "robot",
            "base position (m)",
            "base Euler angles (deg)",
            "sphere radius (m)",
            "moves",
            "start (s)",
            "end (s)",
            "verified",
        ],
        rows,
        formats=[None, None, None, ".3f", "d", ".2f", ".2f", None],
    )
    rep.set_scene(
        scene_from_plans(plans, resolved, obstacles=cell.obstacles),
        "3D view of the workcell",
        "Both arms over time, as planned. Wrist spheres turn red at the instants where they overlap in the "
        "original plan; those instants are marked red on the time slider."
        + (" Choose the resolved plan under 'run' to see it without the conflict." if resolved else ""),
    )
    bar.update(1, "3D view")
    if len(names) >= 2:
        mv = moving or names[0]
        ot = other or next(n for n in names if n != mv)
        a, b = plans[mv], plans[ot]
        det = workcell.detect(a, b)
        cmap = workcell.collision_map(a, b)
        curve = workcell.curve_on_grid(a, b)
        check = cmap.check_curve(curve)
        rep.add_section(
            "Collision detection and the collision map",
            f"Wrist spheres of {mv} and {ot} at every servo instant of their common time grid and between instants "
            f"(swept check with chord-deviation bounds). The collision map (Section 4.3.3, eq. 4.29) shows, at each "
            f"servo instant of {mv}, the traveled lengths of {ot}'s path within the radius sum; {ot}'s traveled-length "
            f"curve enters a region where the original plans collide.",
        )
        rep.add_table(
            f"Detection: {mv} against {ot} (original plans)",
            ["quantity", "value"],
            _detection_rows(det),
            formats=[None, ".3f"],
        )
        add_collision_map(
            rep,
            cmap,
            cell.period,
            curve,
            f"Collision map before resolution: {mv} against the path of {ot}",
            f"Collision map before conflict resolution: {mv}'s servo time against the traveled length of "
            f"{ot}'s path; windows dashed, {ot}'s traveled-length curve solid",
            name="collision_map_before",
            start=a.start,
        )
        win_cols = ["region", "k_s", "k_e", "t_s (s)", "t_e (s)", "l_s (cm)", "l_e (cm)", "curve enters"]
        win_fmt = [None, "d", "d", ".2f", ".2f", ".2f", ".2f", None]
        rep.add_table(
            "Collision regions and windows (before)",
            win_cols,
            map_rows(cmap, cell.period, check),
            formats=win_fmt,
        )
        bar.update(1, "collision map")
        if resolved:
            ra, rb = resolved[mv], resolved[ot]
            rdet = workcell.detect(ra, rb)
            rmap = workcell.collision_map(ra, rb)
            rcurve = workcell.curve_on_grid(ra, rb)
            rcheck = rmap.check_curve(rcurve)
            rep.add_section(
                "After conflict resolution",
                resolved_note
                or f"The resolved plans of {mv} and {ot}: detection and the collision map again.",
            )
            rep.add_table(
                f"Detection: {mv} against {ot} (resolved plans)",
                ["quantity", "value"],
                _detection_rows(rdet),
                formats=[None, ".3f"],
            )
            add_collision_map(
                rep,
                rmap,
                cell.period,
                rcurve,
                f"Collision map after resolution: {mv} against the path of {ot}",
                f"Collision map after conflict resolution; {ot}'s curve should avoid every region",
                name="collision_map_after",
                start=ra.start,
            )
            rep.add_table(
                "Collision regions and windows (after)",
                win_cols,
                map_rows(rmap, cell.period, rcheck),
                formats=win_fmt,
            )
            bar.update(2, "resolved plans")
    rep.add_section(
        "Joint trajectories",
        "Per robot and move: joint position, velocity and acceleration against "
        "time in the style of Figs. 6.1-6.6, and the traveled length against time (Fig. 6.7).",
    )
    for r in cell.robots:
        for label, traj in _planned_moves(r, plans):
            add_trajectory(rep, traj, label)
        bar.update(1, f"figures of {r.name}")
    rep.add_section(
        "Joint torques",
        "The torques each plan needs (eq. 3.21, with the robot's payload) against the "
        "torque envelope of eq. (3.23). Torque bounds bind only where a robot's limits enable them.",
    )
    for r in cell.robots:
        for label, traj in _planned_moves(r, plans):
            add_torques(rep, traj, r.placement.arm, label)
    bar.update(1, "torques")
    if thesis_tables:
        add_thesis_tables(rep)
        bar.update(1, "thesis tables")
    bar.close()
    return rep


def write_scenario_report(
    cell_or_path: Any, out_dir: str | Path, *, hook: Callable[[Report], None] | None = None, **kwargs: Any
) -> Path:
    """Loads a scenario (a path or a built-in name) unless given a
    Workcell, builds :func:`scenario_report` (keyword arguments pass
    through), lets ``hook(report)`` add sections, and writes
    ``out_dir/report.html`` with its figures; returns the HTML path."""
    from armduet import scenario

    cell = cell_or_path
    if isinstance(cell_or_path, (str, Path)):
        cell = scenario.load_scenario(scenario.scenario_path(cell_or_path))
    rep = scenario_report(cell, **kwargs)
    if hook is not None:
        hook(rep)
    return rep.write(Path(out_dir) / "report.html")
