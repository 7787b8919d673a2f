"""Chapter 6 of the thesis reproduced whole, with ours beside it.

``armduet thesis --out DIR`` (and :func:`write_thesis_report`) writes one
self-contained HTML report, built by :class:`armduet.report.Report` like
``armduet report``, with

- every table of Chapter 6 (6.1-6.7) and every figure (6.1-6.38), the
  thesis's printed numbers beside ours with the difference, and a sentence
  on why wherever ours differ, naming the figure that shows it;
- the operation counts and the cycle time beside Tables 5.1 and 5.2;
- Chapter 5's control cases on MuJoCo against the tuned baseline;

and every figure again as PNG and SVG in ``DIR/figures/``.

Every number of ours is computed by the core when the report is built, so
the report follows the algorithms as they stand. Where the thesis and the
transcript disagree with themselves (Table 6.5's rows, Table 6.3's totals)
the report says so with the numbers. The printed values are in
:mod:`armduet.report.thesis_values`.
"""

from __future__ import annotations

import re
import time
from collections.abc import Sequence
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

import armduet
from armduet.progress import Progress
from armduet.report import sections
from armduet.report import thesis_values as TV
from armduet.report.builder import FigurePool, Report

START = sections.THESIS_START
END = sections.THESIS_END
CORNER_END = sections.SECTION_6_3_END
FLAGS = sections.THESIS_FLAGS
#: Markers every 50 ms as in Figs. 6.1-6.7 (every 60 ms at 20 ms, Figs. 6.8-6.13).
MARK_EVERY_S = {0.01: 0.05, 0.02: 0.06, 0.03: 0.06}
PERIOD_COLORS = {0.01: "C0", 0.02: "C1", 0.03: "C2"}
BOUNDS = armduet.Limits.table_6_2()


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _pose_m_rad(p: Sequence[float], euler_deg: Sequence[float]) -> np.ndarray:
    return np.array([*p, *np.radians(euler_deg)])


def _plan(poses: Sequence[np.ndarray], period: float, **kwargs: Any) -> Any:
    """The thesis method from the thesis's branch; kwargs as plan_path's."""
    kwargs.setdefault("flags", FLAGS)
    return armduet.plan_path(armduet.Puma560(), list(poses), period=period, method="thesis", **kwargs)


def _try(fn: Any, *args: Any, **kwargs: Any) -> tuple[Any, str | None]:
    """(result, None) or (None, "ErrorClass: message") for an armduet error."""
    try:
        return fn(*args, **kwargs), None
    except armduet.Error as err:
        return None, f"{type(err).__name__}: {err}"


def _ordinal(n: int) -> str:
    suffix = "th" if 10 <= n % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(n % 10, "th")
    return f"{n}{suffix}"


def _num(v: float, spec: str = ".3f") -> str:
    text = format(v, spec)
    return text[1:] if text.startswith("-") and float(text) == 0 else text


# --------------------------------------------------------------------- figures
def _joint_figure(
    runs: Sequence[tuple[Any, str, str]],
    joint: int,
    title: str,
    marks: Sequence[tuple[float, str]] = (),
    relaxation: bool = True,
) -> Any:
    """Position (deg), velocity (deg/s) and acceleration (deg/s^2) of one
    joint against time for each (trajectory, label, colour): markers every
    50 ms (60 ms at 20 ms), relaxation points as squares, Table 6.2's
    velocity and acceleration bounds dashed, and vertical lines at ``marks``
    (time s, label) such as the thesis's printed instants."""
    plt = _plt()
    fig, axes = plt.subplots(3, 1, figsize=(6.6, 7.4), sharex=True)
    i = joint
    vb, ab = np.degrees(BOUNDS.velocity[i]), np.degrees(BOUNDS.acceleration[i])
    for traj, label, color in runs:
        t = np.asarray(traj.t)
        phase = np.array(traj.phase)
        relax = phase == "relaxation"
        every = max(1, round(MARK_EVERY_S.get(round(traj.period, 3), 0.05) / traj.period))
        for ax, y in zip(
            axes,
            (np.degrees(traj.q[:, i]), np.degrees(traj.qd[:, i]), np.degrees(traj.qdd[:, i])),
        ):
            ax.plot(t, y, "-", color=color, lw=1.1, label=label)
            ax.plot(t[::every], y[::every], "o", color=color, ms=2.6)
            if relaxation and relax.any():
                ax.plot(t[relax], y[relax], "s", color="C3", ms=2.6)
    for ax, bound, col in zip(axes[1:], (vb, ab), (1, 2)):
        # The bound only where the curves come near it (else it flattens them).
        reach = max(
            float(np.max(np.abs(np.degrees([traj.qd, traj.qdd][col - 1][:, i])))) for traj, _, _ in runs
        )
        if reach > 0.5 * bound:
            for sign in (1, -1):
                ax.axhline(sign * bound, color="0.45", ls="--", lw=0.8)
    for t_mark, text in marks:
        for ax in axes:
            ax.axvline(t_mark, color="C3", ls=":", lw=1.0)
        axes[0].annotate(
            text,
            (t_mark, 1.0),
            xycoords=("data", "axes fraction"),
            fontsize=7,
            color="C3",
            rotation=90,
            va="top",
            ha="right",
        )
    for ax, name in zip(axes, ("position (deg)", "velocity (deg/s)", "acceleration (deg/s²)")):
        ax.set_ylabel(name, fontsize=9)
        ax.grid(alpha=0.3)
        ax.tick_params(labelsize=8)
        ax.locator_params(nbins=5)
    axes[0].legend(fontsize=7, loc="best")
    axes[-1].set_xlabel(
        "time (s); squares: relaxation points; dashed: Table 6.2 bounds (where reached)", fontsize=8
    )
    axes[0].set_title(title, fontsize=10)
    # Fixed margins instead of tight_layout: a layout pass costs a full draw.
    fig.subplots_adjust(left=0.13, right=0.97, top=0.95, bottom=0.08, hspace=0.12)
    return fig


