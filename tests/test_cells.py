"""Cells of several robots with tasks: the built-in three PUMAs
around a table resolved, checked independently of the core, reported and
executed on MuJoCo; the scenario keys of tasks; delays-only random cells
against the exact optimum over waits (a MILP solved by scipy)."""

from __future__ import annotations

import itertools
import json
import os
import subprocess
import sys
from pathlib import Path

import cellgen
import numpy as np
import pytest
from plan_checks import assert_move_verified

import armduet
from armduet import resolve, scenario, workcell
from armduet.errors import ScenarioError

SUBSTEPS = 10


@pytest.fixture(scope="module")
def table(resolved_scenario) -> tuple[workcell.Workcell, resolve.Resolution]:
    cell, _, res = resolved_scenario("three_pumas_table")
    return cell, res


def _joints_on_grid(plan: workcell.TimedPlan, t0: float, n: int) -> np.ndarray:
    """Joint vectors of a plan at instants t0 + k T, k < n: its own set points,
    at rest at the first before its start, between moves and after its end."""
    q = np.empty((n, 6))
    period = plan.period
    first = np.asarray(plan.trajectories[0].q)[0]
    q[:] = first
    last = first
    k_prev = 0
    for traj, start in zip(plan.trajectories, plan.start_times):
        k0 = round((start - t0) / period)
        q[k_prev:k0] = last
        qq = np.asarray(traj.q)
        q[k0 : k0 + len(qq)] = qq[: max(0, min(len(qq), n - k0))]
        last = qq[-1]
        k_prev = k0 + len(qq)
    q[k_prev:] = last
    return q


def _independent_check(res: resolve.Resolution) -> float:
    """Every final trajectory verified from q; every move in order with its
    dwell; every pair's sphere centres from FK of the joint vectors at every
    servo instant and at SUBSTEPS sub-steps between (joints interpolated
    linearly). Returns the smallest centre distance less the radius sum (m)."""
    for name, plan in res.final.items():
        free = -np.inf
        for traj, start, move in zip(plan.trajectories, plan.start_times, plan.moves):
            assert_move_verified(name, plan.robot, traj)
            # 1e-9 s: whole periods.
            assert start >= free - 1e-9, (name, start, free)
            free = start + traj.duration + move.dwell
    names = list(res.final)
    plans = [res.final[n] for n in names]
    period = plans[0].period
    t0 = min(p.start for p in plans)
    t1 = max(p.end for p in plans)
    n = round((t1 - t0) / period) + 1
    frac = np.arange(SUBSTEPS) / SUBSTEPS
    centres = []
    for p in plans:
        q = _joints_on_grid(p, t0, n)
        # Instants and sub-steps: q(k) + f (q(k+1) - q(k)), f in [0, 1).
        dense = (q[:-1, None, :] + frac[None, :, None] * (q[1:] - q[:-1])[:, None, :]).reshape(-1, 6)
        dense = np.vstack([dense, q[-1:]])
        local = p.robot.placement.arm.fk(dense, check_range=False)[:, :3, 3]
        centres.append(p.robot.placement.to_world(local))
    worst = np.inf
    for i in range(len(plans)):
        for j in range(i + 1, len(plans)):
            d = np.linalg.norm(centres[i] - centres[j], axis=1)
            radius_sum = plans[i].robot.sphere_radius + plans[j].robot.sphere_radius
            at_instants = d[::SUBSTEPS].min() - radius_sum
            # The core keeps the clearance beyond r1 + r2 and both chord-deviation bounds between instants;
            # at the instants themselves at least the clearance remains (1e-9 m: rounding).
            assert at_instants >= res.cell.resolve.clearance - 1e-9, (names[i], names[j], at_instants)
            # Between instants the joint-interpolated hand is within a few micrometres of the chord
            # the swept check judged (T = 10 ms), far inside the 1 mm clearance: no overlap.
            assert d.min() > radius_sum, (names[i], names[j], d.min() - radius_sum)
            worst = min(worst, d.min() - radius_sum)
    return worst


def test_three_pumas_around_a_table(table) -> None:
    cell, res = table
    assert len(cell.robots) == 3 and all(len(r.task()) == 8 for r in cell.robots)
    det = workcell.detect(*list(res.original.values())[:2])
    assert det["collides"], "the nominal plans of two robots collide"
    assert res.solved, res.reason
    assert res.check["passed"] and len(res.check["pairs"]) == 3
    _independent_check(res)
    # Someone waits, nobody changes the order of its moves, and the cell finishes before one robot at a time.
    assert any(w > 0 for ws in res.waits().values() for w in ws)
    assert res.makespan < res.baselines["sequential"]["makespan"]
    assert res.makespan >= res.lower_bound - 1e-9


