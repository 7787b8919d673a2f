"""Scenario files: the documented TOML schema and its parser.

Every error is a :class:`ScenarioError` naming the file, the key and the value.

Scenario file (TOML)::

    [scenario]
    name = "two PUMAs across a table"
    period = 0.01                       # servo period (s), shared by all robots

    [[robot]]
    name = "robot1"
    model = "puma560"
    base = { position = [0, 0, 0], euler_deg = [0, 0, 0] }   # world frame
    sphere_radius = 0.10                # m, covers links 4-6 and the workpiece
    limits = "table_6_2"                # or a table with the keys of a limits file
    payload_kg = 0.0                    # optional
    method = "optimal"                  # optional: "optimal" or "thesis"
    flags = [1, 1, 1]                   # optional ARM, ELBOW, WRIST
    priority = 1                        # optional: lower yields first (conflict resolution)
    may_retime = true                   # optional: its arrival may be later (cases 1, 2)
    may_change_path = false             # optional: its path may change (cases 2, 3)
    max_start_delay = 0.5               # optional, s: Delta k_allow, the longest wait at the start
    deadline = 3.0                      # optional, s: latest arrival (absolute time)
    may_reduce_speed = true             # optional: Procedure TS may slow it down (false: only waits)
    cycles = 1                          # optional: the list of moves runs this many times (its last
                                        # move must end where its first starts)

    [[robot.move]]                      # one or more straight-line moves, in order
    start = [-0.14, 0.56, 0.39, 0, 90, 90]   # x, y, z (m), alpha, beta, gamma (deg), base frame
    end = [0.0, 0.44, 0.48, 30, 60, 60]
    via = []                            # optional corner poses (connected segments)
    start_time = 0.0                    # optional, s; default: when the previous move ends
    dwell = 0.5                         # optional, s: rest after the move (a pick, a gripper action),
                                        # in whole servo periods

    [resolve]                           # optional: conflict resolution (Section 4.4)
    yield = "priority"                  # "priority" (the lower yields), "auto" (try orders, keep the
                                        # smallest makespan), or a robot's name (it yields to all others)
    max_orders = 32                     # optional: orders the search evaluates above four robots
    clearance = 0.001                   # m of swept margin required beyond touching
    max_segments = 3                    # delta 4 of Procedure TS
    bisections = 6                      # delta 5 of Procedure PM
    detour_allowance = 0.02             # m, via points around a settled robot (Section 4.2)
    windows = [{ t = [0.42, 0.74], length = [0.049, 0.108] }]   # optional assumed collision windows
                                        # (s, m; Section 6.4) for a one-robot scenario
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from armduet.errors import LimitsError, ScenarioError
from armduet.planning import Limits, read_toml
from armduet.workcell import Move, ResolveSettings, Robot, Workcell

__all__ = ["ScenarioError", "builtin_scenarios", "load_scenario", "scenario_from_mapping", "scenario_path"]


def _need(table: dict[str, Any], key: str, where: str) -> Any:
    if key not in table:
        raise ScenarioError(f"{where}: missing key {key!r}")
    return table[key]


def _number(value: Any, where: str, positive: bool = False, nonneg: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ScenarioError(f"{where}: must be a number, got {value!r}")
    if positive and not value > 0:
        raise ScenarioError(f"{where}: must be positive, got {value!r}")
    if nonneg and value < 0:
        raise ScenarioError(f"{where}: must be >= 0, got {value!r}")
    return float(value)


def _vector(value: Any, n: int, where: str) -> NDArray[np.float64]:
    if not isinstance(value, list) or len(value) != n:
        raise ScenarioError(f"{where}: must be a list of {n} numbers, got {value!r}")
    return np.array([_number(v, f"{where}[{i}]") for i, v in enumerate(value)])


def _pose(value: Any, where: str) -> NDArray[np.float64]:
    v = _vector(value, 6, where + " (x, y, z in m; alpha, beta, gamma in deg)")
    return np.concatenate([v[:3], np.radians(v[3:])])


def _dwell(value: Any, period: float, where: str) -> float:
    """A dwell (s, >= 0) that is a whole number of servo periods."""
    d = _number(value, where, nonneg=True)
    n = round(d / period)
    if abs(n * period - d) > 1e-9 * max(1.0, d):
        raise ScenarioError(f"{where}: must be a whole number of servo periods ({period} s), got {d!r}")
    if d > 3600.0:
        raise ScenarioError(f"{where}: must be at most 3600 s (one hour), got {d!r}")
    return n * period


def _check_keys(table: dict[str, Any], allowed: set[str], where: str) -> None:
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise ScenarioError(f"{where}: unknown key(s) {unknown}; allowed: {sorted(allowed)}")


def builtin_scenarios() -> dict[str, Path]:
    """The scenarios shipped with armduet, by name."""
    from importlib import resources

    folder = Path(str(resources.files("armduet") / "scenarios"))
    return {p.stem: p for p in sorted(folder.glob("*.toml"))}


def scenario_path(name_or_path: str | Path) -> Path:
    """A scenario file, or a built-in scenario's file when given its name."""
    p = Path(name_or_path)
    if p.exists():
        return p
    builtin = builtin_scenarios()
    return builtin.get(str(name_or_path), p)


