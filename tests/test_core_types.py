"""The TypedDicts of armduet.core_types against the dicts armduet._core
returns: every required key present, no key the type does not name, and
each value of the declared kind (recursively through nested dicts, lists,
tuples and unions). A key added, dropped or renamed in the bindings'
output structs, or a value of another type, fails here."""

from __future__ import annotations

import types
import typing
from typing import Any, Literal, Union, get_args, get_origin, is_typeddict

import numpy as np
import pytest

import armduet
from armduet import _core, core_types, workcell
from armduet.resolve import cell as cell_resolution

_HINTS = {**vars(core_types), **vars(_core)}


def _hints(td: type) -> dict[str, Any]:
    # localns: the forward references (Trajectory, Arm) of core_types evaluate in its own module otherwise.
    return typing.get_type_hints(td, localns=_HINTS)


def _matches(value: Any, tp: Any, where: str) -> str | None:
    """None when ``value`` is of type ``tp``, else why not (with the key path)."""
    if tp is Any:
        return None
    if is_typeddict(tp):
        if not isinstance(value, dict):
            return f"{where}: {type(value).__name__}, expected a {tp.__name__} dict"
        missing = tp.__required_keys__ - set(value)
        extra = set(value) - tp.__required_keys__ - tp.__optional_keys__
        if missing or extra:
            return f"{where} ({tp.__name__}): missing {sorted(missing)}, not declared {sorted(extra)}"
        hints = _hints(tp)
        for key, v in value.items():
            why = _matches(v, hints[key], f"{where}.{key}")
            if why:
                return why
        return None
    origin = get_origin(tp)
    if origin in (Union, types.UnionType):
        reasons = [_matches(value, arg, where) for arg in get_args(tp)]
        return None if any(r is None for r in reasons) else " / ".join(r for r in reasons if r)
    if origin is Literal:
        return None if value in get_args(tp) else f"{where}: {value!r} not in {get_args(tp)}"
    if tp is type(None):
        return None if value is None else f"{where}: {value!r}, expected None"
    if origin is np.ndarray or tp is np.ndarray:
        return (
            None if isinstance(value, np.ndarray) else f"{where}: {type(value).__name__}, expected an array"
        )
    if origin is list:
        if not isinstance(value, list):
            return f"{where}: {type(value).__name__}, expected a list"
        (item,) = get_args(tp)
        return next((w for i, v in enumerate(value) if (w := _matches(v, item, f"{where}[{i}]"))), None)
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, tuple) or len(value) != len(args):
            return f"{where}: {value!r}, expected a tuple of {len(args)}"
        return next(
            (w for i, (v, a) in enumerate(zip(value, args)) if (w := _matches(v, a, f"{where}[{i}]"))), None
        )
    if origin is dict:
        key_t, value_t = get_args(tp)
        if not isinstance(value, dict):
            return f"{where}: {type(value).__name__}, expected a dict"
        return next(
            (
                w
                for k, v in value.items()
                if (w := _matches(k, key_t, where) or _matches(v, value_t, f"{where}[{k!r}]"))
            ),
            None,
        )
    if tp is float:
        # An int where a float is declared would print differently in JSON: refused.
        return None if type(value) is float else f"{where}: {value!r}, expected a float"
    if tp is int:
        return None if type(value) is int else f"{where}: {value!r}, expected an int"
    if isinstance(tp, type):
        return None if isinstance(value, tp) else f"{where}: {type(value).__name__}, expected {tp.__name__}"
    raise AssertionError(f"{where}: the checker does not know {tp!r}")


def check(value: Any, tp: Any) -> None:
    why = _matches(value, tp, "result")
    assert why is None, why


def test_the_checker_fails_on_a_wrong_key_or_value() -> None:
    good = {"t_start": 0.0, "t_end": 1.0, "length_start": 0.0, "length_end": 0.5}
    check(good, core_types.Window)
    assert _matches({**good, "extra": 1}, core_types.Window, "w")
    assert _matches({k: v for k, v in good.items() if k != "t_end"}, core_types.Window, "w")
    assert _matches({**good, "t_end": 1}, core_types.Window, "w")


@pytest.fixture(scope="module")
def robot() -> armduet.Arm:
    return armduet.Puma560()


@pytest.fixture(scope="module")
def line(robot: armduet.Arm) -> armduet.Trajectory:
    return armduet.plan_line(robot, armduet.THESIS_START, armduet.THESIS_END, period=0.01)


def test_robot_outputs(robot: armduet.Arm) -> None:
    check(robot.describe(), core_types.ArmDescription)
    check(armduet.Arm.builtin("ur5e").describe(), core_types.ArmDescription)
    check(robot.torque_envelope, core_types.TorqueEnvelope)
    assert robot.smoothness_limits is None
    check(armduet.Arm.builtin("ur5e").smoothness_limits, core_types.SmoothnessLimits)


def test_plan_outputs(robot: armduet.Arm, line: armduet.Trajectory) -> None:
    check(line.native.summary(), core_types.Summary)
    thesis = armduet.plan_line(robot, armduet.THESIS_START, armduet.THESIS_END, period=0.01, method="thesis")
    s = thesis.native.summary()
    check(s, core_types.Summary)
    assert s["thesis"] and s["thesis"][0]["final_search_point"] is not None
    v, a, j = _core.table_6_2()
    for torque in (False, True):
        report = _core.verify_trajectory(
            robot, line.q, period=0.01, velocity=v, acceleration=a, jerk=j, torque=torque
        )
        check(report, core_types.VerifierReport)
        assert all(("torque" in u) == torque for u in report["usage"])


