"""``armduet report``: the self-contained HTML report of a scenario."""

from __future__ import annotations

import argparse
from typing import Any


def add(sub: Any) -> None:
    rp = sub.add_parser(
        "report",
        help="plan a scenario and write the HTML report with its 3D view",
        description=(
            "Plans every robot of SCENARIO.toml (or a built-in scenario by name), detects their "
            "wrist-sphere conflicts, coordinates the robots, and writes DIR/report.html: one "
            "self-contained page (works offline) with joint, traveled-length, torque and collision-map "
            "figures (a map per pair of robots, before and after), the schedule as a Gantt chart beside "
            "the baselines, the thesis's Tables 6.3, 6.4 and 6.6 beside ours, and an interactive 3D view of "
            "all arms. Figures are also written as PNG and SVG to DIR/figures."
        ),
    )
    rp.add_argument(
        "scenario", help="scenario TOML file, or a built-in name (two_pumas_table, stationary_robot)"
    )
    rp.add_argument("--out", default="armduet_report", help="output folder (default armduet_report)")
    rp.add_argument("--moving", help="robot whose timed trajectory is mapped (default: the first robot)")
    rp.add_argument("--other", help="robot whose path is mapped (default: the second robot)")
    rp.add_argument("--no-thesis-tables", action="store_true", help="leave out the Chapter 6 tables")
    rp.add_argument("--quiet", action="store_true", help="no progress on stderr")
    rp.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from armduet import outputs

    # Staged, and moved into --out only when everything was written (armduet.outputs).
    with outputs.transaction() as tx:
        name, path, size = _run(args, tx.folder(args.out, "--out folder"))
        final = tx.final(path)
    print(
        f"{name}: wrote {final} ({size:.1f} MB, self-contained; open it in a browser) and its figures in "
        f"{final.parent / 'figures'}"
    )
    return 0


def _run(args: argparse.Namespace, out: Any) -> tuple[str, Any, float]:
    from armduet import resolve, scenario, workcell
    from armduet.cli.common import moving_and_other
    from armduet.report import cells, sections, write_scenario_report

    cell = scenario.load_scenario(scenario.scenario_path(args.scenario))
    if args.moving is not None or args.other is not None:
        moving_and_other(cell, args.moving, args.other)
    # As `armduet plan`: a robot that may change its path goes around fixed obstacles.
    plans = cell.plan_all(avoid_obstacles=True)
    moving = [
        n for n, p in plans.items() if not all(isinstance(t, workcell.StandStill) for t in p.trajectories)
    ]
    res = resolve.resolve(cell, plans) if (cell.resolve.windows or (len(plans) >= 2 and moving)) else None
    d = res.decision if res is not None else None

    def extend(rep: Any) -> None:
        if res is not None:
            sections.add_resolution(rep, res)
            if len(plans) >= 2:
                cells.add_cell(rep, res)

    resolved = (
        res.final if res is not None and res.solved and d is not None and d.keeping is not None else None
    )
    note = (
        f"The plans after conflict resolution: {d.yielding} yields (case {d.case})." if d is not None else ""
    )
    path = write_scenario_report(
        cell,
        out,
        moving=args.moving,
        other=args.other,
        resolved=resolved,
        resolved_note=note,
        hook=extend,
        thesis_tables=not args.no_thesis_tables,
        quiet=True if args.quiet else None,
    )
    return cell.name, path, path.stat().st_size / 1e6
