"""Executed clearance on MuJoCo: whole arms, the default clearance and the controllers.

Every built-in two-robot scenario is planned, resolved as ``armduet
simulate`` does, and executed on MuJoCo (an independent plant) under the
adaptive controller and, beside it, computed torque, with an unknown 2.5 kg
payload from t = 0 (the command's defaults). Asserted:

- the adaptive run keeps a positive executed clearance in the cell's own
  collision model (every pair of capsules and tools and every robot-obstacle
  pair for ``whole_arm``; the wrist spheres for the thesis's ``wrist_sphere``
  cells, whose 1 mm clearance is the thesis's and stays);
- the bound the default clearance rests on: at every servo instant the
  executed whole-arm distance is at least the planned one less both robots'
  link tracking errors (a capsule distance is 1-Lipschitz in its axis end
  points), for both controllers;
- the derivation of :data:`armduet.geometry.WHOLE_ARM_CLEARANCE`: it is at
  least 3.5 times the largest sum of two robots' link tracking errors under
  the adaptive controller, and above computed torque's.

``ARMDUET_EXECUTED_FULL=1`` adds two cases per scenario: the payload picked
up mid-move (0.8 s) and joint sensor noise (the demo's 1e-5 rad, 1e-3 rad/s).
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from armduet import control, geometry, scenario
from armduet.readers import read_toml

pytest.importorskip("mujoco")

FULL = os.environ.get("ARMDUET_EXECUTED_FULL", "") not in ("", "0")

CASES: list[tuple[str, dict[str, float]]] = [("2.5 kg from t = 0", {"payload_kg": 2.5})]
if FULL:
    CASES += [
        ("2.5 kg picked up at 0.8 s", {"payload_kg": 2.5, "pick_time": 0.8}),
        ("2.5 kg, sensor noise", {"payload_kg": 2.5, "noise_q": 1e-5, "noise_qd": 1e-3}),
    ]

#: Distances are computed by the same exact kernel on both sides of the
#: bound; 1e-9 m covers the rounding of the FK of two joint vectors.
BOUND_TOL = 1e-9

#: The margin the default clearance is documented to keep over the
#: adaptive controller's measured loss (geometry.WHOLE_ARM_CLEARANCE: "four
#: times"; 3.99x when measured, 3.5x asserted so that a small change of the
#: plant does not fail this, a large one does).
MARGIN = 3.5


def two_robot_scenarios() -> list[str]:
    return sorted(
        n
        for n, p in scenario.builtin_scenarios().items()
        if len(read_toml(p, ValueError, "scenario").get("robot", [])) == 2
    )


def whole_arm_cell(name: str):
    """The scenario's cell in the whole-arm model (a wrist-sphere cell
    switched to it, only to measure its links' tracking)."""
    data = read_toml(scenario.scenario_path(name), ValueError, "scenario")
    if data["scenario"].get("collision") != "whole_arm":
        data["scenario"]["collision"] = "whole_arm"
        for r in data["robot"]:
            r.pop("sphere_radius", None)
    return scenario.scenario_from_mapping(data, name)


@pytest.fixture(scope="module")
def executions():
    """(scenario, case) -> (cell, whole-arm cell, simulations by controller, info)."""
    out = {}
    for name in two_robot_scenarios():
        cell = scenario.load_scenario(scenario.scenario_path(name))
        wcell = cell if cell.whole_arm else whole_arm_cell(name)
        for label, kw in CASES:
            _, sims, info = control.run_scenario(name, ["adaptive", "computed_torque"], **kw)
            out[(name, label)] = (cell, wcell, {s.controller: s for s in sims}, info)
    return out


def test_every_two_robot_scenario_is_run(executions):
    names = {n for n, _ in executions}
    assert {
        "case1_delay",
        "case2_path_modification",
        "case3_deadline",
        "case4_other_yields",
        "stationary_robot",
        "table_fixture",
        "two_pumas_apart",
        "two_pumas_table",
        "ur5e_kr6_table",
        "whole_arm_reach_over",
    } <= names


