"""``armduet line``: plan a straight line (or connected lines) and verify it."""

from __future__ import annotations

import argparse
from typing import Any

import armduet
from armduet import outputs
from armduet.cli.common import POSE_ARGS, add_model_option, add_plan_options, limits_of, model_of, pose_rad


def add(sub: Any) -> None:
    line = sub.add_parser(
        "line",
        help="plan a straight line (or connected lines) and verify it",
        description=(
            "Plans the straight line from --start to --end (through each --via, stopping at each "
            "corner) at every servo period, verifies every set point, and writes the trajectory. "
            "Positions in metres, Euler angles (alpha, beta, gamma) in degrees, R = Rz(gamma) "
            "Ry(beta) Rx(alpha). Without --limits the arm's own bounds apply (for the PUMA 560 the thesis's Table 6.2) and "
            "torque bounds are off (--torque turns on the robot's torque envelope)."
        ),
    )
    line.add_argument("--start", required=True, help="start pose", **POSE_ARGS)
    line.add_argument("--end", required=True, help="end pose", **POSE_ARGS)
    line.add_argument(
        "--via", action="append", default=[], help="corner pose, repeatable (connected segments)", **POSE_ARGS
    )
    add_plan_options(line)
    add_model_option(line)
    line.add_argument(
        "--out", metavar="CSV", help="write the set points (SI units; units and inputs in CSV.json)"
    )
    line.add_argument("--summary", metavar="JSON", help="write the summary")
    line.add_argument("--plot", metavar="DIR", help="write Figs. 6.1-6.7 style plots (PNG and SVG)")
    line.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    # Every output is staged and moved into place only when all succeeded
    # (armduet.outputs): an error leaves --out, --summary and --plot as they were.
    with outputs.transaction() as tx:
        status = _run(args, tx)
    for path in (args.out, args.summary):
        if path:
            print(f"wrote {path}" + (f" (+ {path}.json)" if path == args.out else ""))
    if args.plot:
        print(f"wrote the figures to {args.plot}")
    return status


def _run(args: argparse.Namespace, tx: outputs.Transaction) -> int:
    out = tx.file(args.out, "--out CSV") if args.out else None
    if out is not None:
        tx.reserve(args.out + ".json", "the sidecar of --out")
    summary = tx.file(args.summary, "--summary JSON") if args.summary else None
    plot = tx.folder(args.plot, "--plot folder") if args.plot else None
    robot = model_of(args)
    limits = limits_of(args, robot)
    payload = armduet.Payload(args.payload) if args.payload > 0 else None
    poses = [
        pose_rad(args.start, "--start"),
        *(pose_rad(v, f"--via[{i}]") for i, v in enumerate(args.via)),
        pose_rad(args.end, "--end"),
    ]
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
    if out is not None:
        traj.to_csv(out)
    if summary is not None:
        outputs.write_json(summary, s)
    if plot is not None:
        from armduet import plots

        plots.joint_figures(traj, plot)
    return 0 if ver["passed"] else 1
