"""Scenario files: the documented TOML schema and its parser.

Every error is a :class:`ScenarioError` naming the file, the key and the value.

Scenario file (TOML)::

    [scenario]
    name = "two PUMAs across a table"
    period = 0.01                       # servo period (s), shared by all robots
    collision = "whole_arm"             # optional: "whole_arm" (capsules per link, tools, fixed
                                        # obstacles; the default for new cells) or "wrist_sphere"
                                        # (the thesis's model, Section 2.4). A scenario without the key
                                        # whose robots are all PUMA 560s with limits = "table_6_2" and a
                                        # sphere_radius is a thesis scenario: "wrist_sphere".

    [[robot]]
    name = "robot1"
    model = "puma560"                   # or "ur5e", "ur10e", "kuka_kr6_r900", "abb_irb2400",
                                        # or { urdf = "cell/arm.urdf", base_link = "...", tip_link = "..." }
                                        # or { file = "cell/arm.toml" } (paths relative to this file)
    base = { position = [0, 0, 0], euler_deg = [0, 0, 0] }   # world frame
    sphere_radius = 0.10                # m, covers links 4-6 and the workpiece (wrist_sphere model;
                                        # required there, unused by whole_arm)
    tool = { a = [0, 0, 0.02], b = [0, 0, 0.15], radius = 0.03 }   # optional, whole_arm: the tool or
                                        # workpiece, a capsule a-b (m, hand frame; a = b for a sphere)
    capsules = [{ link = 1, a = [0, 0, -0.1], b = [0, 0, 0.1], radius = 0.08 }]   # optional, whole_arm:
                                        # a capsule per link (m, link frame: 0 = base .. 6 = hand), replacing
                                        # the model's (needed for a URDF or file arm whose data carry none)
    limits = "table_6_2"                # "model" (the arm's data), or a table with the keys of a limits file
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

    [[obstacle]]                        # optional, whole_arm: fixed obstacles, world frame (m)
    name = "table"
    type = "box"                        # "box", "sphere", "capsule" or "half_space"
    position = [0.5, 0.3, -0.2]         # box: centre (m)
    euler_deg = [0, 0, 0]               # box: optional orientation (alpha, beta, gamma, deg, eq. 2.2)
    half_extents = [0.4, 0.3, 0.02]     # box (m)
    # sphere: centre = [x, y, z], radius;  capsule: a = [..], b = [..], radius;
    # half_space: normal = [nx, ny, nz], offset (the solid {x : normal . x <= offset}, e.g. a floor
    # normal = [0, 0, 1], offset = -0.67)

    [resolve]                           # optional: conflict resolution (Section 4.4)
    yield = "priority"                  # "priority" (the lower yields), "auto" (try orders, keep the
                                        # smallest makespan), or a robot's name (it yields to all others)
    max_orders = 32                     # optional: orders the search evaluates above four robots
    clearance = 0.001                   # m of swept margin required beyond touching (whole_arm: between
                                        # every pair of capsules, and capsules and obstacles)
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
from armduet.geometry import COLLISION_MODES, OBSTACLE_TYPES, Obstacle, Tool
from armduet.inputs import boundary
from armduet.limits import Limits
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


def _vector(value: Any, n: int, where: str, bound: float | None = None) -> NDArray[np.float64]:
    if not isinstance(value, list) or len(value) != n:
        raise ScenarioError(f"{where}: must be a list of {n} numbers, got {inputs.shown(value)}")
    lo = None if bound is None else -bound
    return np.array([_number(v, f"{where}[{i}]", hi=bound, lo=lo) for i, v in enumerate(value)])


def _pose(value: Any, where: str) -> NDArray[np.float64]:
    label = where + " (x, y, z in m; alpha, beta, gamma in deg)"
    v = _vector(value, 6, label)
    for i in range(6):
        bound = inputs.MAX_POSITION_M if i < 3 else inputs.MAX_ANGLE_DEG
        _number(v[i], f"{label}[{i}]", hi=bound, lo=-bound)
    return np.concatenate([v[:3], np.radians(v[3:])])


def _dwell(value: Any, period: float, where: str) -> float:
    """A dwell (s, >= 0) that is a whole number of servo periods."""
    d = _number(value, where, nonneg=True, hi=inputs.MAX_TIME_S)
    n = round(d / period)
    if abs(n * period - d) > 1e-9 * max(1.0, d):
        raise ScenarioError(f"{where}: must be a whole number of servo periods ({period} s), got {d!r}")
    return n * period


def _table(value: Any, where: str) -> dict[str, Any]:
    """``value`` if it is a TOML table; an entry of another kind (``scenario = 7``,
    ``robot = [1, 2]``, ``move = [1]``) is refused with what was found."""
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: must be a table, got {inputs.shown(value)}")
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
        raise ScenarioError(f"a scenario is a file path or a built-in name, got {inputs.shown(name_or_path)}")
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
    _check_keys(data, {"scenario", "robot", "resolve", "simulate", "obstacle"}, source)
    sc = _need(data, "scenario", source)
    _check_keys(sc, {"name", "period", "description", "collision"}, f"{source}: [scenario]")
    period = _number(
        _need(sc, "period", f"{source}: [scenario]"),
        f"{source}: scenario.period",
        positive=True,
        hi=inputs.MAX_PERIOD_S,
        lo=inputs.MIN_PERIOD_S,
    )
    for key in ("name", "description"):
        if key in sc and not isinstance(sc[key], str):
            raise ScenarioError(f"{source}: scenario.{key}: must be a string, got {inputs.shown(sc[key])}")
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
                "tool",
                "capsules",
            },
            where,
        )
        name = _need(rr, "name", where)
        if not isinstance(name, str) or not name or name in names:
            raise ScenarioError(f"{where}.name: must be a unique non-empty string, got {inputs.shown(name)}")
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
        radius = (
            _number(rr["sphere_radius"], f"{where}.sphere_radius (m)", positive=True, hi=inputs.MAX_LENGTH_M)
            if "sphere_radius" in rr
            else None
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
                f"{where}.priority: must be an integer within +-10^9, got {inputs.shown(priority)}"
            )
        moves_raw = _need(rr, "move", where)
        if not isinstance(moves_raw, list) or not moves_raw:
            raise ScenarioError(f"{where}: [[robot.move]] must list at least one move")
        moves = []
        for j, mm in enumerate(moves_raw):
            mw = f"{where}.move[{j}]"
            _check_keys(mm, {"start", "end", "via", "start_time", "dwell"}, mw)
            via = mm.get("via", [])
            if not isinstance(via, list):
                raise ScenarioError(f"{mw}.via: must be a list of poses, got {inputs.shown(via)}")
            st = mm.get("start_time")
            moves.append(
                Move(
                    _pose(_need(mm, "start", mw), f"{mw}.start"),
                    _pose(_need(mm, "end", mw), f"{mw}.end"),
                    [_pose(v, f"{mw}.via[{k}]") for k, v in enumerate(via)],
                    None
                    if st is None
                    else _number(st, f"{mw}.start_time (s)", nonneg=True, hi=inputs.MAX_TIME_S),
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
                capsules=_capsules(rr.get("capsules"), f"{where}.capsules"),
                tool=_tool(rr.get("tool"), f"{where}.tool"),
                **rules,
            )
        )
    collision = _collision_mode(sc, robots_raw, source)
    for r, rr in zip(robots, robots_raw):
        where = f"{source}: robot {r.name!r}"
        r.collision = collision
        if collision == "wrist_sphere":
            if r.sphere_radius is None:
                raise ScenarioError(f"{where}: missing key 'sphere_radius' (the wrist_sphere model needs it)")
            if r.tool is not None or r.capsules is not None:
                raise ScenarioError(
                    f'{where}: tool and capsules belong to collision = "whole_arm"; the wrist sphere covers '
                    "links 4-6 and the workpiece"
                )
        else:
            if r.sphere_radius is None:
                # Only the wrist-sphere figures and the thesis's constructions read it.
                r.sphere_radius = 0.1
            try:
                r.collision_geometry()
            except (ValueError, armduet.Error) as err:
                raise ScenarioError(f"{where}: {err}") from None
    obstacles = _obstacles(data.get("obstacle", []), source)
    if obstacles and collision != "whole_arm":
        raise ScenarioError(f'{source}: [[obstacle]] needs collision = "whole_arm" in [scenario]')
    cell = Workcell(
        robots,
        period,
        sc.get("name", Path(source).stem),
        _resolve_settings(data.get("resolve", {}), source, {r.name for r in robots}),
        collision=collision,
        obstacles=obstacles,
    )
    cell.validate(source)
    return cell


def _collision_mode(sc: dict[str, Any], robots_raw: list[Any], source: str) -> str:
    """[scenario].collision, or the thesis's model for a thesis scenario (every
    robot a PUMA 560 with the Table 6.2 limits and a sphere radius), else "whole_arm"."""
    if "collision" in sc:
        mode = sc["collision"]
        if mode not in COLLISION_MODES:
            raise ScenarioError(
                f"{source}: scenario.collision: must be one of {list(COLLISION_MODES)}, got {mode!r}"
            )
        return str(mode)
    thesis = all(
        isinstance(rr, dict)
        and rr.get("model", "puma560") == "puma560"
        and rr.get("limits") == "table_6_2"
        and "sphere_radius" in rr
        for rr in robots_raw
    )
    return "wrist_sphere" if thesis else "whole_arm"


def _capsules(value: Any, where: str) -> list[dict[str, Any]] | None:
    if value is None:
        return None
    if not isinstance(value, list) or not value:
        raise ScenarioError(f"{where}: must be a non-empty list of {{ link, a, b, radius }}, got {value!r}")
    out = []
    for i, c in enumerate(value):
        cw = f"{where}[{i}]"
        if not isinstance(c, dict):
            raise ScenarioError(f"{cw}: must be a table {{ link, a, b, radius }}, got {c!r}")
        _check_keys(c, {"link", "a", "b", "radius"}, cw)
        link = _need(c, "link", cw)
        if isinstance(link, bool) or not isinstance(link, int) or not 0 <= link <= 6:
            raise ScenarioError(f"{cw}.link: must be an integer from 0 (base) to 6 (hand), got {link!r}")
        out.append(
            {
                "kind": "link",
                "frame": link,
                "a": _vector(_need(c, "a", cw), 3, f"{cw}.a (m)"),
                "b": _vector(_need(c, "b", cw), 3, f"{cw}.b (m)"),
                "radius": _number(_need(c, "radius", cw), f"{cw}.radius (m)", nonneg=True),
            }
        )
    return out


def _tool(value: Any, where: str) -> Tool | None:
    if value is None:
        return None
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: must be a table {{ a, b, radius }} (m, hand frame), got {value!r}")
    _check_keys(value, {"a", "b", "radius"}, where)
    a = _vector(_need(value, "a", where), 3, f"{where}.a (m)")
    b = _vector(value.get("b", a.tolist()), 3, f"{where}.b (m)")
    return Tool(a, b, _number(_need(value, "radius", where), f"{where}.radius (m)", positive=True))


def _obstacles(raw: Any, source: str) -> list[Obstacle]:
    if not isinstance(raw, list):
        raise ScenarioError(f"{source}: [[obstacle]] must be an array of tables")
    out: list[Obstacle] = []
    names: set[str] = set()
    for i, o in enumerate(raw):
        where = f"{source}: obstacle[{i}]"
        if not isinstance(o, dict):
            raise ScenarioError(f"{where}: must be a table, got {o!r}")
        kind = _need(o, "type", where)
        if kind not in OBSTACLE_TYPES:
            raise ScenarioError(f"{where}.type: must be one of {list(OBSTACLE_TYPES)}, got {kind!r}")
        name = o.get("name", f"{kind}{i}")
        if not isinstance(name, str) or not name or name in names:
            raise ScenarioError(f"{where}.name: must be a unique non-empty string, got {name!r}")
        names.add(name)
        where = f"{source}: obstacle {name!r}"
        params: dict[str, Any]
        if kind == "box":
            _check_keys(o, {"name", "type", "position", "euler_deg", "half_extents"}, where)
            euler = np.radians(_vector(o.get("euler_deg", [0, 0, 0]), 3, f"{where}.euler_deg"))
            half = _vector(_need(o, "half_extents", where), 3, f"{where}.half_extents (m)")
            if np.any(half <= 0):
                raise ScenarioError(f"{where}.half_extents (m): must be positive, got {half.tolist()}")
            params = {
                "position": _vector(_need(o, "position", where), 3, f"{where}.position (m)"),
                "rotation": np.asarray(armduet._core.rotation_from_euler(euler)),
                "half_extents": half,
            }
        elif kind == "sphere":
            _check_keys(o, {"name", "type", "centre", "radius"}, where)
            params = {
                "centre": _vector(_need(o, "centre", where), 3, f"{where}.centre (m)"),
                "radius": _number(_need(o, "radius", where), f"{where}.radius (m)", positive=True),
            }
        elif kind == "capsule":
            _check_keys(o, {"name", "type", "a", "b", "radius"}, where)
            params = {
                "a": _vector(_need(o, "a", where), 3, f"{where}.a (m)"),
                "b": _vector(_need(o, "b", where), 3, f"{where}.b (m)"),
                "radius": _number(_need(o, "radius", where), f"{where}.radius (m)", positive=True),
            }
        else:
            _check_keys(o, {"name", "type", "normal", "offset"}, where)
            normal = _vector(_need(o, "normal", where), 3, f"{where}.normal")
            norm = float(np.linalg.norm(normal))
            if norm < 1e-9:
                raise ScenarioError(f"{where}.normal: must not be zero, got {normal.tolist()}")
            params = {
                "normal": normal / norm,
                "offset": _number(_need(o, "offset", where), f"{where}.offset (m)") / norm,
            }
        out.append(Obstacle(name, kind, params))
    return out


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
        raise ScenarioError(f"{where}: must be a table, got {inputs.shown(raw)}")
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
        settings.clearance = _number(
            raw["clearance"], f"{where}.clearance (m)", nonneg=True, hi=inputs.MAX_LENGTH_M
        )
    for key, hi in (("max_segments", 64), ("bisections", 60), ("max_orders", 10_000)):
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
