"""Report sections for what armduet computes: joint trajectories (Figs.
6.1-6.7), torques against the envelope, collision maps before and after
(Figs. 4.9, 6.29, 6.30), the thesis's Tables 6.3, 6.4 and 6.6 beside ours,
location tables in the layout of Tables 6.6 and 6.7, and the whole
scenario report that ``armduet report`` (and ``armduet demo``) write.

Hooks for later stages: :func:`joint_series_figure` plots any per-joint
series (tracking errors, torques) and :meth:`Report.add_figure` /
:meth:`Report.add_table` take the rest.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

import armduet
from armduet import plots
from armduet.progress import Progress
from armduet.report import thesis_values as TV
from armduet.report.builder import Report
from armduet.report.scene import scene_from_plans

#: The thesis line (Table 6.1) and the Section 6.3 corner, m and rad.
THESIS_START = np.array([-0.14, 0.56, 0.39, *np.radians([0.0, 90.0, 90.0])])
THESIS_END = np.array([0.0, 0.44, 0.48, *np.radians([30.0, 60.0, 60.0])])
SECTION_6_3_END = np.array([0.0, 0.34, 0.48, *np.radians([45.0, 40.0, 50.0])])
#: The branch the thesis's Chapter 6 numbers come from (ARM, ELBOW, WRIST),
#: q(0) = (89.03, 4.91, 6.91, 0.99, 78.18, -0.20) deg (see examples/01).
THESIS_FLAGS = (-1, -1, 1)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def joint_series_figure(
    t: ArrayLike,
    values: ArrayLike,
    ylabel: str,
    title: str,
    lower: ArrayLike | None = None,
    upper: ArrayLike | None = None,
    labels: Sequence[str] | None = None,
) -> Any:
    """A 3 x 2 grid, one panel per joint, of ``values`` (N, 6) against ``t``
    (N,) s, with optional bounds ``lower``/``upper`` (N, 6) dashed. For
    torques (N m), tracking errors (give the unit in ``ylabel``) and the
    like. Returns the matplotlib Figure (close it after adding it)."""
    plt = _pyplot()
    tt = np.asarray(t, dtype=float)
    v = np.asarray(values, dtype=float)
    if v.ndim != 2 or v.shape[1] != 6 or len(v) != len(tt):
        raise armduet.InvalidInputError(
            f"joint_series_figure: values must be (N, 6) with N = len(t) = {len(tt)}, got {v.shape}"
        )
    fig, axes = plt.subplots(3, 2, figsize=(9, 7), sharex=True)
    for i, ax in enumerate(axes.T.ravel()):
        ax.plot(tt, v[:, i], "-", color="C0", lw=1.2)
        if lower is not None:
            ax.plot(tt, np.asarray(lower)[:, i], "--", color="C3", lw=0.9)
        if upper is not None:
            ax.plot(tt, np.asarray(upper)[:, i], "--", color="C3", lw=0.9)
        ax.set_title(labels[i] if labels else f"joint {i + 1}", fontsize=9)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=8)
    for ax in axes[:, 0]:
        ax.set_ylabel(ylabel, fontsize=9)
    for ax in axes[-1]:
        ax.set_xlabel("time (s)", fontsize=9)
    fig.suptitle(title, fontsize=11)
    fig.tight_layout()
    return fig


def add_trajectory(rep: Report, traj: Any, label: str, start: float = 0.0) -> None:
    """Figs. 6.1-6.7 for one trajectory: per joint the position (deg),
    velocity (deg/s) and acceleration (deg/s^2) against time, relaxation
    points marked, and the traveled length (cm) against time."""
    with tempfile.TemporaryDirectory() as tmp:
        plots.joint_figures(traj, tmp, label=f" - {label}")
        for i in range(6):
            rep.add_figure(
                Path(tmp) / f"joint{i + 1}.svg",
                f"{label}: joint {i + 1} position, velocity and acceleration "
                f"(Figs. 6.1-6.6 style; markers every 50 ms)",
                name=f"{label}_joint{i + 1}",
            )
        rep.add_figure(
            Path(tmp) / "traveled_length.svg",
            f"{label}: traveled length against time (Fig. 6.7 style)",
            name=f"{label}_traveled_length",
        )


def add_torques(rep: Report, traj: Any, robot: armduet.Arm, label: str) -> None:
    """The planned joint torques (eq. 3.21, N m) against the torque envelope
    of eq. (3.23) at the same (q, qd)."""
    q, qd = np.asarray(traj.q), np.asarray(traj.qd)
    lo, hi = robot.torque_limits(q, qd)
    fig = joint_series_figure(
        traj.t,
        traj.tau,
        "torque (N m)",
        f"{label}: planned joint torques and the envelope (eq. 3.23)",
        lower=lo,
        upper=hi,
    )
    rep.add_figure(
        fig,
        f"{label}: joint torques of the plan (solid) and the torque envelope of eq. (3.23) (dashed)",
        name=f"{label}_torques",
    )
    _pyplot().close(fig)


def add_collision_map(
    rep: Report,
    cmap: Any,
    period: float,
    curve: ArrayLike | None,
    title: str,
    caption: str,
    name: str,
    start: float = 0.0,
) -> None:
    """A collision map (Section 4.3.3): each instant's colliding intervals,
    each region's window dashed, and the other robot's traveled-length curve."""
    with tempfile.TemporaryDirectory() as tmp:
        plots.collision_map_figure(cmap, period, tmp, curve=curve, name="map", title=title, start=start)
        rep.add_figure(Path(tmp) / "map.svg", caption, name=name)


def map_rows(cmap: Any, period: float, check: dict[str, Any] | None) -> list[list[Any]]:
    """Rows (region, k_s, k_e, t_s s, t_e s, l_s cm, l_e cm, curve enters) of a map's windows."""
    rows = []
    touched = set(check["regions"]) if check else set()
    for i, (ks, ke, ls, le) in enumerate(np.asarray(cmap.windows)):
        rows.append(
            [
                i + 1,
                int(ks),
                int(ke),
                ks * period,
                ke * period,
                ls * 100,
                le * 100,
                (i in touched) if check else None,
            ]
        )
    return rows