def load_scenario(path: str | Path) -> Workcell:
    """Reads and validates a scenario TOML file (see the module docstring)."""
    path = Path(path)
    return scenario_from_mapping(read_toml(path, ScenarioError, "scenario"), str(path))


def scenario_from_mapping(data: dict[str, Any], source: str = "scenario") -> Workcell:
    """A workcell from a parsed scenario mapping; errors name ``source`` and the key."""
    _check_keys(data, {"scenario", "robot", "resolve", "simulate"}, source)
    sc = _need(data, "scenario", source)
    _check_keys(sc, {"name", "period", "description"}, f"{source}: [scenario]")
    period = _number(
        _need(sc, "period", f"{source}: [scenario]"), f"{source}: scenario.period", positive=True
    )
    robots_raw = _need(data, "robot", source)
    if not isinstance(robots_raw, list) or not robots_raw:
        raise ScenarioError(f"{source}: [[robot]] must list at least one robot")
    robots = []
    names: set[str] = set()
    for i, rr in enumerate(robots_raw):
        where = f"{source}: robot[{i}]"
        _check_keys(
            rr,
            {
                "name",
                "model",
                "base",
                "sphere_radius",
                "limits",
                "payload_kg",
                "method",
                "flags",
                "priority",
                "move",
                "may_retime",
                "may_change_path",
                "max_start_delay",
                "deadline",
                "cycles",
                "may_reduce_speed",
            },
            where,
        )
        name = _need(rr, "name", where)
        if not isinstance(name, str) or not name or name in names:
            raise ScenarioError(f"{where}.name: must be a unique non-empty string, got {name!r}")
        names.add(name)
        where = f"{source}: robot {name!r}"
        model = rr.get("model", "puma560")
        if model != "puma560":
            raise ScenarioError(f"{where}.model: only 'puma560' is built in, got {model!r}")
        base = _need(rr, "base", where)
        if not isinstance(base, dict):
            raise ScenarioError(
                f"{where}.base: must be a table with position (m) and euler_deg, got {base!r}"
            )
        _check_keys(base, {"position", "euler_deg"}, f"{where}.base")
        base_p = _vector(_need(base, "position", f"{where}.base"), 3, f"{where}.base.position (m)")
        base_e = np.radians(_vector(_need(base, "euler_deg", f"{where}.base"), 3, f"{where}.base.euler_deg"))
        radius = _number(_need(rr, "sphere_radius", where), f"{where}.sphere_radius (m)", positive=True)
        lim = _need(rr, "limits", where)
        try:
            if lim == "table_6_2":
                limits = Limits.table_6_2()
            elif isinstance(lim, dict):
                limits = Limits.from_mapping(lim, source=f"{where}.limits")
            else:
                raise ScenarioError(f'{where}.limits: must be "table_6_2" or a table of limits, got {lim!r}')
        except LimitsError as err:
            raise ScenarioError(str(err)) from None
        payload = _number(rr.get("payload_kg", 0.0), f"{where}.payload_kg", nonneg=True)
        method = rr.get("method", "optimal")
        if method not in ("optimal", "thesis"):
            raise ScenarioError(f"{where}.method: must be 'optimal' or 'thesis', got {method!r}")
        flags = rr.get("flags")
        if flags is not None:
            if not isinstance(flags, list) or len(flags) != 3 or any(f not in (1, -1) for f in flags):
                raise ScenarioError(f"{where}.flags: must be [ARM, ELBOW, WRIST] of +1/-1, got {flags!r}")
            flags = tuple(int(f) for f in flags)
        priority = rr.get("priority", 0)
        if isinstance(priority, bool) or not isinstance(priority, int):
            raise ScenarioError(f"{where}.priority: must be an integer, got {priority!r}")
        moves_raw = _need(rr, "move", where)
        if not isinstance(moves_raw, list) or not moves_raw:
            raise ScenarioError(f"{where}: [[robot.move]] must list at least one move")
        moves = []
        for j, mm in enumerate(moves_raw):
            mw = f"{where}.move[{j}]"
            _check_keys(mm, {"start", "end", "via", "start_time", "dwell"}, mw)
            via = mm.get("via", [])
            if not isinstance(via, list):
                raise ScenarioError(f"{mw}.via: must be a list of poses")
            st = mm.get("start_time")
            moves.append(
                Move(
                    _pose(_need(mm, "start", mw), f"{mw}.start"),
                    _pose(_need(mm, "end", mw), f"{mw}.end"),
                    [_pose(v, f"{mw}.via[{k}]") for k, v in enumerate(via)],
                    None if st is None else _number(st, f"{mw}.start_time (s)", nonneg=True),
                    _dwell(mm.get("dwell", 0.0), period, f"{mw}.dwell (s)"),
                )
            )
        for j in range(1, len(moves)):
            gap = float(np.linalg.norm(moves[j].start[:3] - moves[j - 1].end[:3]))
            if gap > 1e-9:
                raise ScenarioError(
                    f"{where}.move[{j}].start: must equal the previous move's end (they are {gap:.6f} m apart)"
                )
        cycles = rr.get("cycles", 1)
        if isinstance(cycles, bool) or not isinstance(cycles, int) or not 1 <= cycles <= 100:
            raise ScenarioError(f"{where}.cycles: must be an integer from 1 to 100, got {cycles!r}")
        if cycles > 1:
            gap = float(np.linalg.norm(moves[0].start - moves[-1].end))
            if gap > 1e-9:
                raise ScenarioError(
                    f"{where}.cycles: a repeated task must end where it starts; the last move ends "
                    f"{gap:.6f} (m and rad) from the first move's start"
                )
        rules: dict[str, Any] = {"cycles": cycles}
        for key in ("may_retime", "may_change_path", "may_reduce_speed"):
            if key in rr:
                if not isinstance(rr[key], bool):
                    raise ScenarioError(f"{where}.{key}: must be true or false, got {rr[key]!r}")
                rules[key] = rr[key]
        if "max_start_delay" in rr:
            rules["max_start_delay"] = _number(
                rr["max_start_delay"], f"{where}.max_start_delay (s)", nonneg=True
            )
        if "deadline" in rr:
            rules["deadline"] = _number(rr["deadline"], f"{where}.deadline (s)", positive=True)
        robots.append(
            Robot(name, base_p, base_e, radius, limits, moves, payload, method, flags, priority, **rules)
        )
    cell = Workcell(
        robots,
        period,
        sc.get("name", Path(source).stem),
        _resolve_settings(data.get("resolve", {}), source, {r.name for r in robots}),
    )
    cell.validate(source)
    return cell


