"""``armduet map``: the collision map of two robots of a scenario."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

import armduet
from armduet.cli.common import moving_and_other


def add(sub: Any) -> None:
    mp = sub.add_parser(
        "map",
        help="plan both robots of a scenario and write their collision map",
        description=(
            "Plans every robot's task in SCENARIO.toml, detects wrist-sphere collisions between the "
            "moving robot and the other (at every servo instant and by the swept check), builds the "
            "collision map of the moving robot's trajectory against the other's path (Section 4.3.3), "
            "and writes map.json (map, windows, curve, detection, and the workcell: base poses and "
            "sphere radii), map.npz and map.png/svg to --out."
        ),
    )
    mp.add_argument(
        "scenario",
        help="scenario TOML file (see docs/scenarios.md), or the name of a built-in one "
        "(two_pumas_table, stationary_robot)",
    )
    mp.add_argument("--out", default="map_out", help="output folder (default map_out)")
    mp.add_argument("--moving", help="robot whose timed trajectory is mapped (default: the first robot)")
    mp.add_argument("--other", help="robot whose path is mapped (default: the second robot)")
    mp.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from armduet import outputs

    # Staged, and moved into --out only when everything was written (armduet.outputs).
    with outputs.transaction() as tx:
        status = _run(args, tx.folder(args.out, "--out folder"))
    print(f"wrote {args.out}/map.json, map.npz, map.png, map.svg")
    return status


def _run(args: argparse.Namespace, out: Path) -> int:
    from armduet import outputs, plots, scenario, workcell

    cell = scenario.load_scenario(scenario.scenario_path(args.scenario))
    if len(cell.robots) < 2:
        raise armduet.InvalidInputError(f"{args.scenario}: a map needs two robots")
    moving, other = moving_and_other(cell, args.moving, args.other)
    rep = workcell.map_report(cell, moving, other)
    a, b = rep["plans"]
    det = rep["detection"]
    cmap = rep["map"]
    check = rep["curve_check"]
    data = {
        "workcell": cell.describe(),
        "moving": moving,
        "other": other,
        "period_s": cell.period,
        "durations_s": {moving: a.end - a.start, other: b.end - b.start},
        "detection": {k: v for k, v in det.items() if k not in ("times", "distances", "index_a", "index_b")},
        "map": cmap.to_dict(),
        "curve_m": rep["curve"],
        "curve_check": check,
    }
    outputs.write_json(out / "map.json", data)
    np.savez(
        out / "map.npz",
        intervals=np.asarray(cmap.intervals),
        windows=np.asarray(cmap.windows),
        curve=rep["curve"],
        times=det["times"],
        distances=det["distances"],
        centres_moving=a.centres(),
        centres_other=b.centres(),
    )
    plots.collision_map_figure(
        cmap,
        cell.period,
        out,
        curve=rep["curve"],
        name="map",
        title=f"Collision map: {moving} against the path of {other}",
    )
    print(
        f"{cell.name}: {moving} {a.end - a.start:.2f} s, {other} {b.end - b.start:.2f} s at T = {cell.period} s"
    )
    if det["collides"]:
        print(
            f"original trajectories collide from t = {det['first_collision_time']:.2f} s to {det['last_collision_time']:.2f} s; "
            f"minimum margin {det['min_margin'] * 1e3:.1f} mm"
        )
    else:
        print(
            f"no collision at servo instants; minimum margin {det['min_margin'] * 1e3:.1f} mm; swept margin "
            f"{det['swept']['min_margin'] * 1e3:.1f} mm"
        )
    for i, (ks, ke, ls, le) in enumerate(np.asarray(cmap.windows)):
        print(
            f"region {i + 1}: window k_s = {int(ks)}, k_e = {int(ke)}, l_s = {ls * 100:.2f} cm, l_e = {le * 100:.2f} cm"
        )
    if check["touches"]:
        print(
            f"{other}'s curve {'enters' if check['enters'] else 'touches'} a region first at k = {check['first_contact_k']} "
            f"(t = {check['first_contact_k'] * cell.period:.2f} s), length {check['first_contact_length'] * 100:.2f} cm"
        )
    return 0
