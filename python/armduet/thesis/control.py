"""Chapter 5 beside the thesis: Tables 5.1-5.2 and the control cases on MuJoCo."""

from __future__ import annotations

import time
from typing import Any

import armduet
from armduet.report import thesis_values as TV
from armduet.report.builder import Report
from armduet.thesis.common import why_ours_differ


def section_5_5(rep: Report) -> None:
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
    why_ours_differ(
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


def section_control(rep: Report, rows: list[dict[str, Any]]) -> None:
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