def test_sphere_and_map_outputs() -> None:
    t = np.linspace(0, 1, 11)[:, None]
    a = np.hstack([t, 0 * t, 0 * t])
    b = np.hstack([1 - t, 0 * t + 0.05, 0 * t])
    check(_core.detect_spheres(a, 0.1, 0.0, b, 0.1, 0.0, 0.1, 0.1), core_types.SphereDetection)
    check(_core.detect_swept(a, 0.1, 0.0, b, 0.1, 0.0, 0.1, 0.1, 0.01, 0.0), core_types.SweptDetection)
    cmap = _core.collision_map(a, np.array([[1.0, 0.05, 0.0], [0.0, 0.05, 0.0]]), 0.2)
    check(cmap.regions, list[core_types.MapRegion])
    check(cmap.check_curve(np.linspace(0, 1, 11)), core_types.CurveCheck)
    data = cmap.to_dict()
    check(data, core_types.MapData)
    # The rows keep their instants and regions as ints (as JSON shows them).
    assert data["intervals"] and all(type(r[0]) is int and type(r[3]) is int for r in data["intervals"])
    start, end, centre = [0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.05, 0.0, 0.0]
    check(_core.stationary_crossing(start, end, centre, 0.3), core_types.Crossing)
    assert _core.stationary_crossing(start, end, [5.0, 0.0, 0.0], 0.3) is None
    for measure in ("curve", "path"):
        check(_core.stationary_detour(start, end, centre, 0.3, measure, 0.02), core_types.Detour)
    check(_core.stationary_detour(start, end, [5.0, 0.0, 0.0], 0.3, "curve", 0.02), core_types.Detour)


def test_whole_arm_outputs(robot: armduet.Arm, line: armduet.Trajectory) -> None:
    one = _core.capsule_distance([0, 0, 0], [1, 0, 0], 0.1, [0, 1, 0], [1, 1, 0], 0.1)
    check(one, core_types.Separation)
    assert type(one["distance"]) is float
    batch = _core.capsule_sphere_distance([[0, 0, 0]] * 2, [[1, 0, 0]] * 2, 0.1, [0, 1, 0], 0.1)
    check(batch, core_types.Separation)
    assert batch["distance"].shape == (2,)
    check(
        _core.capsule_box_distance([0, 0, 0], [1, 0, 0], 0.1, np.eye(4), [0.1, 0.1, 0.1]),
        core_types.Separation,
    )
    check(_core.capsule_half_space_distance([0, 0, 1], [1, 0, 1], 0.1, [0, 0, 1], 0.0), core_types.Separation)
    g = _core.ArmGeometry.puma560()
    check(g.parts, list[core_types.Part])
    check(_core.ArmGeometry.puma560_pedestal(), core_types.Part)
    # The parts read back as specs.
    assert len(_core.ArmGeometry(g.parts)) == len(g)
    frames = robot.link_frames(line.q[:3])
    check(g.pose(frames[0]), core_types.PosedParts)
    far = np.eye(4)
    far[0, 3] = 2.0
    for f in (frames[0], frames):
        check(_core.arm_distance(g, f, g, frames[0], base_b=far), core_types.ArmPairDistance)
        obstacles = [
            {"type": "sphere", "centre": [0.5, 0.5, 0.5], "radius": 0.1},
            {"type": "half_space", "normal": [0, 0, 1], "offset": -0.7},
        ]
        check(_core.arm_obstacle_distance(g, f, obstacles), core_types.ArmObstacleDistance)
    swept = _core.detect_swept_whole_arm(
        robot,
        g,
        line.q,
        period=0.01,
        arm_b=robot,
        geometry_b=g,
        q_b=line.q,
        base_b=far,
        obstacles=[{"type": "box", "pose": far, "half_extents": [0.1, 0.1, 0.1]}],
    )
    check(swept, core_types.SweptWholeArm)
    assert swept["pair"] is not None and swept["obstacles"] is not None


def test_resolution_outputs(robot: armduet.Arm, line: armduet.Trajectory) -> None:
    raw = _core.resolve_pair(
        robot,
        line.native,
        base_position=[0, 0, 0],
        base_rotation=np.eye(3),
        radius=0.1,
        windows=[(0.2, 0.6, 0.0, 1.0)],
        may_change_path=False,
    )
    check(raw, core_types.ConflictResolution)
    assert raw["candidates"]
    cell = workcell.load_scenario(workcell.builtin_scenarios()["case1_delay"])
    plans = cell.plan_all(avoid_obstacles=True)
    answer = cell_resolution.coordinate(cell, plans)
    check(answer, core_types.CellResolution)
    assert answer["kept"] is not None and answer["sequential"] is not None


def test_control_outputs(robot: armduet.Arm) -> None:
    check(_core.control_operation_counts(), core_types.OperationCounts)
    check(_core.tune_baseline_gain("computed_torque", 0.01, robot), core_types.BaselineGain)
