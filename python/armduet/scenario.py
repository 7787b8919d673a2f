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
    clearance = 0.001                   # m of swept margin required beyond touching; default 1 mm for
                                        # wrist_sphere, 5 mm for whole_arm (between every pair of capsules,
                                        # and capsules and obstacles; from the adaptive controller's
                                        # measured tracking, armduet.geometry.WHOLE_ARM_CLEARANCE)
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

import armduet
from armduet import inputs
from armduet.errors import LimitsError, ScenarioError
from armduet.inputs import boundary
from armduet.limits import Limits
from armduet.placement import Placement
from armduet.readers import read_toml
from armduet.scenario_fields import (
    check_keys,
    need_key,
    read_dwell,
    read_number,
    read_pose,
    read_vector,
)
from armduet.scenario_tables import (
    read_capsules,
    read_collision_mode,
    read_model,
    read_obstacles,
    read_resolve_settings,
    read_tool,
)
from armduet.workcell import Move, Robot, Workcell

__all__ = ["ScenarioError", "builtin_scenarios", "load_scenario", "scenario_from_mapping", "scenario_path"]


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
    check_keys(data, {"scenario", "robot", "resolve", "simulate", "obstacle"}, source)
    sc = need_key(data, "scenario", source)
    check_keys(sc, {"name", "period", "description", "collision"}, f"{source}: [scenario]")
    period = read_number(
        need_key(sc, "period", f"{source}: [scenario]"),
        f"{source}: scenario.period",
        positive=True,
        hi=inputs.MAX_PERIOD_S,
        lo=inputs.MIN_PERIOD_S,
    )
    for key in ("name", "description"):
        if key in sc and not isinstance(sc[key], str):
            raise ScenarioError(f"{source}: scenario.{key}: must be a string, got {inputs.shown(sc[key])}")
    robots_raw = need_key(data, "robot", source)
    if not isinstance(robots_raw, list) or not robots_raw:
        raise ScenarioError(f"{source}: [[robot]] must list at least one robot")
    robots = []
    names: set[str] = set()
    for i, rr in enumerate(robots_raw):
        where = f"{source}: robot[{i}]"
        check_keys(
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
        name = need_key(rr, "name", where)
        if not isinstance(name, str) or not name or name in names:
            raise ScenarioError(f"{where}.name: must be a unique non-empty string, got {inputs.shown(name)}")
        inputs.robot_name(name, f"{where}.name", ScenarioError)
        names.add(name)
        inputs.unique_names(sorted(names), f"{where}.name", ScenarioError)
        where = f"{source}: robot {name!r}"
        model = read_model(rr.get("model", "puma560"), f"{where}.model", source)
        base = need_key(rr, "base", where)
        if not isinstance(base, dict):
            raise ScenarioError(
                f"{where}.base: must be a table with position (m) and euler_deg, got {base!r}"
            )
        check_keys(base, {"position", "euler_deg"}, f"{where}.base")
        base_p = read_vector(
            need_key(base, "position", f"{where}.base"),
            3,
            f"{where}.base.position (m)",
            inputs.MAX_POSITION_M,
        )
        base_e = np.radians(
            read_vector(
                need_key(base, "euler_deg", f"{where}.base"),
                3,
                f"{where}.base.euler_deg",
                inputs.MAX_ANGLE_DEG,
            )
        )
        radius = (
            read_number(
                rr["sphere_radius"], f"{where}.sphere_radius (m)", positive=True, hi=inputs.MAX_LENGTH_M
            )
            if "sphere_radius" in rr
            else None
        )
        lim = need_key(rr, "limits", where)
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
        payload = read_number(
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
        moves_raw = need_key(rr, "move", where)
        if not isinstance(moves_raw, list) or not moves_raw:
            raise ScenarioError(f"{where}: [[robot.move]] must list at least one move")
        moves = []
        for j, mm in enumerate(moves_raw):
            mw = f"{where}.move[{j}]"
            check_keys(mm, {"start", "end", "via", "start_time", "dwell"}, mw)
            via = mm.get("via", [])
            if not isinstance(via, list):
                raise ScenarioError(f"{mw}.via: must be a list of poses, got {inputs.shown(via)}")
            st = mm.get("start_time")
            moves.append(
                Move(
                    read_pose(need_key(mm, "start", mw), f"{mw}.start"),
                    read_pose(need_key(mm, "end", mw), f"{mw}.end"),
                    [read_pose(v, f"{mw}.via[{k}]") for k, v in enumerate(via)],
                    None
                    if st is None
                    else read_number(st, f"{mw}.start_time (s)", nonneg=True, hi=inputs.MAX_TIME_S),
                    read_dwell(mm.get("dwell", 0.0), period, f"{mw}.dwell (s)"),
                )
            )
        for j in range(1, len(moves)):
            gap = math.dist(moves[j].start[:3], moves[j - 1].end[:3])
            if gap > 1e-9:
                raise ScenarioError(
                    f"{where}.move[{j}].start: must equal the previous move's end (they are {gap:.6f} m apart)"
                )
        cycles = rr.get("cycles", 1)
        if isinstance(cycles, bool) or not isinstance(cycles, int) or not 1 <= cycles <= 100:
            raise ScenarioError(f"{where}.cycles: must be an integer from 1 to 100, got {cycles!r}")
        if cycles > 1:
            gap = math.dist(moves[0].start, moves[-1].end)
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
            rules["max_start_delay"] = read_number(
                rr["max_start_delay"], f"{where}.max_start_delay (s)", nonneg=True, hi=inputs.MAX_TIME_S
            )
        if "deadline" in rr:
            rules["deadline"] = read_number(
                rr["deadline"], f"{where}.deadline (s)", positive=True, hi=2 * inputs.MAX_TIME_S
            )
        robots.append(
            Robot(
                Placement(name, model, base_p, base_e),
                radius,
                limits,
                moves,
                payload,
                method,
                flags,
                priority,
                capsules=read_capsules(rr.get("capsules"), f"{where}.capsules"),
                tool=read_tool(rr.get("tool"), f"{where}.tool"),
                **rules,
            )
        )
    collision = read_collision_mode(sc, robots_raw, source)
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
    obstacles = read_obstacles(data.get("obstacle", []), source)
    if obstacles and collision != "whole_arm":
        raise ScenarioError(f'{source}: [[obstacle]] needs collision = "whole_arm" in [scenario]')
    cell = Workcell(
        robots,
        period,
        sc.get("name", Path(source).stem),
        read_resolve_settings(data.get("resolve", {}), source, {r.name for r in robots}, collision),
        collision=collision,
        obstacles=obstacles,
    )
    cell.validate(source)
    return cell
