"""Whole arms, tools and fixed obstacles in workcells.

The final plans are checked here independently of the core: forward
kinematics of q by the thesis's DH table (Appendix A) in numpy, every capsule
placed from its link-frame ends, and distances by coal (its capsule and box
shapes), at every servo instant and at ten sub-steps between (the joints
interpolated linearly between set points, the reference the core's swept
check covers).
"""

from __future__ import annotations

import copy

import numpy as np
import pytest

from armduet import geometry, resolve, scenario
from armduet.errors import ObstacleError
from armduet.readers import read_toml

coal = pytest.importorskip("coal")

# Thesis Appendix A (PUMA560.md): standard DH, A_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
PUMA_ALPHA = np.radians([-90.0, 0.0, 90.0, -90.0, 90.0, 0.0])
PUMA_A = np.array([0.0, 0.432, -0.02032, 0.0, 0.0, 0.0])
PUMA_D = np.array([0.0, 0.1485, 0.0, 0.432, 0.0, 0.0585])

#: coal's GJK/EPA stops at a tolerance of about 1e-6 m for capsule-box
#: pairs (capsule-capsule is closed form); a plan kept 1 mm clear (the
#: required clearance) passes with 1e-6 m to spare for that tolerance.
COAL_TOL = 1e-6


def dh_frames(q: np.ndarray) -> np.ndarray:
    """Frames 0..6 (7, 4, 4) of the thesis's PUMA 560 at q (rad), base frame."""
    out = [np.eye(4)]
    t = np.eye(4)
    for i in range(6):
        c, s = np.cos(q[i]), np.sin(q[i])
        ca, sa = np.cos(PUMA_ALPHA[i]), np.sin(PUMA_ALPHA[i])
        a = np.array(
            [
                [c, -s * ca, s * sa, PUMA_A[i] * c],
                [s, c * ca, -c * sa, PUMA_A[i] * s],
                [0.0, sa, ca, PUMA_D[i]],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
        t = t @ a
        out.append(t)
    return np.array(out)


def capsule_object(a: np.ndarray, b: np.ndarray, radius: float) -> coal.CollisionObject:
    """A coal capsule (axis along its local z, centred) between world points a and b."""
    axis = b - a
    length = float(np.linalg.norm(axis))
    z = axis / length if length > 0 else np.array([0.0, 0.0, 1.0])
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    rot = np.column_stack([x, np.cross(z, x), z])
    shape = coal.Capsule(radius, length) if length > 0 else coal.Sphere(radius)
    return coal.CollisionObject(shape, coal.Transform3s(rot, 0.5 * (a + b)))


def distance(o1: coal.CollisionObject, o2: coal.CollisionObject) -> float:
    req, res = coal.DistanceRequest(), coal.DistanceResult()
    return float(coal.distance(o1, o2, req, res))


def world_capsules(robot, q: np.ndarray) -> list[tuple[str, int, coal.CollisionObject]]:
    """Every part of the robot's geometry at q, in the world."""
    frames = dh_frames(q)
    base = np.eye(4)
    base[:3, :3] = robot.placement.base_rotation
    base[:3, 3] = robot.placement.base_position
    out = []
    for part in robot.collision_geometry().parts:
        f = base @ frames[part["frame"]]
        a = f[:3, :3] @ np.asarray(part["a"]) + f[:3, 3]
        b = f[:3, :3] @ np.asarray(part["b"]) + f[:3, 3]
        out.append((part["kind"], part["frame"], capsule_object(a, b, part["radius"])))
    return out


def obstacle_objects(cell) -> list[tuple[str, coal.CollisionObject]]:
    out = []
    for o in cell.obstacles:
        assert o.kind == "box", "this check covers the built-in scenarios' boxes"
        shape = coal.Box(*(2.0 * np.asarray(o.params["half_extents"])))
        out.append(
            (
                o.name,
                coal.CollisionObject(shape, coal.Transform3s(o.params["rotation"], o.params["position"])),
            )
        )
    return out


def q_at(plan, t: float) -> np.ndarray:
    """The plan's joint vector at time t: linear between set points, resting before and after."""
    q = plan.joints()[0]
    s = (t - plan.start) / plan.period
    if s <= 0:
        return q[0]
    if s >= len(q) - 1:
        return q[-1]
    i = int(np.floor(s))
    u = s - i
    return q[i] + u * (q[min(i + 1, len(q) - 1)] - q[i])


def independent_clearances(cell, plans, substeps: int = 10) -> dict[str, float]:
    """Least coal distance (m) per robot pair and per robot-obstacle pair over
    every servo instant and ``substeps`` sub-steps between."""
    period = cell.period
    t0 = min(p.start for p in plans.values())
    t1 = max(p.end for p in plans.values())
    times = t0 + np.arange(int(round((t1 - t0) / period)) * substeps + 1) * (period / substeps)
    names = list(plans)
    obstacles = obstacle_objects(cell)
    least: dict[str, float] = {}
    for t in times:
        parts = {n: world_capsules(cell.robot(n), q_at(plans[n], t)) for n in names}
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                d = min(distance(pa[2], pb[2]) for pa in parts[a] for pb in parts[b])
                least[f"{a}-{b}"] = min(least.get(f"{a}-{b}", np.inf), d)
            for oname, obj in obstacles:
                # Parts fixed to the base (frame 0) stand on the floor, not on the table.
                d = min(distance(pa[2], obj) for pa in parts[a] if pa[1] > 0)
                least[f"{a}-{oname}"] = min(least.get(f"{a}-{oname}", np.inf), d)
    return least


@pytest.fixture(scope="module")
def table_fixture():
    cell = scenario.load_scenario(scenario.scenario_path("table_fixture"))
    return cell, resolve.resolve(cell).require()


def test_table_fixture_is_whole_arm_with_obstacles(table_fixture):
    cell, _ = table_fixture
    assert cell.collision == "whole_arm"
    assert [o.name for o in cell.obstacles] == ["table", "fixture"]
    kinds = [p["kind"] for p in cell.robot("robot1").collision_geometry().parts]
    assert kinds[:6] == [f"link{i}" for i in range(1, 7)] and "tool" in kinds


def test_table_fixture_line_is_refused_without_path_changes():
    """Robot 1's straight line drives its tool into the fixture: a typed
    error naming the part, the obstacle, lambda and the penetration."""
    data = read_toml(scenario.scenario_path("table_fixture"), ValueError, "scenario")
    data["robot"][0]["may_change_path"] = False
    fixed = scenario.scenario_from_mapping(data)
    with pytest.raises(ObstacleError) as err:
        fixed.plan("robot1")
    e = err.value
    assert (e.robot, e.obstacle) == ("robot1", "fixture")
    # The wrist or the tool meets it (the line runs 3 cm above the fixture's top, the tool forward).
    assert e.part in ("link4", "link5", "link6", "tool")
    # The fixture stands at the middle of the line (x = 0 of -0.3 .. 0.3 m).
    assert 0.3 < e.lam < 0.7
    assert 0.0 < e.penetration < 0.2
    assert "fixture" in str(e) and "lambda" in str(e)


def test_table_fixture_resolved_plans_clear_independently(table_fixture):
    """Must-show 3: the final plans keep the required clearance between the
    robots and from the table and fixture at every servo instant and ten
    sub-steps between, by numpy FK and coal."""
    cell, res = table_fixture
    assert res.check["passed"]
    plans = res.final
    # Robot 1 was sent over the fixture: its path has more corners than its line.
    assert len(plans["robot1"].path_vertices()) > 2
    least = independent_clearances(cell, plans)
    required = cell.resolve.clearance
    assert set(least) == {
        "robot1-robot2",
        "robot1-table",
        "robot1-fixture",
        "robot2-table",
        "robot2-fixture",
    }
    for pair, d in least.items():
        assert d >= required - COAL_TOL, f"{pair}: {d * 1e3:.3f} mm < {required * 1e3:.1f} mm"


@pytest.fixture(scope="module")
def reach_over():
    cell = scenario.load_scenario(scenario.scenario_path("whole_arm_reach_over"))
    return cell, resolve.resolve(cell)


def hand_centres(robot, plan, times: np.ndarray) -> np.ndarray:
    """The hand-frame origin (the wrist sphere's centre, Section 2.4) in the world at ``times``, by numpy FK."""
    out = []
    for t in times:
        f = dh_frames(q_at(plan, t))[6]
        out.append(robot.placement.base_rotation @ f[:3, 3] + robot.placement.base_position)
    return np.array(out)


def test_reach_over_only_the_whole_arm_model_sees_the_conflict(reach_over):
    """Must-show 3, first half: on the plans as first made (both robots start
    at once), robot 2's hand passes through robot 1's forearm, by numpy FK and
    coal, while the two wrist spheres stay far apart; the whole-arm resolver
    finds the conflict, and the same scenario with collision = "wrist_sphere"
    finds none."""
    cell, res = reach_over
    assert cell.collision == "whole_arm"
    first = res.original
    assert all(p.start == 0.0 for p in first.values())
    # Independently: the arms overlap by centimetres (coal's 1e-6 m tolerance is far below that).
    least = independent_clearances(cell, first, substeps=2)
    assert least["robot1-robot2"] < -0.05, least
    # ... while the wrist spheres (10 cm each) keep over 30 cm between them at every instant.
    t = np.arange(0.0, max(p.end for p in first.values()) + 1e-9, cell.period / 2)
    gap = np.linalg.norm(
        hand_centres(cell.robot("robot1"), first["robot1"], t)
        - hand_centres(cell.robot("robot2"), first["robot2"], t),
        axis=1,
    )
    radii = cell.robot("robot1").sphere_radius + cell.robot("robot2").sphere_radius
    assert gap.min() - radii > 0.3, gap.min()
    # The whole-arm resolver sees it (robot 2, the lower priority, yields) ...
    assert any(a.conflict for a in res.attempts)
    assert res.decision.yielding == "robot2"
    # ... the thesis's model of the same cell does not.
    data = read_toml(scenario.scenario_path("whole_arm_reach_over"), ValueError, "scenario")
    data["scenario"]["collision"] = "wrist_sphere"
    spheres = scenario.scenario_from_mapping(data, "reach over, wrist spheres")
    assert spheres.collision == "wrist_sphere"
    sres = resolve.resolve(spheres, baselines=False)
    assert not any(a.conflict for a in sres.attempts)
    assert not sres.check["pairs"][0]["swept_collides"]


def test_reach_over_resolved_plans_clear_independently(reach_over):
    """Must-show 3: the resolved plans keep the required clearance (the
    whole-arm default, 5 mm) between every pair of parts at every servo
    instant and ten sub-steps between, by numpy FK and coal."""
    cell, res = reach_over
    res.require()
    assert res.check["passed"]
    required = cell.resolve.clearance
    assert required == pytest.approx(geometry.WHOLE_ARM_CLEARANCE)
    assert "tracking" in cell.resolve.describe()["clearance_source"]
    plans = res.final
    # Robot 2 waits at its start (case 1), its path unchanged.
    assert plans["robot2"].start > 0.5
    least = independent_clearances(cell, plans)
    assert set(least) == {"robot1-robot2"}
    d = least["robot1-robot2"]
    assert d >= required - COAL_TOL, f"{d * 1e3:.3f} mm < {required * 1e3:.1f} mm"


def test_thesis_scenarios_use_the_wrist_sphere():
    """Must-show 5: every built-in scenario written for the thesis says so."""
    for name, path in scenario.builtin_scenarios().items():
        data = read_toml(path, ValueError, "scenario")
        cell = scenario.load_scenario(path)
        if name == "table_fixture" or name.startswith("whole_arm"):
            assert cell.collision == "whole_arm"
        else:
            assert data["scenario"]["collision"] == "wrist_sphere", name
            assert cell.collision == "wrist_sphere"


def test_collision_default_and_thesis_recognition():
    base = read_toml(scenario.scenario_path("case1_delay"), ValueError, "scenario")
    data = copy.deepcopy(base)
    del data["scenario"]["collision"]
    # PUMAs with the Table 6.2 limits and sphere radii: a thesis scenario.
    assert scenario.scenario_from_mapping(data).collision == "wrist_sphere"
    for r in data["robot"]:
        r["limits"] = "model"
    assert scenario.scenario_from_mapping(data).collision == "whole_arm"
    data["scenario"]["collision"] = "spheres"
    with pytest.raises(scenario.ScenarioError, match="scenario.collision: must be one of"):
        scenario.scenario_from_mapping(data)


def test_obstacle_keys_are_checked():
    data = read_toml(scenario.scenario_path("table_fixture"), ValueError, "scenario")
    bad = copy.deepcopy(data)
    bad["obstacle"][0]["half_extents"] = [0.6, -0.2, 0.02]
    with pytest.raises(scenario.ScenarioError, match="half_extents .m.: must be positive"):
        scenario.scenario_from_mapping(bad)
    bad = copy.deepcopy(data)
    bad["obstacle"][1]["type"] = "cone"
    with pytest.raises(scenario.ScenarioError, match="type: must be one of"):
        scenario.scenario_from_mapping(bad)
    bad = copy.deepcopy(data)
    bad["scenario"]["collision"] = "wrist_sphere"
    for r in bad["robot"]:
        r.pop("tool", None)
        r["sphere_radius"] = 0.1
    with pytest.raises(scenario.ScenarioError, match="needs collision"):
        scenario.scenario_from_mapping(bad)


def test_whole_arm_cell_beyond_two_robots_is_refused():
    """The cell coordinator (three or more robots, tasks of several moves)
    judges wrist spheres: a whole-arm cell it would have to coordinate is
    refused with a ScenarioError naming the count, never resolved on spheres."""
    data = read_toml(scenario.scenario_path("three_pumas_table"), ValueError, "scenario")
    assert scenario.scenario_from_mapping(copy.deepcopy(data)).collision == "wrist_sphere"
    data["scenario"]["collision"] = "whole_arm"
    cell = scenario.scenario_from_mapping(data, "three")
    with pytest.raises(scenario.ScenarioError, match=r"resolves two robots with one move each \(3 robots\)"):
        resolve.resolve(cell)


def test_reach_over_scene_draws_capsules_and_marks_the_overlapping_links(reach_over):
    """The report's 3D view of a whole-arm cell: every frame
    carries each robot's posed capsules, which parts overlap another robot's
    (drawn red) and the closest pair; checked against coal at every 10th
    frame, and the overlapping links are robot 1's upper arm and forearm and
    robot 2's wrist and hand."""
    from armduet.report.scene import scene_from_plans

    cell, res = reach_over
    scene = scene_from_plans(res.original, res.final)
    names = {r["name"]: r["partNames"] for r in scene.robots}
    assert names["robot1"][:6] == [f"link{i}" for i in range(1, 7)]
    original, resolved = scene.runs
    for run in (original, resolved):
        for k in range(0, len(run.times), 10):
            t = run.times[k]
            plans = res.final if run is resolved else res.original
            parts = {n: world_capsules(cell.robot(n), q_at(p, t)) for n, p in plans.items()}
            d = min(distance(pa[2], pb[2]) for pa in parts["robot1"] for pb in parts["robot2"])
            # coal's GJK/EPA tolerance (COAL_TOL); the scene's distance is the core's exact one.
            assert run.distance[k] == pytest.approx(d, abs=COAL_TOL), (run.name, t)
            assert bool(run.colliding[k]) == (run.distance[k] < 0)
    red = {n: {names[n][i] for i in np.flatnonzero(h.any(axis=0))} for n, h in original.hits.items()}
    assert red == {"robot1": {"link2", "link3"}, "robot2": {"link4", "link5", "link6"}}
    worst = int(np.argmin(original.distance))
    r1, p1, r2, p2 = original.closest[worst]
    assert (r1, names[r1][p1], r2, names[r2][p2]) == ("robot1", "link3", "robot2", "link6")
    assert not resolved.colliding.any() and not any(h.any() for h in resolved.hits.values())
    data = scene.to_json()["runs"][0]
    assert (
        len(data["capsules"]["robot1"][0]) == len(names["robot1"])
        and len(data["capsules"]["robot1"][0][0]) == 6
    )


def test_table_fixture_scene_draws_the_obstacles_and_marks_parts_inside_them(table_fixture):
    """The 3D view draws the table and the fixture (boxes by their corners),
    and marks red a part inside an obstacle: a sphere put around robot 2's
    hand marks its hand parts, and nothing of robot 1."""
    from armduet.geometry import Obstacle
    from armduet.report.scene import scene_from_plans

    cell, res = table_fixture
    scene = scene_from_plans(res.final, None, obstacles=cell.obstacles)
    assert [o["name"] for o in scene.obstacles] == ["table", "fixture"]
    fixture = np.array(scene.obstacles[1]["corners"])
    # The fixture's corners: centre (0, 0.55, -0.015) m, half extents (0.06, 0.06, 0.285) m.
    assert np.allclose(fixture.min(axis=0), [-0.06, 0.49, -0.3]) and np.allclose(
        fixture.max(axis=0), [0.06, 0.61, 0.27]
    )
    assert not scene.runs[0].colliding.any()
    robot2 = cell.robot("robot2")
    hand = (
        robot2.placement.base_matrix @ robot2.placement.arm.link_frames(res.final["robot2"].joints()[0][0])[6]
    )[:3, 3]
    ball = Obstacle("ball", "sphere", {"centre": hand, "radius": 0.02})
    run = scene_from_plans(res.final, None, obstacles=[*cell.obstacles, ball]).runs[0]
    names = [p["kind"] for p in robot2.collision_geometry().parts]
    red = {names[i] for i in np.flatnonzero(run.hits["robot2"][0])}
    assert red and red <= {"link4", "link5", "link6"}, red
    assert not run.hits["robot1"][0].any()


def test_report_of_table_fixture_goes_around_the_fixture(tmp_path):
    """`armduet report` plans as `armduet plan` does (robot 1's line over the
    fixture) and reports a whole-arm resolution, which has no lower bound on
    the makespan; it used to stop at the fixture (ObstacleError) and then at
    the missing bound."""
    import json

    from armduet.cli import main

    out = tmp_path / "rep"
    assert main(["report", "table_fixture", "--out", str(out), "--no-thesis-tables", "--quiet"]) == 0
    html = (out / "report.html").read_text()
    start = html.index('id="armduet-scene-data"')
    data = json.loads(html[html.index(">", start) + 1 : html.index("</script>", start)])
    assert [o["name"] for o in data["obstacles"]] == ["table", "fixture"]
    assert "capsules" in data["runs"][0]
