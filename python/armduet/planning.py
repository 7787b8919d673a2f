"""Straight-line trajectory planning: limits, ``plan_line``, ``plan_path``, the
trajectory file format, and the independent check.

Units: SI and radians throughout (m, rad, s). Poses are given as
``(x, y, z, alpha, beta, gamma)`` (m, rad), or as 4x4 homogeneous matrices,
whose Euler angles are then extracted by :func:`armduet.euler_from_rotation`.
With the thesis's Euler interpolation (eq. 3.2) the Euler triple matters, not
only the rotation: give the 6-vector to control it.
"""

from __future__ import annotations

import csv
import json
import math
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet import _core
from armduet._core import Arm, Payload, euler_from_rotation
from armduet.errors import LimitsError

Method = Literal["optimal", "thesis"]
RelaxationKind = Literal["stop", "spline", "printed"]

#: Column names of the trajectory CSV, in order, with their units.
CSV_COLUMNS: list[tuple[str, str]] = (
    [("k", "1"), ("t", "s"), ("lambda", "1"), ("length", "m")]
    + [(n, "m") for n in ("px", "py", "pz")]
    + [(n, "rad") for n in ("alpha", "beta", "gamma")]
    + [(n, "m/s") for n in ("vx", "vy", "vz")]
    + [(n, "rad/s") for n in ("wx", "wy", "wz")]
    + [(n, "m/s^2") for n in ("vdx", "vdy", "vdz")]
    + [(n, "rad/s^2") for n in ("wdx", "wdy", "wdz")]
    + [(f"q{i}", "rad") for i in range(1, 7)]
    + [(f"qd{i}", "rad/s") for i in range(1, 7)]
    + [(f"qdd{i}", "rad/s^2") for i in range(1, 7)]
    + [(f"jerk{i}", "rad/s^3") for i in range(1, 7)]
    + [(f"tau{i}", "N m") for i in range(1, 7)]
    + [("phase", "acceleration|deceleration|relaxation|dwell"), ("segment", "1")]
)


def read_toml(path: Path, error: type[Exception], what: str) -> dict[str, Any]:
    """The parsed TOML file at ``path``; a missing file or bad TOML raises
    ``error`` with the path (``what`` names the kind of file)."""
    try:
        return tomllib.loads(path.read_text())
    except FileNotFoundError:
        raise error(f"{path}: no such {what} file") from None
    except tomllib.TOMLDecodeError as err:
        raise error(f"{path}: not valid TOML: {err}") from None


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
            value = np.asarray(getattr(self, name), dtype=float)
            if value.shape != (6,):
                raise LimitsError(f"limits.{name} must have 6 entries, got shape {value.shape}")
            for i, v in enumerate(value):
                if not (math.isfinite(v) and v > 0):
                    raise LimitsError(f"limits.{name}[{i + 1}] must be finite and positive, got {v}")
            object.__setattr__(self, name, value)
        for name in ("hand_speed", "hand_angular_speed"):
            v = getattr(self, name)
            if v is not None and not (math.isfinite(v) and v > 0):
                raise LimitsError(f"limits.{name} must be positive, got {v}")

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
        path = Path(path)
        return cls.from_mapping(read_toml(path, LimitsError, "limits"), source=str(path))

    @classmethod
    def from_mapping(cls, data: dict[str, Any], source: str = "limits") -> Limits:
        """Limits from a mapping with the keys of :meth:`from_file`."""
        known = {"units", "velocity", "acceleration", "jerk", "torque", "hand_speed", "hand_angular_speed"}
        unknown = sorted(set(data) - known)
        if unknown:
            raise LimitsError(f"{source}: unknown key(s) {unknown}; expected {sorted(known)}")
        for key in ("units", "velocity", "acceleration", "jerk", "torque"):
            if key not in data:
                raise LimitsError(f"{source}: missing key {key!r}")
        units = data["units"]
        if units not in ("deg", "rad"):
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
                if not (math.isfinite(x) and x > 0):
                    raise LimitsError(f"{source}: {key}[{i + 1}] must be positive, got {x}")
            values[key] = np.array(v, dtype=float) * scale
        if not isinstance(data["torque"], bool):
            raise LimitsError(f"{source}: torque must be true or false, got {data['torque']!r}")
        hand = data.get("hand_speed")
        hand_w = data.get("hand_angular_speed")
        for key, v in (("hand_speed", hand), ("hand_angular_speed", hand_w)):
            if v is not None and (not isinstance(v, (int, float)) or isinstance(v, bool) or not v > 0):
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


def as_waypoint(pose: ArrayLike) -> NDArray[np.float64]:
    """(x, y, z, alpha, beta, gamma) in m and rad from a 6-vector or a 4x4 pose."""
    a = np.asarray(pose, dtype=float)
    if a.shape == (6,):
        return a
    if a.shape == (4, 4):
        return np.concatenate([a[:3, 3], euler_from_rotation(a[:3, :3])])
    raise _core.InvalidInputError(
        f"a pose must be (x, y, z, alpha, beta, gamma) or a 4x4 matrix, got shape {a.shape}"
    )


