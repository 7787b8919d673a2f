"""Two (or more) robots in one workcell: scenario files, planning of every
robot's task, wrist-sphere detection between them and the collision map.

Frames: each robot has a base pose in the world frame. A robot's task poses
are given in its own base frame (that is what its inverse kinematics
solves); wrist-sphere centres (the hand-frame origins, thesis Section 2.4)
are reported in the world frame. Units: m, s, rad inside; scenario files
give angles in degrees where a key ends in ``_deg``.

The scenario file format is :mod:`armduet.scenario`'s.
"""

from typing import Any

from armduet.errors import ObstacleError, ScenarioError
from armduet.workcell.cell import Workcell
from armduet.workcell.detection import (
    chord_deviation,
    collision_map,
    curve_on_grid,
    detect,
    map_report,
)
from armduet.workcell.robot import Move, Robot, StandStill
from armduet.workcell.settings import ResolveSettings
from armduet.workcell.stationary import avoid_stationary, detour_poses
from armduet.workcell.timed_plan import TimedPlan

__all__ = [
    "Move",
    "ObstacleError",
    "ResolveSettings",
    "Robot",
    "ScenarioError",
    "StandStill",
    "TimedPlan",
    "Workcell",
    "avoid_stationary",
    "chord_deviation",
    "collision_map",
    "curve_on_grid",
    "detect",
    "detour_poses",
    "map_report",
]

_SCENARIO_NAMES = ("builtin_scenarios", "load_scenario", "scenario_from_mapping", "scenario_path")


def __getattr__(name: str) -> Any:
    if name in _SCENARIO_NAMES:
        from armduet import scenario

        return getattr(scenario, name)
    if name in ("to_jsonable", "write_json"):
        from armduet import outputs

        return getattr(outputs, name)
    raise AttributeError(f"module 'armduet.workcell' has no attribute {name!r}")
