"""The payload cases of the adaptive-control example on the thesis line,
and their table against a baseline controller."""

from __future__ import annotations

from typing import Any

import numpy as np

import armduet
from armduet import _core
from armduet.control.plans import ArmPlan, thesis_line_plan
from armduet.control.simulation import simulate

#: The payload cases of ``examples/03_adaptive_control.py`` on the thesis line:
#: (label, keyword arguments of :func:`simulate`). Each runs without and with
#: :data:`SENSOR_NOISE`; the targets are :data:`TARGET_MM` and :data:`TARGET_DEG`.
CASES: tuple[tuple[str, dict[str, float]], ...] = (
    ("unknown 2.5 kg from the start", {"payload_kg": 2.5}),
    ("0 -> 2.5 kg picked up mid-move at 0.8 s", {"payload_kg": 2.5, "pick_time": 0.8}),
    ("wrong nominal payload: believes 2.5 kg, holds none", {"payload_kg": 0.0, "nominal_payload_kg": 2.5}),
    ("no payload, nominal model", {"payload_kg": 0.0}),
)
#: Joint sensor noise of the noisy runs: standard deviations in rad and rad/s.
SENSOR_NOISE = {"noise_q": 1e-5, "noise_qd": 1e-3}
#: The issue's tracking targets: maximum hand position (mm) and orientation (deg) error.
TARGET_MM, TARGET_DEG = 1.0, 0.1


def case_table(
    plan: ArmPlan | None = None,
    *,
    baseline: str = "computed_torque",
    adaptive_options: dict[str, Any] | None = None,
    baseline_options: dict[str, Any] | None = None,
    noise: tuple[bool, ...] = (False, True),
) -> list[dict[str, Any]]:
    """Every case of :data:`CASES`, without and with :data:`SENSOR_NOISE`,
    under the adaptive controller (``adaptive_options``; default: its
    defaults) and under ``baseline`` at its tuned gain (``baseline_options``,
    e.g. ``{"omega": 20.0}``, override it), on MuJoCo along ``plan``
    (default: :func:`thesis_line_plan`). One dict per run: ``case``,
    ``noise``, ``adaptive`` and ``baseline`` (:meth:`RobotRun.metrics`), the
    baseline's ``omega`` (rad/s), ``ratio_rms`` (baseline RMS position error
    over the adaptive one's) and ``met`` (the adaptive run within
    :data:`TARGET_MM` and :data:`TARGET_DEG`)."""
    plan = plan or thesis_line_plan()
    peak = np.asarray(armduet.Puma560().torque_envelope["peak"])
    rows = []
    omega = (baseline_options or {}).get("omega")
    if omega is None:
        omega = _core.Controller(baseline, plan.period, armduet.Puma560(), None, q0=plan.q[0]).omega
    for label, kwargs in CASES:
        for noisy in noise:
            kw = dict(kwargs, **(SENSOR_NOISE if noisy else {}))
            a = simulate([plan], "adaptive", options=adaptive_options, **kw).robots[0].metrics(peak)
            b = simulate([plan], baseline, options=baseline_options, **kw).robots[0].metrics(peak)
            rows.append(
                {
                    "case": label,
                    "noise": noisy,
                    "adaptive": a,
                    "baseline": b,
                    "baseline_kind": baseline,
                    "omega": omega,
                    "ratio_rms": b["rms_position_error_mm"] / a["rms_position_error_mm"],
                    "met": a["max_position_error_mm"] <= TARGET_MM
                    and a["max_orientation_error_deg"] <= TARGET_DEG,
                }
            )
    return rows
