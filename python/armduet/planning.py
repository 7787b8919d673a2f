"""Straight-line trajectory planning: limits, ``plan_line``, ``plan_path``, the
trajectory file format, and the independent check.

Units: SI and radians throughout (m, rad, s). Poses are given as
``(x, y, z, alpha, beta, gamma)`` (m, rad), or as 4x4 homogeneous matrices,
whose Euler angles are then extracted by :func:`armduet.euler_from_rotation`.
With the thesis's Euler interpolation (eq. 3.2) the Euler triple matters, not
only the rotation: give the 6-vector to control it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet import _core, inputs, readers
from armduet._core import Arm, Payload, euler_from_rotation
from armduet.inputs import boundary
from armduet.limits import Limits
from armduet.trajectory import Trajectory

Method = Literal["optimal", "thesis"]
RelaxationKind = Literal["stop", "spline", "printed"]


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
        raise _core.InvalidInputError(f"tuning: must be a dict of tuning values, got {inputs.shown(tuning)}")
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
                raise _core.ParameterError(f"{where}: must be True or False, got {inputs.shown(v)}")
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
            f"flags: must be (ARM, ELBOW, WRIST), each +1 or -1, got {inputs.shown(flags)}"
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
        raise _core.InvalidInputError(
            f"limits: must be an armduet.Limits or None, got {inputs.shown(limits)}"
        )
    if payload is not None and not isinstance(payload, Payload):
        raise _core.InvalidInputError(
            f"payload: must be an armduet.Payload or None, got {inputs.shown(payload)}"
        )
    inputs.choice(orientation, "orientation", ("euler", "slerp"))
    inputs.choice(method, "method", ("optimal", "thesis"))
    inputs.choice(relaxation, "relaxation", ("stop", "spline", "printed"))
    return period, Limits.table_6_2() if limits is None else limits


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
            f"poses: must be a list of at least 2 poses (start and end), got {inputs.shown(poses)}"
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
                f"off_path: must be {len(q)} booleans (one per set point), got {inputs.shown(off_path)}"
            )
        off_path = [bool(x) for x in off_path]
    if not isinstance(rest_after, (bool, np.bool_)):
        raise _core.InvalidInputError(f"rest_after: must be True or False, got {inputs.shown(rest_after)}")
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
