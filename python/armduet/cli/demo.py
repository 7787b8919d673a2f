"""``armduet demo``: the built-in thesis scenario end to end."""

from __future__ import annotations

import argparse
from typing import Any

from armduet.cli.common import PAYLOAD, POSE_ARGS, THESIS_START, pose_rad


def add(sub: Any) -> None:
    p = sub.add_parser(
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
    p.add_argument(
        "--pose",
        default=THESIS_START,
        help="hand pose: metres, then Euler angles in degrees (default: the thesis start pose)",
        **POSE_ARGS,
    )
    p.add_argument(
        "--payload", type=PAYLOAD, default=0.0, metavar="KG", help="point mass at the hand origin (kg)"
    )
    p.add_argument(
        "--out", default="armduet_demo", help="folder for the files it writes (default armduet_demo)"
    )
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from armduet import demo

    pose_rad(args.pose, "--pose")  # the bounds of armduet.inputs, before anything runs
    return demo.run(args.pose, payload_kg=args.payload, out_dir=args.out)