def location_rows(traj: Any, start_time: float = 0.0) -> list[list[Any]]:
    """Rows in the layout of Tables 6.6 and 6.7 from a trajectory's phases:
    initial point, break points (ACC-DEC: the last acceleration set point;
    DEC-ACC: the last deceleration one), final search point (the last
    planned point before relaxation), relaxed point (the last relaxation
    point), and each segment's desired end (corner or final point), with p
    (m), Euler angles (deg) and the travel time (s)."""
    phase = list(traj.phase)
    seg = np.asarray(traj.segment).astype(int)
    p, e, t = np.asarray(traj.p), np.degrees(np.asarray(traj.euler)), np.asarray(traj.t) + start_time
    wp = np.asarray(traj.waypoints)
    rows: list[list[Any]] = []

    def row(name: str, k: int | None, pose: Any = None) -> None:
        if k is not None:
            rows.append([name, *p[k], *e[k], float(t[k])])
        else:
            rows.append([name, *pose[:3], *np.degrees(pose[3:]), None])

    row("Initial point", 0)
    n = len(phase)
    for k in range(n):
        nxt = phase[k + 1] if k + 1 < n else None
        same_seg = k + 1 < n and seg[k + 1] == seg[k]
        if phase[k] == "acceleration" and nxt == "deceleration":
            row("Break point (ACC-DEC)", k)
        elif phase[k] == "deceleration" and nxt == "acceleration" and same_seg:
            row("Break point (DEC-ACC)", k)
        # A deceleration followed by acceleration on the same segment is a
        # hand-over (DEC-ACC), not the end of the planned points.
        if phase[k] == "deceleration" and (nxt not in ("deceleration", "acceleration") or not same_seg):
            row("Final search point", k)
        if phase[k] == "relaxation" and (nxt != "relaxation" or not same_seg):
            row("Relaxed point", k)
        if k + 1 == n or seg[k + 1] != seg[k]:
            last = k + 1 == n
            row("Final point" if last else "Corner point", None, wp[seg[k] + 1])
    return rows


