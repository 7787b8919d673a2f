"""What several commands share: the argument parser, typed number arguments,
pose arguments, planning options, limits, and the robots a command maps."""

from __future__ import annotations

import argparse
import dataclasses
import re
from collections.abc import Callable
from typing import Any

import numpy as np

import armduet
from armduet import inputs

#: The thesis start pose of Table 6.1 as the command line gives poses: metres,
#: then Euler angles in degrees.
THESIS_START = (*map(float, armduet.THESIS_START[:3]), *map(float, np.degrees(armduet.THESIS_START[3:])))

#: What argparse should read as a (negative) number rather than an option:
#: any float literal, with exponent (``-1e-3``, ``-1.4E-1``), and ``-inf``/``-nan``
#: (so that the number type can refuse them by name).
_NUMBER = re.compile(
    r"^-(?:(?:\d[\d_]*(?:\.[\d_]*)?|\.\d[\d_]*)(?:[eE][-+]?\d+)?|inf(?:inity)?|nan)$", re.IGNORECASE
)


class _Formatter(argparse.HelpFormatter):
    """Shows a space-separated metavar of a fixed-count argument as one name per value."""

    def _metavar_formatter(
        self, action: argparse.Action, default_metavar: str
    ) -> Callable[[int], tuple[str, ...]]:
        mv = action.metavar
        if isinstance(mv, str) and isinstance(action.nargs, int) and len(mv.split()) == action.nargs > 1:
            names = tuple(mv.split())
            return lambda size: names if size == len(names) else (mv,) * size
        return super()._metavar_formatter(action, default_metavar)


class ArgumentParser(argparse.ArgumentParser):
    """argparse, with negative numbers in any notation read as numbers, tuple
    metavars that cannot crash the error path, and one-line errors (exit 2)."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", _Formatter)
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = _NUMBER

    def add_argument(self, *args: Any, **kwargs: Any) -> argparse.Action:
        # argparse joins positional metavars into its "required" message and
        # fails with TypeError on a tuple (armduet ik 0 0 0 0 0); a
        # space-separated string is shown the same way by _Formatter.
        if isinstance(kwargs.get("metavar"), tuple):
            kwargs["metavar"] = " ".join(kwargs["metavar"])
        return super().add_argument(*args, **kwargs)

    def error(self, message: str) -> Any:
        self.exit(2, f"{self.prog}: error: {' '.join(message.split())} (see '{self.prog} --help')\n")


def number(
    unit: str = "", lo: float | None = None, hi: float | None = None, lo_open: bool = False
) -> Callable[[str], float]:
    """An argparse ``type``: a finite number within the bounds; the message names the value and the bound."""

    def parse(text: str) -> float:
        try:
            x = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
        try:
            return inputs.number(x, "value", unit=unit, lo=lo, hi=hi, lo_open=lo_open)
        except armduet.Error as err:
            raise argparse.ArgumentTypeError(str(err).removeprefix("value: ")) from None

    parse.__name__ = "number"
    return parse


def flag(text: str) -> int:
    """An argparse ``type``: a configuration flag, +1 or -1."""
    if text.strip() not in ("1", "+1", "-1"):
        raise argparse.ArgumentTypeError(f"a configuration flag is +1 or -1, got {text!r}")
    return int(text)


#: A finite number (poses are checked for their bounds as a whole by :func:`pose_rad`).
FINITE = number()

#: Six numbers: a hand pose in metres and degrees.
POSE_ARGS: dict[str, Any] = {"nargs": 6, "type": FINITE, "metavar": ("X", "Y", "Z", "ALPHA", "BETA", "GAMMA")}

#: Payload mass (kg).
PAYLOAD = number("kg", 0.0, inputs.MAX_PAYLOAD_KG)
#: Servo period (s): positive, at most 1 s (the core refuses below 0.1 ms, with the bound).
PERIOD = number("s", 0.0, inputs.MAX_PERIOD_S, lo_open=True)


def pose_rad(values: list[float], name: str = "pose") -> np.ndarray:
    """A command-line pose (m, deg) as (x, y, z, alpha, beta, gamma) in m and rad,
    within the bounds of :mod:`armduet.inputs`."""
    return inputs.pose(list(values), name, degrees=True)


def add_plan_options(p: argparse.ArgumentParser) -> None:
    """The planner's options, shared by ``line`` and others."""
    p.add_argument("--period", type=PERIOD, default=0.01, help="servo period T in seconds (default 0.01)")
    p.add_argument(
        "--method",
        choices=["optimal", "thesis"],
        default="optimal",
        help="optimal: fewest periods (default); thesis: Chapter 3's FW/BW/BR/MFW/ESLT",
    )
    p.add_argument(
        "--limits", metavar="TOML", help="limits file (see docs/api.md); default: Table 6.2, torque off"
    )
    p.add_argument("--torque", action="store_true", help="apply the robot's torque envelope (eq. 3.23)")
    p.add_argument(
        "--payload", type=PAYLOAD, default=0.0, metavar="KG", help="point mass at the hand origin (kg)"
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
        type=flag,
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


def moving_and_other(cell: Any, moving: str | None, other: str | None) -> tuple[str, str]:
    """The robots a map is drawn for (``--moving``, ``--other``): each must be a
    robot of the scenario, and they must differ."""
    names = [r.name for r in cell.robots]
    for option, name in (("--moving", moving), ("--other", other)):
        if name is not None and name not in names:
            raise armduet.InvalidInputError(f"{option} {name!r}: no such robot; the robots are {names}")
    mv = moving or names[0]
    rest = [n for n in names if n != mv]
    ot = other or (rest[0] if rest else None)
    if ot is None or ot == mv:
        raise armduet.InvalidInputError(
            f"--moving {mv!r} and --other {ot!r}: a map needs two different robots; the robots are {names}"
        )
    return mv, ot
