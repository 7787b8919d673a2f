"""Scenario files: the documented TOML schema and its parser.

Every error is a :class:`ScenarioError` naming the file, the key and the value.

Scenario file (TOML)::

    [scenario]
    name = "two PUMAs across a table"
    period = 0.01                       # servo period (s), shared by all robots

    [[robot]]
    name = "robot1"
    model = "puma560"                   # or "ur5e", "ur10e", "kuka_kr6_r900", "abb_irb2400",
                                        # or { urdf = "cell/arm.urdf", base_link = "...", tip_link = "..." }
                                        # or { file = "cell/arm.toml" } (paths relative to this file)
    base = { position = [0, 0, 0], euler_deg = [0, 0, 0] }   # world frame
    sphere_radius = 0.10                # m, covers links 4-6 and the workpiece
    limits = "table_6_2"                # "model" (the arm's data), or a table with the keys of a limits file
    payload_kg = 0.0                    # optional
    method = "optimal"                  # optional: "optimal" or "thesis"
    flags = [1, 1, 1]                   # optional ARM, ELBOW, WRIST
    priority = 1                        # optional: lower yields first (conflict resolution)
    may_retime = true                   # optional: its arrival may be later (cases 1, 2)
    may_change_path = false             # optional: its path may change (cases 2, 3)
    max_start_delay = 0.5               # optional, s: Delta k_allow, the longest wait at the start
    deadline = 3.0                      # optional, s: latest arrival (absolute time)

    [[robot.move]]                      # one or more straight-line moves, in order
    start = [-0.14, 0.56, 0.39, 0, 90, 90]   # x, y, z (m), alpha, beta, gamma (deg), base frame
    end = [0.0, 0.44, 0.48, 30, 60, 60]
    via = []                            # optional corner poses (connected segments)
    start_time = 0.0                    # optional, s; default: when the previous move ends

    [resolve]                           # optional: conflict resolution (Section 4.4)
    yield = "priority"                  # "priority" (the lower yields), "auto" (try both), or a robot's name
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

import armduet
from armduet import inputs
from armduet.errors import LimitsError, ScenarioError
from armduet.inputs import boundary
from armduet.planning import Limits
from armduet.readers import read_toml
from armduet.workcell import Move, ResolveSettings, Robot, Workcell

__all__ = ["ScenarioError", "builtin_scenarios", "load_scenario", "scenario_from_mapping", "scenario_path"]


def _need(table: dict[str, Any], key: str, where: str) -> Any:
    _table(table, where)
    if key not in table:
        raise ScenarioError(f"{where}: missing key {key!r}")
    return table[key]


def _number(
    value: Any,
    where: str,
    positive: bool = False,
    nonneg: bool = False,
    hi: float | None = None,
    lo: float | None = None,
) -> float:
    """A finite number; ``hi``/``lo`` are the documented bounds of :mod:`armduet.inputs`."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ScenarioError(f"{where}: must be a number, got {inputs._fmt(value)}")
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


def _vector(value: Any, n: int, where: str, bound: float | None = None) -> NDArray[np.float64]:
    if not isinstance(value, list) or len(value) != n:
        raise ScenarioError(f"{where}: must be a list of {n} numbers, got {inputs._fmt(value)}")
    lo = None if bound is None else -bound
    return np.array([_number(v, f"{where}[{i}]", hi=bound, lo=lo) for i, v in enumerate(value)])


def _pose(value: Any, where: str) -> NDArray[np.float64]:
    label = where + " (x, y, z in m; alpha, beta, gamma in deg)"
    v = _vector(value, 6, label)
    for i in range(6):
        bound = inputs.MAX_POSITION_M if i < 3 else inputs.MAX_ANGLE_DEG
        _number(v[i], f"{label}[{i}]", hi=bound, lo=-bound)
    return np.concatenate([v[:3], np.radians(v[3:])])


def _table(value: Any, where: str) -> dict[str, Any]:
    """``value`` if it is a TOML table; an entry of another kind (``scenario = 7``,
    ``robot = [1, 2]``, ``move = [1]``) is refused with what was found."""
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: must be a table, got {inputs._fmt(value)}")
    return value


def _check_keys(table: dict[str, Any], allowed: set[str], where: str) -> None:
    _table(table, where)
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
    if not isinstance(name_or_path, (str, Path)):
        raise ScenarioError(f"a scenario is a file path or a built-in name, got {inputs._fmt(name_or_path)}")
    p = Path(name_or_path)
    try:
        if p.exists():
            return p
    except (OSError, ValueError):
        return p
    builtin = builtin_scenarios()
    return builtin.get(str(name_or_path), p)