LOCATION_COLUMNS = [
    "point",
    "x (m)",
    "y (m)",
    "z (m)",
    "alpha (deg)",
    "beta (deg)",
    "gamma (deg)",
    "travel time (s)",
]
LOCATION_FORMATS = [None, ".6f", ".6f", ".6f", ".4f", ".4f", ".4f", ".2f"]


def add_location_table(
    rep: Report,
    traj: Any,
    title: str,
    thesis: list[tuple[Any, ...]] | None = None,
    note: str = "",
    start_time: float = 0.0,
    difference: bool = False,
    corner_as: str | None = None,
) -> list[list[Any]]:
    """A Table 6.6/6.7-style table of ``traj`` (see :func:`location_rows`);
    with ``thesis`` (rows of :data:`thesis_values.TABLE_6_6` layout) the
    thesis's rows stand beside ours, aligned by interpretation in order (the
    longest common subsequence of the two lists of interpretations), and
    with ``difference`` ours minus the thesis's. ``corner_as``: the
    interpretation an intermediate corner of ours stands for in the
    thesis's table (Table 6.7: our stop at l_s for its "Break point
    (DEC-ACC)")."""
    import difflib

    rows = location_rows(traj, start_time)
    theirs: list[list[Any] | None] | None = None
    if thesis is not None:
        ours_keys = [corner_as if (corner_as and r[0] == "Corner point") else r[0] for r in rows]
        their_keys = [tr[1] for tr in thesis]
        theirs = [None] * len(rows)
        matcher = difflib.SequenceMatcher(a=ours_keys, b=their_keys, autojunk=False)
        for block in matcher.get_matching_blocks():
            for i in range(block.size):
                theirs[block.a + i] = list(thesis[block.b + i][2:])
    rep.add_table(
        title,
        LOCATION_COLUMNS,
        rows,
        thesis=theirs,
        formats=LOCATION_FORMATS,
        note=note,
        difference=difference,
    )
    return rows


def add_resolution(rep: Report, res: Any) -> None:
    """The conflict-resolution section of an :class:`armduet.resolution.Resolution`:
    who yields and why, every alternative tried (arrival, delay, deviation,
    swept margin, admissible or why not), and, for a scenario with assumed
    windows (Section 6.4), the time-scheduled trajectory in the layout of
    Table 6.7 beside the thesis's."""
    d = res.decision if res.decision is not None else (res.attempts[0] if res.attempts else None)
    if d is None or not d.conflict:
        return
    if res.solved:
        text = (
            f"{d.yielding} yields (case {d.case}); every alternative its rules admit was planned, verified and "
            "checked; the earliest admissible arrival was kept."
        )
    else:
        text = f"No collision-free plan under the constraints: {res.reason}"
    rep.add_section("Conflict resolution (Section 4.4)", text)
    # The kept order's conflicts, and where each other order failed.
    shown = [a for a in (res.order.attempts if res.order else []) if a.conflict]
    shown += [o.attempts[-1] for o in res.orders if o is not res.order and o.attempts and not o.solved]
    several = {a.yielding for a in shown if res.move_count(a.yielding) > 1}
    for attempt in shown:
        rows = [
            [
                a.strategy,
                a.ok,
                a.arrival,
                a.start_delay,
                a.deviation * 100 if a.ok else None,
                None if a.margin is None else a.margin * 1e3,
                a.admissible,
                (a.error or a.inadmissible or "")[:160],
            ]
            for a in attempt.alternatives
        ]
        if rows:
            move = f", move {attempt.move + 1}" if attempt.yielding in several else ""
            rep.add_table(
                f"Alternatives with {attempt.yielding} yielding (case {attempt.case}{move})",
                [
                    "strategy",
                    "planned",
                    "arrival (s)",
                    "start delay (s)",
                    "deviation (cm)",
                    "swept margin (mm)",
                    "admissible",
                    "why not",
                ],
                rows,
                formats=[None, None, ".2f", ".2f", ".1f", ".2f", None, None],
            )
    ts = next((a for a in d.alternatives if a.strategy == "speed_reduction_1" and a.ok), None)
    if res.cell.resolve.windows and ts is not None:
        add_location_table(
            rep,
            ts.trajectory,
            "Table 6.7: the time-scheduled trajectory (Procedure TS, l_s split once)",
            thesis=TV.TABLE_6_7,
            start_time=ts.start_time,
            corner_as="Break point (DEC-ACC)",
            note="With the thesis method both join without a stop at l_s as the thesis's do (C is the DEC-ACC "
            "hand-over 1 mm short of l_s; with the optimal method ours stops at rest there); ours ends exactly at "
            "rest on the final pose, the thesis's with the printed relaxation.",
        )


