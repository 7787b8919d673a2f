"""Joint bounds for planning and checking: Table 6.2, an arm's own, or a TOML file."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from armduet import _core, inputs, readers
from armduet._core import Arm
from armduet.errors import LimitsError
from armduet.inputs import boundary


def _positive(x: Any) -> bool:
    """Whether ``x`` is a finite positive number (ints too large for a float are not)."""
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, (int, float, np.integer, np.floating)):
        return False
    try:
        return math.isfinite(float(x)) and x > 0
    except OverflowError:
        return False


@dataclass(frozen=True)
class Limits:
    """Joint smoothness bounds VB, AB, JB (eqs. 3.9-3.11) in rad/s, rad/s^2,
    rad/s^3, whether the robot's torque envelope (eq. 3.23) applies, and
    optional hand speed limits (m/s, rad/s)."""

    velocity: NDArray[np.float64]
    acceleration: NDArray[np.float64]
    jerk: NDArray[np.float64]
    torque: bool = False
    hand_speed: float | None = None
    hand_angular_speed: float | None = None

    def __post_init__(self) -> None:
        for name in ("velocity", "acceleration", "jerk"):
            raw = getattr(self, name)
            try:
                value = np.array(raw, dtype=float)
            except (TypeError, ValueError, OverflowError):
                raise LimitsError(f"limits.{name} must be 6 numbers, got {inputs.shown(raw)}") from None
            if value.shape != (6,):
                raise LimitsError(f"limits.{name} must have 6 entries, got shape {value.shape}")
            for i, v in enumerate(value):
                if not (math.isfinite(v) and v > 0):
                    raise LimitsError(f"limits.{name}[{i + 1}] must be finite and positive, got {v}")
            object.__setattr__(self, name, value)
        if not isinstance(self.torque, (bool, np.bool_)):
            raise LimitsError(f"limits.torque must be True or False, got {inputs.shown(self.torque)}")
        object.__setattr__(self, "torque", bool(self.torque))
        for name in ("hand_speed", "hand_angular_speed"):
            v = getattr(self, name)
            if v is not None:
                if not _positive(v):
                    raise LimitsError(f"limits.{name} must be positive, got {inputs.shown(v)}")
                object.__setattr__(self, name, float(v))

    @classmethod
    def table_6_2(cls, torque: bool = False) -> Limits:
        """The thesis's Table 6.2 bounds (VB 100, 95, 100, 150, 130, 110 deg/s;
        AB 45, 40, 75, 70, 90, 80 deg/s^2; JB 700, 500, 2100, 4000, 2100, 8100 deg/s^3)."""
        v, a, j = _core.table_6_2()
        return cls(np.array(v), np.array(a), np.array(j), torque=torque)

    @classmethod
    def of_arm(cls, robot: Arm, torque: bool = False) -> Limits:
        """The smoothness bounds an arm's data give (``robot.smoothness_limits``);
        the PUMA 560's are the thesis's Table 6.2."""
        data = robot.smoothness_limits
        if data is None:
            if robot.family == "puma560":
                return cls.table_6_2(torque=torque)
            raise LimitsError(
                f"{robot.key}: the arm's description gives no acceleration and jerk bounds; give limits explicitly"
            )
        return cls(
            np.asarray(data["velocity"]),
            np.asarray(data["acceleration"]),
            np.asarray(data["jerk"]),
            torque=torque,
        )

    @classmethod
    @boundary
    def from_file(cls, path: str | Path) -> Limits:
        """Reads a TOML limits file. Every key is required except the hand speed limits:

        .. code-block:: toml

            units = "deg"          # "deg" (deg/s, deg/s^2, deg/s^3) or "rad"
            velocity = [100, 95, 100, 150, 130, 110]
            acceleration = [45, 40, 75, 70, 90, 80]
            jerk = [700, 500, 2100, 4000, 2100, 8100]
            torque = false         # apply the robot's torque envelope
            hand_speed = 0.5       # optional, m/s
            hand_angular_speed = 1 # optional, rad/s (deg/s when units = "deg")
        """
        return cls.from_mapping(readers.read_toml(path, LimitsError, "limits"), source=str(path))

    @classmethod
    @boundary
    def from_mapping(cls, data: dict[str, Any], source: str = "limits") -> Limits:
        """Limits from a mapping with the keys of :meth:`from_file`."""
        if not isinstance(data, dict):
            raise LimitsError(
                f"{source}: must be a table of limits (keys units, velocity, ...), got {inputs.shown(data)}"
            )
        known = {"units", "velocity", "acceleration", "jerk", "torque", "hand_speed", "hand_angular_speed"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise LimitsError(f"{source}: unknown key(s) {unknown}; expected {sorted(known)}")
        for key in ("units", "velocity", "acceleration", "jerk", "torque"):
            if key not in data:
                raise LimitsError(f"{source}: missing key {key!r}")
        units = data["units"]
        if not isinstance(units, str) or units not in ("deg", "rad"):
            raise LimitsError(f"{source}: units must be 'deg' or 'rad', got {units!r}")
        scale = math.pi / 180 if units == "deg" else 1.0
        values = {}
        for key in ("velocity", "acceleration", "jerk"):
            v = data[key]
            if (
                not isinstance(v, list)
                or len(v) != 6
                or not all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
            ):
                raise LimitsError(f"{source}: {key} must be a list of 6 numbers, got {v!r}")
            for i, x in enumerate(v):
                if not _positive(x):
                    raise LimitsError(f"{source}: {key}[{i + 1}] must be positive, got {inputs.shown(x)}")
            values[key] = np.array(v, dtype=float) * scale
        if not isinstance(data["torque"], bool):
            raise LimitsError(f"{source}: torque must be true or false, got {data['torque']!r}")
        hand = data.get("hand_speed")
        hand_w = data.get("hand_angular_speed")
        for key, v in (("hand_speed", hand), ("hand_angular_speed", hand_w)):
            if v is not None and not _positive(v):
                raise LimitsError(f"{source}: {key} must be a positive number, got {v!r}")
        return cls(
            values["velocity"],
            values["acceleration"],
            values["jerk"],
            torque=data["torque"],
            hand_speed=None if hand is None else float(hand),
            hand_angular_speed=None if hand_w is None else float(hand_w) * scale,
        )

    def to_dict(self) -> dict[str, Any]:
        """SI values, for summaries."""
        return {
            "units": "rad",
            "velocity": self.velocity.tolist(),
            "acceleration": self.acceleration.tolist(),
            "jerk": self.jerk.tolist(),
            "torque": self.torque,
            "hand_speed": self.hand_speed,
            "hand_angular_speed": self.hand_angular_speed,
        }
