"""What several commands share: pose arguments, planning options, limits."""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np

import armduet

#: The thesis start pose of Table 6.1: metres, then Euler angles in degrees.
THESIS_START = (-0.14, 0.56, 0.39, 0.0, 90.0, 90.0)

#: Six numbers: a hand pose in metres and degrees.
POSE_ARGS = dict(nargs=6, type=float, metavar=("X", "Y", "Z", "ALPHA", "BETA", "GAMMA"))


def pose_rad(values: list[float]) -> np.ndarray:
    """A command-line pose (m, deg) as (x, y, z, alpha, beta, gamma) in m and rad."""
    v = np.asarray(values, dtype=float)
    return np.concatenate([v[:3], np.radians(v[3:])])


def add_plan_options(p: argparse.ArgumentParser) -> None:
    """The planner's options, shared by ``line`` and others."""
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


def add_model_option(p: argparse.ArgumentParser) -> None:
    """``--model NAME|FILE``: the arm (default the thesis's PUMA 560)."""
    p.add_argument(
        "--model",
        default="puma560",
        metavar="NAME|FILE",
        help="the arm: a built-in name (" + ", ".join(armduet.arm_names()) + "), a URDF file (.urdf) "
        "or a data file (.toml); default puma560",
    )


def model_of(args: argparse.Namespace) -> armduet.Arm:
    """The arm ``--model`` names."""
    name = str(getattr(args, "model", "puma560"))
    if name.endswith(".urdf"):
        return armduet.Arm.from_urdf(name)
    if name.endswith(".toml"):
        return armduet.Arm.from_file(name)
    return armduet.arm(name)


def limits_of(args: argparse.Namespace, robot: armduet.Arm | None = None) -> armduet.Limits:
    """The limits a planning command asked for: --limits FILE, else the arm's
    own (Table 6.2 for the PUMA 560), and --torque."""
    if args.limits:
        limits = armduet.Limits.from_file(args.limits)
    elif robot is not None:
        limits = armduet.Limits.of_arm(robot)
    else:
        limits = armduet.Limits.table_6_2()
    if args.torque and not limits.torque:
        limits = dataclasses.replace(limits, torque=True)
    return limits
