"""Sections 6.2 and 6.3: Procedure ESLT on Table 6.5's path and connected segments (Tables 6.5-6.6, Figures 6.14-6.28)."""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

import armduet
from armduet.report import sections
from armduet.report import thesis_values as TV
from armduet.report.builder import Report
from armduet.report.thesis_tables import POSE_OR_JOINT_COLUMNS
from armduet.thesis.common import (
    END,
    FLAGS,
    START,
    add_numbered_figure,
    attempt,
    joint_set,
    length_figure,
    path_figure,
    plan_line,
    pose_m_rad,
    why_ours_differ,
)


def _line_distance(point: np.ndarray, a: np.ndarray, f: np.ndarray) -> tuple[float, float, float]:
    """(fraction s of the projection on a -> f, distance of the position from
    the line (mm), largest Euler-angle difference from a + s (f - a) (deg))."""
    d = f[:3] - a[:3]
    s = float(np.dot(point[:3] - a[:3], d) / np.dot(d, d))
    pos = math.dist(point[:3], a[:3] + s * d) * 1e3
    ang = float(np.max(np.abs(point[3:] - (a[3:] + s * (f[3:] - a[3:])))))
    return s, pos, ang


def section_6_2(rep: Report, ctx: dict[str, Any]) -> None:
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
        ["point", "quantity", *POSE_OR_JOINT_COLUMNS],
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
    why_ours_differ(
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
    fig = path_figure(
        [traj.waypoints[0][:3], traj.waypoints[-1][:3]],
        pts,
        thesis_pts,
        f"Figure 6.14: the straight-line path for Procedure ESLT ({used_label})",
        extra=[([printed_a[:3], printed_f[:3]], "the printed A-F")],
    )
    add_numbered_figure(
        rep, fig, "6.14", f"straight-line path for the Procedure ESLT: {used_label} and the printed A-F"
    )
    marks = [(k * traj.period, f"{n}") for n, k in ours_pts.items() if k is not None and n in "BCDE"]
    fig = length_figure(
        [(traj, "ours (ESLT)", "C0")], "Figure 6.15: traveled length versus servo time", marks, True
    )
    add_numbered_figure(
        rep, fig, "6.15", "traveled length versus servo time from the Procedure ESLT, without the relaxation"
    )
    joint_set(rep, 16, [(traj, "ours (ESLT)", "C0")], "trajectory from the Procedure ESLT", marks)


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
                    if math.dist(x.q, y.q) < 1e-3:
                        d = (y.q - x.q) / 1e-6
                        c = float(abs(d @ v) / math.hypot(*d) / math.hypot(*v))
                        best = c if best is None else max(best, c)
            cos.append(best)
        out.append({"label": f"({flags[0]:+d}, {flags[1]:+d}, {flags[2]:+d})", "flags": flags, "cos": cos})
    return out


def _stall_detail(err: str) -> str:
    m = re.search(r"stalled at lambda = ([0-9.]+) \(k = (\d+)\): (.*?); passes:", err)
    if m:
        return f"stalls at lambda = {m.group(1)}, k = {m.group(2)}: {m.group(3)}"
    return err[:600]


def compute_eslt(ctx: dict[str, Any]) -> None:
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
        traj, err = attempt(
            armduet.plan_path,
            armduet.Puma560(),
            [pose_m_rad(a[:3], a[3:]), pose_m_rad(f[:3], f[3:])],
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
        traj = plan_line([START, END], 0.03, flags=None)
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


def section_6_3(rep: Report, ctx: dict[str, Any]) -> None:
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
    why_ours_differ(rep, text)
    rows = sections.location_rows(path)
    pts = [(chr(ord("A") + i), r[1:4]) for i, r in enumerate(rows) if r[1] is not None]
    thesis_pts = [(r[0], r[2:5]) for r in TV.TABLE_6_6]
    fig = path_figure(
        [path.waypoints[0][:3], path.waypoints[1][:3], path.waypoints[2][:3]],
        pts,
        thesis_pts,
        "Figure 6.22: simulated connected straight line segments",
    )
    add_numbered_figure(
        rep,
        fig,
        "6.22",
        "simulated connected straight line segments (our points lettered in the order of Table 6.6)",
    )
    joint_set(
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
