"""The boundary where values enter armduet: numbers, vectors, arrays and robot
names are checked here, once, and a bad one raises a typed :class:`armduet.Error`
naming the input and the value. Scenario files, limits, the command line and
the Python API all call these functions, so one class of bad value is refused
the same way wherever it comes from.

The bounds below are documented in docs/api.md ("Input bounds"). They are wide
(a workcell, not a planet; an hour, not a year) and exist so that a
finite-looking value can never overflow into NaN or infinity further on, or
size an allocation.
"""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np
from numpy.typing import NDArray

from armduet import _core

#: |x|, |y|, |z| of a hand pose or a robot base (m).
MAX_POSITION_M = 100.0
#: |angle| of an Euler angle or a joint angle (deg): ten turns.
MAX_ANGLE_DEG = 3600.0
MAX_ANGLE_RAD = math.radians(MAX_ANGLE_DEG)
#: Times on the workcell clock (start times, deadlines, delays, pick-up time), s: one hour.
MAX_TIME_S = 3600.0
#: Payload mass (kg).
MAX_PAYLOAD_KG = 1000.0
#: Wrist-sphere radii, clearances, detour allowances (m).
MAX_LENGTH_M = 10.0
#: Servo period (s): the core refuses periods below 0.1 ms; a servo period above 1 s is not one.
MIN_PERIOD_S = 1e-4
MAX_PERIOD_S = 1.0
#: Standard deviation of simulated sensor noise (rad, rad/s).
MAX_NOISE = 1.0

#: A robot's name: it becomes a file name (``NAME.csv``), an XML attribute of the
#: MuJoCo world and a label in the report. Letters, digits, ``_``, ``-`` and
#: ``.``, starting with a letter or digit, not ending with ``.``, at most 64
#: characters; not ``_move`` followed by digits at the end (those names are
#: what a robot with several moves writes).
ROBOT_NAME_PATTERN = re.compile(r"[A-Za-z0-9](?:[A-Za-z0-9_.-]{0,62}[A-Za-z0-9_-])?")
_MOVE_SUFFIX = re.compile(r"_move[0-9]+$", re.IGNORECASE)
#: Names that Windows reserves for devices, refused so that outputs can be copied anywhere.
_RESERVED = {"con", "prn", "aux", "nul", *(f"com{i}" for i in range(10)), *(f"lpt{i}" for i in range(10))}


def shown(value: Any) -> str:
    """A refused value as an error message quotes it: its repr, cut at 80 characters."""
    text = repr(value)
    return text if len(text) <= 80 else text[:77] + "..."


def number(
    value: Any,
    name: str,
    *,
    unit: str = "",
    lo: float | None = None,
    hi: float | None = None,
    lo_open: bool = False,
    error: type[Exception] = _core.InvalidInputError,
) -> float:
    """``value`` as a finite float within [lo, hi] (or (lo, hi] with ``lo_open``).

    Accepts Python and numpy numbers, not booleans or strings. ``name`` and
    ``unit`` appear in the message: ``"limits.velocity[2]: must be > 0 rad/s, got -1.0"``."""
    u = f" {unit}" if unit else ""
    pu = f" ({unit})" if unit else ""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise error(f"{name}: must be a number{pu}, got {shown(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise error(
            f"{name}: must be a finite number{pu}, got an integer of {len(str(value))} digits"
        ) from None
    if not math.isfinite(x):
        raise error(f"{name}: must be a finite number{pu}, got {x}")
    if lo is not None and (x <= lo if lo_open else x < lo):
        raise error(f"{name}: must be {'>' if lo_open else '>='} {lo:g}{u}, got {x:g}")
    if hi is not None and x > hi:
        raise error(f"{name}: must be <= {hi:g}{u}, got {x:g}")
    return x


