"""A cell of three robots with pick-and-place tasks (the built-in
``three_pumas_table``, one cycle): every order of the robots tried, and the
moves interleaved; the smallest makespan kept, beside one robot at a time and
interference zones with interlocks; each robot's waits; the independent check
of every pair; the Gantt chart and a collision map per pair written.

    python examples/06_robot_cell.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

from armduet import resolve, scenario


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("cell_out")
    cell = scenario.load_scenario(scenario.scenario_path("three_pumas_table"))
    for r in cell.robots:
        r.cycles = 1  # one pick-and-place cycle each: four moves, two dwells
    plans = cell.plan_all()  # each distinct move planned once and verified
    res = resolve.resolve(cell, plans)
    print(
        f"== {cell.name}: {len(cell.robots)} robots, {sum(len(p.trajectories) for p in plans.values())} moves"
    )
    for o in res.orders:
        what = f"makespan {o.makespan:.2f} s" if o.solved else f"fails: {o.failure.line()[:90]}"
        print(f"   {o.label:50s} {what}")
    o = res.order
    print(
        f"   kept: {o.label}, makespan {o.makespan:.2f} s (no schedule can finish before {res.lower_bound:.2f} s)"
    )
    for name in o.robots:
        waits = ", ".join(f"{w:.2f}" for w in res.waits()[name])
        print(f"   {name:6s} waits before its moves (s): {waits}")
    for name, b in res.baselines.items():
        print(
            f"   baseline {name:10s} makespan {b['makespan']:.2f} s"
            if b["makespan"]
            else f"   baseline {name}: {b['failure']}"
        )
    for pair in res.check["pairs"]:
        a, b = pair["robots"]
        print(f"   final check {a}-{b}: swept margin {pair['swept_min_margin_m'] * 1e3:.2f} mm")
    print(f"   -> {'PASSED' if res.check['passed'] else 'FAILED'}")
    res.write(out)
    print(f"wrote the CSVs, decision.json, schedule.png and the maps per pair to {out}/")
    return 0 if res.check["passed"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
