"""``armduet plan`` (alias ``resolve``): plan and resolve a scenario (plan its robots, resolve their
conflicts: the resolve stage, :mod:`armduet.resolve`)."""

from __future__ import annotations

import argparse
from typing import Any


def add(sub: Any) -> None:
    pl = sub.add_parser(
        "plan",
        aliases=["resolve"],
        help="plan and resolve a scenario: plan its robots, resolve their conflicts, verify, write the result",
        description=(
            "Plans every robot of SCENARIO.toml (or a built-in scenario by name), detects the wrist-sphere "
            "conflicts, and resolves them (Section 4.4): the robots go in an order (by priority, searched "
            "with [resolve].yield = 'auto', or with a named robot last), each yielding to all before it, "
            "move by move: it waits, slows down by Procedure TS, or changes its path (C2 detour, Procedure "
            "PM, via points around a settled robot), as its rules allow (may_retime, may_change_path, "
            "may_reduce_speed, max_start_delay, deadline). Every alternative is verified and swept-checked; "
            "the earliest admissible arrival is kept. Writes one CSV per robot and move, decision.json (the "
            "workcell, the order, every order tried, each robot's waits, every alternative, the baselines, "
            "every pair's margin, the final check), the collision maps before and after (for three robots "
            "or more, one per pair) and the schedule's Gantt chart. Exit status 0 when solved and the "
            "final check passes, 3 when no plan exists under the constraints (decision.json says why), 1 if "
            "the final check fails."
        ),
    )
    pl.add_argument(
        "scenario", help="scenario TOML file, or the name of a built-in one (docs/cli.md lists them)"
    )
    pl.add_argument("--out", default="armduet_plan", help="output folder (default armduet_plan)")
    pl.add_argument("--no-plots", action="store_true", help="skip the collision-map figures")
    pl.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from armduet import outputs, resolve, scenario

    # Staged, and moved into --out only when everything was written (armduet.outputs).
    with outputs.transaction() as tx:
        out = tx.folder(args.out, "--out folder")
        cell = scenario.load_scenario(scenario.scenario_path(args.scenario))
        res = resolve.resolve(cell)
        written = res.write(out, plots=not args.no_plots)
    for name, plan in res.original.items():
        print(f"{cell.name}: {name} planned {plan.start:.2f}-{plan.end:.2f} s")
    print(res.account())
    maps = " and the maps before/after" if any(p.name.startswith("map_") for p in written) else ""
    gantt = ", the Gantt chart" if any(p.name.startswith("schedule.") for p in written) else ""
    print(
        f"wrote decision.json, one CSV (with a .json sidecar) per moving robot and move{gantt}{maps} to {args.out}"
    )
    if not res.solved:
        return 3
    return 0 if res.check["passed"] else 1
