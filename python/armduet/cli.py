"""The ``armduet`` command line.

Each subcommand is a thin layer over the Python API; numbers are computed in
the Rust core. Units: metres and degrees on the command line (as the thesis's
tables give them), SI and radians in files unless a column name says ``_deg``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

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
        help="run the built-in thesis scenario and print a summary",
        description=(
            "The built-in thesis scenario. Prints, for the thesis start pose "
            "(-0.14, 0.56, 0.39) m, (0, 90, 90) deg: every inverse-kinematics solution "
            "with its ARM/ELBOW/WRIST flags, the Jacobian's condition number and the "
            "gravity torques."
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
    demo.add_argument("--payload", type=float, default=0.0, metavar="KG", help="point mass at the hand origin (kg)")

    ik = sub.add_parser("ik", help="inverse kinematics of one hand pose")
    ik.add_argument("pose", nargs=6, type=float, metavar=("X", "Y", "Z", "ALPHA", "BETA", "GAMMA"),
                    help="metres, then Euler angles in degrees")
    ik.add_argument("--all", action="store_true", help="include solutions outside the joint ranges")

    fk = sub.add_parser("fk", help="forward kinematics of one joint vector")
    fk.add_argument("q", nargs=6, type=float, metavar="Q", help="joint angles in degrees")
    return parser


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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of the ``armduet`` command; returns the exit status."""
    parser = _build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    try:
        if args.command == "demo":
            return demo_module.run(args.pose, payload_kg=args.payload)
        if args.command == "ik":
            return _cmd_ik(args)
        if args.command == "fk":
            return _cmd_fk(args)
    except armduet.Error as err:
        print(f"armduet {args.command}: {type(err).__name__}: {err}", file=sys.stderr)
        return 2
    parser.error(f"unknown command {args.command}")
    return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