@boundary
def load_scenario(path: str | Path) -> Workcell:
    """Reads and validates a scenario TOML file (see the module docstring)."""
    return scenario_from_mapping(read_toml(path, ScenarioError, "scenario"), str(path))


@boundary
def scenario_from_mapping(data: dict[str, Any], source: str = "scenario") -> Workcell:
    """A workcell from a parsed scenario mapping; errors name ``source`` and the key."""
    _check_keys(data, {"scenario", "robot", "resolve", "simulate"}, source)
    sc = _need(data, "scenario", source)
    _check_keys(sc, {"name", "period", "description"}, f"{source}: [scenario]")
    period = _number(
        _need(sc, "period", f"{source}: [scenario]"),
        f"{source}: scenario.period",
        positive=True,
        hi=inputs.MAX_PERIOD_S,
        lo=inputs.MIN_PERIOD_S,
    )
    for key in ("name", "description"):
        if key in sc and not isinstance(sc[key], str):
            raise ScenarioError(f"{source}: scenario.{key}: must be a string, got {inputs._fmt(sc[key])}")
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
            },
            where,
        )
        name = _need(rr, "name", where)
        if not isinstance(name, str) or not name or name in names:
            raise ScenarioError(f"{where}.name: must be a unique non-empty string, got {inputs._fmt(name)}")
        inputs.robot_name(name, f"{where}.name", ScenarioError)
        names.add(name)
        inputs.unique_names(sorted(names), f"{where}.name", ScenarioError)
        where = f"{source}: robot {name!r}"
        model = _model(rr.get("model", "puma560"), f"{where}.model", source)
        base = _need(rr, "base", where)
        if not isinstance(base, dict):
            raise ScenarioError(
                f"{where}.base: must be a table with position (m) and euler_deg, got {base!r}"
            )
        _check_keys(base, {"position", "euler_deg"}, f"{where}.base")
        base_p = _vector(
            _need(base, "position", f"{where}.base"), 3, f"{where}.base.position (m)", inputs.MAX_POSITION_M
        )
        base_e = np.radians(
            _vector(
                _need(base, "euler_deg", f"{where}.base"), 3, f"{where}.base.euler_deg", inputs.MAX_ANGLE_DEG
            )
        )
        radius = _number(
            _need(rr, "sphere_radius", where),
            f"{where}.sphere_radius (m)",
            positive=True,
            hi=inputs.MAX_LENGTH_M,
        )
        lim = _need(rr, "limits", where)
        try:
            if isinstance(lim, str) and lim == "table_6_2":
                limits = Limits.table_6_2()
            elif lim == "model":
                limits = Limits.of_arm(model)
            elif isinstance(lim, dict):
                limits = Limits.from_mapping(lim, source=f"{where}.limits")
            else:
                raise ScenarioError(
                    f'{where}.limits: must be "table_6_2", "model" or a table of limits, got {lim!r}'
                )
        except LimitsError as err:
            raise ScenarioError(str(err)) from None
        payload = _number(
            rr.get("payload_kg", 0.0), f"{where}.payload_kg", nonneg=True, hi=inputs.MAX_PAYLOAD_KG
        )
        method = rr.get("method", "optimal")
        if not isinstance(method, str) or method not in ("optimal", "thesis"):
            raise ScenarioError(f"{where}.method: must be 'optimal' or 'thesis', got {method!r}")
        flags = rr.get("flags")
        if flags is not None:
            if (
                not isinstance(flags, list)
                or len(flags) != 3
                or any(isinstance(f, bool) or not isinstance(f, int) or f not in (1, -1) for f in flags)
            ):
                raise ScenarioError(f"{where}.flags: must be [ARM, ELBOW, WRIST] of +1/-1, got {flags!r}")
            flags = tuple(int(f) for f in flags)
        priority = rr.get("priority", 0)
        if isinstance(priority, bool) or not isinstance(priority, int) or abs(priority) > 10**9:
            raise ScenarioError(
                f"{where}.priority: must be an integer within +-10^9, got {inputs._fmt(priority)}"
            )
        moves_raw = _need(rr, "move", where)
        if not isinstance(moves_raw, list) or not moves_raw:
            raise ScenarioError(f"{where}: [[robot.move]] must list at least one move")
        moves = []
        for j, mm in enumerate(moves_raw):
            mw = f"{where}.move[{j}]"
            _check_keys(mm, {"start", "end", "via", "start_time"}, mw)
            via = mm.get("via", [])
            if not isinstance(via, list):
                raise ScenarioError(f"{mw}.via: must be a list of poses, got {inputs._fmt(via)}")
            st = mm.get("start_time")
            moves.append(
                Move(
                    _pose(_need(mm, "start", mw), f"{mw}.start"),
                    _pose(_need(mm, "end", mw), f"{mw}.end"),
                    [_pose(v, f"{mw}.via[{k}]") for k, v in enumerate(via)],
                    None
                    if st is None
                    else _number(st, f"{mw}.start_time (s)", nonneg=True, hi=inputs.MAX_TIME_S),
                )
            )
        for j in range(1, len(moves)):
            gap = float(np.linalg.norm(moves[j].start[:3] - moves[j - 1].end[:3]))
            if gap > 1e-9:
                raise ScenarioError(
                    f"{where}.move[{j}].start: must equal the previous move's end (they are {gap:.6f} m apart)"
                )
        rules: dict[str, Any] = {}
        for key in ("may_retime", "may_change_path"):
            if key in rr:
                if not isinstance(rr[key], bool):
                    raise ScenarioError(f"{where}.{key}: must be true or false, got {rr[key]!r}")
                rules[key] = rr[key]
        if "max_start_delay" in rr:
            rules["max_start_delay"] = _number(
                rr["max_start_delay"], f"{where}.max_start_delay (s)", nonneg=True, hi=inputs.MAX_TIME_S
            )
        if "deadline" in rr:
            rules["deadline"] = _number(
                rr["deadline"], f"{where}.deadline (s)", positive=True, hi=2 * inputs.MAX_TIME_S
            )
        robots.append(
            Robot(
                name,
                base_p,
                base_e,
                radius,
                limits,
                moves,
                payload,
                method,
                flags,
                priority,
                model=model,
                **rules,
            )
        )
    cell = Workcell(
        robots,
        period,
        sc.get("name", Path(source).stem),
        _resolve_settings(data.get("resolve", {}), source, {r.name for r in robots}),
    )
    cell.validate(source)
    return cell


