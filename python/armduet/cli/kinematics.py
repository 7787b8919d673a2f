"""``armduet ik`` and ``armduet fk``: the robot model from the command line."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

import armduet
from armduet import inputs
from armduet.cli.common import POSE_ARGS, add_model_option, model_of, number, pose_rad


def add(sub: Any) -> None:
    ik = sub.add_parser("ik", help="inverse kinematics of one hand pose")
    ik.add_argument("pose", help="metres, then Euler angles in degrees", **POSE_ARGS)
    ik.add_argument("--all", action="store_true", help="include solutions outside the joint ranges")
    add_model_option(ik)
    ik.set_defaults(run=run_ik)

    fk = sub.add_parser("fk", help="forward kinematics of one joint vector")
    fk.add_argument(
        "q",
        nargs=6,
        type=number("deg", -inputs.MAX_ANGLE_DEG, inputs.MAX_ANGLE_DEG),
        metavar=("Q1", "Q2", "Q3", "Q4", "Q5", "Q6"),
        help="joint angles in degrees",
    )
    add_model_option(fk)
    fk.set_defaults(run=run_fk)


def run_ik(args: argparse.Namespace) -> int:
    robot = model_of(args)
    p = pose_rad(args.pose, "pose")
    pose = armduet.pose_from_euler(p[:3], p[3:])
    # The thesis's flag names for its PUMA; shoulder / elbow / wrist for every other arm.
    first = "ARM" if robot.family == "puma560" else "SHOULDER"
    for s in robot.ik(pose, ignore_ranges=args.all):
        flags = f"{first}={s.arm:+d} ELBOW={s.elbow:+d} WRIST={s.wrist:+d}"
        print(f"{flags}  q = " + " ".join(f"{v:9.4f}" for v in np.degrees(s.q)) + " deg")
    return 0


def run_fk(args: argparse.Namespace) -> int:
    robot = model_of(args)
    pose = robot.fk(np.radians(args.q))
    e = armduet.euler_deg(pose)
    print("p = " + " ".join(f"{v:.6f}" for v in pose[:3, 3]) + " m")
    print("(alpha, beta, gamma) = " + " ".join(f"{v:.4f}" for v in e) + " deg")
    return 0
