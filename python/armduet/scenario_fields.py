"""Reading one value of a scenario file: a required key, a bounded number,
a vector, a pose (m and deg in the file, m and rad returned), a dwell on the
servo grid, a table, and the allowed keys of a table. Every error is a
:class:`armduet.ScenarioError` naming where in the file the value is."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

from armduet import inputs
from armduet.errors import ScenarioError


def need_key(table: dict[str, Any], key: str, where: str) -> Any:
    read_table(table, where)
    if key not in table:
        raise ScenarioError(f"{where}: missing key {key!r}")
    return table[key]


def read_number(
    value: Any,
    where: str,
    positive: bool = False,
    nonneg: bool = False,
    hi: float | None = None,
    lo: float | None = None,
) -> float:
    """A finite number; ``hi``/``lo`` are the documented bounds of :mod:`armduet.inputs`."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{where}: must be a number, got {inputs.shown(value)}")
    try:
        x = float(value)
    except OverflowError:
        raise ScenarioError(
            f"{where}: must be a number, got an integer of {len(str(value))} digits"
        ) from None
    if not math.isfinite(x):
        raise ScenarioError(f"{where}: must be a number, got {value!r}")
    if positive and not x > 0:
        raise ScenarioError(f"{where}: must be positive, got {value!r}")
    if nonneg and x < 0:
        raise ScenarioError(f"{where}: must be >= 0, got {value!r}")
    if hi is not None and x > hi:
        raise ScenarioError(f"{where}: must be at most {hi:g}, got {value!r}")
    if lo is not None and x < lo:
        raise ScenarioError(f"{where}: must be at least {lo:g}, got {value!r}")
    return x


def read_vector(value: Any, n: int, where: str, bound: float | None = None) -> NDArray[np.float64]:
    if not isinstance(value, list) or len(value) != n:
        raise ScenarioError(f"{where}: must be a list of {n} numbers, got {inputs.shown(value)}")
    lo = None if bound is None else -bound
    return np.array([read_number(v, f"{where}[{i}]", hi=bound, lo=lo) for i, v in enumerate(value)])


def read_pose(value: Any, where: str) -> NDArray[np.float64]:
    label = where + " (x, y, z in m; alpha, beta, gamma in deg)"
    v = read_vector(value, 6, label)
    for i in range(6):
        bound = inputs.MAX_POSITION_M if i < 3 else inputs.MAX_ANGLE_DEG
        read_number(v[i], f"{label}[{i}]", hi=bound, lo=-bound)
    return np.concatenate([v[:3], np.radians(v[3:])])


def read_dwell(value: Any, period: float, where: str) -> float:
    """A dwell (s, >= 0) that is a whole number of servo periods."""
    d = read_number(value, where, nonneg=True, hi=inputs.MAX_TIME_S)
    n = round(d / period)
    if abs(n * period - d) > 1e-9 * max(1.0, d):
        raise ScenarioError(f"{where}: must be a whole number of servo periods ({period} s), got {d!r}")
    return n * period


def read_table(value: Any, where: str) -> dict[str, Any]:
    """``value`` if it is a TOML table; an entry of another kind (``scenario = 7``,
    ``robot = [1, 2]``, ``move = [1]``) is refused with what was found."""
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: must be a table, got {inputs.shown(value)}")
    return value


def check_keys(table: dict[str, Any], allowed: set[str], where: str) -> None:
    read_table(table, where)
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ScenarioError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")
