"""Workcells: scenario files, detection between two planned robots, the
collision map, and planning around a stationary robot (Sections 2.4-4.3)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import armduet
from armduet import collision, workcell

SCENARIOS = Path(__file__).resolve().parent.parent / "scenarios"


@pytest.fixture(scope="module")
def table() -> workcell.Workcell:
    return workcell.load_scenario(SCENARIOS / "two_pumas_table.toml")


@pytest.fixture(scope="module")
def report(table: workcell.Workcell) -> dict:
    return workcell.map_report(table, "robot1", "robot2")


def test_builtin_cell_conflicts_and_the_map_has_a_window(table: workcell.Workcell, report: dict) -> None:
    a, b = report["plans"]
    assert (
        a.trajectories[0].summary()["verification"]["passed"]
        and b.trajectories[0].summary()["verification"]["passed"]
    )
    det = report["detection"]
    assert det["collides"] and det["min_margin"] < 0
    windows = np.asarray(report["map"].windows)
    assert len(windows) >= 1
    ks, ke, ls, le = windows[0]
    assert 0 <= ks < ke <= len(a.centres()) - 1 and 0 <= ls < le <= report["map"].path_length
    assert report["curve_check"]["enters"]


def test_map_agrees_with_dense_sampling(report: dict) -> None:
    a, b = report["plans"]
    centres = a.centres()
    verts = b.path_vertices()
    r = a.robot.sphere_radius + b.robot.sphere_radius
    s = np.linspace(0, report["map"].path_length, 20001)
    pts = collision.point_at_length(verts, s)
    iv = np.asarray(report["map"].intervals)
    for k in range(0, len(centres), 10):
        inside = np.linalg.norm(pts - centres[k], axis=1) <= r
        rows = iv[iv[:, 0] == k]
        if not inside.any():
            assert len(rows) == 0
            continue
        # One sample spacing of the dense grid (path length / 20000 ~ 25 um).
        step = s[1] - s[0]
        assert abs(rows[:, 1].min() - s[inside].min()) <= step + 1e-12
        assert abs(rows[:, 2].max() - s[inside].max()) <= step + 1e-12


def test_world_frame_and_description(table: workcell.Workcell, report: dict) -> None:
    _, b = report["plans"]
    # Robot 2's base is turned 180 deg: base (x, y, z) is world (-x, 1.1 - y, z).
    np.testing.assert_allclose(b.centres()[0], [0.25, 0.5, 0.36], atol=1e-12)
    d = table.describe()
    assert [r["sphere_radius_m"] for r in d["robots"]] == [0.1, 0.1]
    assert d["robots"][1]["base_position_m"] == [0.0, 1.1, 0.0]


def test_stationary_robot_both_measures() -> None:
    cell = workcell.load_scenario(SCENARIOS / "stationary_robot.toml")
    r1, r2 = cell.robot("robot1"), cell.robot("robot2")
    obstacle = r2.placement.to_world(r2.moves[0].start[:3])[0]
    results = {}
    for measure in ("curve", "path"):
        res = workcell.avoid_stationary(
            r1, r1.moves[0], obstacle, r2.sphere_radius, measure=measure, allowable=0.005
        )
        assert res["verified"], measure
        assert not res["swept"]["collides"] and res["swept"]["min_margin"] > 0
        det = res["detour"]
        # eqs. (4.20) and (4.25): the via-point count for the allowable deviation,
        # over the whole arc phi (Measure 1) or the arc phi' between the corner points (Measure 2).
        angle = det["phi"] if measure == "curve" else det["arc"]
        assert res["via_count"] == collision.via_count(
            measure, angle, r1.sphere_radius + r2.sphere_radius + 0.001, 0.005
        )
        assert det["deviation"] <= 0.005 + 1e-12
        results[measure] = res
    # Section 4.2.4: Measure (2) needs no more via points than Measure (1).
    assert results["path"]["via_count"] <= results["curve"]["via_count"]


BAD = {
    "missing key 'period'": '[scenario]\nname = "x"\n',
    "sphere_radius \\(m\\): must be positive": None,
    "base.position \\(m\\): must be a list of 3": None,
    "unknown key\\(s\\) \\['speed'\\]": None,
    "move\\[0\\].end .*must be a list of 6": None,
    "overlap at their start poses": None,
    "unreachable pose": None,
    "limits: velocity\\[2\\] must be positive": None,
    "flags: must be \\[ARM, ELBOW, WRIST\\]": None,
    "must be a unique non-empty string": None,
    "not valid TOML": "[scenario\nperiod = 0.01\n",
    "scenario.period: must be positive": None,
    "may_change_path: must be true or false": None,
    "max_start_delay \\(s\\): must be >= 0": None,
    '\\[resolve\\].yield: must be "priority", "auto" or a robot\'s name': None,
    "\\[resolve\\].windows\\[0\\]: needs t start <= end": None,
    "\\[resolve\\].max_segments: must be an integer from 1 to 64": None,
}


def _base_text() -> str:
    return (SCENARIOS / "two_pumas_table.toml").read_text()


def _broken(message: str) -> str:
    t = _base_text()
    edits = {
        "sphere_radius \\(m\\): must be positive": (
            "sphere_radius = 0.10\nlimits",
            "sphere_radius = -0.1\nlimits",
        ),
        "base.position \\(m\\): must be a list of 3": ("position = [0.0, 0.0, 0.0]", "position = [0.0, 0.0]"),
        "unknown key\\(s\\) \\['speed'\\]": ("priority = 1\n", "priority = 1\nspeed = 3\n"),
        "move\\[0\\].end .*must be a list of 6": (
            "end = [0.0, 0.44, 0.48, 30.0, 60.0, 60.0]",
            "end = [0.0, 0.44, 0.48]",
        ),
        "overlap at their start poses": ("position = [0.0, 1.1, 0.0]", "position = [-0.35, 1.06, 0.0]"),
        "unreachable pose": (
            "end = [0.0, 0.44, 0.48, 30.0, 60.0, 60.0]",
            "end = [2.0, 0.44, 0.48, 30.0, 60.0, 60.0]",
        ),
        "limits: velocity\\[2\\] must be positive": (
            'limits = "table_6_2"\npriority = 1',
            (
                'limits = { units = "deg", velocity = [100, -95, 100, 150, 130, 110], '
                "acceleration = [45, 40, 75, 70, 90, 80], jerk = [700, 500, 2100, 4000, 2100, 8100], "
                "torque = false }\npriority = 1"
            ),
        ),
        "flags: must be \\[ARM, ELBOW, WRIST\\]": ("priority = 1\n", "priority = 1\nflags = [1, 2, 1]\n"),
        "must be a unique non-empty string": ('name = "robot2"', 'name = "robot1"'),
        "scenario.period: must be positive": ("period = 0.01", "period = -0.01"),
        "may_change_path: must be true or false": ("may_change_path = true", 'may_change_path = "yes"'),
        "max_start_delay \\(s\\): must be >= 0": (
            "may_change_path = true",
            "may_change_path = true\nmax_start_delay = -0.5",
        ),
        '\\[resolve\\].yield: must be "priority", "auto" or a robot\'s name': (
            "[scenario]",
            '[resolve]\nyield = "robot3"\n\n[scenario]',
        ),
        "\\[resolve\\].windows\\[0\\]: needs t start <= end": (
            "[scenario]",
            "[resolve]\nwindows = [{ t = [0.9, 0.4], length = [0.0, 0.1] }]\n\n[scenario]",
        ),
        "\\[resolve\\].max_segments: must be an integer from 1 to 64": (
            "[scenario]",
            "[resolve]\nmax_segments = 0\n\n[scenario]",
        ),
    }
    old, new = edits[message]
    assert old in t, message
    return t.replace(old, new, 1)


@pytest.mark.parametrize("message", list(BAD))
def test_broken_scenarios_name_the_problem(tmp_path: Path, message: str) -> None:
    text = BAD[message] if BAD[message] is not None else _broken(message)
    path = tmp_path / "broken.toml"
    path.write_text(text)
    with pytest.raises(workcell.ScenarioError, match=message) as err:
        workcell.load_scenario(path)
    assert str(path) in str(err.value)
    assert isinstance(err.value, armduet.Error)


def test_cli_map(tmp_path: Path) -> None:
    out = subprocess.run(
        [sys.executable, "-m", "armduet.cli", "map", str(SCENARIOS / "two_pumas_table.toml"), "--out", "m"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    assert "window k_s" in out.stdout and "collide from" in out.stdout
    data = json.loads((tmp_path / "m" / "map.json").read_text())
    assert data["workcell"]["robots"][0]["sphere_radius_m"] == 0.1
    assert data["map"]["windows"]
    assert (tmp_path / "m" / "map.png").stat().st_size > 1000 and (tmp_path / "m" / "map.npz").exists()
    bad = subprocess.run(
        [sys.executable, "-m", "armduet.cli", "map", "nope.toml"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert bad.returncode == 2 and "no such scenario file" in bad.stderr