def add_thesis_tables(rep: Report, robot: armduet.Arm | None = None) -> dict[str, Any]:
    """Chapter 6 beside ours: the thesis line (Table 6.1) planned by the
    thesis's method from the thesis's branch at T = 10 ms; Table 6.3 (break
    points), Table 6.4 (the final search point of each break point) and
    Table 6.6 (the connected segments of Section 6.3). Returns the plans."""
    robot = robot or armduet.arm("puma560")
    line = armduet.plan_line(
        robot, THESIS_START, THESIS_END, period=0.01, method="thesis", flags=THESIS_FLAGS
    )
    s = line.summary()
    th = s["thesis"][0]
    rep.add_section(
        "Chapter 6 beside ours: Tables 6.3, 6.4 and 6.6",
        f"The thesis line of Table 6.1 planned with the thesis's method (Chapter 3: FW, BW, BR, MFW, relaxation) "
        f"from the thesis's branch ARM, ELBOW, WRIST = {THESIS_FLAGS} at T = 10 ms and the bounds of Table 6.2. "
        f"Ours: {th['forward_points']} forward and {th['backward_points']} backward search points "
        f"(thesis: {TV.SECTION_6_1['forward_points']} and {TV.SECTION_6_1['backward_points']}), best break point the "
        f"{th['break_points'][0] + 1}th set point (thesis: the {TV.SECTION_6_1['best_break_point']}th), "
        f"{s['set_points']} set points, {s['duration_s']:.2f} s, verified: {'yes' if s['verification']['passed'] else 'NO'}. "
        "Break points are counted from 1 as the thesis counts set points. Our errors after relaxation are those of "
        'eq. (3.79) as printed (`relaxation="printed"`); the plan itself relaxes to rest at the end point.',
    )
    add_table_6_3(rep, s)
    add_table_6_4(rep, s)
    path = armduet.plan_path(
        robot, [THESIS_START, THESIS_END, SECTION_6_3_END], period=0.01, method="thesis", flags=THESIS_FLAGS
    )
    ps = path.summary()
    add_location_table(
        rep,
        path,
        "Table 6.6: connected straight line segment location information",
        thesis=TV.TABLE_6_6,
        note=f"Section 6.3's two segments, thesis method, T = 10 ms; ours {ps['duration_s']:.2f} s, verified "
        f"{'yes' if ps['verification']['passed'] else 'NO'}. Our plan relaxes to rest exactly at the corner, "
        "so our relaxed point is the corner itself; the thesis's discrete relaxation ends 0.274 mm away and "
        "starts the second segment there. The thesis prints C's z as 0.479882 (Table 6.4: 0.479982).",
    )
    return {"line": line, "path": path}


