"""Straight-line trajectory planning: limits, ``plan_line``, ``plan_path``, the
trajectory file format, and the independent check.

Units: SI and radians throughout (m, rad, s). Poses are given as
``(x, y, z, alpha, beta, gamma)`` (m, rad), or as 4x4 homogeneous matrices,
whose Euler angles are then extracted by :func:`armduet.euler_from_rotation`.
With the thesis's Euler interpolation (eq. 3.2) the Euler triple matters, not
only the rotation: give the 6-vector to control it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet import _core, inputs, outputs, readers
from armduet._core import Arm, Payload, euler_from_rotation
from armduet.errors import LimitsError
from armduet.inputs import boundary
from armduet.readers import read_toml  # noqa: F401  (the TOML reader's old home)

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
                raise LimitsError(f"limits.{name} must be 6 numbers, got {inputs._fmt(raw)}") from None
            if value.shape != (6,):
                raise LimitsError(f"limits.{name} must have 6 entries, got shape {value.shape}")
            for i, v in enumerate(value):
                if not (math.isfinite(v) and v > 0):
                    raise LimitsError(f"limits.{name}[{i + 1}] must be finite and positive, got {v}")
            object.__setattr__(self, name, value)
        if not isinstance(self.torque, (bool, np.bool_)):
            raise LimitsError(f"limits.torque must be True or False, got {inputs._fmt(self.torque)}")
        object.__setattr__(self, "torque", bool(self.torque))
        for name in ("hand_speed", "hand_angular_speed"):
            v = getattr(self, name)
            if v is not None:
                if not _positive(v):
                    raise LimitsError(f"limits.{name} must be positive, got {inputs._fmt(v)}")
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
                f"{source}: must be a table of limits (keys units, velocity, ...), got {inputs._fmt(data)}"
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
                    raise LimitsError(f"{source}: {key}[{i + 1}] must be positive, got {inputs._fmt(x)}")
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


def as_waypoint(pose: ArrayLike, name: str = "pose") -> NDArray[np.float64]:
    """(x, y, z, alpha, beta, gamma) in m and rad from a 6-vector or a 4x4 pose
    (positions within +-100 m, angles within +-3600 deg: :mod:`armduet.inputs`)."""
    a = inputs.array(pose, name, shapes=((6,), (4, 4)))
    if a.shape == (4, 4):
        a = np.concatenate([a[:3, 3], euler_from_rotation(a[:3, :3])])
    return inputs.pose(a, name, degrees=False)


#: The planner's tuning keys (see :func:`plan_line`) and what each must be.
_TUNING_FLOATS = ("rho1_fw", "rho2_fw", "rho1_mfw", "rho2_mfw", "delta1", "delta2", "kd")


def _tuning(tuning: Any) -> dict[str, Any]:
    """The ``tuning`` mapping checked key by key: unknown keys, wrong kinds and
    integers that do not fit the core's are refused with the key named."""
    if tuning is None:
        return {}
    if not isinstance(tuning, dict):
        raise _core.InvalidInputError(f"tuning: must be a dict of tuning values, got {inputs._fmt(tuning)}")
    known = (*_TUNING_FLOATS, "max_bisections", "strict_estimate", "max_periods")
    out: dict[str, Any] = {}
    for key, v in tuning.items():
        where = f"tuning[{key!r}]"
        if key in _TUNING_FLOATS:
            out[key] = inputs.number(v, where, lo=-1e6, hi=1e6, error=_core.ParameterError)
        elif key == "max_bisections":
            # 64 halvings take a bracket below a double's resolution of its estimate.
            out[key] = inputs.integer(v, where, lo=1, hi=64, error=_core.ParameterError)
        elif key == "max_periods":
            out[key] = inputs.integer(v, where, lo=1, hi=2**32, error=_core.ParameterError)
        elif key == "strict_estimate":
            if not isinstance(v, (bool, np.bool_)):
                raise _core.ParameterError(f"{where}: must be True or False, got {inputs._fmt(v)}")
            out[key] = bool(v)
        else:
            raise _core.ParameterError(f"tuning: unknown key {key!r}; known: {', '.join(known)}")
    return out


def _flags(flags: Any) -> tuple[int, int, int] | None:
    if flags is None:
        return None
    if (
        not isinstance(flags, (list, tuple, np.ndarray))
        or len(flags) != 3
        or any(isinstance(f, (bool, np.bool_)) or f not in (1, -1) for f in flags)
    ):
        raise _core.InvalidInputError(
            f"flags: must be (ARM, ELBOW, WRIST), each +1 or -1, got {inputs._fmt(flags)}"
        )
    return (int(flags[0]), int(flags[1]), int(flags[2]))