def _resolve_settings(raw: Any, source: str, names: set[str]) -> ResolveSettings:
    where = f"{source}: [resolve]"
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where}: must be a table, got {raw!r}")
    _check_keys(
        raw,
        {"yield", "clearance", "max_segments", "bisections", "detour_allowance", "windows", "max_orders"},
        where,
    )
    settings = ResolveSettings()
    if "yield" in raw:
        mode = raw["yield"]
        if not isinstance(mode, str) or (mode not in ("priority", "auto") and mode not in names):
            raise ScenarioError(
                f'{where}.yield: must be "priority", "auto" or a robot\'s name ({sorted(names)}), got {mode!r}'
            )
        settings.yield_mode = mode
    if "clearance" in raw:
        settings.clearance = _number(raw["clearance"], f"{where}.clearance (m)", nonneg=True)
    for key, hi in (("max_segments", 64), ("bisections", 60), ("max_orders", 10_000)):
        if key in raw:
            v = raw[key]
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= hi:
                raise ScenarioError(f"{where}.{key}: must be an integer from 1 to {hi}, got {v!r}")
            setattr(settings, key, v)
    if "detour_allowance" in raw:
        settings.detour_allowance = _number(
            raw["detour_allowance"], f"{where}.detour_allowance (m)", positive=True
        )
    windows = raw.get("windows", [])
    if not isinstance(windows, list):
        raise ScenarioError(
            f"{where}.windows: must be a list of {{ t = [start, end], length = [start, end] }}"
        )
    for i, w in enumerate(windows):
        ww = f"{where}.windows[{i}]"
        if not isinstance(w, dict):
            raise ScenarioError(
                f"{ww}: must be a table {{ t = [start, end], length = [start, end] }}, got {w!r}"
            )
        _check_keys(w, {"t", "length"}, ww)
        t = _vector(_need(w, "t", ww), 2, f"{ww}.t (s)")
        length = _vector(_need(w, "length", ww), 2, f"{ww}.length (m)")
        if max(abs(t[0]), abs(t[1])) > 3600.0:
            raise ScenarioError(
                f"{ww}.t (s): must lie within +-3600 s (one hour) of the workcell clock, got {t.tolist()}"
            )
        if t[0] > t[1] or length[0] > length[1] or length[0] < 0:
            raise ScenarioError(
                f"{ww}: needs t start <= end and 0 <= length start <= end, got t {t.tolist()} s, length {length.tolist()} m"
            )
        settings.windows.append((float(t[0]), float(t[1]), float(length[0]), float(length[1])))
    return settings
