"""Section 6.1: the thesis line at 10, 20 and 30 ms (Tables 6.1-6.4, Figures 6.1-6.13)."""

from __future__ import annotations

from typing import Any

import numpy as np

from armduet.report import thesis_tables
from armduet.report import thesis_values as TV
from armduet.report.builder import Report
from armduet.thesis.common import (
    BOUNDS,
    PERIOD_COLORS,
    add_numbered_figure,
    joint_set,
    length_figure,
    ordinal,
    why_ours_differ,
)


def section_6_1_1(rep: Report, ctx: dict[str, Any]) -> None:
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
    thesis_tables.add_table_6_3(rep, s, difference=True)
    thesis_tables.add_table_6_4(rep, s, difference=True)
    cand = {c["break_point"] + 1: c for c in th["break_point_candidates"]}
    ours84 = cand.get(84)
    ref = TV.TABLE_6_4[84]
    why = (
        f"our best break point is the {ordinal(bp)} set point"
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
    why_ours_differ(rep, why)
    marks = [
        (bp * line.period - line.period, f"break point, {ordinal(bp)}"),
        (1.66, "thesis: final search point 1.66 s"),
        (1.71, "thesis: 1.71 s"),
    ]
    runs = [(line, "ours (thesis method, printed relaxation)", "C0")]
    joint_set(rep, 1, runs, "trajectory of the straight line (T = 10 ms)", marks)
    fig = length_figure(
        [*runs, (stop, "ours, relaxation to rest (default)", "C2")],
        "Figure 6.7: traveled length versus time",
        marks[1:],
    )
    add_numbered_figure(
        rep, fig, "6.7", "traveled length versus time of the straight line (Eqs. 3.1 and 3.60)"
    )


def section_6_1_2(rep: Report, ctx: dict[str, Any]) -> None:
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
            f"{ordinal(s30['break_points'][0] + 1)}, verified), "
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
            f" At 20 ms the break point ({ordinal(t20.summary()['thesis'][0]['break_points'][0] + 1)} against the "
            "42nd) "
            f"and the errors before relaxation ({fsp20['position_error_mm']:.3f} mm against 0.242 mm) differ for the "
            "reason given under Table 6.3; Figures 6.8-6.13 show the three periods' curves on one another."
        )
    why_ours_differ(rep, text)
    runs = [
        (traj, f"T = {p * 1e3:.0f} ms", PERIOD_COLORS[p])
        for p, (traj, _) in sorted(plans.items())
        if traj is not None
    ]
    joint_set(
        rep, 8, runs, "trajectory: sampling effects (T = 10, 20, 30 ms)", [(1.62, "thesis, 20 ms: 1.62 s")]
    )