def integer(
    value: Any, name: str, *, lo: int, hi: int, error: type[Exception] = _core.InvalidInputError
) -> int:
    """``value`` as an int within [lo, hi] (Python or numpy integers, not booleans or floats)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise error(f"{name}: must be an integer from {lo} to {hi}, got {shown(value)}")
    if not lo <= int(value) <= hi:
        amount = value if len(str(value)) <= 20 else f"an integer of {len(str(value))} digits"
        raise error(f"{name}: must be an integer from {lo} to {hi}, got {amount}")
    return int(value)


def vector(
    value: Any, n: int, name: str, *, error: type[Exception] = _core.InvalidInputError, **bounds: Any
) -> NDArray[np.float64]:
    """``value`` (a list, tuple or 1-D array of ``n`` numbers) as a float array,
    each entry checked by :func:`number` (``bounds``: unit, lo, hi, lo_open)."""
    if isinstance(value, np.ndarray):
        value = value.tolist() if value.ndim == 1 else value
    if not isinstance(value, (list, tuple)) or len(value) != n:
        raise error(f"{name}: must be a list of {n} numbers, got {shown(value)}")
    return np.array([number(v, f"{name}[{i}]", error=error, **bounds) for i, v in enumerate(value)])


def array(
    value: Any,
    name: str,
    *,
    shapes: tuple[tuple[int | None, ...], ...],
    max_abs: float | None = None,
    error: type[Exception] = _core.InvalidInputError,
) -> NDArray[np.float64]:
    """``value`` as a float array of one of ``shapes`` (``None``: any length),
    every entry finite (and within +-``max_abs``). Strings, objects and ragged
    lists are refused with the name and what was given."""
    if isinstance(value, (str, bytes, dict, set)) or value is None:
        raise error(f"{name}: must be an array of numbers, got {shown(value)}")
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError, OverflowError) as err:
        raise error(f"{name}: must be an array of numbers, got {shown(value)} ({err})") from None
    if not any(len(s) == a.ndim and all(d is None or d == m for d, m in zip(s, a.shape)) for s in shapes):
        want = " or ".join("(" + ", ".join("N" if d is None else str(d) for d in s) + ")" for s in shapes)
        raise error(f"{name}: must have shape {want}, got {a.shape}")
    bad = np.flatnonzero(~np.isfinite(a))
    if bad.size:
        idx = np.unravel_index(bad[0], a.shape)
        raise error(f"{name}{list(map(int, idx))}: must be finite, got {a[idx]}")
    if max_abs is not None:
        over = np.flatnonzero(np.abs(a) > max_abs)
        if over.size:
            idx = np.unravel_index(over[0], a.shape)
            raise error(f"{name}{list(map(int, idx))}: must lie within +-{max_abs:g}, got {a[idx]:g}")
    return a


def choice(
    value: Any, name: str, options: tuple[str, ...], error: type[Exception] = _core.InvalidInputError
) -> str:
    """``value`` if it is one of the strings ``options``."""
    if not isinstance(value, str) or value not in options:
        raise error(f"{name}: must be one of {', '.join(repr(o) for o in options)}, got {shown(value)}")
    return value


def robot_name(value: Any, where: str, error: type[Exception] = _core.InvalidInputError) -> str:
    """``value`` if it is a safe robot name (:data:`ROBOT_NAME_PATTERN`)."""
    if not isinstance(value, str) or not ROBOT_NAME_PATTERN.fullmatch(value):
        raise error(
            f"{where}: a robot name must be 1 to 64 letters, digits, '_', '-' or '.', starting with a letter "
            f"or digit and not ending with '.', got {shown(value)}"
        )
    if _MOVE_SUFFIX.search(value):
        raise error(
            f"{where}: a robot name must not end in '_move' and digits (the files of a robot with several "
            f"moves are named so), got {value!r}"
        )
    if value.split(".")[0].lower() in _RESERVED:
        raise error(f"{where}: {value!r} is a reserved device name on Windows; choose another robot name")
    return value


def unique_names(names: list[str], where: str, error: type[Exception] = _core.InvalidInputError) -> None:
    """Refuses two names that would give the same file name (compared without case,
    since macOS and Windows file systems ignore it)."""
    seen: dict[str, str] = {}
    for n in names:
        key = n.casefold()
        if key in seen:
            raise error(
                f"{where}: robot names {seen[key]!r} and {n!r} would write the same files; names must differ "
                "by more than letter case"
            )
        seen[key] = n


def pose(
    value: Any, name: str, *, degrees: bool, error: type[Exception] = _core.InvalidInputError
) -> NDArray[np.float64]:
    """A pose (x, y, z, alpha, beta, gamma): metres, then degrees (``degrees``)
    or radians; returned in m and rad. Positions within +-:data:`MAX_POSITION_M`,
    angles within +-:data:`MAX_ANGLE_DEG`."""
    if isinstance(value, np.ndarray):
        value = value.tolist() if value.ndim == 1 else value
    if not isinstance(value, (list, tuple)) or len(value) != 6:
        unit = "deg" if degrees else "rad"
        raise error(
            f"{name}: must be 6 numbers (x, y, z in m; alpha, beta, gamma in {unit}), got {shown(value)}"
        )
    xyz = [
        number(v, f"{name}[{i}]", unit="m", lo=-MAX_POSITION_M, hi=MAX_POSITION_M, error=error)
        for i, v in enumerate(value[:3])
    ]
    lim = MAX_ANGLE_DEG if degrees else MAX_ANGLE_RAD
    ang = [
        number(v, f"{name}[{i + 3}]", unit="deg" if degrees else "rad", lo=-lim, hi=lim, error=error)
        for i, v in enumerate(value[3:])
    ]
    return np.array(xyz + (np.radians(ang).tolist() if degrees else ang))


#: Python exceptions that mean "this input was not what the function takes"
#: when they escape a public function; :func:`boundary` turns them into
#: :class:`armduet.InvalidInputError` naming the function.
_STRAY = (
    TypeError,
    ValueError,
    OverflowError,
    KeyError,
    IndexError,
    AttributeError,
    UnicodeError,
    RecursionError,
    MemoryError,
    OSError,
)


def boundary(fn: Any) -> Any:
    """Decorator for a public function: every exception it lets out is an
    :class:`armduet.Error`. Inputs are validated explicitly inside (with the
    key and value named); this is the safety net behind that validation, so
    that a case nobody thought of still gives a typed error naming the
    function, not a traceback. A Rust panic that crosses the binding (a
    ``PanicException``, which is not an ``Exception``) becomes an
    :class:`armduet.Error` too."""
    import functools

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except _core.Error:
            raise
        except _STRAY as err:
            raise _core.InvalidInputError(
                f"{fn.__qualname__}: bad input ({type(err).__name__}: {err})"
            ) from err
        except BaseException as err:
            if type(err).__name__ == "PanicException":
                raise _core.Error(
                    f"{fn.__qualname__}: internal error in the core (Rust panic: {err})"
                ) from err
            raise

    return wrapper
