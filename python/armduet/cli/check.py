"""``armduet check``: verify a trajectory file independently."""

from __future__ import annotations

import argparse
import dataclasses
from typing import Any

import armduet
from armduet.cli.common import PAYLOAD, PERIOD, POSE_ARGS, add_model_option, model_of, pose_rad


def add(sub: Any) -> None:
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
    chk.add_argument("--start", help="start pose", **POSE_ARGS)
    chk.add_argument("--end", help="end pose", **POSE_ARGS)
    chk.add_argument("--via", action="append", default=None, help="corner pose, repeatable", **POSE_ARGS)
    chk.add_argument(
        "--period", type=PERIOD, help="servo period (s); default: recorded, else from the t column"
    )
    chk.add_argument(
        "--limits", metavar="TOML", help="limits file (see docs/api.md); default: recorded, else Table 6.2"
    )
    chk.add_argument("--torque", action="store_true", default=None, help="check the torque envelope")
    chk.add_argument("--payload", type=PAYLOAD, metavar="KG", help="point mass at the hand origin (kg)")
    add_model_option(chk)
    chk.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    robot = model_of(args)
    data = armduet.read_csv(args.csv)
    rec = data["inputs"] or {}
    if args.start is not None or args.end is not None:
        if args.start is None or args.end is None:
            raise armduet.InvalidInputError("give both --start and --end")
        waypoints = [
            pose_rad(args.start, "--start"),
            *(pose_rad(v, f"--via[{i}]") for i, v in enumerate(args.via or [])),
            pose_rad(args.end, "--end"),
        ]
    elif rec.get("waypoints") is not None:
        waypoints = rec["waypoints"]
    else:
        raise armduet.InvalidInputError(f"{args.csv}: no recorded path; give --start and --end")
    if args.limits:
        limits = armduet.Limits.from_file(args.limits)
    elif rec.get("limits") is not None:
        limits = armduet.Limits.from_mapping(rec["limits"], source=f"{args.csv}.json limits")
    else:
        limits = armduet.Limits.of_arm(robot)
    if args.torque:
        limits = dataclasses.replace(limits, torque=True)
    t = data["t"]
    period = args.period or rec.get("period_s")
    if period is None:
        if len(t) < 2:
            raise armduet.InvalidInputError(
                f"{args.csv}: one set point and no recorded period; give --period"
            )
        period = float(t[1] - t[0])
        if not period > 0:
            raise armduet.InvalidInputError(
                f"{args.csv}: the t column does not increase (t[1] - t[0] = {period} s) and no period is "
                "recorded; give --period"
            )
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
