"""The ``armduet`` command line.

Each subcommand is a thin layer over the Python API; numbers are computed in
the Rust core. Units: metres and degrees on the command line (as the thesis's
tables give them), SI and radians in files unless a column name says ``_deg``.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import armduet
from armduet import demo as demo_module

THESIS_START = (-0.14, 0.56, 0.39, 0.0, 90.0, 90.0)


def _build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="armduet",
        description=(
            "Two industrial arms in one workspace: straight-line planning, collision "
            "scheduling and adaptive control after B. H. Lee (1985). The default robot is "
            "the thesis's PUMA 560."
        ),
    )
    parser.add_argument("--version", action="version", version=f"armduet {armduet.__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")

    demo = sub.add_parser(
        "demo",
        help="run the built-in thesis scenario end to end and write the report",
        description=(
            "The built-in thesis scenario, end to end: the robot model at the thesis start pose "
            "(-0.14, 0.56, 0.39) m, (0, 90, 90) deg (IK solutions with flags, Jacobian condition, "
            "gravity torques); the thesis line planned by both methods and verified; the built-in "
            "two-robot cell planned, its conflict detected, mapped, resolved and checked again; the "
            "resolved plans executed on MuJoCo under adaptive control and computed torque with an "
            "unknown 2.5 kg payload; and the self-contained HTML report with its 3D view. Writes "
            "everything to --out and exits 0 when the resolved plan passes its final check."
        ),
    )
    demo.add_argument(
        "--pose",
        nargs=6,
        type=float,
        metavar=("X", "Y", "Z", "ALPHA", "BETA", "GAMMA"),
        default=THESIS_START,
        help="hand pose: metres, then Euler angles in degrees (default: the thesis start pose)",
    )
    demo.add_argument(
        "--payload", type=float, default=0.0, metavar="KG", help="point mass at the hand origin (kg)"
    )
    demo.add_argument(
        "--out", default="armduet_demo", help="folder for the files it writes (default armduet_demo)"
    )

    ik = sub.add_parser("ik", help="inverse kinematics of one hand pose")
    ik.add_argument(
        "pose",
        nargs=6,
        type=float,
        metavar=("X", "Y", "Z", "ALPHA", "BETA", "GAMMA"),
        help="metres, then Euler angles in degrees",
    )
    ik.add_argument("--all", action="store_true", help="include solutions outside the joint ranges")

    pose_args = dict(nargs=6, type=float, metavar=("X", "Y", "Z", "ALPHA", "BETA", "GAMMA"))
    line = sub.add_parser(
        "line",
        help="plan a straight line (or connected lines) and verify it",
        description=(
            "Plans the straight line from --start to --end (through each --via, stopping at each "
            "corner) at every servo period, verifies every set point, and writes the trajectory. "
            "Positions in metres, Euler angles (alpha, beta, gamma) in degrees, R = Rz(gamma) "
            "Ry(beta) Rx(alpha). Without --limits the bounds of the thesis's Table 6.2 apply and "
            "torque bounds are off (--torque turns on the robot's torque envelope)."
        ),
    )
    line.add_argument("--start", required=True, help="start pose", **pose_args)
    line.add_argument("--end", required=True, help="end pose", **pose_args)
    line.add_argument(
        "--via", action="append", default=[], help="corner pose, repeatable (connected segments)", **pose_args
    )
    _add_plan_options(line)
    line.add_argument(
        "--out", metavar="CSV", help="write the set points (SI units; units and inputs in CSV.json)"
    )
    line.add_argument("--summary", metavar="JSON", help="write the summary")
    line.add_argument("--plot", metavar="DIR", help="write Figs. 6.1-6.7 style plots (PNG and SVG)")

    chk = sub.add_parser(
        "check",
        help="independently verify a trajectory CSV",
        description=(
            "Recomputes, from the joint columns q1..q6 alone, the finite differences, torques, "
            "distance from the line and orientation error, and exits 1 listing every violation "
            "(set point, joint, bound, value, limit). Options default to the inputs recorded in "
            "CSV.json beside the file; options given here override them."
        ),
    )
    chk.add_argument("csv", help="trajectory file written by 'armduet line --out'")
    chk.add_argument("--start", help="start pose", **pose_args)
    chk.add_argument("--end", help="end pose", **pose_args)
    chk.add_argument("--via", action="append", default=None, help="corner pose, repeatable", **pose_args)
    chk.add_argument("--period", type=float, help="servo period (s); default: from the t column")
    chk.add_argument(
        "--limits", metavar="TOML", help="limits file (see README); default: recorded, else Table 6.2"
    )
    chk.add_argument("--torque", action="store_true", default=None, help="check the torque envelope")
    chk.add_argument("--payload", type=float, metavar="KG", help="point mass at the hand origin (kg)")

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
        help="scenario TOML file (see README), or the name of a built-in one "
        "(two_pumas_table, stationary_robot)",
    )
    mp.add_argument("--out", default="map_out", help="output folder (default map_out)")
    mp.add_argument("--moving", help="robot whose timed trajectory is mapped (default: the first robot)")
    mp.add_argument("--other", help="robot whose path is mapped (default: the second robot)")

    # --- plan (issue 5: conflict resolution) -------------------------------------------------
    pl = sub.add_parser(
        "plan",
        help="plan both robots of a scenario, resolve their conflict, verify, write the result",
        description=(
            "Plans every robot of SCENARIO.toml (or a built-in scenario by name), detects the wrist-sphere "
            "conflict, and resolves it (Section 4.4): the yielding robot (by priority, 'auto', or named in "
            "[resolve].yield) waits, slows down by Procedure TS, or changes its path (C2 detour, Procedure "
            "PM, via points around a settled robot), as its rules allow (may_retime, may_change_path, "
            "max_start_delay, deadline). Every alternative is verified and swept-checked; the earliest "
            "admissible arrival is kept. Writes one CSV per robot, decision.json (the workcell, every "
            "alternative, the choice, the final check) and, for two robots, the collision maps before and "
            "after. Exit status 0 when solved and the final check passes, 3 when no plan exists under the "
            "constraints (decision.json says why), 1 if the final check fails."
        ),
    )
    pl.add_argument("scenario", help="scenario TOML file, or the name of a built-in one (README lists them)")
    pl.add_argument("--out", default="armduet_plan", help="output folder (default armduet_plan)")
    pl.add_argument("--no-plots", action="store_true", help="skip the collision-map figures")
    # --- end plan -------------------------------------------------------------------------------

    # --- report (issue 7: the report and 3D view) -------------------------------------------
    rp = sub.add_parser(
        "report",
        help="plan a scenario and write the HTML report with its 3D view",
        description=(
            "Plans every robot of SCENARIO.toml (or a built-in scenario by name), detects their "
            "wrist-sphere conflict, builds the collision map, and writes DIR/report.html: one "
            "self-contained page (works offline) with joint, traveled-length, torque and collision-map "
            "figures, the thesis's Tables 6.3, 6.4 and 6.6 beside ours, and an interactive 3D view of the "
            "arms. Figures are also written as PNG and SVG to DIR/figures."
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
    # --- end report ---------------------------------------------------------------------------

    # --- simulate (issue 6: control) ---
    _add_simulate_parser(sub)
    # --- end simulate ---
    _add_thesis_parser(sub)

    fk = sub.add_parser("fk", help="forward kinematics of one joint vector")
    fk.add_argument("q", nargs=6, type=float, metavar="Q", help="joint angles in degrees")
    return parser


def _add_plan_options(p: argparse.ArgumentParser) -> None:
    p.add_argument("--period", type=float, default=0.01, help="servo period T in seconds (default 0.01)")
    p.add_argument(
        "--method",
        choices=["optimal", "thesis"],
        default="optimal",
        help="optimal: fewest periods (default); thesis: Chapter 3's FW/BW/BR/MFW/ESLT",
    )
    p.add_argument(
        "--limits", metavar="TOML", help="limits file (see README); default: Table 6.2, torque off"
    )
    p.add_argument("--torque", action="store_true", help="apply the robot's torque envelope (eq. 3.23)")
    p.add_argument(
        "--payload", type=float, default=0.0, metavar="KG", help="point mass at the hand origin (kg)"
    )
    p.add_argument(
        "--relaxation",
        choices=["stop", "spline", "printed"],
        default="stop",
        help="thesis method: relaxation after the final search point (default stop)",
    )
    p.add_argument(
        "--orientation",
        choices=["euler", "slerp"],
        default="euler",
        help="orientation interpolation (default euler, eq. 3.2)",
    )
    p.add_argument(
        "--flags",
        nargs=3,
        type=int,
        metavar=("ARM", "ELBOW", "WRIST"),
        help="configuration flags (+1/-1); default: the fastest in-range branch",
    )


def _pose_rad(values: list[float]) -> np.ndarray:
    v = np.asarray(values, dtype=float)
    return np.concatenate([v[:3], np.radians(v[3:])])


def _limits_of(args: argparse.Namespace) -> armduet.Limits:
    limits = armduet.Limits.from_file(args.limits) if args.limits else armduet.Limits.table_6_2()
    if args.torque and not limits.torque:
        limits = dataclasses.replace(limits, torque=True)
    return limits


def _cmd_line(args: argparse.Namespace) -> int:
    robot = armduet.Puma560()
    limits = _limits_of(args)
    payload = armduet.Payload(args.payload) if args.payload > 0 else None
    poses = [_pose_rad(args.start), *(_pose_rad(v) for v in args.via), _pose_rad(args.end)]
    traj = armduet.plan_path(
        robot,
        poses,
        period=args.period,
        limits=limits,
        method=args.method,
        payload=payload,
        orientation=args.orientation,
        relaxation=args.relaxation,
        flags=tuple(args.flags) if args.flags else None,
    )
    s = traj.summary()
    ver = s["verification"]
    arm, elbow, wrist = s["configuration"]
    print(f"{s['method']} plan: {s['set_points']} set points, {s['duration_s']:.3f} s at T = {args.period} s")
    print(
        f"configuration ARM={arm:+d} ELBOW={elbow:+d} WRIST={wrist:+d}, start q = "
        + " ".join(f"{v:.2f}" for v in s["q_start_deg"])
        + " deg"
    )
    print(
        f"break points {s['break_points']}, relaxation points {s['relaxation_points']}, "
        f"max distance from the line {ver['max_line_deviation_m']:.2e} m, compute {s['compute_time_s'] * 1e3:.1f} ms"
    )
    for th in s["thesis"]:
        back = th["backward_points"]
        print(
            f"thesis: forward search points {th['forward_points']}, backward {back if back is not None else '-'}, "
            f"ESLT {'yes' if th['eslt'] else 'no'}, relaxation points used {th['relaxation_used']}"
        )
    print(f"verified: {'yes' if ver['passed'] else 'NO'} ({len(ver['violations'])} violations)")
    for v in ver["violations"][:20]:
        print("  " + v["message"])
    if args.out:
        traj.to_csv(args.out)
        print(f"wrote {args.out} (+ {args.out}.json)")
    if args.summary:
        Path(args.summary).write_text(json.dumps(s, indent=2))
        print(f"wrote {args.summary}")
    if args.plot:
        from armduet import plots

        paths = plots.joint_figures(traj, args.plot)
        print(f"wrote {len(paths)} figures to {args.plot}")
    return 0 if ver["passed"] else 1


def _cmd_check(args: argparse.Namespace) -> int:
    robot = armduet.Puma560()
    data = armduet.read_csv(args.csv)
    rec = data["inputs"] or {}
    if args.start is not None or args.end is not None:
        if args.start is None or args.end is None:
            raise armduet.InvalidInputError("give both --start and --end")
        waypoints = [_pose_rad(args.start), *(_pose_rad(v) for v in (args.via or [])), _pose_rad(args.end)]
    elif rec.get("waypoints"):
        waypoints = rec["waypoints"]
    else:
        raise armduet.InvalidInputError(f"{args.csv}: no recorded path; give --start and --end")
    if args.limits:
        limits = armduet.Limits.from_file(args.limits)
    elif rec.get("limits"):
        limits = armduet.Limits.from_mapping(rec["limits"], source=f"{args.csv}.json limits")
    else:
        limits = armduet.Limits.table_6_2()
    if args.torque:
        limits = dataclasses.replace(limits, torque=True)
    t = data["t"]
    period = (
        args.period if args.period else (rec.get("period_s") or (float(t[1] - t[0]) if len(t) > 1 else None))
    )
    if not period:
        raise armduet.InvalidInputError("give --period")
    mass = args.payload if args.payload is not None else ((rec.get("payload") or {}).get("mass") or 0.0)
    payload = armduet.Payload(mass) if mass > 0 else None
    report = armduet.check(
        robot,
        data["q"],
        period=period,
        limits=limits,
        waypoints=waypoints,
        orientation=rec.get("orientation", "euler"),
        payload=payload,
        off_path=[p == "relaxation" for p in data["phase"]],
        rest_after=rec.get("rest_after", True),
    )
    n = len(data["q"])
    if report["passed"]:
        print(
            f"{args.csv}: {n} set points pass every check (max distance from the line "
            f"{report['max_line_deviation_m']:.2e} m, orientation {report['max_orientation_error_rad']:.2e} rad)"
        )
        return 0
    print(f"{args.csv}: {len(report['violations'])} violation(s) in {n} set points:")
    for v in report["violations"]:
        print("  " + v["message"])
    return 1


def _cmd_map(args: argparse.Namespace) -> int:
    from armduet import plots, workcell

    cell = workcell.load_scenario(workcell.scenario_path(args.scenario))
    if len(cell.robots) < 2:
        raise armduet.InvalidInputError(f"{args.scenario}: a map needs two robots")
    moving = args.moving or cell.robots[0].name
    other = args.other or next(r.name for r in cell.robots if r.name != moving)
    rep = workcell.map_report(cell, moving, other)
    a, b = rep["plans"]
    det = rep["detection"]
    cmap = rep["map"]
    check = rep["curve_check"]
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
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
    workcell.write_json(out / "map.json", data)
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
    print(f"wrote {out}/map.json, map.npz, map.png, map.svg")
    return 0


# --- plan (issue 5: conflict resolution) ---------------------------------------------------
def _cmd_plan(args: argparse.Namespace) -> int:
    from armduet import resolution, workcell

    cell = workcell.load_scenario(workcell.scenario_path(args.scenario))
    res = resolution.resolve(cell)
    written = res.write(args.out, plots=not args.no_plots)
    for name, plan in res.original.items():
        print(f"{cell.name}: {name} planned {plan.start:.2f}-{plan.end:.2f} s")
    print(_resolution_lines(res))
    maps = " and the maps before/after" if any(p.name.startswith("map_") for p in written) else ""
    print(f"wrote decision.json, one CSV (with a .json sidecar) per moving robot{maps} to {args.out}")
    if not res.solved:
        return 3
    return 0 if res.check["passed"] else 1


def _resolution_lines(res: Any) -> str:
    """A short account of a :class:`armduet.resolution.Resolution`."""
    lines = []
    d = res.decision
    first = res.attempts[0] if res.attempts else None
    if first is not None and not first.conflict:
        lines.append(
            "no conflict: the planned trajectories are clear (swept check)"
            if res.solved
            else f"NO SOLUTION under the constraints: {res.reason}"
        )
    elif d is None:
        lines.append(f"NO SOLUTION under the constraints: {res.reason}")
    else:
        alt = d.alternatives[d.chosen]
        how = alt.strategy
        extra = []
        if alt.start_delay:
            extra.append(f"start delay {alt.start_delay:.2f} s")
        if alt.wait:
            extra.append(f"wait {alt.wait:.2f} s at {alt.wait_length * 100:.1f} cm")
        if alt.deviation:
            extra.append(f"path deviation {alt.deviation * 100:.1f} cm")
        lines.append(
            f"case {d.case}: {d.yielding} yields by {how}"
            + (f" ({', '.join(extra)})" if extra else "")
            + f"; arrives {alt.arrival:.2f} s; makespan {d.makespan:.2f} s"
        )
        ok = [a for a in d.alternatives[1:] if a.ok]
        lines.append(
            "alternatives: "
            + ", ".join(
                f"{a.strategy} {a.arrival:.2f} s{'' if a.admissible else ' (inadmissible)'}" for a in ok
            )
        )
    chk = res.check
    for pair in chk["pairs"]:
        lines.append(
            f"final check {pair['robots'][0]}-{pair['robots'][1]}: swept margin {pair['swept_min_margin_m'] * 1e3:.2f} mm, "
            f"closest {pair['swept_min_distance_m'] * 1e3:.1f} mm at {pair['swept_min_distance_time_s']:.2f} s; "
            f"verified {all(chk['verified'].values())}; {'PASSED' if chk['passed'] else 'FAILED'}"
        )
    return "\n".join(lines)


# --- end plan -------------------------------------------------------------------------------


# --- report (issue 7: the report and 3D view) -----------------------------------------------
def _cmd_report(args: argparse.Namespace) -> int:
    from armduet import resolution, workcell
    from armduet.report import sections, write_scenario_report

    cell = workcell.load_scenario(workcell.scenario_path(args.scenario))
    plans = cell.plan_all()
    moving = [
        n for n, p in plans.items() if not all(isinstance(t, workcell.StandStill) for t in p.trajectories)
    ]
    res = resolution.resolve(cell, plans) if (cell.resolve.windows or (len(plans) == 2 and moving)) else None
    d = res.decision if res is not None else None

    def extend(rep: Any) -> None:
        if res is not None:
            sections.add_resolution(rep, res)

    resolved = (
        res.final if res is not None and res.solved and d is not None and d.keeping is not None else None
    )
    note = (
        f"The plans after conflict resolution: {d.yielding} yields (case {d.case})." if d is not None else ""
    )
    path = write_scenario_report(
        cell,
        args.out,
        moving=args.moving,
        other=args.other,
        resolved=resolved,
        resolved_note=note,
        hook=extend,
        thesis_tables=not args.no_thesis_tables,
        quiet=True if args.quiet else None,
    )
    size = path.stat().st_size / 1e6
    print(
        f"{cell.name}: wrote {path} ({size:.1f} MB, self-contained; open it in a browser) and its figures in "
        f"{path.parent / 'figures'}"
    )
    return 0


# --- end report -----------------------------------------------------------------------------


def _cmd_ik(args: argparse.Namespace) -> int:
    robot = armduet.Puma560()
    pose = armduet.pose_from_euler_deg(args.pose[:3], args.pose[3:])
    for s in robot.ik(pose, ignore_ranges=args.all):
        flags = f"ARM={s.arm:+d} ELBOW={s.elbow:+d} WRIST={s.wrist:+d}"
        print(f"{flags}  q = " + " ".join(f"{v:9.4f}" for v in np.degrees(s.q)) + " deg")
    return 0


def _cmd_fk(args: argparse.Namespace) -> int:
    robot = armduet.Puma560()
    pose = robot.fk(np.radians(args.q))
    e = armduet.euler_deg(pose)
    print("p = " + " ".join(f"{v:.6f}" for v in pose[:3, 3]) + " m")
    print("(alpha, beta, gamma) = " + " ".join(f"{v:.4f}" for v in e) + " deg")
    return 0


def _add_thesis_parser(sub: Any) -> None:
    from armduet import thesis

    thesis.add_cli_parser(sub)


def _cmd_thesis(args: argparse.Namespace) -> int:
    from armduet import thesis

    return thesis.cli_main(args)


# --- simulate (issue 6: control) ---
def _add_simulate_parser(sub: Any) -> None:
    sim = sub.add_parser(
        "simulate",
        help="execute a scenario's plans on MuJoCo with the adaptive controller and/or the baselines",
        description=(
            "Plans every robot of SCENARIO.toml, then runs all robots at once on one MuJoCo world, each "
            "with its own controller called every servo period on measured q, qd. Each hand picks up "
            "--payload kg at --pick-time s, which no controller is told of. If the plans' wrist spheres "
            "collide, the later robots are delayed until they do not. Writes tracking_<controller>.csv, "
            "summary.json (errors, torque use, sphere clearances) and figures (errors, torques, estimates)."
        ),
    )
    sim.add_argument("scenario", help="scenario TOML file, or a built-in name (e.g. two_pumas_apart)")
    sim.add_argument("--out", default="simulate_out", help="output folder (default simulate_out)")
    sim.add_argument(
        "--controller",
        choices=["adaptive", "feedforward", "pd", "computed_torque", "all"],
        default="all",
        help="controller(s) to run (default all)",
    )
    sim.add_argument(
        "--payload", type=float, default=2.5, metavar="KG", help="payload picked up, unknown (default 2.5)"
    )
    sim.add_argument(
        "--pick-time", type=float, default=0.0, metavar="S", help="time of the pick-up (default 0)"
    )
    sim.add_argument(
        "--noise",
        type=float,
        nargs=2,
        default=(0.0, 0.0),
        metavar=("Q_RAD", "QD_RAD_S"),
        help="standard deviations of the joint position and velocity sensor noise (default 0 0)",
    )
    sim.add_argument("--no-plots", action="store_true", help="skip the figures")


def _cmd_simulate(args: argparse.Namespace) -> int:
    from armduet import control

    kinds = list(control.CONTROLLERS) if args.controller == "all" else [args.controller]
    _, sims, info = control.run_scenario(
        args.scenario,
        kinds,
        payload_kg=args.payload,
        pick_time=args.pick_time,
        noise_q=args.noise[0],
        noise_qd=args.noise[1],
    )
    files = control.write_outputs(sims, args.out, info, plots=not args.no_plots)
    if "resolution" in info:
        r = info["resolution"]
        print(f"conflict resolved first: {r['yielding']} yields by {r['strategy']} (case {r['case']})")
    print("\n".join(control.describe_runs(sims) + control.ratio_lines(sims)))
    print(f"wrote {len(files)} files to {args.out}")
    return 0


# --- end simulate ---


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``armduet`` command; returns the exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        if args.command == "demo":
            return demo_module.run(args.pose, payload_kg=args.payload, out_dir=args.out)
        if args.command == "line":
            return _cmd_line(args)
        if args.command == "check":
            return _cmd_check(args)
        if args.command == "map":
            return _cmd_map(args)
        if args.command == "plan":  # issue 5: conflict resolution
            return _cmd_plan(args)
        if args.command == "report":  # issue 7: the report
            return _cmd_report(args)
        if args.command == "ik":
            return _cmd_ik(args)
        if args.command == "fk":
            return _cmd_fk(args)
        if args.command == "simulate":  # issue 6: control
            return _cmd_simulate(args)
        if args.command == "thesis":
            return _cmd_thesis(args)
    except armduet.Error as err:
        print(f"armduet {args.command}: {type(err).__name__}: {err}", file=sys.stderr)
        return 2
    parser.error(f"unknown command {args.command}")
    return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