def test_plan_writes_the_order_pairs_waits_and_gantt(tmp_path: Path) -> None:
    # One cycle of the built-in cell: the same files, half the moves.
    path = tmp_path / "one_cycle.toml"
    path.write_text(
        scenario.scenario_path("three_pumas_table").read_text().replace("cycles = 2", "cycles = 1")
    )
    out = tmp_path / "plan"
    proc = subprocess.run(
        [sys.executable, "-m", "armduet.cli", "plan", str(path), "--out", str(out)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert "order:" in proc.stdout and "baseline interlocks" in proc.stdout and "PASSED" in proc.stdout
    data = json.loads((out / "decision.json").read_text())
    assert sorted(data["order"]) == ["east", "north", "west"]
    assert len(data["pairs"]) == 3 and all(p["swept_min_margin_m"] >= 0 for p in data["pairs"])
    assert set(data["waits_s"]) == {"east", "north", "west"} and all(
        len(w) == 4 for w in data["waits_s"].values()
    )
    assert data["baselines"]["sequential"]["makespan"] > data["makespan_after_s"]
    for f in ("schedule.png", "schedule.svg", "west_move4.csv"):
        assert (out / f).exists(), f
    # A map per pair, before and after.
    assert len(list(out.glob("map_*_*_before.png"))) == 3 and len(list(out.glob("map_*_*_after.svg"))) == 3
    # Each move's CSV starts when decision.json says.
    side = json.loads((out / "east_move2.csv.json").read_text())
    assert side["start_time_s"] == pytest.approx(data["schedule"]["east"][1]["start"])


def test_the_report_shows_the_gantt_chart_and_a_map_per_pair(table, tmp_path: Path) -> None:
    from armduet.report import Report, cells

    _, res = table
    rep = Report("cell")
    cells.add_cell(rep, res)
    rep.write(tmp_path / "r.html")
    tables = {t["title"]: t for t in json.loads((tmp_path / "r.tables.json").read_text())}
    assert {"Orders tried", "Schedule", "Makespan beside the baselines"} <= set(tables)
    assert len(tables["Schedule"]["rows"]) == 24
    figures = {p.stem for p in (tmp_path / "figures").glob("*.svg")}
    assert "gantt" in figures
    assert sum(f.startswith("map_") for f in figures) == 6, figures
    rows = cells.schedule_rows(res)
    assert [r["robot"] for r in rows] == res.order.robots
    # Moves, dwells and waits tile each robot's time without overlap.
    for r in rows:
        spans = sorted((a, b) for kind, a, b, _ in r["bars"] if kind != "inside")
        assert all(b0 <= a1 + 1e-9 for (_, b0), (a1, _) in itertools.pairwise(spans))


def test_simulate_runs_all_arms_with_per_pair_clearances(table) -> None:
    from armduet import control

    _, res = table
    plans = control.plans_from_workcell(res.final)
    sim = control.simulate(plans, "computed_torque", payload_kg=0.0)
    assert len(sim.robots) == 3 and len(sim.pairs) == 3
    errs = {r.name: r.position_error.max() for r in sim.robots}
    for p in sim.pairs:
        a, b = p["robots"]
        # Executed clearance never below the planned one less both tracking errors (1e-12 m: rounding).
        assert p["executed_min_m"] >= p["plan_min_m"] - errs[a] - errs[b] - 1e-12
    assert sim.executed_clearance == min(p["executed_min_m"] for p in sim.pairs)


@pytest.fixture(scope="module")
def conveyor(resolved_scenario) -> tuple[workcell.Workcell, resolve.Resolution]:
    cell, _, res = resolved_scenario("four_arms_conveyor")
    return cell, res


def test_four_mixed_arms_around_a_conveyor(conveyor) -> None:
    from armduet import control

    cell, res = conveyor
    assert sorted(r.placement.arm.key for r in cell.robots) == ["kuka_kr6_r900", "puma560", "ur10e", "ur5e"]
    assert res.solved, res.reason
    assert res.check["passed"] and len(res.check["pairs"]) == 6
    _independent_check(res)
    # Somebody waits; the schedule beats both baselines run on the same plans.
    assert any(w > 0 for ws in res.waits().values() for w in ws)
    assert res.makespan < res.baselines["interlocks"]["makespan"] < res.baselines["sequential"]["makespan"]
    # All four arms executed at once on MuJoCo, each from its own chain and inertias.
    sim = control.simulate(control.plans_from_workcell(res.final), "computed_torque", payload_kg=0.0)
    assert len(sim.robots) == 4 and len(sim.pairs) == 6
    errs = {r.name: r.position_error.max() for r in sim.robots}
    for p in sim.pairs:
        a, b = p["robots"]
        # As for the table: executed clearance within both tracking errors of the planned (1e-12 m: rounding).
        assert p["executed_min_m"] >= p["plan_min_m"] - errs[a] - errs[b] - 1e-12
        assert p["executed_min_m"] > 0.0, p


BROKEN = {
    "\ncycles = 2\n": ("\ncycles = 0\n", "cycles: must be an integer from 1 to 100"),
    "\ndwell = 0.3\n": ("\ndwell = 0.305\n", "dwell (s): must be a whole number of servo periods"),
}


@pytest.mark.parametrize("old", list(BROKEN))
def test_task_keys_are_checked(tmp_path: Path, old: str) -> None:
    new, message = BROKEN[old]
    text = scenario.scenario_path("three_pumas_table").read_text()
    assert old in text
    path = tmp_path / "broken.toml"
    path.write_text(text.replace(old, new, 1))
    with pytest.raises(ScenarioError, match=message.replace("(", r"\(").replace(")", r"\)")):
        scenario.load_scenario(path)


def test_a_cycle_must_close(tmp_path: Path) -> None:
    text = scenario.scenario_path("three_pumas_table").read_text()
    # The last move of west's cycle ends elsewhere than its first starts.
    text = text.replace(
        "end = [-0.30, 0.40, 0.40, 0.0, 90.0, 90.0]\n", "end = [-0.28, 0.40, 0.40, 0.0, 90.0, 90.0]\n", 1
    )
    path = tmp_path / "open.toml"
    path.write_text(text)
    with pytest.raises(ScenarioError, match="cycles: a repeated task must end where it starts"):
        scenario.load_scenario(path)


@pytest.mark.parametrize("seed", [3, 11])
def test_delays_only_cells_against_the_milp_optimum(seed: int) -> None:
    rng = np.random.default_rng(seed)
    while True:
        cell = cellgen.random_cell(rng, 3, True)
        if not cellgen.apart(cell):
            continue
        try:
            plans = cell.plan_all()
        except armduet.Error:
            continue
        res = resolve.resolve(cell, plans, baselines=False)
        if res.solved and any(a.conflict for a in res.attempts):
            break
    opt = cellgen.milp_optimum(cell, plans)
    assert opt.makespan is not None, opt.message
    # The optimum's schedule is itself collision-free by the independent swept check.
    check = resolve.final_check(cell, cellgen.plans_at(plans, opt.starts), False)
    assert check["collision_free"]
    # The cell study's target: within 5 % of the optimum over waits.
    assert res.makespan <= 1.05 * opt.makespan + 1e-9, (res.makespan, opt.makespan)


# Cell 156 of the 300-cell study (`bench/bench_cells.py study`, seed 20261215), drawn alone from the
# generator's state just before it: three robots, delays only. The optimum over waits has every robot give a
# little (the robot with the longest task first, waiting before a later move); the robot orders and the
# interleaved schedules end at 14.76 s against the optimum's 13.44 s (+9.8 %), the improvement of the waits
# (crates/armduet-core/src/resolve/cell/improve.rs and given.rs) at 13.66 s (+1.6 %).
STUDY_CELL_156 = {
    "bit_generator": "PCG64",
    "state": {"state": 61082911640429858273783106710011118180, "inc": 52438131650696570866968121996265743549},
    "has_uint32": 0,
    "uinteger": 3459880775,
}


def _study_cell(state: dict, robots: int, name: str, **options):
    """A delays-only study cell drawn alone from the generator's `state`:
    planned, resolved (`options` go to `resolve.resolve`), checked by the
    core and independently, with the MILP optimum over its waits."""
    rng = np.random.default_rng()
    rng.bit_generator.state = state
    cell = cellgen.random_cell(rng, robots, True, name=name)
    plans = cell.plan_all()
    res = resolve.resolve(cell, plans, **options)
    assert res.solved and res.check["passed"], res.check
    assert _independent_check(res) > 0.0
    opt = cellgen.milp_optimum(cell, plans)
    assert opt.makespan is not None, opt.message
    return res, opt


def test_improved_waits_bring_a_study_cell_within_5_percent() -> None:
    res, opt = _study_cell(STUDY_CELL_156, 3, "cell 156")
    # The kept schedule is the improved one (the orders and interleaved schedules end at 14.76 s).
    assert res.order.kind == "refined"
    # The study's target, 5 % of the optimum (1e-9 s: whole periods).
    assert res.makespan <= 1.05 * opt.makespan + 1e-9, (res.makespan, opt.makespan)


# Cell 261 of the same study, drawn alone likewise: four robots, delays only. In each of the 24 robot
# orders a robot comes to rest (between its moves or at its end) where a later robot's first move must
# pass, and the moves interleaved with the preferred order's priority end the same way; the optimum over
# waits (9.90 s) lets every robot start within 1.8 s of the others. The interleaved schedule under the
# other priorities, tried when neither a robot order nor the preferred priority completes
# (crates/armduet-core/src/resolve/cell/order.rs), finds it: 18 of the 24 priorities end at 9.90 s,
# the first tried that completes, (r0, r2, r1, r3), among them.
STUDY_CELL_261 = {
    "bit_generator": "PCG64",
    "state": {
        "state": 298944048342493191710889879729788359727,
        "inc": 52438131650696570866968121996265743549,
    },
    "has_uint32": 1,
    "uinteger": 718126023,
}


def test_a_cell_no_robot_order_completes_is_solved_by_interleaving() -> None:
    res, opt = _study_cell(STUDY_CELL_261, 4, "cell 261", baselines=False)
    orders = [o for o in res.orders if o.kind == "order"]
    assert len(orders) == 24 and all(o.failure is not None and o.failure.reason for o in orders)
    assert res.order.kind in ("interleaved", "refined")
    # Within 5 % of the optimum over waits (1e-9 s: whole periods); it reaches it.
    assert res.makespan <= 1.05 * opt.makespan + 1e-9, (res.makespan, opt.makespan)


# The cell property test at CI size; ARMDUET_CELL_STUDY_CASES=300 runs the full study
# (`bench/bench_cells.py study` prints the same study's figures: 300 cells in about 5 minutes on two
# loaded cores; the test adds the independent check of every solved cell).
STUDY_CASES = int(os.environ.get("ARMDUET_CELL_STUDY_CASES", "4"))


def test_random_cells_end_sound_or_typed_beside_the_optimum() -> None:
    """Seeded random cells of 3 and 4 robots with 2 to 4 moves each (every
    third with delays only): each ends in a plan that passes the core's
    check and the independent one (FK of q, every pair at every servo
    instant and ten sub-steps between), or in a failure per order with its
    reason; a solved cell never finishes before its lower bound; for the
    delays-only ones the MILP optimum over waits exists and is collision-free."""
    rng = np.random.default_rng(20261217)
    done = solved = 0
    while done < STUDY_CASES:
        n = 3 + done % 2
        delays_only = done % 3 == 0
        cell = cellgen.random_cell(rng, n, delays_only)
        if not cellgen.apart(cell):
            continue
        try:
            plans = cell.plan_all()
        except armduet.Error:
            continue
        done += 1
        res = resolve.resolve(cell, plans)
        if not res.solved:
            assert res.orders and all(o.failure is not None and o.failure.reason for o in res.orders)
            assert res.reason
            continue
        solved += 1
        assert res.check["passed"], res.check
        assert _independent_check(res) > 0.0
        # 1e-9 s: whole periods.
        assert res.makespan >= res.lower_bound - 1e-9
        if delays_only:
            # The oracle solves, and its schedule is itself collision-free by the swept check. The study's
            # 5 % target is asserted for the seeds above and cell 156 of the study; this seed's fourth cell
            # (four robots) ends at 16.28 s against the optimum's 16.18 s (18.58 s before the waits were
            # improved); BENCHMARKS.md records the 300-cell figures.
            opt = cellgen.milp_optimum(cell, plans)
            assert opt.makespan is not None, opt.message
            assert resolve.final_check(cell, cellgen.plans_at(plans, opt.starts), False)["collision_free"]
    assert solved > 0