def test_adaptive_keeps_a_positive_executed_clearance(executions):
    rows = []
    for (name, label), (cell, _, sims, info) in executions.items():
        for kind in ("adaptive", "computed_torque"):
            s = sims[kind]
            if cell.whole_arm:
                wa = info["whole_arm_clearance"][kind]
                least = min(e["min_distance_m"] for e in wa["pairs"] + wa["obstacles"])
                assert wa["judged"] == (kind == "adaptive")
            else:
                least = s.executed_clearance
            rows.append((name, label, cell.collision, kind, least))
            if kind == "adaptive":
                assert least > 0, f"{name} ({label}): adaptive executed clearance {least * 1e3:.3f} mm"
    print("\nexecuted clearance (mm), the cell's own model:")
    for name, label, model, kind, least in rows:
        print(f"  {name:26s} {label:28s} {model:13s} {kind:16s} {least * 1e3:9.3f}")


def test_executed_whole_arm_clearance_is_bounded_by_the_link_tracking(executions):
    """Executed >= planned - e_a - e_b (and - e_a against an obstacle), per pair,
    on the same servo instants: the inequality the default clearance rests on."""
    checked = 0
    for (name, label), (cell, _, sims, info) in executions.items():
        if not cell.whole_arm:
            continue
        for kind, s in sims.items():
            ex = info["whole_arm_clearance"][kind]
            pl = control.executed_whole_arm_clearance(cell, s, planned=True)
            err = ex["link_tracking_error_m"]
            for e, p in zip(ex["pairs"], pl["pairs"]):
                a, b = e["robots"]
                assert e["min_distance_m"] >= p["min_distance_m"] - err[a] - err[b] - BOUND_TOL, (
                    name,
                    kind,
                    e,
                )
                # The required clearance was planned for (within the swept check's rounding).
                assert p["min_distance_m"] >= cell.resolve.clearance - 1e-6, (name, p)
                checked += 1
            for e, p in zip(ex["obstacles"], pl["obstacles"]):
                assert e["min_distance_m"] >= p["min_distance_m"] - err[e["robot"]] - BOUND_TOL, (
                    name,
                    kind,
                    e,
                )
                checked += 1
    assert checked >= 2 * 6


def test_the_default_clearance_covers_the_measured_tracking(executions):
    """geometry.WHOLE_ARM_CLEARANCE against the measured link tracking errors
    of every two-robot scenario (wrist-sphere cells measured on their whole
    arms): at least MARGIN times the adaptive controller's worst two-robot
    loss, and more than computed torque's."""
    worst = {"adaptive": 0.0, "computed_torque": 0.0}
    for (name, _), (_, wcell, sims, _) in executions.items():
        for kind, s in sims.items():
            err = control.link_tracking_error(wcell, s)
            assert all(np.isfinite(v) and v >= 0 for v in err.values()), (name, err)
            worst[kind] = max(worst[kind], sum(sorted(err.values())[-2:]))
    print(
        f"\nworst two-robot link tracking loss: adaptive {worst['adaptive'] * 1e3:.3f} mm, "
        f"computed torque {worst['computed_torque'] * 1e3:.3f} mm; default clearance "
        f"{geometry.WHOLE_ARM_CLEARANCE * 1e3:.1f} mm"
    )
    assert geometry.WHOLE_ARM_CLEARANCE >= MARGIN * worst["adaptive"]
    assert geometry.WHOLE_ARM_CLEARANCE > worst["computed_torque"]


def test_simulate_judges_the_adaptive_controller_only(tmp_path, capsys, monkeypatch):
    """`armduet simulate` exits 1 on a negative executed whole-arm clearance
    of a judged controller (control.JUDGED_CONTROLLERS: the adaptive one) and
    reports the others: on table_fixture the open-loop feed-forward baseline
    drives the arms through the table by decimetres."""
    from armduet.cli import main

    rc = main(
        [
            "simulate",
            "table_fixture",
            "--out",
            str(tmp_path / "ff"),
            "--controller",
            "feedforward",
            "--no-plots",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 0, out
    lines = [x for x in out.splitlines() if "whole-arm clearance robot1-table" in x]
    assert len(lines) == 1 and "[reported]" in lines[0]
    assert float(lines[0].split("executed ")[1].split(" mm")[0]) < 0
    assert "judged: none" in out and "reported only: feedforward" in out
    # The same run with the feed-forward baseline judged fails, and says which.
    monkeypatch.setattr(control, "JUDGED_CONTROLLERS", ("adaptive", "feedforward"))
    rc = main(
        [
            "simulate",
            "table_fixture",
            "--out",
            str(tmp_path / "ff2"),
            "--controller",
            "feedforward",
            "--no-plots",
        ]
    )
    out = capsys.readouterr().out
    assert rc == 1
    assert "FAILED: an executed whole-arm clearance of feedforward is negative" in out
