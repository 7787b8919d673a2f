"""Cells of several robots, in one process.

    python bench/bench_cells.py study [--cells 300] [--seed 20261215]
    python bench/bench_cells.py speed [--repeats 3]

``study``: seeded random cells of 3 and 4 PUMA 560s around a table, each
with 2 to 4 moves (``tests/cellgen.py``; every third cell with delays only,
the others also with speed reduction and, for a third of the robots, path
changes), each coordinated with ``yield = "auto"`` and checked
independently (verifier, swept check of every pair). Prints the solved
fraction, our makespan against the sequential and interlock baselines run
in the same call, and, for the delays-only cells, against the exact optimum
over waits (the MILP of ``tests/cellgen.py``, solved by scipy's HiGHS).

``speed``: resolution time of cells of 4 robots x 4 moves and 8 robots x 4
moves (plans made beforehand; the figure is the coordination alone), on
one core (the process is pinned to CPU 0). There is no peer library that
coordinates robot cells, so the figures are absolute; the load of the
machine at the time is printed with them.
"""

from __future__ import annotations

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))

import cellgen

import armduet
from armduet import resolve


def _header() -> str:
    load = os.getloadavg()
    return (
        f"armduet {armduet.__version__}, Python {sys.version.split()[0]}, {platform.machine()}, "
        f"{os.cpu_count()} CPUs, load {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}"
    )


def study(cells: int, seed: int) -> int:
    rng = np.random.default_rng(seed)
    rows = []
    drawn = 0
    t_all = time.perf_counter()
    while len(rows) < cells:
        drawn += 1
        n = 3 + len(rows) % 2
        delays_only = len(rows) % 3 == 0
        cell = cellgen.random_cell(rng, n, delays_only, name=f"cell {len(rows)}")
        if not cellgen.apart(cell):
            continue
        try:
            plans = cell.plan_all()
        except armduet.Error:
            continue
        t0 = time.perf_counter()
        res = resolve.resolve(cell, plans)
        took = time.perf_counter() - t0
        row = {
            "cell": len(rows),
            "n": n,
            "delays_only": delays_only,
            "solved": res.solved,
            "time": took,
            "lb": res.lower_bound,
        }
        if res.solved:
            assert res.check["passed"], f"cell {len(rows)}: the independent check failed"
            row["ours"] = res.makespan
            for name in ("sequential", "interlocks"):
                b = res.baselines[name]
                row[name] = b["makespan"] if b["clear"] else None
        else:
            assert res.orders and all(o.failure is not None and o.failure.reason for o in res.orders), (
                f"cell {len(rows)}: unsolved without a reason per order"
            )
        if delays_only:
            opt = cellgen.milp_optimum(cell, plans)
            row["milp"] = opt.makespan
            if opt.makespan is not None:
                chk = resolve.final_check(cell, cellgen.plans_at(plans, opt.starts), False)
                assert chk["collision_free"], f"cell {len(rows)}: the MILP's schedule collides"
        rows.append(row)
        if len(rows) % 10 == 0:
            print(
                f"  {len(rows)} cells ({drawn} drawn), {time.perf_counter() - t_all:.0f} s", file=sys.stderr
            )
    solved = [r for r in rows if r["solved"]]
    print(_header())
    print(f"{cells} random cells (seed {seed}, {drawn} drawn; 3 and 4 robots, 2-4 moves each):")
    print(f"  solved: {len(solved)} of {cells} ({100 * len(solved) / cells:.1f} %)")
    for name in ("sequential", "interlocks"):
        pairs = [(r["ours"], r[name]) for r in solved if r.get(name) is not None]
        if pairs:
            ratio = [o / b for o, b in pairs]
            print(
                f"  makespan / {name}: mean {statistics.mean(ratio):.3f} (our makespan {100 * (1 - statistics.mean(ratio)):.1f} % "
                f"shorter), median {statistics.median(ratio):.3f}, worst {max(ratio):.3f}, over {len(pairs)} solved cells "
                f"where {name} completes collision-free"
            )
    gaps = [(r["ours"] / r["milp"]) for r in solved if r.get("milp")]
    if gaps:
        within = sum(g <= 1.05 + 1e-9 for g in gaps)
        print(
            f"  delays only, against the MILP optimum over waits: mean ratio {statistics.mean(gaps):.3f}, "
            f"worst {max(gaps):.3f}, {within} of {len(gaps)} within 5 %"
        )
        over = [r for r in solved if r.get("milp") and r["ours"] > 1.05 * r["milp"] + 1e-9]
        for r in over:
            print(
                f"    over 5 %: cell {r['cell']} ({r['n']} robots): ours {r['ours']:.2f} s, "
                f"optimum {r['milp']:.2f} s (+{100 * (r['ours'] / r['milp'] - 1):.1f} %)"
            )
    unsolved_milp = [r for r in rows if r["delays_only"] and not r["solved"] and r.get("milp")]
    if unsolved_milp:
        print(
            f"  delays-only cells unsolved by us that the MILP solves: {len(unsolved_milp)} "
            f"(cells {', '.join(str(r['cell']) for r in unsolved_milp)})"
        )
    print(
        f"  coordination time per cell: median {statistics.median(r['time'] for r in rows):.2f} s, worst {max(r['time'] for r in rows):.2f} s"
    )
    return 0


def _speed_cell(rng: np.random.Generator, n: int, moves: int) -> tuple[armduet.workcell.Workcell, dict]:
    """A plannable random cell of ``n`` robots with exactly ``moves`` moves each, and its plans."""
    while True:
        # Eight robots on one circle need a larger table: at 1.0 m their
        # moves no longer meet (the first order is at the lower bound, the
        # figure would measure no coordination); at 0.85 m the drawn cell
        # has no solution (every order fails: an end pose on another's
        # path); at 0.9 m it is solvable and robots wait for each other.
        cell = cellgen.random_cell(
            rng, n, False, period=0.01, radius=0.68 if n <= 4 else 0.9, move_count=moves
        )
        if not cellgen.apart(cell):
            continue
        try:
            return cell, cell.plan_all()
        except armduet.Error:
            continue


def speed(repeats: int) -> int:
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    rng = np.random.default_rng(7)
    print(_header() + "; pinned to CPU 0")
    for n, limit in ((4, 1.0), (8, 10.0)):
        cell, plans = _speed_cell(rng, n, 4)
        times, cpu = [], []
        for _ in range(repeats):
            t0, c0 = time.perf_counter(), time.process_time()
            res = resolve.resolve(cell, plans)
            times.append(time.perf_counter() - t0)
            cpu.append(time.process_time() - c0)
        print(
            f"  {n} robots x 4 moves: median {statistics.median(times):.2f} s, best {min(times):.2f} s "
            f"(CPU median {statistics.median(cpu):.2f} s) "
            f"(target <= {limit:.0f} s); {len(res.orders)} orders, "
            f"{sum(o.makespan is None for o in res.orders)} failed, solved {res.solved}, "
            f"makespan {res.makespan if res.solved else float('nan'):.2f} s (lower bound {res.lower_bound:.2f} s), "
            f"checked {res.check['passed']}"
        )
    return 0


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="what", required=True)
    s = sub.add_parser("study")
    s.add_argument("--cells", type=int, default=300)
    s.add_argument("--seed", type=int, default=20261215)
    p = sub.add_parser("speed")
    p.add_argument("--repeats", type=int, default=3)
    args = ap.parse_args()
    return study(args.cells, args.seed) if args.what == "study" else speed(args.repeats)


if __name__ == "__main__":
    raise SystemExit(main())