@dataclass
class Trajectory:
    """Set points at every servo instant k = 0 .. N-1 (arrays of N rows), SI units.

    Attributes mirror the CSV columns: ``k``, ``t`` (s), ``lam`` (lambda on the
    set point's segment), ``length`` (traveled length, m), ``p`` (N, 3) m,
    ``euler`` (N, 3) rad, ``v``/``omega`` (N, 3) m/s, rad/s, ``vdot``/``omegadot``,
    ``q``, ``qd``, ``qdd``, ``jerk``, ``tau`` (N, 6), ``phase`` (list of str).
    """

    native: Any
    waypoints: NDArray[np.float64]
    limits: Limits
    orientation: str = "euler"
    payload: Payload | None = None
    robot_name: str = "PUMA 560"
    method: str = "optimal"
    relaxation: str = "stop"
    _cache: dict[str, Any] = field(default_factory=dict, repr=False)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("_") or name in ("native",):
            raise AttributeError(name)
        if name in self._cache:
            return self._cache[name]
        value = getattr(self.native, name)
        self._cache[name] = value
        return value

    def __len__(self) -> int:
        return len(self.native)

    def __repr__(self) -> str:
        return repr(self.native)

    @property
    def period(self) -> float:
        """Servo period T (s)."""
        return float(self.native.period)

    @property
    def duration(self) -> float:
        """Duration (s): the last set point's time."""
        return float(self.native.t[-1])

    def summary(self) -> dict[str, Any]:
        """Duration, break points, final-search-point errors (Tables 6.3, 6.4),
        relaxation count, bound use per joint and where each binds, the
        verifier's findings, compute time, and the inputs."""
        s = self.native.summary()
        s["inputs"] = self.inputs()
        return s

    def inputs(self) -> dict[str, Any]:
        """Everything needed to re-check this trajectory independently."""
        return {
            "robot": self.robot_name,
            "waypoints": self.waypoints.tolist(),
            "waypoint_units": "x, y, z in m; alpha, beta, gamma in rad",
            "orientation": self.orientation,
            "period_s": self.period,
            "method": self.method,
            "relaxation": self.relaxation,
            "rest_after": not (self.method == "thesis" and self.relaxation == "printed"),
            "limits": self.limits.to_dict(),
            "payload": None
            if self.payload is None
            else {
                "mass": self.payload.mass,
                "com": self.payload.com.tolist(),
                "inertia": self.payload.inertia.tolist(),
            },
        }

    def to_csv(self, path: str | Path) -> Path:
        """Writes one row per set point (columns :data:`CSV_COLUMNS`, 17
        significant digits so that values read back exactly) and a sidecar
        ``<path>.json`` with the units of every column and the inputs."""
        path = Path(path)
        tmp = path.with_name(path.name + ".tmp")
        blocks = [
            self.k[:, None],
            self.t[:, None],
            self.lam[:, None],
            self.length[:, None],
            self.p,
            self.euler,
            self.v,
            self.omega,
            self.vdot,
            self.omegadot,
            self.q,
            self.qd,
            self.qdd,
            self.jerk,
            self.tau,
        ]
        numeric = np.hstack(blocks)
        with tmp.open("w", newline="") as f:
            w = csv.writer(f)
            w.writerow([c for c, _ in CSV_COLUMNS])
            for row, phase, seg in zip(numeric, self.phase, self.segment):
                w.writerow([f"{int(row[0])}"] + [repr(float(x)) for x in row[1:]] + [phase, int(seg)])
        tmp.replace(path)
        sidecar = path.with_name(path.name + ".json")
        sidecar.write_text(json.dumps({"columns": dict(CSV_COLUMNS), "inputs": self.inputs()}, indent=2))
        return path


def _plan(
    robot: Arm,
    waypoints: NDArray[np.float64],
    *,
    period: float,
    limits: Limits | None,
    method: Method,
    payload: Payload | None,
    orientation: str,
    relaxation: RelaxationKind,
    flags: tuple[int, int, int] | None,
    q_start: ArrayLike | None,
    tuning: dict[str, Any] | None,
) -> Trajectory:
    limits = Limits.table_6_2() if limits is None else limits
    native = _core.plan_path(
        robot,
        waypoints,
        period=period,
        velocity=limits.velocity,
        acceleration=limits.acceleration,
        jerk=limits.jerk,
        torque=limits.torque,
        payload=payload,
        method=method,
        relaxation=relaxation,
        orientation=orientation,
        flags=flags,
        q_start=None if q_start is None else np.asarray(q_start, dtype=float),
        hand_speed=limits.hand_speed,
        hand_angular_speed=limits.hand_angular_speed,
        **(tuning or {}),
    )
    return Trajectory(native, waypoints, limits, orientation, payload, robot.name, method, relaxation)


