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
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

import armduet
from armduet import plots
from armduet.plots import pyplot
from armduet.report import thesis_values as TV
from armduet.report.builder import Report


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
    plt = pyplot()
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
    pyplot().close(fig)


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
    """The conflict-resolution section of an :class:`armduet.resolve.Resolution`:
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
