"""Reading the sub-tables of a scenario file: the collision model, capsules,
tools, fixed obstacles, the robot model and the ``[resolve]`` table (the
schema is :mod:`armduet.scenario`'s docstring)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

import armduet
from armduet import inputs
from armduet.errors import ScenarioError
from armduet.geometry import COLLISION_MODES, OBSTACLE_TYPES, WHOLE_ARM_CLEARANCE, Obstacle, Tool
from armduet.scenario_fields import check_keys, need_key, read_number, read_vector
from armduet.workcell import ResolveSettings


def read_collision_mode(sc: dict[str, Any], robots_raw: list[Any], source: str) -> str:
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


def read_capsules(value: Any, where: str) -> list[dict[str, Any]] | None:
    if value is None:
        return None
    if not isinstance(value, list) or not value:
        raise ScenarioError(f"{where}: must be a non-empty list of {{ link, a, b, radius }}, got {value!r}")
    out = []
    for i, c in enumerate(value):
        cw = f"{where}[{i}]"
        if not isinstance(c, dict):
            raise ScenarioError(f"{cw}: must be a table {{ link, a, b, radius }}, got {c!r}")
        check_keys(c, {"link", "a", "b", "radius"}, cw)
        link = need_key(c, "link", cw)
        if isinstance(link, bool) or not isinstance(link, int) or not 0 <= link <= 6:
            raise ScenarioError(f"{cw}.link: must be an integer from 0 (base) to 6 (hand), got {link!r}")
        out.append(
            {
                "kind": "link",
                "frame": link,
                "a": read_vector(need_key(c, "a", cw), 3, f"{cw}.a (m)"),
                "b": read_vector(need_key(c, "b", cw), 3, f"{cw}.b (m)"),
                "radius": read_number(need_key(c, "radius", cw), f"{cw}.radius (m)", nonneg=True),
            }
        )
    return out


def read_tool(value: Any, where: str) -> Tool | None:
    if value is None:
        return None
    if not isinstance(value, dict):
        raise ScenarioError(f"{where}: must be a table {{ a, b, radius }} (m, hand frame), got {value!r}")
    check_keys(value, {"a", "b", "radius"}, where)
    a = read_vector(need_key(value, "a", where), 3, f"{where}.a (m)")
    b = read_vector(value.get("b", a.tolist()), 3, f"{where}.b (m)")
    return Tool(a, b, read_number(need_key(value, "radius", where), f"{where}.radius (m)", positive=True))


def read_obstacles(raw: Any, source: str) -> list[Obstacle]:
    if not isinstance(raw, list):
        raise ScenarioError(f"{source}: [[obstacle]] must be an array of tables")
    out: list[Obstacle] = []
    names: set[str] = set()
    for i, o in enumerate(raw):
        where = f"{source}: obstacle[{i}]"
        if not isinstance(o, dict):
            raise ScenarioError(f"{where}: must be a table, got {o!r}")
        kind = need_key(o, "type", where)
        if kind not in OBSTACLE_TYPES:
            raise ScenarioError(f"{where}.type: must be one of {list(OBSTACLE_TYPES)}, got {kind!r}")
        name = o.get("name", f"{kind}{i}")
        if not isinstance(name, str) or not name or name in names:
            raise ScenarioError(f"{where}.name: must be a unique non-empty string, got {name!r}")
        names.add(name)
        where = f"{source}: obstacle {name!r}"
        params: dict[str, Any]
        if kind == "box":
            check_keys(o, {"name", "type", "position", "euler_deg", "half_extents"}, where)
            euler = np.radians(read_vector(o.get("euler_deg", [0, 0, 0]), 3, f"{where}.euler_deg"))
            half = read_vector(need_key(o, "half_extents", where), 3, f"{where}.half_extents (m)")
            if np.any(half <= 0):
                raise ScenarioError(f"{where}.half_extents (m): must be positive, got {half.tolist()}")
            params = {
                "position": read_vector(need_key(o, "position", where), 3, f"{where}.position (m)"),
                "rotation": np.asarray(armduet._core.rotation_from_euler(euler)),
                "half_extents": half,
            }
        elif kind == "sphere":
            check_keys(o, {"name", "type", "centre", "radius"}, where)
            params = {
                "centre": read_vector(need_key(o, "centre", where), 3, f"{where}.centre (m)"),
                "radius": read_number(need_key(o, "radius", where), f"{where}.radius (m)", positive=True),
            }
        elif kind == "capsule":
            check_keys(o, {"name", "type", "a", "b", "radius"}, where)
            params = {
                "a": read_vector(need_key(o, "a", where), 3, f"{where}.a (m)"),
                "b": read_vector(need_key(o, "b", where), 3, f"{where}.b (m)"),
                "radius": read_number(need_key(o, "radius", where), f"{where}.radius (m)", positive=True),
            }
        else:
            check_keys(o, {"name", "type", "normal", "offset"}, where)
            normal = read_vector(need_key(o, "normal", where), 3, f"{where}.normal")
            norm = math.hypot(*normal)
            if norm < 1e-9:
                raise ScenarioError(f"{where}.normal: must not be zero, got {normal.tolist()}")
            params = {
                "normal": normal / norm,
                "offset": read_number(need_key(o, "offset", where), f"{where}.offset (m)") / norm,
            }
        out.append(Obstacle(name, kind, params))
    return out


def read_model(value: Any, where: str, source: str) -> armduet.Arm:
    """The arm a scenario's ``model`` names: a built-in name, ``{ urdf = path,
    base_link, tip_link }`` or ``{ file = path }`` (a data file in the
    registry's format), paths relative to the scenario file."""
    folder = Path(source).parent
    try:
        if isinstance(value, str):
            return armduet.arm(value)
        if isinstance(value, dict):
            if "urdf" in value:
                check_keys(value, {"urdf", "base_link", "tip_link"}, where)
                return armduet.Arm.from_urdf(
                    folder / str(value["urdf"]),
                    base_link=value.get("base_link"),
                    tip_link=value.get("tip_link"),
                )
            if "file" in value:
                check_keys(value, {"file"}, where)
                return armduet.Arm.from_file(folder / str(value["file"]))
    except armduet.Error as err:
        raise ScenarioError(f"{where}: {err}") from None
    raise ScenarioError(
        f'{where}: must be a model name ({", ".join(armduet.arm_names())}), {{ urdf = "path" }} or '
        f'{{ file = "path" }}, got {value!r}'
    )


def read_resolve_settings(
    raw: Any, source: str, names: set[str], collision: str = "wrist_sphere"
) -> ResolveSettings:
    where = f"{source}: [resolve]"
    if not isinstance(raw, dict):
        raise ScenarioError(f"{where}: must be a table, got {inputs.shown(raw)}")
    check_keys(
        raw,
        {"yield", "clearance", "max_segments", "bisections", "detour_allowance", "windows", "max_orders"},
        where,
    )
    settings = ResolveSettings()
    if collision == "whole_arm":
        settings.clearance = WHOLE_ARM_CLEARANCE
        settings.clearance_source = (
            f"default for whole arms: {WHOLE_ARM_CLEARANCE * 1e3:g} mm, 4.8 times the worst sum of two "
            "robots' link tracking errors under the adaptive controller (1.03 mm, measured on MuJoCo on "
            "the built-in two-robot scenarios with an unknown 2.5 kg payload; "
            "armduet.geometry.WHOLE_ARM_CLEARANCE)"
        )
    if "yield" in raw:
        mode = raw["yield"]
        if not isinstance(mode, str) or (mode not in ("priority", "auto") and mode not in names):
            raise ScenarioError(
                f'{where}.yield: must be "priority", "auto" or a robot\'s name ({sorted(names)}), got {mode!r}'
            )
        settings.yield_mode = mode
    if "clearance" in raw:
        settings.clearance = read_number(
            raw["clearance"], f"{where}.clearance (m)", nonneg=True, hi=inputs.MAX_LENGTH_M
        )
        settings.clearance_source = "the scenario's [resolve].clearance"
    for key, hi in (("max_segments", 64), ("bisections", 60), ("max_orders", 10_000)):
        if key in raw:
            v = raw[key]
            if isinstance(v, bool) or not isinstance(v, int) or not 1 <= v <= hi:
                raise ScenarioError(f"{where}.{key}: must be an integer from 1 to {hi}, got {v!r}")
            setattr(settings, key, v)
    if "detour_allowance" in raw:
        settings.detour_allowance = read_number(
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
        check_keys(w, {"t", "length"}, ww)
        t = read_vector(need_key(w, "t", ww), 2, f"{ww}.t (s)")
        length = read_vector(need_key(w, "length", ww), 2, f"{ww}.length (m)", 10 * inputs.MAX_POSITION_M)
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
