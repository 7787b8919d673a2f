"""The thesis's Tables 6.1-6.4 and 6.6 beside ours, for any report."""

from __future__ import annotations

from typing import Any

import armduet
from armduet.poses import SECTION_6_3_END, THESIS_END, THESIS_FLAGS, THESIS_START
from armduet.report import thesis_values as TV
from armduet.report.builder import Report
from armduet.report.sections import add_location_table

#: Columns of the thesis's tables that give a pose (m, deg) or six joint values in one row.
POSE_OR_JOINT_COLUMNS = [
    "px or joint 1",
    "py or joint 2",
    "pz or joint 3",
    "alpha or joint 4",
    "beta or joint 5",
    "gamma or joint 6",
]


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
        ["break point", "quantity", *POSE_OR_JOINT_COLUMNS],
        rows4,
        thesis=theirs4,
        key_columns=2,
        formats=[None, None] + [".6f"] * 6,
        difference=difference,
        note="The thesis prints joint 4's velocity at break point 87 without a sign (22.690571).",
    )
