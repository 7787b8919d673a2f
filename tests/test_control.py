"""Chapter 5 control on the independent MuJoCo plant: targets on the thesis
line with an unknown 2.5 kg payload, identification convergence, the MJCF
model against the core's dynamics, two robots at once, the simulate CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest

import armduet
from armduet import _core
from armduet.cli import main
from armduet.control import CONTROLLERS, simulate, thesis_line_plan
from armduet.mujoco_plant import ArmSpec, MujocoPlant, core_payload

PEAK = np.array([97.6, 186.4, 89.4, 24.2, 20.1, 21.3])


@pytest.fixture(scope="module")
def runs():
    plan = thesis_line_plan()
    return {c: simulate([plan], c, payload_kg=2.5, pick_time=0.0) for c in CONTROLLERS}


def test_adaptive_meets_the_targets_beside_the_baselines(runs):
    m = {c: s.robots[0].metrics(PEAK) for c, s in runs.items()}
    a = m["adaptive"]
    # Issue targets at T = 10 ms: <= 1 mm, <= 0.1 deg (observed 0.49 mm, 0.062 deg).
    assert a["max_position_error_mm"] <= 1.0, a
    assert a["max_orientation_error_deg"] <= 0.1, a
    # >= 2x lower RMS than computed torque + PD at its tuned gain (observed 17x).
    assert 2 * a["rms_position_error_mm"] < m["computed_torque"]["rms_position_error_mm"]
    assert 2 * a["rms_orientation_error_deg"] < m["computed_torque"]["rms_orientation_error_deg"]
    assert a["saturated_periods"] == 0
    # The unknown payload makes the open-loop feedforward fail outright (the arm falls).
    assert m["feedforward"]["max_position_error_mm"] > 100


def test_the_two_cases_that_missed_meet_the_targets_and_the_printed_forms_do_not():
    # Example 03's "wrong nominal payload" and "noisy mid-move pick" under the
    # defaults (observed 0.380 mm / 0.048 deg and 0.500 mm / 0.083 deg).
    plan = thesis_line_plan()
    wrong = {"payload_kg": 0.0, "nominal_payload_kg": 2.5}
    noisy_pick = {"pick_time": 0.8, "noise_q": 1e-5, "noise_qd": 1e-3}
    for kw in (wrong, noisy_pick):
        m = simulate([plan], **kw).robots[0].metrics(PEAK)
        assert m["max_position_error_mm"] <= 1.0 and m["max_orientation_error_deg"] <= 0.1, (kw, m)
    # The thesis's forms stay available: G(0) of the believed model (eq. 5.34)
    # misses the first (observed 3.87 mm), no bias drift (eq. 5.32) with G
    # identified in torques from G(0) the second (0.126 deg; with the input
    # scheduled by J D^-1 but no drift 0.098 deg, a hair inside).
    m = simulate([plan], options={"gain_model": "believed"}, **wrong).robots[0].metrics(PEAK)
    assert m["max_position_error_mm"] > 1.0, m
    held = {"bias_drift": 0.0, "schedule_input": False}
    m = simulate([plan], options=held, **noisy_pick).robots[0].metrics(PEAK)
    assert m["max_orientation_error_deg"] > 0.1, m
    c = _core.Controller("adaptive", 0.01, printed=True)
    assert c.name == "adaptive" and c.covariance_trace() >= 0


def test_the_baselines_default_to_their_tuned_gain_at_the_period():
    q0 = thesis_line_plan().q[0]
    for period in (0.01, 0.02):
        t = _core.tune_baseline_gain("computed_torque", period, q0=q0)
        # omega T = 2 (sqrt 2 - 1), where the sampled loop's two eigenvalues
        # have equal magnitude (the core's tests derive it); stable below 1/T.
        # 1e-3: the golden section stops at 1e-4 and gravity varies within a period.
        assert t["omega"] * period == pytest.approx(2 * (2**0.5 - 1), rel=1e-3)
        assert t["stability_limit"] * period == pytest.approx(1.0, rel=1e-3)
        assert t["spectral_radius"] < 0.57 and t["scan"].shape[1] == 2
        assert _core.Controller("computed_torque", period, q0=q0).omega == pytest.approx(t["omega"])
    pd = _core.tune_baseline_gain("pd", 0.01, q0=q0)
    assert pd["omega"] < 82 and _core.Controller("pd", 0.01, q0=q0).omega == pytest.approx(pd["omega"])
    assert _core.Controller("pd", 0.01, q0=q0, omega=20.0).omega == 20.0
    assert _core.Controller("adaptive", 0.01).omega is None
    with pytest.raises(armduet.InvalidInputError, match="no tuned gain"):
        _core.tune_baseline_gain("adaptive", 0.01)
    with pytest.raises(armduet.InvalidInputError, match="gain_model"):
        _core.Controller("adaptive", 0.01, gain_model="heavier")
    with pytest.raises(armduet.ParameterError, match="bias_drift"):
        _core.Controller("adaptive", 0.01, bias_drift=-1.0)


def test_identification_converges(runs):
    r = runs["adaptive"].robots[0]
    pe = np.linalg.norm(r.prediction_error[:, :3], axis=1)
    # The first prediction (k = 1) misses the payload's whole first-period
    # effect (0.20 mm); after the start-up (k >= 40) the position rows predict
    # to 23 um RMS (observed; 14 um without the trace bound, which keeps the
    # gain up to follow later changes), the rest being the motion's changing
    # linearisation that rho = 0.98 keeps tracking: assert a fivefold drop.
    assert pe[1] > 1e-4
    assert np.sqrt(np.mean(pe[40:] ** 2)) < 0.2 * pe[1], pe[40:].max()
    # The bias estimate E absorbs the payload: its velocity rows are far from 0.
    assert np.abs(r.bias[-1, 6:9]).max() > 1e-3


def test_mjcf_model_matches_the_core_dynamics():
    robot = armduet.Puma560()
    spec = ArmSpec(armduet.Placement("arm", robot))
    # Dynamics are linear in the inertia: two MuJoCo models with link 3's
    # I_zz at 0.020 and 0.0275 extrapolate to the published 0.0125 exactly.
    a = MujocoPlant(robot, [spec], link3_izz=0.020)
    b = MujocoPlant(robot, [spec], link3_izz=0.0275)
    payload = core_payload(1.7, spec)
    a.set_payload(0, 1.7)
    b.set_payload(0, 1.7)
    rng = np.random.default_rng(5)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6), rng.uniform(-5, 5, 6)
        m_mj = 2 * a.mass_matrix(0, q) - b.mass_matrix(0, q)
        m_core = robot.mass_matrix(q, payload=payload, check_range=False)
        # Two independent O(1) recursions in double precision: 1e-10 kg m^2
        # is ~1e3 roundings; a wrong frame or armature shows at >= 1e-3.
        assert np.abs(m_mj - m_core).max() < 1e-10
        t_mj = 2 * a.inverse_dynamics(0, q, qd, qdd) - b.inverse_dynamics(0, q, qd, qdd)
        t_core = robot.inverse_dynamics(q, qd, qdd, payload=payload, check_range=False)
        assert np.abs(t_mj - t_core).max() < 1e-9 * max(1.0, np.abs(t_core).max())
    # The plant actually simulated differs from the published link 3 (I_zz fix).
    assert np.abs(a.mass_matrix(0, q) - robot.mass_matrix(q, check_range=False)).max() > 1e-3


def test_two_robots_at_once_keep_their_planned_clearance():
    from armduet.control import run_scenario

    _, sims, _info = run_scenario("two_pumas_apart", ["adaptive"], payload_kg=2.5)
    s = sims[0]
    summary = s.summary(PEAK)["sphere_clearance"]
    assert summary["holds"]
    # The executed clearance is within the summed tracking errors of the plan's.
    assert abs(s.executed_clearance - s.plan_clearance) <= summary["sum_of_max_position_errors_m"] + 1e-12
    assert s.plan_clearance > 0.04
    for r in s.robots:
        assert r.position_error.max() < 1e-3


def test_controller_errors_are_typed():
    with pytest.raises(armduet.InvalidInputError):
        _core.Controller("nonsense", 0.01)
    with pytest.raises(armduet.ParameterError):
        _core.Controller("adaptive", 0.01, rho=2.0)
    c = _core.Controller("adaptive", 0.01)
    q = np.radians([-57.83, -99.07, 6.91, 86.57, 32.23, 94.05])
    with pytest.raises(armduet.InvalidInputError):
        c.step(q, np.zeros(6), np.zeros(6), np.full(6, np.nan), np.zeros(6))
    with pytest.raises(armduet.InvalidInputError):
        _core.Controller("pd", 0.01).estimates()


def test_simulate_cli_writes_its_files(tmp_path):
    out = tmp_path / "sim"
    rc = main(
        [
            "simulate",
            "two_pumas_apart",
            "--out",
            str(out),
            "--controller",
            "adaptive",
            "--payload",
            "1.0",
            "--pick-time",
            "0.3",
        ]
    )
    assert rc == 0
    names = {p.name for p in out.iterdir()}
    assert {
        "summary.json",
        "tracking_adaptive.csv",
        "errors_robot1.png",
        "torques_robot2_adaptive.png",
        "estimates_robot1.png",
    } <= names
    summary = json.loads((out / "summary.json").read_text())
    run = summary["runs"][0]
    assert run["pick_time_s"] == 0.3 and run["robots"]["robot1"]["max_position_error_mm"] < 1.0
    rows = (out / "tracking_adaptive.csv").read_text().splitlines()
    assert rows[0].startswith("robot,k,t,position_error")
    assert len(rows) > 300


def test_example_03_prints_the_study():
    import subprocess
    import sys
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "examples" / "03_adaptive_control.py"
    out = subprocess.run([sys.executable, str(path)], capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr
    first = next(line for line in out.stdout.splitlines() if line.startswith("| adaptive (defaults)"))
    cells = [c.strip() for c in first.strip("|").split("|")]
    assert float(cells[1]) <= 1.0 and float(cells[3]) <= 0.1
    assert "Sensitivity to R" in out.stdout