def plan_line(
    robot: Arm,
    start: ArrayLike,
    end: ArrayLike,
    *,
    period: float = 0.01,
    limits: Limits | None = None,
    method: Method = "optimal",
    payload: Payload | None = None,
    orientation: Literal["euler", "slerp"] = "euler",
    relaxation: RelaxationKind = "stop",
    flags: tuple[int, int, int] | None = None,
    q_start: ArrayLike | None = None,
    tuning: dict[str, Any] | None = None,
) -> Trajectory:
    """Plans a straight line from ``start`` to ``end`` at rest at both ends.

    ``start``/``end``: (x, y, z, alpha, beta, gamma) in m and rad, or 4x4 poses.
    ``period``: servo period T (s). ``limits``: :class:`Limits` (default: Table
    6.2, torque bounds off). ``method``: ``"optimal"`` (fewest periods) or
    ``"thesis"`` (Chapter 3). ``flags`` (ARM, ELBOW, WRIST) or ``q_start`` (rad)
    fix the configuration; by default the fastest branch that stays in range
    is taken. ``relaxation`` (thesis method): ``"stop"``, ``"spline"`` or
    ``"printed"`` (eq. 3.79 as printed; does not end at rest). ``tuning``:
    rho1_fw, rho2_fw, rho1_mfw, rho2_mfw, delta1, delta2, kd, max_bisections,
    strict_estimate, max_periods.

    Raises :class:`armduet.Error` subclasses: ``UnreachableError``,
    ``ParameterError``, and ``InfeasibleError``/``PathError`` (see README).
    """
    return plan_path(
        robot,
        [start, end],
        period=period,
        limits=limits,
        method=method,
        payload=payload,
        orientation=orientation,
        relaxation=relaxation,
        flags=flags,
        q_start=q_start,
        tuning=tuning,
    )


def plan_path(
    robot: Arm,
    poses: ArrayLike,
    *,
    period: float = 0.01,
    limits: Limits | None = None,
    method: Method = "optimal",
    payload: Payload | None = None,
    orientation: Literal["euler", "slerp"] = "euler",
    relaxation: RelaxationKind = "stop",
    flags: tuple[int, int, int] | None = None,
    q_start: ArrayLike | None = None,
    tuning: dict[str, Any] | None = None,
) -> Trajectory:
    """Connected straight lines through ``poses`` with a stop at each corner
    (Section 6.3). Arguments as :func:`plan_line`."""
    waypoints = np.vstack([as_waypoint(p) for p in poses])
    return _plan(
        robot,
        waypoints,
        period=period,
        limits=limits,
        method=method,
        payload=payload,
        orientation=orientation,
        relaxation=relaxation,
        flags=flags,
        q_start=q_start,
        tuning=tuning,
    )


def check(
    robot: Arm,
    q: ArrayLike,
    *,
    period: float,
    limits: Limits | None = None,
    waypoints: ArrayLike | None = None,
    orientation: str = "euler",
    payload: Payload | None = None,
    off_path: ArrayLike | None = None,
    rest_after: bool = True,
) -> dict[str, Any]:
    """The independent verifier on joint vectors ``q`` (N, 6) rad: finite
    differences against VB/AB/JB, torques against the envelope (if
    ``limits.torque``), distance from the path and orientation error (rows
    where ``off_path`` is true are exempt), progress and end points. Returns a
    dict with ``passed`` and every violation (set point, joint, bound, value, limit)."""
    limits = Limits.table_6_2() if limits is None else limits
    return _core.verify_trajectory(
        robot,
        np.asarray(q, dtype=float),
        period=period,
        velocity=limits.velocity,
        acceleration=limits.acceleration,
        jerk=limits.jerk,
        waypoints=None if waypoints is None else np.asarray(waypoints, dtype=float),
        orientation=orientation,
        torque=limits.torque,
        payload=payload,
        off_path=None if off_path is None else [bool(x) for x in off_path],
        rest_after=rest_after,
        hand_speed=limits.hand_speed,
        hand_angular_speed=limits.hand_angular_speed,
    )


def read_csv(path: str | Path) -> dict[str, Any]:
    """Reads a trajectory CSV written by :meth:`Trajectory.to_csv`: the q
    columns (N, 6), the times, the phases, and the sidecar's inputs if present."""
    path = Path(path)
    with path.open(newline="") as f:
        reader = csv.DictReader(f)
        fields = reader.fieldnames or []
        missing = [c for c in ("t", *[f"q{i}" for i in range(1, 7)]) if c not in fields]
        if missing:
            raise _core.InvalidInputError(f"{path}: missing column(s) {missing}")
        rows = list(reader)
    if not rows:
        raise _core.InvalidInputError(f"{path}: no set points")
    try:
        q = np.array([[float(r[f"q{i}"]) for i in range(1, 7)] for r in rows])
        t = np.array([float(r["t"]) for r in rows])
    except ValueError as err:
        raise _core.InvalidInputError(f"{path}: {err}") from None
    sidecar = path.with_name(path.name + ".json")
    inputs = json.loads(sidecar.read_text())["inputs"] if sidecar.exists() else None
    return {
        "q": q,
        "t": t,
        "phase": [r.get("phase", "") for r in rows],
        "inputs": inputs,
    }
