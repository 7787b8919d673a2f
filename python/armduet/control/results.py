"""What a run reports: lines for the terminal, the baselines' RMS ratios
against the adaptive controller, and the CSV, JSON and figures written."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import armduet
from armduet.control.simulation import Simulation


def describe_runs(sims: list[Simulation]) -> list[str]:
    """One line per robot and controller (hand errors, max and RMS) and one per
    run for the wrist-sphere clearance, planned and executed."""
    lines = []
    for s in sims:
        for r in s.robots:
            lines.append(
                f"{s.controller:16s} {r.name}: hand error max {r.position_error.max() * 1e3:6.3f} mm, "
                f"{np.degrees(r.orientation_error.max()):6.4f} deg; RMS "
                f"{r.rms_position_error * 1e3:6.3f} mm"
            )
        if s.plan_clearance is not None:
            lines.append(
                f"{'':16s} wrist-sphere clearance: planned {s.plan_clearance * 1e3:.2f} mm, executed "
                f"{s.executed_clearance * 1e3:.2f} mm"
            )
            if len(s.pairs) > 1:
                lines += [
                    f"{'':16s}   {p['robots'][0]}-{p['robots'][1]}: planned {p['plan_min_m'] * 1e3:.2f} mm, "
                    f"executed {p['executed_min_m'] * 1e3:.2f} mm"
                    for p in s.pairs
                ]
    return lines


def baseline_ratios(sims: list[Simulation]) -> list[dict[str, Any]]:
    """For each robot and each baseline run beside an adaptive run: the
    baseline's gain omega (rad/s; tuned at the period unless it was given)
    and the ratio of its RMS hand position error to the adaptive one's."""
    adaptive = next((s for s in sims if s.controller == "adaptive"), None)
    out: list[dict[str, Any]] = []
    if adaptive is None:
        return out
    for s in sims:
        if s.controller not in ("pd", "computed_torque"):
            continue
        for ra, rb in zip(adaptive.robots, s.robots):
            a, b = ra.rms_position_error, rb.rms_position_error
            out.append(
                {
                    "robot": ra.name,
                    "baseline": s.controller,
                    "omega": rb.omega,
                    "adaptive_rms_mm": a * 1e3,
                    "baseline_rms_mm": b * 1e3,
                    "ratio": b / a if a > 0 else float("inf"),
                }
            )
    return out


def ratio_lines(sims: list[Simulation]) -> list[str]:
    """One line per robot and baseline: the RMS ratio against the adaptive run."""
    return [
        f"{r['baseline']:16s} {r['robot']}: at its tuned omega = {r['omega']:.1f} rad/s, RMS "
        f"{r['baseline_rms_mm']:.3f} mm against the adaptive {r['adaptive_rms_mm']:.3f} mm: "
        f"{r['ratio']:.1f}x the adaptive controller's"
        for r in baseline_ratios(sims)
    ]


def write_outputs(
    sims: list[Simulation], out_dir: str, info: dict[str, Any] | None = None, plots: bool = True
) -> list[str]:
    """tracking_<controller>.csv per run (one row per servo instant and robot),
    summary.json (metrics, clearances, inputs) and, with ``plots``, figures
    (errors over time, torques, estimates) as PNG and SVG. Each file is
    written atomically by :mod:`armduet.outputs`; a NaN or infinite value
    raises :class:`armduet.OutputError` naming it (``armduet simulate``
    stages the whole folder, so then nothing is written)."""
    from pathlib import Path

    from armduet import outputs

    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise armduet.OutputError(f"{out}: cannot create the folder ({err.strerror or err})") from None
    peak = np.asarray(armduet.arm("puma560").torque_envelope["peak"])
    written = []
    summary = {
        "inputs": info or {},
        "runs": [s.summary(peak) for s in sims],
        "baseline_ratios": baseline_ratios(sims),
        "columns": "robot,k,t(s),position_error(m),orientation_error(rad),q1..q6(rad),q_n1..q_n6(rad),"
        "tau1..tau6(N m),tau_n1..tau_n6(N m),saturated(mask),prediction_error_norm(-),E1..E12",
    }
    header = (
        ["robot", "k", "t", "position_error", "orientation_error"]
        + [f"q{i}" for i in range(1, 7)]
        + [f"q_n{i}" for i in range(1, 7)]
        + [f"tau{i}" for i in range(1, 7)]
        + [f"tau_n{i}" for i in range(1, 7)]
        + ["saturated", "prediction_error_norm"]
        + [f"E{i}" for i in range(1, 13)]
    )
    for s in sims:
        path = out / f"tracking_{s.controller}.csv"
        for r in s.robots:
            # The cells below are formatted text; the one CSV writer sees no
            # floats, so the finiteness of every number is checked here.
            numeric = np.column_stack(
                [r.t, r.position_error, r.orientation_error, r.q, r.q_n, r.torque, r.nominal]
                + ([] if r.prediction_error is None else [r.prediction_error])
                + ([] if r.bias is None else [r.bias])
            )
            cols = (
                header[2:29]
                + ([] if r.prediction_error is None else [f"prediction_error[{i}]" for i in range(12)])
                + ([] if r.bias is None else header[31:])
            )
            outputs.check_finite(f"{outputs.shown(path)} (robot {r.name})", cols, numeric)
        rows = []
        for r in s.robots:
            for k in range(len(r.t)):
                pe = "" if r.prediction_error is None else f"{math.hypot(*r.prediction_error[k]):.9g}"
                e = [""] * 12 if r.bias is None else [f"{v:.9g}" for v in r.bias[k]]
                rows.append(
                    [
                        r.name,
                        k,
                        f"{r.t[k]:.6f}",
                        f"{r.position_error[k]:.9g}",
                        f"{r.orientation_error[k]:.9g}",
                    ]
                    + [f"{v:.12g}" for v in r.q[k]]
                    + [f"{v:.12g}" for v in r.q_n[k]]
                    + [f"{v:.9g}" for v in r.torque[k]]
                    + [f"{v:.9g}" for v in r.nominal[k]]
                    + [int(r.saturated[k]), pe]
                    + e
                )
        outputs.write_csv(path, header, rows)
        written.append(str(path))
    jpath = out / "summary.json"
    outputs.write_json(jpath, summary)
    written.append(str(jpath))
    if plots:
        from armduet import control_plots

        written += [str(p) for p in control_plots.tracking_figures(sims, out)]
    return written