def _model(value: Any, where: str, source: str) -> armduet.Arm:
    """The arm a scenario's ``model`` names: a built-in name, ``{ urdf = path,
    base_link, tip_link }`` or ``{ file = path }`` (a data file in the
    registry's format), paths relative to the scenario file."""
    folder = Path(source).parent
    try:
        if isinstance(value, str):
            return armduet.arm(value)
        if isinstance(value, dict):
            if "urdf" in value:
                _check_keys(value, {"urdf", "base_link", "tip_link"}, where)
                return armduet.Arm.from_urdf(
                    folder / str(value["urdf"]),
                    base_link=value.get("base_link"),
                    tip_link=value.get("tip_link"),
                )
            if "file" in value:
                _check_keys(value, {"file"}, where)
                return armduet.Arm.from_file(folder / str(value["file"]))
    except armduet.Error as err:
        raise ScenarioError(f"{where}: {err}") from None
    raise ScenarioError(
        f'{where}: must be a model name ({", ".join(armduet.arm_names())}), {{ urdf = "path" }} or '
        f'{{ file = "path" }}, got {value!r}'
    )


def _resolve_settings(raw: Any, source: str, names: set[str]) -> ResolveSettings:
    where = f"{source}: [resolve]"
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where}: must be a table, got {inputs._fmt(raw)}")
    _check_keys(
        raw, {"yield", "clearance", "max_segments", "bisections", "detour_allowance", "windows"}, where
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
        settings.clearance = _number(
            raw["clearance"], f"{where}.clearance (m)", nonneg=True, hi=inputs.MAX_LENGTH_M
        )
    for key, hi in (("max_segments", 64), ("bisections", 60)):
        if key in raw:
            v = raw[key]
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= hi:
                raise ScenarioError(f"{where}.{key}: must be an integer from 1 to {hi}, got {v!r}")
            setattr(settings, key, v)
    if "detour_allowance" in raw:
        settings.detour_allowance = _number(
            raw["detour_allowance"], f"{where}.detour_allowance (m)", positive=True, hi=inputs.MAX_LENGTH_M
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
        length = _vector(_need(w, "length", ww), 2, f"{ww}.length (m)", 10 * inputs.MAX_POSITION_M)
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
