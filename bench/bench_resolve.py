"""Conflict resolution timings (Section 4.4), in one process.

    python bench/bench_resolve.py [--repeats N]

For the built-in case 1 (``case1_delay``), case 2
(``case2_path_modification``) and demo (``two_pumas_table``) scenarios, the
whole job a user runs with ``armduet plan``, split into its stages:

- plan: both robots' straight lines (the optimal planner, verified);
- map: detection at every instant, the swept check and the collision map;
- resolve: every alternative the case admits, each replanned, verified and
  swept-checked, and the choice;
- check: the independent final check (verifier and swept check).

No peer library resolves two-robot conflicts (Robotics Toolbox, TOPP-RA,
Ruckig and Pinocchio plan or check one arm at a time), so there is no ratio
to print here; the collision checks inside are compared with Coal in
bench/bench_collide.py, and the planner that every replan runs with TOPP-RA
and Ruckig in bench/bench_planner.py.

Each measurement runs once to warm up, then ``repeats`` times; the table gives
the median and the best run.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import armduet
from armduet import resolve, workcell

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


def timed(fn: Callable[[], Any], repeats: int) -> tuple[float, float, Any]:
    out = fn()
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), min(times), out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument(
        "--scenarios",
        nargs="+",
        default=["case1_delay", "case2_path_modification", "two_pumas_table"],
        help="built-in scenario names (default: case 1, case 2 and the demo's cell)",
    )
    args = ap.parse_args()
    print(
        f"armduet {armduet.__version__}, Python {sys.version.split()[0]}, {platform.machine()}; "
        f"{args.repeats} repeats, median (best)"
    )
    load = os.getloadavg() if hasattr(os, "getloadavg") else None
    if load:
        print("load average before the run: " + " ".join(f"{x:.2f}" for x in load))
    print(
        f"{'scenario':28s} {'plan':>14s} {'map':>14s} {'resolve':>16s} {'check':>14s} {'total':>14s}  decision"
    )
    for name in args.scenarios:
        cell = workcell.load_scenario(SCENARIOS / f"{name}.toml")
        a, b = (r.name for r in cell.robots)
        plan_t = timed(lambda: cell.plan_all(), args.repeats)
        plans = plan_t[2]
        map_t = timed(
            lambda: (workcell.detect(plans[a], plans[b]), workcell.collision_map(plans[a], plans[b])),
            args.repeats,
        )
        res_t = timed(lambda: resolve.resolve(cell, plans), args.repeats)
        res = res_t[2]
        check_t = timed(lambda: resolve.final_check(cell, res.final, False), args.repeats)
        med = plan_t[0] + map_t[0] + res_t[0] + check_t[0]
        best = plan_t[1] + map_t[1] + res_t[1] + check_t[1]
        d = res.decision
        alt = d.alternatives[d.chosen]
        cell_s = lambda t: f"{t[0] * 1e3:7.1f} ({t[1] * 1e3:5.1f})"
        print(
            f"{name:28s} {cell_s(plan_t)} {cell_s(map_t)} {res_t[0] * 1e3:8.1f} ({res_t[1] * 1e3:6.1f}) {cell_s(check_t)} "
            f"{med * 1e3:7.1f} ({best * 1e3:5.1f})  {alt.strategy}, {len(d.alternatives) - 1} alternatives, ms"
        )
        per = {}
        for alt_ in d.alternatives[1:]:
            per[alt_.strategy] = alt_.ok
        print(
            f"  {name}: {sum(per.values())} of {len(per)} alternatives planned and verified; chosen arrives at {alt.arrival:.2f} s"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