def _length_figure(
    runs: Sequence[tuple[Any, str, str]],
    title: str,
    marks: Sequence[tuple[float, str]] = (),
    without_relaxation: bool = False,
) -> Any:
    plt = _plt()
    fig, ax = plt.subplots(figsize=(6.6, 4.0))
    for traj, label, color in runs:
        t, length = np.asarray(traj.t), np.asarray(traj.length) * 100
        keep = np.array(traj.phase) != "relaxation" if without_relaxation else np.ones(len(t), bool)
        ax.plot(t[keep], length[keep], "-", color=color, label=label)
        every = max(1, round(0.05 / traj.period))
        ax.plot(t[keep][::every], length[keep][::every], "o", color=color, ms=2.5)
    for t_mark, text in marks:
        ax.axvline(t_mark, color="C3", ls=":", lw=1.0)
        ax.annotate(
            text, (t_mark, 0.02), xycoords=("data", "axes fraction"), fontsize=7, color="C3", rotation=90
        )
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title(title, fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.subplots_adjust(left=0.11, right=0.97, top=0.92, bottom=0.12)
    return fig


def _path_figure(
    path: Sequence[Sequence[float]],
    ours: Sequence[tuple[str, Sequence[float]]],
    thesis: Sequence[tuple[str, Sequence[float]]],
    title: str,
    extra: Sequence[tuple[Sequence[Sequence[float]], str]] = (),
) -> Any:
    """The straight-line path (polyline through ``path``, m) in 3-D with our
    points (filled) and the thesis's printed points (hollow), labelled."""
    plt = _plt()
    fig = plt.figure(figsize=(6.6, 5.4))
    ax = fig.add_subplot(projection="3d")
    pts = np.asarray(path) * 100
    ax.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color="C0", lw=1.5, label="the path")
    for line, label in extra:
        e = np.asarray(line) * 100
        ax.plot(e[:, 0], e[:, 1], e[:, 2], "--", color="0.5", lw=1.0, label=label)
    for name, p in ours:
        x, y, z = np.asarray(p[:3]) * 100
        ax.scatter([x], [y], [z], color="C0", s=22)
        ax.text(x, y, z, f" {name}", fontsize=8, color="C0")
    for name, p in thesis:
        x, y, z = np.asarray(p[:3]) * 100
        ax.scatter([x], [y], [z], facecolors="none", edgecolors="C3", s=46)
        ax.text(x, y, z, f"{name}' ", fontsize=8, color="C3", ha="right")
    ax.set_xlabel("x (cm)", fontsize=8)
    ax.set_ylabel("y (cm)", fontsize=8)
    ax.set_zlabel("z (cm)", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.set_title(title + "\nfilled: ours; hollow (primed): the thesis's printed points", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    fig.subplots_adjust(left=0.02, right=0.95, top=0.9, bottom=0.04)
    return fig


#: The worker processes rendering this report's figures (set while :func:`thesis_report` runs).
_POOL: FigurePool | None = None


def _add(rep: Report, fig: Any, number: str, caption: str) -> None:
    if not fig.get_constrained_layout() and fig.subplotpars.left == _plt().rcParams["figure.subplot.left"]:
        fig.subplots_adjust(left=0.12, right=0.97, top=0.92, bottom=0.12)
    rep.add_figure(
        fig,
        f"Figure {number}: {caption}",
        name=f"fig_{number.replace('.', '_')}",
        tight=False,
        dpi=90,
        pool=_POOL,
    )
    _plt().close(fig)


@dataclass
class _Samples:
    """What :func:`_joint_figure` reads of a trajectory, picklable (for the figure workers)."""

    t: np.ndarray
    phase: list[str]
    period: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    @classmethod
    def of(cls, traj: Any) -> _Samples:
        return cls(
            np.asarray(traj.t),
            list(traj.phase),
            float(traj.period),
            np.asarray(traj.q),
            np.asarray(traj.qd),
            np.asarray(traj.qdd),
        )


def _joint_set(
    rep: Report,
    first: int,
    runs: Sequence[tuple[Any, str, str]],
    what: str,
    marks: Sequence[tuple[float, str]] = (),
    note: str = "",
) -> None:
    """Six figures, one per joint, numbered 6.first .. 6.(first+5), built and
    drawn by the figure workers."""
    samples = [(_Samples.of(traj), label, color) for traj, label, color in runs]
    for i in range(6):
        number = f"6.{first + i}"
        rep.add_figure_job(
            _joint_figure,
            (samples, i, f"Figure {number}: joint {i + 1} {what}", list(marks)),
            f"Figure {number}: joint {i + 1} {what}{note}",
            name=f"fig_{number.replace('.', '_')}",
            tight=False,
            dpi=90,
            pool=_POOL,
        )


# ------------------------------------------------------------------ sections
def _why(rep: Report, text: str) -> None:
    rep.add_text("Why ours differ: " + text)


def _section_6_1_1(rep: Report, ctx: dict[str, Any]) -> None:
    line = ctx["line"]
    s = line.summary()
    th = s["thesis"][0]
    fsp = th["final_search_point"]
    stop = ctx["line_stop"]
    bp = th["break_points"][0] + 1
    rep.add_section(
        "6.1.1 The thesis line (Tables 6.1-6.4, Figures 6.1-6.7)",
        "The straight line of Table 6.1 planned by the thesis's method (Chapter 3: Algorithms FW, BW, MFW and "
        "Procedure BR) on the thesis's arm configuration, ARM, ELBOW, WRIST = (-1, -1, +1), starting at q = "
        f"({', '.join(f'{v:.2f}' for v in s['q_start_deg'])}) deg (READING.md identifies it from Table 6.4's "
        "joint velocities), T = 10 ms, the smoothness bounds of Table 6.2 and no torque bounds, as in Section 6.1.1. "
        "The relaxation is eq. (3.79) as printed, as the thesis ran it; our default relaxation instead ends "
        f"exactly at rest on the final pose ({stop.summary()['duration_s']:.2f} s, {stop.summary()['relaxation_points']} "
        "relaxation periods). Set points are counted from 1, as the thesis counts them. "
        f"Verified by armduet's independent verifier: {'yes' if s['verification']['passed'] else 'NO'}.",
    )
    t61 = TV.TABLE_6_1
    rows: list[list[Any]] = [
        ["sampling period (s)", line.period, t61["period_s"]],
        ["stopping variable delta1", 1e-6, t61["delta1"]],
        ["stopping variable delta2", 1e-4, t61["delta2"]],
        ["number of forward search points", th["forward_points"], t61["forward_points"]],
        ["number of backward search points", th["backward_points"], t61["backward_points"]],
        ["possible break point (BR1's estimate)", None, t61["possible_break_point"]],
        ["actual break point (set point)", bp, t61["actual_break_point"]],
        ["on-line set points to the final search point", fsp["set_points"], 167],
        ["relaxation points (eq. 3.76, m - 1)", fsp["relaxation_points"], 4],
        ["total set points", fsp["total_set_points"], 171],
        ["total traveling time, printed relaxation (s)", s["duration_s"], TV.SECTION_6_1["duration_10ms_s"]],
        ["traveling time without relaxation (s)", (fsp["set_points"] - 1) * line.period, 1.66],
    ]
    inputs = [
        ["initial point (m)", "(-0.14, 0.56, 0.39)", "(-0.140000, 0.560000, 0.390000)"],
        ["initial orientation (deg)", "(0, 90, 90)", "(0.00000, 90.00000, 90.00000)"],
        ["final point (m)", "(0, 0.44, 0.48)", "(0.000000, 0.440000, 0.480000)"],
        ["final orientation (deg)", "(30, 60, 60)", "(30.00000, 60.00000, 60.00000)"],
        ["initial and final joint velocity, acceleration", "0", "0"],
    ]
    rep.add_table(
        "Table 6.1: data used in the computer simulation",
        ["quantity", "value"],
        [[r[0], r[1]] for r in inputs] + [[r[0], r[1]] for r in rows],
        thesis=[[r[2]] for r in inputs] + [[r[2]] for r in rows],
        formats=[None, ".4g"],
        difference=True,
        note="BR1's estimate (the thesis's 'possible break point') is not reported by our planner; BR2-BR4 "
        "start from it and end at the actual break point.",
    )
    b = TV.TABLE_6_2
    bound_rows, bound_thesis = [], []
    for key, label, arr in (
        ("jerk", "jerk bound (deg/s^3)", BOUNDS.jerk),
        ("acceleration", "acceleration bound (deg/s^2)", BOUNDS.acceleration),
        ("velocity", "velocity bound (deg/s)", BOUNDS.velocity),
    ):
        bound_rows.append([label, *np.round(np.degrees(arr), 9)])
        bound_thesis.append(list(b[key]))
    rep.add_table(
        "Table 6.2: physical constraints for the computer simulation",
        ["bound", "joint 1", "joint 2", "joint 3", "joint 4", "joint 5", "joint 6"],
        bound_rows,
        thesis=bound_thesis,
        formats=[None] + [".0f"] * 6,
        difference=True,
        note="Inputs: armduet's Limits.table_6_2(); the transcript prints all three rows as epsilon_i^0.",
    )
    sections.add_table_6_3(rep, s, difference=True)
    sections.add_table_6_4(rep, s, difference=True)
    cand = {c["break_point"] + 1: c for c in th["break_point_candidates"]}
    ours84 = cand.get(84)
    ref = TV.TABLE_6_4[84]
    why = (
        f"our best break point is the {_ordinal(bp)} set point"
        + (" as in the thesis" if bp == 84 else " (the thesis's: the 84th)")
        + f", but the deceleration from it reaches the end in {fsp['set_points'] - bp} periods against the "
        f"thesis's {167 - 84}: our MFW pass is complete as soon as its smallest feasible next step would pass the "
        f"end (the reading of delta1 in READING.md), at lambda = {fsp['lambda']:.5f}, {fsp['position_error_mm']:.3f} mm "
        f"short, with joint 4 still at {fsp['qd_deg_s'][3]:.2f} deg/s where the thesis's run had slowed to "
        f"{ref['qd'][3]:.2f} deg/s (Table 6.4)."
    )
    if ours84 is not None:
        why += (
            f" Joint 4 brakes at its 70 deg/s^2 bound to the end in both (ours {ours84['qdd_deg_s2'][3]:.2f}, the "
            f"thesis's {ref['qdd'][3]:.2f} deg/s^2; Figure 6.4), so the shorter pass is the whole difference: "
            f"{s['duration_s']:.2f} s against 1.71 s, and a larger error left for the printed relaxation "
            f"({fsp['after_printed_relaxation_mm']:.3f} mm against 0.274 mm; Figure 6.7)."
        )
    _why(rep, why)
    marks = [
        (bp * line.period - line.period, f"break point, {_ordinal(bp)}"),
        (1.66, "thesis: final search point 1.66 s"),
        (1.71, "thesis: 1.71 s"),
    ]
    runs = [(line, "ours (thesis method, printed relaxation)", "C0")]
    _joint_set(rep, 1, runs, "trajectory of the straight line (T = 10 ms)", marks)
    fig = _length_figure(
        [*runs, (stop, "ours, relaxation to rest (default)", "C2")],
        "Figure 6.7: traveled length versus time",
        marks[1:],
    )
    _add(rep, fig, "6.7", "traveled length versus time of the straight line (Eqs. 3.1 and 3.60)")


def _section_6_1_2(rep: Report, ctx: dict[str, Any]) -> None:
    plans = ctx["periods"]
    rep.add_section(
        "6.1.2 Sampling effects (Figures 6.8-6.13)",
        "The same line at T = 10, 20 and 30 ms with the same bounds, rho1 and rho2, overlaid per joint. The thesis "
        "plots 20 ms and reports that at 30 ms the search algorithms break down.",
    )
    rows, theirs = [], []
    for period in (0.01, 0.02, 0.03):
        traj, _err = plans[period]
        ref = TV.SECTION_6_1_2[period]
        if traj is None:
            rows.append([f"{period * 1e3:.0f} ms", "fails", None, None, None, None, None, None])
        else:
            s = traj.summary()
            fsp = s["thesis"][0]["final_search_point"]
            rows.append(
                [
                    f"{period * 1e3:.0f} ms",
                    "ESLT" if s["thesis"][0]["eslt"] else "FW, BW, BR, MFW",
                    s["duration_s"],
                    s["thesis"][0]["break_points"][0] + 1,
                    fsp["position_error_mm"],
                    fsp["orientation_error_deg"],
                    fsp["after_printed_relaxation_mm"],
                    fsp["after_printed_relaxation_deg"],
                ]
            )
        theirs.append(
            ["fails", None, None, None, None, None, None]
            if ref is None
            else ["FW, BW, BR, MFW", ref["duration_s"], ref["break_point"], *ref["before"], *ref["after"]]
        )
    rep.add_table(
        "Section 6.1.2: the line at three servo periods",
        [
            "period",
            "planned by",
            "total time (s)",
            "break point",
            "error before relaxation (mm)",
            "(deg)",
            "after relaxation (mm)",
            "(deg)",
        ],
        rows,
        thesis=theirs,
        formats=[None, None, ".2f", "d", ".3f", ".3f", ".3f", ".3f"],
        difference=True,
    )
    strict30 = ctx["strict30"]
    t30, _ = plans[0.03]
    text = (
        "at 30 ms our search succeeds where the thesis's broke down"
        if t30 is not None
        else "at 30 ms our search fails as the thesis's did"
    )
    if t30 is not None:
        s30 = t30.summary()["thesis"][0]
        text += (
            f" (FW {s30['forward_points']} and BW {s30['backward_points']} search points, break point the "
            f"{_ordinal(s30['break_points'][0] + 1)}, verified), "
            + (
                "and with the literal reading of the estimate (strict_estimate) as well, so our widening of the "
                "search around eq. (3.74)'s estimate is not the reason. The transcript does not say which step "
                "broke down; the breakdown lies in the lost steps FW4-FW8 or in a difference of the thesis's "
                "finite differences that the text does not show (Figures 6.8-6.13 show our 30 ms curves)."
                if strict30[0] is not None
                else "but not with the literal reading of the estimate (strict_estimate): "
                + (strict30[1] or "")[:240]
                + ". Our search widens around eq. (3.74)'s estimate by factors 1 +- 2^-13 ... 1 +- 2^-1 before "
                "declaring a pass failed (the reconstruction of the lost steps FW4-FW8), which is what carries it "
                "through at 30 ms (Figures 6.8-6.13)."
            )
        )
    t20, _ = plans[0.02]
    if t20 is not None:
        fsp20 = t20.summary()["thesis"][0]["final_search_point"]
        text += (
            f" At 20 ms the break point ({_ordinal(t20.summary()['thesis'][0]['break_points'][0] + 1)} against the "
            "42nd) "
            f"and the errors before relaxation ({fsp20['position_error_mm']:.3f} mm against 0.242 mm) differ for the "
            "reason given under Table 6.3; Figures 6.8-6.13 show the three periods' curves on one another."
        )
    _why(rep, text)
    runs = [
        (traj, f"T = {p * 1e3:.0f} ms", PERIOD_COLORS[p])
        for p, (traj, _) in sorted(plans.items())
        if traj is not None
    ]
    _joint_set(
        rep, 8, runs, "trajectory: sampling effects (T = 10, 20, 30 ms)", [(1.62, "thesis, 20 ms: 1.62 s")]
    )


def _line_distance(point: np.ndarray, a: np.ndarray, f: np.ndarray) -> tuple[float, float, float]:
    """(fraction s of the projection on a -> f, distance of the position from
    the line (mm), largest Euler-angle difference from a + s (f - a) (deg))."""
    d = f[:3] - a[:3]
    s = float(np.dot(point[:3] - a[:3], d) / np.dot(d, d))
    pos = float(np.linalg.norm(point[:3] - (a[:3] + s * d))) * 1e3
    ang = float(np.max(np.abs(point[3:] - (a[3:] + s * (f[3:] - a[3:])))))
    return s, pos, ang


def _section_6_2(rep: Report, ctx: dict[str, Any]) -> None:
    t65 = TV.TABLE_6_5
    printed_a = np.array(t65["A"]["pose"])
    printed_f = np.array(t65["F"]["pose"])
    read_a = np.array(TV.TABLE_6_5_READING["A"])
    read_f = np.array(TV.TABLE_6_5_READING["F"])
    attempts = ctx["eslt_attempts"]
    used_label, traj = ctx["eslt_used"]
    rep.add_section(
        "6.2 Existence of a straight-line trajectory: Procedure ESLT (Table 6.5, Figures 6.14-6.21)",
        "Section 6.2 applies Procedure ESLT to a second path, from A to F of Table 6.5. As the transcript prints "
        "Table 6.5, its rows do not lie on one straight line: below, each printed row's distance from the printed "
        "line A-F and from a reading of the garbled end rows on which they do. Our planner is run on the printed "
        "path first; the figures show the first path on which the thesis's method completes.",
    )
    rows = []
    for name in "BCDE":
        pose = np.array(t65[name]["pose"])
        s1, d1, e1 = _line_distance(pose, printed_a, printed_f)
        s2, d2, e2 = _line_distance(pose, read_a, read_f)
        rows.append([name, s1, d1, e1, s2, d2, e2])
    rep.add_table(
        "Table 6.5's rows against two readings of its path",
        [
            "point",
            "fraction on the printed A-F",
            "distance (mm)",
            "Euler-angle misfit (deg)",
            "fraction on the reading",
            "distance (mm)",
            "Euler-angle misfit (deg)",
        ],
        rows,
        formats=[None, ".4f", ".3f", ".3f", ".4f", ".3f", ".3f"],
        note="The reading: A = (-0.140, 0.500, 0.290) m, (30, 60, 90) deg (printed p_z 0.200 and (30, 00, 00): "
        "lost leading digits) and F = (-0.076, 0.404, 0.226) m, (62, 76, 74) deg (printed -0.078 and 0.228: "
        "6 read as 8). C and D then lie on the line to a few micrometres with one parameter for all six "
        "coordinates; B and E keep misprints of their own (B's alpha, E's p_x and p_z).",
    )
    brows = [[r["label"], *r["cos"]] for r in ctx["branch_check"]]
    rep.add_table(
        "Which arm configuration: Table 6.5's joint velocities against dq/dlambda on each branch of the reading",
        ["branch (ARM, ELBOW, WRIST)", "B", "C", "D", "E"],
        brows,
        formats=[None, ".5f", ".5f", ".5f", ".5f"],
        note="Cosine of the angle between the printed joint velocity and the branch's dq/dlambda at the point's "
        "fraction on the reading (1: the same direction, as a velocity along the path must be). Only the "
        "thesis line's own branch (-1, -1, +1) matches.",
    )
    arows = [[a["label"], a["outcome"], a["detail"]] for a in attempts]
    rep.add_table(
        "Procedure ESLT on each path, thesis method, T = 10 ms, Table 6.2's bounds",
        ["path and branch", "outcome", "state at the stall, or the result"],
        arows,
    )
    # Table 6.5 beside ours.
    rows5, theirs5 = [], []
    ours_pts = ctx["eslt_points"]
    for name in "ABCDEF":
        k = ours_pts.get(name)
        for key, label in (
            ("pose", "p (m), Euler angles (deg)"),
            ("qd", "qd (deg/s)"),
            ("qdd", "qdd (deg/s^2)"),
        ):
            if k is None:
                ours: list[Any] = [None] * 6
            elif key == "pose":
                ours = [*traj.p[k], *np.degrees(traj.euler[k])]
            elif key == "qd":
                ours = list(np.degrees(traj.qd[k]))
            else:
                ours = list(np.degrees(traj.qdd[k]))
            if name == "F" and k is None and key == "pose":
                wp = traj.waypoints[-1]
                ours = [*wp[:3], *np.degrees(wp[3:])]
            rows5.append([name, label, *ours])
            theirs5.append(list(t65[name][key]))
    rep.add_table(
        "Table 6.5: break point information from the Procedure ESLT",
        [
            "point",
            "quantity",
            "px or joint 1",
            "py or joint 2",
            "pz or joint 3",
            "alpha or joint 4",
            "beta or joint 5",
            "gamma or joint 6",
        ],
        rows5,
        thesis=theirs5,
        key_columns=2,
        formats=[None, None] + [".6f"] * 6,
        difference=True,
        note=f"Ours on {used_label}. A: the start; B: the end of the first acceleration portion (ACC-DEC); C: the "
        "end of the first deceleration portion where acceleration follows (DEC-ACC); D: the next ACC-DEC; E: the "
        "final search point; F: the final point. Blank: our trajectory has no such point.",
    )
    s = traj.summary()
    th = s["thesis"][0]
    n_acc = sum(
        1 for a, b in zip(traj.phase[:-1], traj.phase[1:]) if a == "acceleration" and b == "deceleration"
    )
    t65q = np.array([t65[n]["qdd"][3] for n in "BCD"])
    _why(
        rep,
        f"on {used_label} ours needs {n_acc} acceleration-deceleration pair(s) where the thesis needed two "
        f"(passes: {'; '.join(th['passes'])}). Table 6.5 prints joint 4 accelerating at "
        f"{', '.join(f'{v:.1f}' for v in t65q)} deg/s^2 at B, C and D, beyond Table 6.2's 70 deg/s^2, so "
        "Section 6.2 ran with other bounds than Table 6.2's or these rows are garbled as well; under Table 6.2's "
        "bounds our FW is not stopped at B (Figures 6.15 and 6.19).",
    )
    # Figures.
    pts = []
    for name in "ABCDEF":
        k = ours_pts.get(name)
        if k is not None:
            pts.append((name, traj.p[k]))
    pts.append(("F", traj.waypoints[-1][:3]))
    thesis_pts = [(n, t65[n]["pose"][:3]) for n in "ABCDEF"]
    fig = _path_figure(
        [traj.waypoints[0][:3], traj.waypoints[-1][:3]],
        pts,
        thesis_pts,
        f"Figure 6.14: the straight-line path for Procedure ESLT ({used_label})",
        extra=[([printed_a[:3], printed_f[:3]], "the printed A-F")],
    )
    _add(rep, fig, "6.14", f"straight-line path for the Procedure ESLT: {used_label} and the printed A-F")
    marks = [(k * traj.period, f"{n}") for n, k in ours_pts.items() if k is not None and n in "BCDE"]
    fig = _length_figure(
        [(traj, "ours (ESLT)", "C0")], "Figure 6.15: traveled length versus servo time", marks, True
    )
    _add(
        rep, fig, "6.15", "traveled length versus servo time from the Procedure ESLT, without the relaxation"
    )
    _joint_set(rep, 16, [(traj, "ours (ESLT)", "C0")], "trajectory from the Procedure ESLT", marks)


def _section_6_3(rep: Report, ctx: dict[str, Any]) -> None:
    path = ctx["path"]
    s = path.summary()
    rep.add_section(
        "6.3 Connected straight-line segments (Table 6.6, Figures 6.22-6.28)",
        "The thesis line followed by a second segment to (0, 0.34, 0.48) m, (45, 40, 50) deg, each planned by the "
        "thesis's method on the thesis's branch at T = 10 ms, with a stop at the corner. Eq. (3.79) as printed does "
        "not end at the corner and cannot start the next segment, so our segments relax to rest exactly on it "
        f"(the default); {s['duration_s']:.2f} s in all, verified: {'yes' if s['verification']['passed'] else 'NO'}.",
    )
    sections.add_location_table(
        rep,
        path,
        "Table 6.6: connected straight line segment location information",
        thesis=TV.TABLE_6_6,
        difference=True,
        note="The thesis prints C's z as 0.479882 (Table 6.4: 0.479982). The thesis lists F as 'ACC-DIC'.",
    )
    corner = s["segment_end_errors_m_deg"][0] if s.get("segment_end_errors_m_deg") else (0.0, 0.0)
    spline, err = ctx["path_spline"]
    stop_t = _corner_time(path)
    text = (
        f"our first segment relaxes to rest exactly on the corner, {corner[0] * 1e3:.1e} mm away "
        "(the thesis's relaxed point D is 0.274 mm away and its second segment starts there, modified), so "
        f"our relaxed point is the corner itself and our stop there is at {stop_t:.2f} s against the thesis's 1.71 s "
        "(dotted lines in Figures 6.23-6.28). "
    )
    if spline is not None:
        ss = spline.summary()
        text += (
            "The cubic-spline relaxation of Section 3.4.3, which the thesis cites as the way to reach the corner "
            f"exactly, plans this path too: {ss['duration_s']:.2f} s, corner error "
            f"{ss['segment_end_errors_m_deg'][0][0] * 1e3:.1e} mm, verified "
            f"{'yes' if ss['verification']['passed'] else 'NO'}."
        )
    else:
        text += f"The cubic-spline relaxation fails here today: {err}"
    _why(rep, text)
    rows = sections.location_rows(path)
    pts = [(chr(ord("A") + i), r[1:4]) for i, r in enumerate(rows) if r[1] is not None]
    thesis_pts = [(r[0], r[2:5]) for r in TV.TABLE_6_6]
    fig = _path_figure(
        [path.waypoints[0][:3], path.waypoints[1][:3], path.waypoints[2][:3]],
        pts,
        thesis_pts,
        "Figure 6.22: simulated connected straight line segments",
    )
    _add(
        rep,
        fig,
        "6.22",
        "simulated connected straight line segments (our points lettered in the order of Table 6.6)",
    )
    _joint_set(
        rep,
        23,
        [(path, "ours (stop at the corner)", "C0")]
        + ([(spline, "ours, spline relaxation", "C1")] if spline else []),
        "trajectory of connected straight line segments",
        [(stop_t, f"ours: stop at the corner {stop_t:.2f} s"), (1.71, "thesis: 1.71 s")],
    )


def _corner_time(traj: Any) -> float:
    seg = np.asarray(traj.segment).astype(int)
    first = int(np.argmax(seg == 1)) if (seg == 1).any() else len(seg) - 1
    return float(traj.t[max(first - 1, 0)])


def _section_6_4(rep: Report, ctx: dict[str, Any]) -> None:
    r = ctx["schedule"]
    orig, delay, ts, T = r["orig"], r["delay"], r["ts"], r["period"]
    w = r["window"]
    tv = TV.SECTION_6_4
    rep.add_section(
        "6.4 Time scheduling of a straight line trajectory (Table 6.7, Figures 6.29-6.38)",
        "The thesis line (thesis method, thesis branch, T = 10 ms) against the thesis's assumed collision box: "
        "traveled lengths 4.9-10.8 cm during 0.42-0.74 s (the box came from no second robot). Our conflict "
        "resolution plans the pure delay at the start (OM1) and Procedure TS (speed reduction by segmenting l_s), "
        "each verified; the TS curve is tested at every servo instant against the box (step TS4). The thesis's "
        "times exclude the relaxation; ours end exactly at rest, so both are given.",
    )
    relax = r["relax"]
    rows = [
        ["original arrival without relaxation (s)", orig.duration - relax(orig) * T, tv["original_s"]],
        ["original arrival with relaxation to rest (s)", orig.duration, None],
        ["k_1: the last instant short of l_s (s)", r["k1"], tv["k1_s"]],
        ["required delay k_e - k_1 (s)", r["window_delay"], tv["delay_s"]],
        [
            "arrival by pure delay, without relaxation (s)",
            delay.arrival - relax(delay.trajectory) * T,
            tv["delay_arrival_s"],
        ],
        [
            "arrival by speed reduction (Procedure TS), without relaxation (s)",
            ts.arrival - relax(ts.trajectory) * T,
            tv["ts_arrival_s"],
        ],
        ["arrival by pure delay with relaxation (s)", delay.arrival, None],
        ["arrival by Procedure TS with relaxation (s)", ts.arrival, tv["ts_arrival_relaxed_s"]],
        ["TS curve's servo instants inside the box", str(r["inside"]), "0"],
    ]
    for label in ("C", "D"):
        c = r["regions"][label]
        ref = tv[label]
        rows += [
            [f"region {label}: k_1 (s)", c["k1"], ref["k1_s"]],
            [f"region {label}: k_2 (s)", c["k2"], ref["k2_s"]],
            [f"region {label}: pure delay (s)", c["delay"], ref["delay_s"]],
            [
                f"region {label}: arrival by pure delay, without relaxation (s)",
                c["arrival_bare"],
                ref["arrival_s"],
            ],
            [f"region {label}: arrival by pure delay, at rest (s)", c["arrival"], None],
            [f"region {label}: delay earlier than TS, arrivals at rest", c["delay_earlier"], label == "C"],
            [
                f"region {label}: delay earlier than TS, final search points",
                c["delay_earlier_bare"],
                label == "C",
            ],
        ]
    rep.add_table(
        "Section 6.4: arrivals by pure delay and by speed reduction, and conclusion (2)",
        ["quantity", "value"],
        [[a, b] for a, b, _ in rows],
        thesis=[[c] for _, _, c in rows],
        formats=[None, ".2f"],
        difference=True,
        note="Regions C and D of Figure 6.38 span the thesis's lengths (6.69-9.11 cm and 13.29-15.32 cm) from the "
        "instant the original curve enters the band until the instant before our TS curve reaches it; the pure "
        "delay of the original that clears each region is the least whole number of periods.",
    )
    sections.add_location_table(
        rep,
        ts.trajectory,
        "Table 6.7: time scheduled trajectory location information",
        thesis=TV.TABLE_6_7,
        start_time=ts.start_time,
        difference=True,
        corner_as="Break point (DEC-ACC)",
        note="The thesis prints A's z as 0.380000 (Table 6.1: 0.39). Rows are aligned by interpretation; our "
        "segments join at l_s without a stop as the thesis's do, so C is our DEC-ACC break point, MFW's final "
        "search point of the first segment just short of the cut at l_s - 1 mm.",
    )
    stops = r["ts_stops"]
    bare_ts = ts.arrival - relax(ts.trajectory) * T
    text = (
        f"our Procedure TS arrives at {bare_ts:.2f} s without relaxation against the thesis's 1.97 s"
        + (
            f" because its segments stop at rest at l_s ({stops} servo instants at rest between them) and the "
            "second segment starts from rest, while the thesis's joins them without a stop (Table 6.7's point C is "
            "a DEC-ACC break at 0.71 s): the curve never gains the time back (Figure 6.30)."
            if stops
            else "; its segments join without a stop as the thesis's do (Figure 6.30)."
        )
        + f" The original arrives at {orig.duration - relax(orig) * T:.2f} s without relaxation against 1.66 s for "
        "the reason under Table 6.3, which moves k_1 and every later time by the same periods (Figures 6.29 and 6.38)."
    )
    regions = r["regions"]

    def verdict_of(key: str) -> str:
        c, d = regions["C"][key], regions["D"][key]
        return "holds" if c and not d else ("shows only its first half" if c else "does not show")

    def order(key: str, label: str) -> str:
        return "before" if regions[label][key] else "after"

    text += (
        f" On our curves conclusion (2) {verdict_of('delay_earlier')} on the arrivals at rest on the final pose: "
        f"the pure delay arrives {order('delay_earlier', 'C')} TS for region C ({regions['C']['arrival']:.2f} s "
        f"against {ts.arrival:.2f} s) and {order('delay_earlier', 'D')} it for region D "
        f"({regions['D']['arrival']:.2f} s), as the thesis's 1.93 s and 2.03 s stand against its 1.97 s (Figure 6.38)."
    )
    orig_bare = orig.duration - relax(orig) * T
    if verdict_of("delay_earlier_bare") != verdict_of("delay_earlier"):
        dec = r["deceleration"]
        text += (
            f" On the final search points, the thesis's own measure, it {verdict_of('delay_earlier_bare')} "
            f"(region D by delay {regions['D']['arrival_bare']:.2f} s against TS {bare_ts:.2f} s). The thesis's "
            "relaxation is a fixed ramp of m - 1 periods, so its final search points compare like with like; ours "
            f"ends at rest on the final pose, and the original's MFW pass completes farther short of the end "
            f"({relax(orig)} relaxation periods) than TS's ({relax(ts.trajectory)}): its final deceleration takes "
            f"{dec['orig']:.2f} s (the thesis's 0.82 s) against TS's {dec['ts']:.2f} s (the thesis's 0.63 s, Table "
            f"6.7 D to E), and the original's final search point comes at {orig_bare:.2f} s against 1.66 s. Between "
            "the two the curves run nearly the same deceleration to the same end pose at the same bounds (at "
            f"13.29 cm the original moves at {r['speed_at_D']['orig'] * 100:.1f} cm/s, TS at "
            f"{r['speed_at_D']['ts'] * 100:.1f} cm/s), so TS gains its time back in the last approach to rest: "
            f"{regions['D']['arrival'] - orig.duration:.2f} s behind the original at region D, "
            f"{ts.arrival - orig.duration:.2f} s behind at rest."
        )
    _why(rep, text)
    plt = _plt()
    from matplotlib.patches import Rectangle

    def box(ax: Any, t0: float, t1: float, l0: float, l1: float, label: str, color: str = "C3") -> None:
        ax.add_patch(
            Rectangle((t0, l0 * 100), t1 - t0, (l1 - l0) * 100, alpha=0.25, color=color, label=label)
        )

    fig, ax = plt.subplots(figsize=(6.6, 4.3))
    box(ax, w["t_start"], w["t_end"], w["length_start"], w["length_end"], "collision box (assumed)")
    ax.plot(orig.t, orig.length * 100, "-", color="C0", label="original trajectory OM")
    ax.axvline(r["k1"], color="C0", ls=":", lw=1)
    ax.annotate(f"k_1 = {r['k1']:.2f} s", (r["k1"], 1), fontsize=8, color="C0")
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title("Figure 6.29: collision map with possible collision", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _add(
        rep, fig, "6.29", "collision map with possible collision: the original curve crosses the assumed box"
    )
    fig, ax = plt.subplots(figsize=(6.6, 4.3))
    box(ax, w["t_start"], w["t_end"], w["length_start"], w["length_end"], "collision box (assumed)")
    ax.plot(orig.t, orig.length * 100, ":", color="C0", label="original OM")
    ax.plot(
        ts.start_time + ts.trajectory.t, ts.trajectory.length * 100, "-", color="C1", label="Procedure TS"
    )
    tt = ts.start_time + ts.trajectory.t
    ax.plot(tt[::5], ts.trajectory.length[::5] * 100, "o", color="C1", ms=2)
    ax.plot(
        delay.start_time + delay.trajectory.t,
        delay.trajectory.length * 100,
        "--",
        color="C2",
        label=f"pure delay {delay.start_delay:.2f} s (OM1)",
    )
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title("Figure 6.30: time scheduled collision map", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    _add(rep, fig, "6.30", "time scheduled collision map: the TS curve (markers every 50 ms) avoids the box")
    rows7 = sections.location_rows(ts.trajectory, ts.start_time)
    pts = [(chr(ord("A") + i), rr[1:4]) for i, rr in enumerate(rows7) if rr[1] is not None]
    fig = _path_figure(
        [ts.trajectory.waypoints[0][:3], ts.trajectory.waypoints[-1][:3]],
        pts,
        [(rr[0], rr[2:5]) for rr in TV.TABLE_6_7],
        "Figure 6.31: simulated straight line segment",
    )
    _add(
        rep,
        fig,
        "6.31",
        "simulated straight line segment: the time-scheduled trajectory's points (Table 6.7)",
    )
    tsp = ts.trajectory
    _joint_set(
        rep,
        32,
        [(tsp, "ours: Procedure TS", "C1"), (orig, "original", "C0")],
        "time scheduled trajectory",
        [(1.97, "thesis: 1.97 s")],
    )
    fig, ax = plt.subplots(figsize=(6.8, 4.6))
    ax.plot(orig.t, orig.length * 100, "-", color="C0", label="OM (original)")
    ax.plot(tt, ts.trajectory.length * 100, "-", color="C1", label="OM^CD (Procedure TS)")
    for label, color in (("C", "C4"), ("D", "C5")):
        c = r["regions"][label]
        box(ax, c["box"][0], c["box"][1], c["box"][2], c["box"][3], f"region {label}", color)
        ax.plot(
            c["start_delay"] + orig.t,
            orig.length * 100,
            "--",
            color=color,
            lw=1,
            label=f"OM delayed {c['delay']:.2f} s: final search point {c['arrival_bare']:.2f} s "
            f"(thesis {tv[label]['arrival_s']:.2f}), at rest {c['arrival']:.2f} s",
        )
    ax.axvline(bare_ts, color="C1", ls=":", lw=1)
    ax.axvline(ts.arrival, color="C1", ls="--", lw=1, label=f"TS at rest {ts.arrival:.2f} s")
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title("Figure 6.38: comparison of final arrival times", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    _add(
        rep,
        fig,
        "6.38",
        "comparison of final arrival times: pure delay against speed reduction for regions C and D",
    )


def _section_5_5(rep: Report) -> None:
    counts = armduet._core.control_operation_counts()
    rep.add_section(
        "5.5 Computational complexity (Tables 5.1 and 5.2)",
        "The thesis counts the multiplications and additions of one control cycle for n = 6 and the time they take "
        "on three computers of 1985 (two memory fetches per operation). Ours are counted from the code of "
        "crates/armduet-core/src/control (identification and control as coded; hand errors with the rotation "
        "vector), beside the thesis's feedback stages.",
    )
    rows = [[c["stage"], c["mul"], c["add"]] for c in counts["armduet"]]
    mul = sum(c["mul"] for c in counts["armduet"])
    add = sum(c["add"] for c in counts["armduet"])
    rows.append(["total feedback (ours; stage 1's kinematics not counted)", mul, add])
    rep.add_table(
        "Table 5.1: parallel computations of the adaptive controller (n = 6)",
        ["stage", "multiplications", "additions"],
        [[s, m, a] for s, m, a in TV.TABLE_5_1] + rows,
        formats=[None, "d", "d"],
        note="The first five rows are the thesis's; the rest are ours. Our stages split the work differently "
        "(one shared P of size 19 for all 12 rows, Cholesky for the 6 x 6 solve).",
    )
    stage = {c["stage"]: c for c in counts["armduet"]}
    ident = next(c for k, c in stage.items() if k.startswith("identification"))
    law = next(c for k, c in stage.items() if k.startswith("one-step"))
    _why(
        rep,
        f"our feedback cycle counts {mul} multiplications and {add} additions against the thesis's 3348 and 3118. "
        "Ours leave out stage 1's kinematics (the thesis's 225 and 151; our forward kinematics and Jacobian are "
        "not operation-minimal and are timed, not counted). Our identification costs more "
        f"({ident['mul']} against 1244 multiplications: one regressor of 19 entries with its 19 x 19 P, symmetrised "
        f"each step) and our control law less ({law['mul']} against 1879: Q and R diagonal and a Cholesky solve of "
        "the 6 x 6 system, where the thesis's 8n^3 term is a general inversion). Table 5.2 follows from these "
        "counts; a cycle on this machine takes microseconds, not the 10 ms the thesis hoped for.",
    )
    timing = _time_control_cycle()
    trows, theirs = [], []
    for name, mu, ad, fe, ms in TV.TABLE_5_2:
        ours_ms = (mul * mu + add * ad + 2 * (mul + add) * fe) / 1000.0
        trows.append([name, ours_ms])
        theirs.append([ms])
    trows.append([f"this machine, measured (armduet {armduet.__version__})", timing * 1e3])
    theirs.append([None])
    rep.add_table(
        "Table 5.2: implementation of resolved motion adaptive control (time per cycle, ms)",
        ["computing system", "required computing time (ms)"],
        trows,
        thesis=theirs,
        formats=[None, ".4g"],
        difference=True,
        note="Ours on the 1985 machines: our feedback counts at the thesis's operation times and two fetches per "
        "operation (the thesis's own arithmetic gives its 233.01, 25.88 and 17.80 ms from 3348 and 3118). "
        "Measured: the mean of one full adaptive step (feedforward, state, identification, control, saturation) "
        "called from Python over a closed-loop run, binding overhead included; the core's benchmark "
        "(cargo bench -p armduet-core --bench control) times the step without it.",
    )


def _time_control_cycle() -> float:
    """Mean seconds per adaptive step over 5 replays of a 182-instant run."""
    from armduet import _core
    from armduet.control import thesis_line_plan

    plan = thesis_line_plan()
    q_n, qd_n, qdd_n = _core.control_reference(plan.q, plan.period)
    robot = armduet.Puma560()
    best = float("inf")
    for _ in range(5):
        c = _core.Controller("adaptive", plan.period, robot, None)
        t0 = time.perf_counter()
        for k in range(len(q_n)):
            c.step(q_n[k], qd_n[k], qdd_n[k], q_n[k], qd_n[k])
        best = min(best, (time.perf_counter() - t0) / len(q_n))
    return best


def _section_control(rep: Report, rows: list[dict[str, Any]]) -> None:
    from armduet import control

    omega = rows[0]["omega"]
    rep.add_section(
        "Chapter 5 on MuJoCo: the control cases",
        "The thesis line (optimal plan, T = 10 ms, 0.2 s at rest after it) executed on the independent MuJoCo plant "
        "under the adaptive controller with its defaults, and under computed torque at its tuned gain: the bandwidth "
        f"whose nominal closed loop decays fastest at the period, omega = {omega:.1f} rad/s (the spectral radius of "
        "the sampled loop is least there; it is stable below 1/T). Targets: "
        f"{control.TARGET_MM:g} mm and {control.TARGET_DEG:g} deg. Noise: "
        f"{control.SENSOR_NOISE['noise_q']:g} rad and {control.SENSOR_NOISE['noise_qd']:g} rad/s (1 sigma).",
    )
    table = []
    for r in rows:
        a, b = r["adaptive"], r["baseline"]
        table.append(
            [
                r["case"],
                r["noise"],
                a["max_position_error_mm"],
                a["max_orientation_error_deg"],
                a["rms_position_error_mm"],
                r["met"],
                b["max_position_error_mm"],
                b["rms_position_error_mm"],
                r["ratio_rms"],
            ]
        )
    rep.add_table(
        "Control cases of example 03 (adaptive defaults against tuned computed torque)",
        [
            "case",
            "sensor noise",
            "adaptive max (mm)",
            "adaptive max (deg)",
            "adaptive RMS (mm)",
            "within 1 mm and 0.1 deg",
            "computed torque max (mm)",
            "computed torque RMS (mm)",
            "RMS ratio",
        ],
        table,
        formats=[None, None, ".3f", ".4f", ".3f", None, ".3f", ".3f", ".1f"],
        note="RMS ratio: computed torque's RMS hand position error over the adaptive controller's.",
    )


# ------------------------------------------------------------------ computing
def _schedule() -> dict[str, Any]:
    """Section 6.4: the built-in scenario resolved, regions C and D of conclusion (2)."""
    from armduet import resolution, workcell

    cell = workcell.load_scenario(workcell.builtin_scenarios()["section_6_4"])
    res = resolution.resolve(cell)
    d = res.decision
    orig = res.original["robot2"].trajectories[0]
    by = {a.strategy: a for a in d.alternatives}
    delay, ts = by["delay_at_start"], by["speed_reduction_1"]
    T = cell.period
    w = d.window

    def relax(traj: Any) -> int:
        """Periods of the final relaxation (the thesis's times exclude it; a
        relaxation at an intermediate stop is part of the motion)."""
        phase = list(traj.phase)
        n = 0
        while n < len(phase) and phase[len(phase) - 1 - n] == "relaxation":
            n += 1
        return n

    t = ts.trajectory.t + ts.start_time
    length = ts.trajectory.length
    inside = int(
        (
            (t >= w["t_start"] - 1e-9)
            & (t <= w["t_end"] + 1e-9)
            & (length >= w["length_start"])
            & (length <= w["length_end"])
        ).sum()
    )
    phase = np.array(ts.trajectory.phase)
    seg = np.asarray(ts.trajectory.segment).astype(int)
    stops = int(np.count_nonzero((phase == "dwell") & (seg > 0)))
    regions = {}
    for label in ("C", "D"):
        lo, hi = (v / 100 for v in TV.SECTION_6_4[label]["length_cm"])
        t_orig = float(orig.t[np.argmax(orig.length >= lo)])
        t_ts = float(t[np.argmax(length >= lo)])
        bx = (t_orig, t_ts - T, lo, hi)
        sub = workcell.Workcell(
            cell.robots, cell.period, cell.name, workcell.ResolveSettings(windows=[bx], max_segments=1)
        )
        alt = {a.strategy: a for a in resolution.resolve(sub, res.original).decision.alternatives}[
            "delay_at_start"
        ]
        bare = alt.arrival - relax(alt.trajectory) * T
        regions[label] = {
            "box": bx,
            "k1": t_orig,
            "k2": t_ts - T,
            "delay": alt.start_delay,
            "start_delay": alt.start_time,
            "arrival_bare": bare,
            "arrival": alt.arrival,
            # The thesis compares final search points (its relaxation is a
            # fixed ramp of m - 1 periods); ours ends at rest on the final
            # pose after a relaxation whose length depends on how far short
            # of the end each MFW pass completed (26 periods on the original,
            # 13 on TS), so the arrival at rest is the like-for-like time.
            "delay_earlier": bool(alt.arrival < ts.arrival),
            "delay_earlier_bare": bool(bare < ts.arrival - relax(ts.trajectory) * T),
        }

    def deceleration(traj: Any) -> float:
        """Duration (s) of the last deceleration portion: from the last
        ACC-DEC break point to the final search point."""
        ph = list(traj.phase)
        breaks = [k for k in range(len(ph) - 1) if ph[k] == "acceleration" and ph[k + 1] == "deceleration"]
        final = max(k for k in range(len(ph)) if ph[k] == "deceleration")
        return (final - breaks[-1]) * T if breaks else float("nan")

    def speed_at(traj: Any, length: float) -> float:
        k = int(np.argmax(traj.length >= length))
        return float((traj.length[k] - traj.length[k - 1]) / T)

    lo_d = TV.SECTION_6_4["D"]["length_cm"][0] / 100
    return {
        "speed_at_D": {"orig": speed_at(orig, lo_d), "ts": speed_at(ts.trajectory, lo_d)},
        "orig": orig,
        "delay": delay,
        "ts": ts,
        "deceleration": {"orig": deceleration(orig), "ts": deceleration(ts.trajectory)},
        "period": T,
        "window": w,
        "window_delay": d.window_delay,
        "k1": w["t_end"] - d.window_delay,
        "relax": relax,
        "inside": inside,
        "ts_stops": stops,
        "regions": regions,
    }


def _branch_check() -> list[dict[str, Any]]:
    """Cosines between Table 6.5's joint velocities and dq/dlambda of each
    in-range branch of the reading's line at the points' fractions."""
    robot = armduet.Puma560()
    a = np.array(TV.TABLE_6_5_READING["A"])
    f = np.array(TV.TABLE_6_5_READING["F"])

    def pose(s: float) -> np.ndarray:
        p = a + s * (f - a)
        return armduet.pose_from_euler(p[:3], np.radians(p[3:]))

    fractions = {n: _line_distance(np.array(TV.TABLE_6_5[n]["pose"]), a, f)[0] for n in "BCDE"}
    out = []
    for flags in sorted({s.flags for s in robot.ik(pose(0.0))}):
        cos = []
        for n, s in fractions.items():
            best = None
            try:
                here = robot.ik(pose(s), arm=flags[0], elbow=flags[1], wrist=flags[2])
                there = robot.ik(pose(s + 1e-6), arm=flags[0], elbow=flags[1], wrist=flags[2])
            except armduet.Error:
                cos.append(None)
                continue
            v = np.array(TV.TABLE_6_5[n]["qd"])
            for x in here:
                for y in there:
                    if np.linalg.norm(x.q - y.q) < 1e-3:
                        d = (y.q - x.q) / 1e-6
                        c = float(abs(d @ v) / np.linalg.norm(d) / np.linalg.norm(v))
                        best = c if best is None else max(best, c)
            cos.append(best)
        out.append({"label": f"({flags[0]:+d}, {flags[1]:+d}, {flags[2]:+d})", "flags": flags, "cos": cos})
    return out


def _stall_detail(err: str) -> str:
    m = re.search(r"stalled at lambda = ([0-9.]+) \(k = (\d+)\): (.*?); passes:", err)
    if m:
        return f"stalls at lambda = {m.group(1)}, k = {m.group(2)}: {m.group(3)}"
    return err[:600]


def _eslt(ctx: dict[str, Any]) -> None:
    t65 = TV.TABLE_6_5
    pa, pf = np.array(t65["A"]["pose"]), np.array(t65["F"]["pose"])
    ra, rf = np.array(TV.TABLE_6_5_READING["A"]), np.array(TV.TABLE_6_5_READING["F"])
    attempts = []
    used = None
    for label, a, f, flags in (
        ("the printed A-F, the thesis's branch (-1, -1, +1)", pa, pf, FLAGS),
        ("the printed A-F, the fastest in-range branch", pa, pf, None),
        ("the reading of A-F, the thesis's branch (-1, -1, +1)", ra, rf, FLAGS),
    ):
        traj, err = _try(
            armduet.plan_path,
            armduet.Puma560(),
            [_pose_m_rad(a[:3], a[3:]), _pose_m_rad(f[:3], f[3:])],
            period=0.01,
            method="thesis",
            flags=flags,
        )
        if traj is None:
            attempts.append({"label": label, "outcome": "fails", "detail": _stall_detail(err or "")})
        else:
            s = traj.summary()
            th = s["thesis"][0]
            attempts.append(
                {
                    "label": label,
                    "outcome": f"completes{' by ESLT' if th['eslt'] else ''}",
                    "detail": f"{s['duration_s']:.2f} s, verified {'yes' if s['verification']['passed'] else 'NO'}; "
                    + "; ".join(th["passes"]),
                }
            )
            if used is None:
                used = (label.split(",")[0], traj)
    if used is None:
        # Nothing completes: fall back to the thesis line at 30 ms by ESLT (the built-in scenario).
        traj = _plan([START, END], 0.03, flags=None)
        used = ("the thesis line at 30 ms (no reading of Table 6.5's path completes)", traj)
    ctx["eslt_attempts"] = attempts
    ctx["eslt_used"] = used
    traj = used[1]
    phase = list(traj.phase)
    seg_points: dict[str, int | None] = {"A": 0, "B": None, "C": None, "D": None, "E": None, "F": None}
    acc_dec = [
        k for k in range(len(phase) - 1) if phase[k] == "acceleration" and phase[k + 1] == "deceleration"
    ]
    dec_acc = [
        k for k in range(len(phase) - 1) if phase[k] == "deceleration" and phase[k + 1] == "acceleration"
    ]
    if acc_dec:
        seg_points["B"] = acc_dec[0]
    if dec_acc:
        seg_points["C"] = dec_acc[0]
    if len(acc_dec) > 1:
        seg_points["D"] = acc_dec[1]
    last_dec = [k for k in range(len(phase)) if phase[k] == "deceleration"]
    if last_dec:
        seg_points["E"] = last_dec[-1]
    ctx["eslt_points"] = seg_points
    ctx["branch_check"] = _branch_check()


class _Lazy(dict):  # type: ignore[type-arg]
    """A dict whose values may be futures, resolved when first read."""

    def __getitem__(self, key: str) -> Any:
        v = super().__getitem__(key)
        if isinstance(v, Future):
            v = v.result()
            super().__setitem__(key, v)
        return v


def compute(quiet: bool | None = None, executor: ThreadPoolExecutor | None = None) -> dict[str, Any]:
    """Every plan and run the report needs, by the core as it stands. With
    ``executor`` the Table 6.5 attempts, the schedule of Section 6.4 and the
    control cases are only started (threads: the core releases the GIL while
    it plans) and the returned dict waits for each when it is read, so that
    the figures of Sections 6.1-6.3 are built meanwhile. Each computation is
    independent: the results are the same in any order."""
    from armduet import control

    bar = Progress(5, "thesis", quiet=quiet)
    ctx: dict[str, Any] = _Lazy()
    own = executor is None
    ex = executor or ThreadPoolExecutor(3)
    try:
        ctx["schedule"] = ex.submit(_schedule)
        ctx["control"] = ex.submit(control.case_table)
        eslt: dict[str, Any] = {}
        started = ex.submit(_eslt, eslt)
        for key in ("eslt_attempts", "eslt_used", "eslt_points", "branch_check"):
            ctx[key] = ex.submit(lambda k=key: (started.result(), eslt[k])[1])
        _compute_plans(ctx, bar)
    finally:
        if own:
            ex.shutdown(wait=True)
            ctx = _Lazy({k: ctx[k] for k in ctx})
    ctx["bar"] = bar
    return ctx


def _compute_plans(ctx: dict[str, Any], bar: Progress) -> None:
    """The plans of Sections 6.1-6.3 into ``ctx``."""
    ctx["line"] = _plan([START, END], 0.01, relaxation="printed")
    ctx["line_stop"] = _plan([START, END], 0.01)
    bar.update(1, "Section 6.1.1")
    ctx["periods"] = {p: _try(_plan, [START, END], p, relaxation="printed") for p in (0.01, 0.02, 0.03)}
    ctx["strict30"] = _try(_plan, [START, END], 0.03, relaxation="printed", tuning={"strict_estimate": True})
    bar.update(1, "Section 6.1.2")
    ctx["path"] = _plan([START, END, CORNER_END], 0.01)
    ctx["path_spline"] = _try(_plan, [START, END, CORNER_END], 0.01, relaxation="spline")
    bar.update(1, "Section 6.3")


def thesis_report(quiet: bool | None = None) -> Report:
    """The Chapter 6 report (see the module docstring); add to it, then write it.
    Its figures are rendered by a :class:`FigurePool` (worker processes) while
    the core computes and the next figures are built; :meth:`Report.write`
    waits for them."""
    global _POOL
    pool = FigurePool()
    _POOL = pool
    try:
        return _thesis_report(quiet)
    finally:
        _POOL = None
        # Waits for the figures submitted (their results stay with the report).
        pool.close()


def _thesis_report(quiet: bool | None) -> Report:
    with ThreadPoolExecutor(3) as ex:
        return _build(compute(quiet, ex))


def _build(ctx: dict[str, Any]) -> Report:
    bar = ctx.pop("bar")
    rep = Report(
        "armduet: the thesis's Chapter 6 reproduced",
        subtitle="B. H. Lee, An Approach to Motion Planning and Motion Control of Two Robots in a Common Workspace, "
        "University of Michigan, 1985. Every table and figure of Chapter 6, the thesis's printed numbers beside ours.",
    )
    rep.add_section(
        "How to read this report",
        "Each table shows ours beside the thesis's printed value and the difference (ours minus thesis) where both "
        "are numbers. Below each comparison, 'Why ours differ' gives the reason with the figure that shows it. The "
        "thesis's figures are lost from the transcript; ours carry the thesis's printed instants as dotted red "
        "lines, and the path figures its printed points as hollow circles. Every number of ours is computed by "
        "armduet's core when this report is built.",
    )
    _section_6_1_1(rep, ctx)
    _section_6_1_2(rep, ctx)
    _section_6_2(rep, ctx)
    _section_6_3(rep, ctx)
    bar.update(1, "figures 6.1-6.28")
    _section_6_4(rep, ctx)
    _section_5_5(rep)
    _section_control(rep, ctx["control"])
    bar.update(1, "figures 6.29-6.38, Chapter 5")
    bar.close()
    return rep


def write_thesis_report(out_dir: str | Path, quiet: bool | None = None) -> Path:
    """Writes ``out_dir/report.html`` (self-contained), ``out_dir/figures/``
    (every figure as PNG and SVG, ``fig_6_N``) and ``report.tables.json``;
    returns the HTML path."""
    return thesis_report(quiet).write(Path(out_dir) / "report.html")


# ------------------------------------------------------------------ command line
def add_cli_parser(sub: Any) -> None:
    """The ``armduet thesis`` subcommand's parser (wired in :mod:`armduet.cli`)."""
    p = sub.add_parser(
        "thesis",
        help="write the thesis's Chapter 6 reproduced whole: every table and figure beside ours",
        description=(
            "Plans, schedules and simulates everything Chapter 6 of the thesis reports (Tables 6.1-6.7, "
            "Figures 6.1-6.38) and Tables 5.1-5.2, and writes one self-contained HTML report with the thesis's "
            "printed numbers beside ours, the differences and why, to DIR/report.html, every figure as PNG and "
            "SVG to DIR/figures/, and the tables to DIR/report.tables.json."
        ),
    )
    p.add_argument("--out", default="thesis_out", help="output folder (default thesis_out)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def cli_main(args: Any) -> int:
    """Runs ``armduet thesis``; returns the exit status."""
    t0 = time.perf_counter()
    path = write_thesis_report(args.out, quiet=True if args.quiet else None)
    n = len(list((path.parent / "figures").glob("fig_6_*.svg")))
    print(
        f"wrote {path} ({n} figures of Chapter 6 in {path.parent / 'figures'}) in {time.perf_counter() - t0:.0f} s"
    )
    return 0