def _options(
    period: Any,
    limits: Any,
    payload: Any,
    orientation: Any,
    *,
    method: Any = "optimal",
    relaxation: Any = "stop",
) -> tuple[float, Limits]:
    """The options every planning and checking function shares, checked once."""
    period = inputs.number(
        period, "period", unit="s", lo=0.0, lo_open=True, hi=inputs.MAX_PERIOD_S, error=_core.ParameterError
    )
    if limits is not None and not isinstance(limits, Limits):
        raise _core.InvalidInputError(f"limits: must be an armduet.Limits or None, got {inputs._fmt(limits)}")
    if payload is not None and not isinstance(payload, Payload):
        raise _core.InvalidInputError(
            f"payload: must be an armduet.Payload or None, got {inputs._fmt(payload)}"
        )
    inputs.choice(orientation, "orientation", ("euler", "slerp"))
    inputs.choice(method, "method", ("optimal", "thesis"))
    inputs.choice(relaxation, "relaxation", ("stop", "spline", "printed"))
    return period, Limits.table_6_2() if limits is None else limits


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
        ``<path>.json`` with the units of every column and the inputs. Each
        file is written atomically (:mod:`armduet.outputs`); a NaN or infinite
        value raises :class:`armduet.OutputError` naming it, and nothing is written."""
        path = Path(path)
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
        columns = [c for c, _ in CSV_COLUMNS]
        outputs.check_finite(str(path), columns, numeric)
        sidecar_text = outputs.json_text(
            {"columns": dict(CSV_COLUMNS), "inputs": self.inputs()}, f"{path}.json"
        )
        outputs.write_csv(
            path,
            columns,
            (
                [f"{int(row[0])}", *row[1:].tolist(), phase, int(seg)]
                for row, phase, seg in zip(numeric, self.phase, self.segment)
            ),
        )
        outputs.write_text(path.with_name(path.name + ".json"), sidecar_text)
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
    period, limits = _options(period, limits, payload, orientation, method=method, relaxation=relaxation)
    flags = _flags(flags)
    if q_start is not None:
        q_start = inputs.array(q_start, "q_start", shapes=((6,),), max_abs=inputs.MAX_ANGLE_RAD)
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
        q_start=q_start,
        hand_speed=limits.hand_speed,
        hand_angular_speed=limits.hand_angular_speed,
        **_tuning(tuning),
    )
    return Trajectory(native, waypoints, limits, orientation, payload, robot.name, method, relaxation)


@boundary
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
    ``ParameterError``, and ``InfeasibleError``/``PathError`` (see docs/api.md).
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


@boundary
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
    if isinstance(poses, np.ndarray) and poses.ndim >= 2:
        poses = list(poses)
    if not isinstance(poses, (list, tuple)) or len(poses) < 2:
        raise _core.InvalidInputError(
            f"poses: must be a list of at least 2 poses (start and end), got {inputs._fmt(poses)}"
        )
    waypoints = np.vstack([as_waypoint(p, f"poses[{i}]") for i, p in enumerate(poses)])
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


@boundary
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
    period, limits = _options(period, limits, payload, orientation)
    q = inputs.array(q, "q", shapes=((None, 6),), max_abs=inputs.MAX_ANGLE_RAD)
    if len(q) == 0:
        raise _core.InvalidInputError("q: no set points")
    if waypoints is not None:
        waypoints = inputs.array(waypoints, "waypoints", shapes=((None, 6),))
        if len(waypoints) < 2:
            raise _core.InvalidInputError(f"waypoints: at least 2 poses, got {len(waypoints)}")
        waypoints = np.array(
            [inputs.pose(w, f"waypoints[{i}]", degrees=False) for i, w in enumerate(waypoints)]
        )
    if off_path is not None:
        if isinstance(off_path, (str, bytes)) or not hasattr(off_path, "__len__") or len(off_path) != len(q):
            raise _core.InvalidInputError(
                f"off_path: must be {len(q)} booleans (one per set point), got {inputs._fmt(off_path)}"
            )
        off_path = [bool(x) for x in off_path]
    if not isinstance(rest_after, (bool, np.bool_)):
        raise _core.InvalidInputError(f"rest_after: must be True or False, got {inputs._fmt(rest_after)}")
    return _core.verify_trajectory(
        robot,
        q,
        period=period,
        velocity=limits.velocity,
        acceleration=limits.acceleration,
        jerk=limits.jerk,
        waypoints=waypoints,
        orientation=orientation,
        torque=limits.torque,
        payload=payload,
        off_path=off_path,
        rest_after=bool(rest_after),
        hand_speed=limits.hand_speed,
        hand_angular_speed=limits.hand_angular_speed,
    )


@boundary
def read_csv(path: str | Path) -> dict[str, Any]:
    """Reads a trajectory CSV written by :meth:`Trajectory.to_csv`: the q
    columns (N, 6), the times, the phases, and the sidecar's inputs if present.
    A damaged file or sidecar raises :class:`armduet.InputFileError` naming the
    line, column or key (:mod:`armduet.readers`)."""
    return readers.read_trajectory_csv(path)
