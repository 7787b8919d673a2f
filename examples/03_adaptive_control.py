"""Chapter 5 on the independent MuJoCo plant: the adaptive controller beside
the baselines on the thesis line (T = 10 ms) with payloads it is not told
of, the thesis's own variants of the law, sensor noise, and the sensitivity
to P(0), rho, Q and R that Section 5.4.2 discusses.

    python examples/03_adaptive_control.py

First the control table: every payload case (``armduet.control.CASES``)
without and with sensor noise under the adaptive controller's defaults,
against computed torque at its tuned gain (the fastest-decaying stable
bandwidth at the period, ``armduet._core.tune_baseline_gain``), with the
ratio of their RMS errors. Then every row is one closed-loop run of the
whole line plus 0.2 s at rest: hand position error (mm) and orientation
error (deg), maximum and RMS over all servo instants, the largest |torque| /
peak torque, and the periods with a saturated joint.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from armduet import _core
from armduet.control import TARGET_DEG, TARGET_MM, case_table, simulate, thesis_line_plan

PEAK = np.array([97.6, 186.4, 89.4, 24.2, 20.1, 21.3])
QP = 4.0 / 0.01**2  # the default position weight of Q at T = 10 ms


def row(label: str, **kw: Any) -> dict[str, Any]:
    controller = kw.pop("controller", "adaptive")
    s = simulate([PLAN], controller, **kw)
    m = s.robots[0].metrics(PEAK)
    print(
        f"| {label:52s} | {m['max_position_error_mm']:9.3f} | {m['rms_position_error_mm']:8.3f} | "
        f"{m['max_orientation_error_deg']:8.4f} | {m['rms_orientation_error_deg']:8.4f} | "
        f"{m['max_torque_over_peak']:5.2f} | {m['saturated_periods']:3d} |"
    )
    return m


def header(title: str) -> None:
    print(f"\n{title}\n")
    print("| run | max mm | RMS mm | max deg | RMS deg | tau/peak | sat |")
    print("|---|---:|---:|---:|---:|---:|---:|")


def q_weights(position: float, velocity: float = 1.0) -> list[float]:
    return [position] * 6 + [velocity] * 6


def control_table() -> bool:
    """The control table; True when every adaptive run meets the targets."""
    rows = case_table(PLAN)
    tuned = _core.tune_baseline_gain("computed_torque", PLAN.period, q0=PLAN.q[0])
    print(
        f"Control table: adaptive defaults against computed torque at its tuned omega = {tuned['omega']:.1f} rad/s "
        f"(spectral radius {tuned['spectral_radius']:.3f} per period; stable below {tuned['stability_limit']:.1f} rad/s)"
    )
    print(f"targets: {TARGET_MM:g} mm and {TARGET_DEG:g} deg\n")
    print(
        "| case | noise | adaptive max mm | max deg | RMS mm | met | computed torque max mm | RMS mm | RMS ratio |"
    )
    print("|---|---|---:|---:|---:|---|---:|---:|---:|")
    for r in rows:
        a, b = r["adaptive"], r["baseline"]
        print(
            f"| {r['case']} | {'yes' if r['noise'] else 'no'} | {a['max_position_error_mm']:.3f} | "
            f"{a['max_orientation_error_deg']:.4f} | {a['rms_position_error_mm']:.3f} | {'yes' if r['met'] else 'NO'} | "
            f"{b['max_position_error_mm']:.3f} | {b['rms_position_error_mm']:.3f} | {r['ratio_rms']:.1f} |"
        )
    return all(r["met"] for r in rows)


def main() -> None:
    met = control_table()
    print(f"\nevery case within the targets: {'yes' if met else 'NO'}")
    header("Thesis line, unknown 2.5 kg payload taken at the start (controllers believe 0 kg)")
    for c in ("adaptive", "feedforward", "pd", "computed_torque"):
        row(c + (" (tuned omega)" if c in ("pd", "computed_torque") else " (defaults)"), controller=c)
    for w in (20.0, 40.0, 60.0, 95.0):
        row(f"computed_torque (omega = {w:g} rad/s)", controller="computed_torque", options={"omega": w})
        row(f"pd (omega = {w:g} rad/s)", controller="pd", options={"omega": w})
    row("one-step law without identification (F(0), G(0), E = 0)", options={"adapt": False})
    row("the thesis's printed forms (eqs. 5.32-5.36), all at once", options={"printed": True})
    row("eq. (5.36) as printed: bias E left out of the law", options={"bias_in_control": False})
    row("eq. (5.33) as printed: P(0) = 1e3 I", options={"sigma": 1e3})
    row("no bound on trace P (eq. 5.32 as is)", options={"trace_bound": 0.0})
    row("no bias drift (eq. 5.32 as is)", options={"bias_drift": 0.0})
    row("F(0), G(0) of the believed model (eq. 5.34 as printed)", options={"gain_model": "believed"})
    row("P(0) = diag(1e3, 0.1, 1e3): G identified faster", options={"sigma_blocks": [1e3, 0.1, 1e3]})

    header("Other payload cases (adaptive, defaults)")
    row("0 -> 2.5 kg picked up mid-move at 0.8 s", pick_time=0.8)
    row("  same, no bound on trace P", pick_time=0.8, options={"trace_bound": 0.0})
    row("  same, P(0) = diag(1e3, 0.1, 1e3)", pick_time=0.8, options={"sigma_blocks": [1e3, 0.1, 1e3]})
    row(
        "  same, computed_torque omega = 60",
        pick_time=0.8,
        controller="computed_torque",
        options={"omega": 60.0},
    )
    row("  same, no bias drift (eq. 5.32 as is)", pick_time=0.8, options={"bias_drift": 0.0})
    row(
        "  same with noise, no bias drift",
        pick_time=0.8,
        noise_q=1e-5,
        noise_qd=1e-3,
        options={"bias_drift": 0.0},
    )
    row("wrong nominal payload: believes 2.5 kg, holds none", payload_kg=0.0, nominal_payload_kg=2.5)
    row(
        "  same, F(0), G(0) of the believed model (eq. 5.34)",
        payload_kg=0.0,
        nominal_payload_kg=2.5,
        options={"gain_model": "believed"},
    )
    row(
        "  same, P(0) = diag(1e3, 0.1, 1e3)",
        payload_kg=0.0,
        nominal_payload_kg=2.5,
        options={"sigma_blocks": [1e3, 0.1, 1e3]},
    )
    row(
        "  same, computed_torque omega = 60",
        payload_kg=0.0,
        nominal_payload_kg=2.5,
        controller="computed_torque",
        options={"omega": 60.0},
    )
    row("no payload, nominal model (plant: link 3 I_zz fix only)", payload_kg=0.0)
    row("2.5 kg at the start, sensor noise 1e-5 rad, 1e-3 rad/s", noise_q=1e-5, noise_qd=1e-3)
    row("0 -> 2.5 kg at 0.8 s with the same noise", pick_time=0.8, noise_q=1e-5, noise_qd=1e-3)
    row("computed_torque with the same noise", controller="computed_torque", noise_q=1e-5, noise_qd=1e-3)

    header("Sensitivity to P(0) = sigma I (eq. 5.33), uniform")
    for s in (1e-3, 1e0, 1e3, 1e6):
        row(f"sigma = {s:g}", options={"sigma": s})
        row("  same, 2.5 kg picked at 0.8 s", pick_time=0.8, options={"sigma": s})
    header("Sensitivity to P(0) = diag(s_F I, s_G I, s_E), default (1e3, 1e-3, 1e3)")
    for blocks in (
        (1e3, 1e-6, 1e3),
        (1e3, 1e-3, 1e3),
        (1e3, 1e-1, 1e3),
        (1e3, 1e0, 1e3),
        (1e0, 1e-3, 1e0),
        (1e-3, 1e-3, 1e3),
        (1e6, 1e-3, 1e6),
    ):
        label = f"(s_F, s_G, s_E) = ({blocks[0]:g}, {blocks[1]:g}, {blocks[2]:g})"
        row(label, options={"sigma_blocks": list(blocks)})
        row("  same, 2.5 kg picked at 0.8 s", pick_time=0.8, options={"sigma_blocks": list(blocks)})
    header("Sensitivity to the forgetting factor rho (eq. 5.32)")
    for rho in (0.9, 0.95, 0.98, 0.995, 1.0):
        row(f"rho = {rho:g}", options={"rho": rho})
        row("  same, 2.5 kg picked at 0.8 s", pick_time=0.8, options={"rho": rho})
    header("Sensitivity to the bias drift (default 1; 0: eq. 5.32 as printed)")
    for d in (0.0, 0.1, 1.0, 3.0, 10.0):
        row(
            f"bias drift {d:g}, 0 -> 2.5 kg at 0.8 s with noise",
            pick_time=0.8,
            noise_q=1e-5,
            noise_qd=1e-3,
            options={"bias_drift": d},
        )
    header("Sensitivity to Q (position weight q_p against velocity weight 1; default q_p = 4 / T^2)")
    for f in (0.01, 0.25, 1.0, 4.0):
        row(f"q_p = {f:g} x 4 / T^2", options={"q": q_weights(f * QP)})
    header("Sensitivity to R (default 1e-9 I)")
    for r in (1e-12, 1e-9, 1e-6, 1e-5, 1e-4):
        row(f"R = {r:g} I", options={"r": [r] * 6})


PLAN = thesis_line_plan()

if __name__ == "__main__":
    main()
