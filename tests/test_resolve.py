"""Conflict resolution (Sections 2.5, 4.4 and 6.4) on the built-in scenarios,
each result re-checked here independently of the core: joint trajectories by
the verifier from q alone, and wrist-sphere distances recomputed from the
forward kinematics of those joint vectors at every common servo instant."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from plan_checks import assert_move_verified

import armduet
from armduet import resolve, workcell

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


@pytest.fixture(scope="module")
def resolved(resolved_scenario) -> dict[str, resolve.Resolution]:
    names = [
        "case1_delay",
        "case2_path_modification",
        "case3_deadline",
        "case4_other_yields",
        "section_6_4",
        "two_pumas_table",
    ]
    return {n: resolved_scenario(n)[2] for n in names}


def _world_centres(plan: workcell.TimedPlan) -> tuple[np.ndarray, float]:
    """Hand-frame origins from FK of the joint vectors (not the planner's p), world frame, on the task's grid."""
    rows = []
    for traj, start in zip(plan.trajectories, plan.start_times):
        p = plan.robot.placement.arm.fk(np.asarray(traj.q))[:, :3, 3]
        w = plan.robot.placement.to_world(p)
        gap = int(round((start - plan.start) / plan.period)) - len(rows)
        if rows and gap > 0:
            rows.extend([rows[-1]] * gap)
        rows.extend(w if not rows else w[1:])
    return np.array(rows), plan.start


def _distances(a: workcell.TimedPlan, b: workcell.TimedPlan) -> np.ndarray:
    """Centre distance at every instant of the common grid (equal periods), both resting outside their spans."""
    ca, sa = _world_centres(a)
    cb, sb = _world_centres(b)
    t0, t1 = min(sa, sb), max(sa + (len(ca) - 1) * a.period, sb + (len(cb) - 1) * b.period)
    k = np.arange(int(round((t1 - t0) / a.period)) + 1)
    ia = np.clip(k - int(round((sa - t0) / a.period)), 0, len(ca) - 1)
    ib = np.clip(k - int(round((sb - t0) / b.period)), 0, len(cb) - 1)
    return np.linalg.norm(ca[ia] - cb[ib], axis=1)


def _independent_check(res: resolve.Resolution) -> None:
    for name, plan in res.final.items():
        for traj in plan.trajectories:
            if isinstance(traj, workcell.StandStill):
                continue
            assert_move_verified(name, plan.robot, traj)
    names = list(res.final)
    if len(names) == 2:
        a, b = (res.final[n] for n in names)
        d = _distances(a, b)
        radius_sum = a.robot.sphere_radius + b.robot.sphere_radius
        # The core demands its 1 mm clearance beyond r1 + r2 plus chord deviations
        # (each below 0.1 mm here); at the instants themselves that leaves >= 1 mm.
        assert d.min() >= radius_sum + res.cell.resolve.clearance - 1e-9, d.min() - radius_sum
        assert res.check["collision_free"] and res.check["passed"]


@pytest.mark.parametrize(
    "name",
    ["case1_delay", "case2_path_modification", "case3_deadline", "case4_other_yields", "two_pumas_table"],
)
def test_conflicts_are_resolved_and_independently_clear(resolved: dict, name: str) -> None:
    res = resolved[name]
    assert res.attempts[0].conflict, "the scenario must start with a conflict"
    det = workcell.detect(*res.original.values())
    assert det["collides"], "the original plans collide at servo instants"
    assert res.solved, res.reason
    _independent_check(res)


def test_case_1_waits_on_the_same_path(resolved: dict) -> None:
    d = resolved["case1_delay"].decision
    assert d.case == 1 and d.yielding == "robot2"
    alt = d.alternatives[d.chosen]
    assert alt.strategy == "delay_at_start" and alt.start_delay > 0
    # Same path: the corners of the new trajectory are the original's.
    orig = resolved["case1_delay"].original["robot2"].trajectories[0]
    np.testing.assert_array_equal(alt.trajectory.native.waypoints, orig.native.waypoints)
    # Procedure TS also found a clear speed reduction, later (eq. 4.34).
    ts = [a for a in d.alternatives if a.strategy.startswith("speed_reduction") and a.ok and a.admissible]
    assert ts and min(a.arrival for a in ts) > alt.arrival


def test_case_2_has_ls_zero_and_a_binding_start_delay(resolved: dict) -> None:
    res = resolved["case2_path_modification"]
    d = res.decision
    assert d.case == 2
    # l_s below 1 cm: speed reduction on l_s is not available (Section 4.4.1).
    assert d.window["length_start"] < 0.01
    by = {a.strategy: a for a in d.alternatives}
    assert "l_s" in by["speed_reduction_1"].error
    # A pure delay would clear it but needs more than delta k_allow = 0.3 s.
    delay = by["delay_at_start"]
    assert delay.ok and delay.clear and not delay.admissible and delay.start_delay > 0.3
    chosen = d.alternatives[d.chosen]
    assert chosen.strategy.startswith(("path_modification", "detour_c2"))
    assert chosen.start_delay <= 0.3 + 1e-9 and chosen.deviation > 0
    # Category (2)'s C2 keeps r1 + r2 from robot 1's path; PM's deviation is at most d_act.
    g = d.geometry
    assert g is not None and 0 < chosen.deviation <= g["d_act"] + 1e-9


def test_case_3_meets_its_deadline_by_a_path_change(resolved: dict) -> None:
    d = resolved["case3_deadline"].decision
    assert d.case == 3
    chosen = d.alternatives[d.chosen]
    assert chosen.arrival <= 6.5 + 1e-9 and chosen.deviation > 0
    by = {a.strategy: a for a in d.alternatives}
    assert not by["delay_at_start"].ok, "robot 1 settles beside robot 2's path: no wait helps"


def test_case_4_the_other_robot_yields(resolved: dict) -> None:
    res = resolved["case4_other_yields"]
    first = res.attempts[0]
    assert first.yielding == "robot2" and first.case == 4 and not first.solved and "case 4" in first.reason
    assert res.decision.yielding == "robot1" and res.decision.case == 1


def test_section_6_4_reproduced(resolved: dict) -> None:
    res = resolved["section_6_4"]
    d = res.decision
    orig = res.original["robot2"].trajectories[0]
    by = {a.strategy: a for a in d.alternatives}
    delay, ts = by["delay_at_start"], by["speed_reduction_1"]
    # The delay-only arrival is the original arrival plus k_e - k_1 (whole periods; 1e-9 s of rounding).
    assert abs(delay.start_delay - d.window_delay) < 1e-9
    assert abs(delay.arrival - (orig.duration + d.window_delay)) < 1e-9
    # The thesis: k_1 = 0.60 s and a 0.14 s delay; ours is within one period.
    assert abs(d.window_delay - 0.14) <= 0.01 + 1e-9
    # TS avoids the box at every servo instant without waiting, and arrives later (conclusion (1)).
    assert ts.ok and ts.clear and ts.start_delay == 0 and ts.arrival > delay.arrival
    t = ts.trajectory.t
    inside = (t >= 0.42) & (t <= 0.74) & (ts.trajectory.length >= 0.049) & (ts.trajectory.length <= 0.108)
    assert not inside.any()
    # Procedure TS as printed (thesis method): the segments join at l_s
    # without a stop, so the arm never stands still between its start and the
    # final relaxation, and the phases are Table 6.7's: ACC-DEC (B), DEC-ACC
    # (C, the hand-over short of l_s), ACC-DEC (D).
    phase = list(ts.trajectory.phase)
    moving = phase[1 : phase.index("relaxation")]
    assert "dwell" not in moving
    changes = [(a, b) for a, b in itertools.pairwise(moving) if a != b]
    assert changes == [
        ("acceleration", "deceleration"),
        ("deceleration", "acceleration"),
        ("acceleration", "deceleration"),
    ]
    assert d.alternatives[d.chosen].strategy == "delay_at_start"


def test_no_solution_is_an_answer(tmp_path: Path) -> None:
    # The built-in cell with robot 2 held to its path: neither robot can wait it out.
    text = (
        (SCENARIOS / "two_pumas_table.toml")
        .read_text()
        .replace("may_change_path = true", "may_change_path = false")
    )
    path = tmp_path / "stuck.toml"
    path.write_text(text)
    res = resolve.resolve(workcell.load_scenario(path))
    assert not res.solved and "no solution under these constraints" in res.reason
    with pytest.raises(armduet.ConflictError):
        res.require()
    out = tmp_path / "out"
    proc = subprocess.run(
        [sys.executable, "-m", "armduet.cli", "plan", str(path), "--out", str(out), "--no-plots"],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 3, proc.stderr
    assert "NO SOLUTION" in proc.stdout
    data = json.loads((out / "decision.json").read_text())
    assert data["solved"] is False and data["reason"]


def test_plan_cli_writes_trajectories_decision_and_maps(tmp_path: Path) -> None:
    out = tmp_path / "plan"
    proc = subprocess.run(
        [sys.executable, "-m", "armduet.cli", "plan", "case1_delay", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert proc.returncode == 0, proc.stderr
    assert "case 1: robot2 yields by delay_at_start" in proc.stdout and "PASSED" in proc.stdout
    for f in (
        "robot1.csv",
        "robot2.csv",
        "robot2.csv.json",
        "decision.json",
        "map_before.png",
        "map_after.svg",
    ):
        assert (out / f).exists(), f
    data = json.loads((out / "decision.json").read_text())
    robots = {r["name"]: r for r in data["workcell"]["robots"]}
    assert (
        robots["robot2"]["base_position_m"] == [0.0, 1.1, 0.0] and robots["robot2"]["sphere_radius_m"] == 0.1
    )
    assert data["decision"]["chosen"] == "delay_at_start" and data["check"]["passed"]
    # The CSV round-trips and re-verifies.
    back = armduet.read_csv(out / "robot2.csv")
    assert back["q"].shape[1] == 6
    sidecar = json.loads((out / "robot2.csv.json").read_text())
    assert sidecar["start_time_s"] == pytest.approx(data["decision"]["alternatives"][1]["start_time"])


def test_the_map_after_resolution_is_clear(resolved: dict) -> None:
    maps = resolved["case1_delay"].maps()
    before = maps["before"]["map"].check_curve(maps["before"]["curve"])
    after = maps["after"]["map"].check_curve(maps["after"]["curve"])
    assert before["touches"] and not after["touches"]


def test_the_report_shows_the_resolution_and_table_6_7(resolved: dict, tmp_path: Path) -> None:
    from armduet.report import Report, sections

    rep = Report("resolution")
    sections.add_resolution(rep, resolved["section_6_4"])
    sections.add_resolution(rep, resolved["case4_other_yields"])
    rep.write(tmp_path / "r.html")
    tables = {t["title"]: t for t in json.loads((tmp_path / "r.tables.json").read_text())}
    t67 = next(t for title, t in tables.items() if title.startswith("Table 6.7"))
    points = [r[0] for r in t67["rows"]]
    # Procedure TS with l_s split once: two rest-to-rest segments, a break point in each.
    assert points.count("Break point (ACC-DEC)") == 2 and points[-1] == "Final point"
    # The thesis's first break point is at 0.42 s; ours within two periods.
    assert abs(t67["rows"][1][-1] - 0.42) <= 0.02 + 1e-9 and t67["thesis"][1] is not None
    # Case 4: both attempts are listed, robot 2's empty of alternatives but for the original plan.
    assert any("robot1 yielding (case 1)" in title for title in tables)


SWEEP_THERE_AND_BACK = """
[scenario]
name = "robot 1 sweeps there and back across robot 2's path"
period = 0.01

[resolve]
yield = "{mode}"

[[robot]]
name = "robot1"
base = {{ position = [0.0, 0.0, 0.0], euler_deg = [0.0, 0.0, 0.0] }}
sphere_radius = 0.10
limits = "table_6_2"
priority = 1
[[robot.move]]
start = [-0.35, 0.50, 0.30, 0.0, 90.0, 90.0]
end = [0.35, 0.50, 0.30, 0.0, 90.0, 90.0]
[[robot.move]]
start = [0.35, 0.50, 0.30, 0.0, 90.0, 90.0]
end = [-0.35, 0.50, 0.30, 0.0, 90.0, 90.0]

[[robot]]
name = "robot2"
base = {{ position = [0.0, 1.1, 0.0], euler_deg = [0.0, 0.0, 180.0] }}
sphere_radius = 0.10
limits = "table_6_2"
priority = 0
[[robot.move]]
start = [0.0, 0.60, 0.51, 0.0, 90.0, 90.0]
end = [0.0, 0.60, 0.0, 0.0, 90.0, 90.0]
"""


@pytest.mark.parametrize("mode", ["priority", "auto"])
def test_several_regions_several_segments_and_the_auto_mode(tmp_path: Path, mode: str) -> None:
    path = tmp_path / "sweep.toml"
    path.write_text(SWEEP_THERE_AND_BACK.format(mode=mode))
    res = resolve.resolve(workcell.load_scenario(path))
    assert res.solved, res.reason
    before = res.maps()["before"]["map"]
    # Robot 1 passes robot 2's path twice: two regions of the map.
    assert len(before.windows) >= 2
    _independent_check(res)
    if mode == "auto":
        # Robot 2 yields to robot 1's two moves and still arrives before robot 1 is done: the makespan is
        # robot 1's own arrival, which no order can beat, so the search ends with the first order.
        assert res.order.robots == ["robot1", "robot2"] and len(res.orders) == 1
        assert res.decision.yielding == "robot2"
        assert abs(res.makespan - res.lower_bound) < 1e-9


def test_execution_of_the_resolved_built_in_cell_keeps_the_margin(resolved: dict) -> None:
    from armduet import control

    res = resolved["two_pumas_table"]
    sim = control.simulate(control.plans_from_workcell(res.final), "adaptive", payload_kg=2.5)
    errs = [r.position_error.max() for r in sim.robots]
    # The control targets at T = 10 ms with an unknown 2.5 kg payload: 1 mm and 0.1 deg.
    assert max(errs) <= 1e-3 and max(np.degrees(r.orientation_error.max()) for r in sim.robots) <= 0.1
    # The spheres never come closer than the planned clearance minus both tracking errors (1e-12 m: rounding).
    assert sim.executed_clearance >= sim.plan_clearance - sum(errs) - 1e-12
    assert sim.executed_clearance > 0


def _with_robot2_key(tmp_path: Path, name: str, old: str, new: str) -> Path:
    text = (SCENARIOS / f"{name}.toml").read_text()
    assert old in text
    path = tmp_path / f"{name}_edited.toml"
    path.write_text(text.replace(old, new, 1))
    return path


def test_a_deadline_is_checked_even_without_a_conflict(tmp_path: Path) -> None:
    # section_6_4 without its window has no conflict; its plan takes 1.84 s.
    path = _with_robot2_key(tmp_path, "section_6_4", "may_retime = true", "may_retime = true\ndeadline = 1.0")
    text = path.read_text().replace(
        "windows = [{ t = [0.42, 0.74], length = [0.049, 0.108] }]",
        "windows = [{ t = [3.0, 3.1], length = [0.30, 0.31] }]",
    )
    path.write_text(text)
    res = resolve.resolve(workcell.load_scenario(path))
    assert not res.attempts[0].conflict and not res.solved
    assert "after the deadline 1.00 s" in res.reason


def test_a_deadline_before_the_start_is_refused(tmp_path: Path) -> None:
    path = _with_robot2_key(
        tmp_path, "case1_delay", "start = [0.0, 0.48, 0.55", "start_time = 2.0\nstart = [0.0, 0.48, 0.55"
    )
    path.write_text(
        path.read_text().replace("may_change_path = false", "may_change_path = false\ndeadline = 1.5")
    )
    with pytest.raises(armduet.ParameterError, match="deadline.*not after the robot's start"):
        resolve.resolve(workcell.load_scenario(path))


def test_the_map_after_a_path_change_uses_the_new_path(resolved: dict) -> None:
    maps = resolved["case2_path_modification"].maps()
    after = maps["after"]["map"].check_curve(maps["after"]["curve"])
    assert maps["before"]["map"].check_curve(maps["before"]["curve"])["enters"]
    assert not after["touches"]
    # The new path has the PM corner: one more vertex than the straight line.
    assert len(resolved["case2_path_modification"].final["robot2"].path_vertices()) == 3


def test_a_wait_at_ls_lands_at_ls_when_the_path_has_a_corner_before_it(tmp_path: Path) -> None:
    # case1_delay with a collinear corner 5 cm into robot 2's path (l_s is 12.4 cm), and robot 1
    # starting 0.9 s later so that the slower robot 2 still meets it.
    path = _with_robot2_key(
        tmp_path,
        "case1_delay",
        "end = [0.0, 0.55, 0.25, 0.0, 90.0, 90.0]",
        "via = [[0.0, 0.4913, 0.5013, 0.0, 90.0, 90.0]]\nend = [0.0, 0.55, 0.25, 0.0, 90.0, 90.0]",
    )
    path.write_text(
        path.read_text().replace(
            "start = [-0.35, 0.50, 0.25", "start_time = 0.9\nstart = [-0.35, 0.50, 0.25", 1
        )
    )
    d = resolve.resolve(workcell.load_scenario(path)).attempts[0]
    ls = d.window["length_start"]
    waits = [a for a in d.alternatives if a.strategy.endswith("_wait_at_ls") and a.ok and a.wait]
    assert waits and ls > 0.06
    for a in waits:
        # 1 mm short of l_s (1e-9 m: rounding), not at the corner 5 cm in.
        assert abs(a.wait_length - (ls - 1e-3)) < 1e-9, (a.strategy, a.wait_length, ls)
