"""``armduet arm``: the built-in arms and what their data say."""

from __future__ import annotations

import argparse
from typing import Any

import numpy as np

import armduet
from armduet.cli.common import model_of


def add(sub: Any) -> None:
    p = sub.add_parser(
        "arm",
        help="list the built-in arms, or describe one (--info: sources and estimates)",
        description=(
            "Without NAME: the built-in arms. With NAME (a built-in name, a .urdf or a .toml file): its "
            "family, joint ranges, speed and torque limits; --info adds the source of every number and "
            "which ones are estimates."
        ),
    )
    p.add_argument("model", nargs="?", metavar="NAME|FILE", help="a built-in name, a URDF or a data file")
    p.add_argument("--info", action="store_true", help="sources, notes and estimates")
    p.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    if args.model is None:
        for name in armduet.arm_names():
            a = armduet.arm(name)
            print(f"{name:16s} {a.name} ({a.family} inverse kinematics)")
        return 0
    robot = model_of(args)
    d = robot.describe()
    print(f"{robot.name} [{robot.key}]: {robot.family} inverse kinematics")
    lim = np.degrees(robot.joint_limits)
    smooth = robot.smoothness_limits
    peak = robot.torque_envelope["peak"]
    names = d["joint_names"] or [f"joint {i + 1}" for i in range(6)]
    for i in range(6):
        speed = f", {np.degrees(smooth['velocity'][i]):6.1f} deg/s" if smooth else ""
        print(
            f"  {names[i]:22s} [{lim[i, 0]:8.1f}, {lim[i, 1]:8.1f}] deg{speed}, peak torque {peak[i]:8.1f} N m"
        )
    if d["missing_inertials"]:
        print("  no inertial for links " + ", ".join(d["missing_inertials"]) + ": kinematics only")
    print(f"  inertias: {'estimates' if d['inertia_estimated'] else 'as published'}")
    if args.info:
        print("sources:")
        for s in d["sources"]:
            print(f"  - {s}")
        if d["notes"]:
            print("notes:")
            for n in d["notes"]:
                print(f"  - {n}")
    return 0