def add_table_6_3(rep: Report, summary: dict[str, Any], difference: bool = False) -> None:
    """Table 6.3 (break points) of a thesis-method plan's ``summary()`` beside the thesis's."""
    th = summary["thesis"][0]
    rows: list[list[Any]] = []
    theirs: list[list[Any] | None] = []
    for c in sorted(th["break_point_candidates"], key=lambda c: c["break_point"]):
        n = c["break_point"] + 1
        rows.append(
            [
                n,
                c["reachable"],
                c["position_error_mm"],
                c["orientation_error_deg"],
                c["velocity_error_mm_s"],
                c["acceleration_error_mm_s2"],
                c["set_points"],
                c["relaxation_points"],
                c["total_set_points"],
                c["after_printed_relaxation_mm"],
                c["after_printed_relaxation_deg"],
            ]
        )
        ref = TV.TABLE_6_3.get(n)
        if ref is not None:
            theirs.append([True, *ref])
        elif n < 84:
            theirs.append([False, *([None] * 9)])
        else:
            theirs.append(None)
    rep.add_table(
        "Table 6.3: comparison of several break points",
        [
            "break point",
            "reachable",
            "position error (mm)",
            "orientation error (deg)",
            "velocity error (mm/s)",
            "acceleration error (mm/s^2)",
            "set points",
            "relaxation points",
            "total set points",
            "after relaxation (mm)",
            "after relaxation (deg)",
        ],
        rows,
        thesis=theirs,
        formats=[None, None, ".3f", ".3f", ".1f", ".0f", "d", "d", "d", ".3f", ".3f"],
        difference=difference,
        note="Errors of the final search point against the end point, before relaxation. The thesis prints 157 as "
        "the total for break point 85 (164 + 3 = 167) and marks break points 1-83 not reachable.",
    )


def add_table_6_4(rep: Report, summary: dict[str, Any], difference: bool = False) -> None:
    """Table 6.4 (the final search point of each break point) beside the thesis's."""
    th = summary["thesis"][0]
    rows4: list[list[Any]] = []
    theirs4: list[list[Any] | None] = []
    cands = {c["break_point"] + 1: c for c in th["break_point_candidates"]}
    for n in sorted(set(cands) | set(TV.TABLE_6_4)):
        c = cands.get(n)
        ref4 = TV.TABLE_6_4.get(n)
        for key, label in (
            ("pose", "p (m), Euler angles (deg)"),
            ("qd", "qd (deg/s)"),
            ("qdd", "qdd (deg/s^2)"),
        ):
            if c is None:
                ours: list[Any] = [None] * 6
            elif key == "pose":
                ours = [*c["position_m"], *c["euler_deg"]]
            else:
                ours = list(c["qd_deg_s"] if key == "qd" else c["qdd_deg_s2"])
            rows4.append([n, label, *ours])
            theirs4.append(list(ref4[key]) if ref4 else None)
    rep.add_table(
        "Table 6.4: effects of various break points on the final search point",
        [
            "break point",
            "quantity",
            "px or joint 1",
            "py or joint 2",
            "pz or joint 3",
            "alpha or joint 4",
            "beta or joint 5",
            "gamma or joint 6",
        ],
        rows4,
        thesis=theirs4,
        key_columns=2,
        formats=[None, None] + [".6f"] * 6,
        difference=difference,
        note="The thesis prints joint 4's velocity at break point 87 without a sign (22.690571).",
    )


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
                ", ".join(f"{v:.3f}" for v in r.base_position),
                ", ".join(f"{v:.1f}" for v in np.degrees(r.base_euler)),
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
        # A repeated cycle runs the same plans: each distinct move once.
        for i, traj in enumerate(plans[r.name].trajectories[: len(r.moves)]):
            if hasattr(traj, "q"):
                add_trajectory(rep, traj, r.name if len(r.moves) == 1 else f"{r.name} move {i + 1}")
        bar.update(1, f"figures of {r.name}")
    rep.add_section(
        "Joint torques",
        "The torques each plan needs (eq. 3.21, with the robot's payload) against the "
        "torque envelope of eq. (3.23). Torque bounds bind only where a robot's limits enable them.",
    )
    for r in cell.robots:
        for i, traj in enumerate(plans[r.name].trajectories[: len(r.moves)]):
            if hasattr(traj, "q"):
                add_torques(rep, traj, r.model, r.name if len(r.moves) == 1 else f"{r.name} move {i + 1}")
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
