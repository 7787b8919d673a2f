"""The report: its 3D data against the robot model and the planner, its
tables against the planner's summary and the thesis's printed values, a
self-contained page, the figures beside it, the CLI, and the progress helper."""

from __future__ import annotations

import copy
import io
import json
import re
import tomllib
from pathlib import Path

import numpy as np
import pytest

import armduet
from armduet import workcell
from armduet.progress import Progress, progress, quiet_by_default
from armduet.report import Report, link_points, scenario_report, scene_from_plans, sections, thesis_values
from armduet.report.scene import run_from_plans

SCENARIO = workcell.scenario_path("two_pumas_table")


@pytest.fixture(scope="module")
def cell() -> workcell.Workcell:
    return workcell.load_scenario(SCENARIO)


@pytest.fixture(scope="module")
def plans(cell: workcell.Workcell) -> dict[str, workcell.TimedPlan]:
    return cell.plan_all()


def _random_q(robot: armduet.Arm, n: int, seed: int = 7) -> np.ndarray:
    lim = robot.joint_limits
    return np.random.default_rng(seed).uniform(lim[:, 0], lim[:, 1], size=(n, 6))


def test_link_points_end_at_the_hand_and_pass_the_wrist_centre() -> None:
    robot = armduet.Puma560()
    q = _random_q(robot, 500)
    pts = link_points(robot, q)
    T = robot.fk(q)
    # The general chain's points against the PUMA's closed-form fk: only
    # rounding differs; the arm spans ~1 m, so 1e-12 m is many ulps.
    assert np.abs(pts[:, -1] - T[:, :3, 3]).max() < 1e-12
    # Frame 4's origin (axis point of joint 5) is the wrist centre: the hand origin less d6 along z6.
    d6 = robot.dh[5, 2]
    wrist = T[:, :3, 3] - d6 * T[:, :3, 2]
    assert np.abs(pts[:, 9] - wrist).max() < 1e-12
    # Link lengths are constant: |O2 - after d2| = a2, |after d4 - O3| = d4.
    assert np.allclose(np.linalg.norm(pts[:, 5] - pts[:, 4], axis=1), robot.dh[1, 0], atol=1e-12)
    assert np.allclose(np.linalg.norm(pts[:, 8] - pts[:, 7], axis=1), robot.dh[3, 2], atol=1e-12)
    # The DH frames' origins are the link frames' (for the PUMA, exactly DhChain::frames).
    frames = robot.link_frames(q)
    for k, j in ((1, 3), (2, 5), (3, 7), (4, 9), (5, 11), (6, 13)):
        assert np.abs(pts[:, j] - frames[:, k, :3, 3]).max() < 1e-12


def test_scene_spheres_are_the_planned_centres_and_collide_where_detection_says(plans: dict) -> None:
    scene = scene_from_plans(plans)
    run = scene.runs[0]
    for name, plan in plans.items():
        c = plan.centres()
        # The viewer's last link point is the wrist-sphere centre of workcell.TimedPlan.
        assert np.abs(run.points[name][: len(c), -1] - c).max() < 1e-12
        rest = run.points[name][len(c) :, -1]
        assert len(rest) == 0 or np.abs(rest - c[-1]).max() < 1e-12  # rests after its end
    assert len(run.times) == max(len(p.centres()) for p in plans.values())
    det = workcell.detect(plans["robot1"], plans["robot2"])
    # Both robots start at 0 on one period: the detection grid is the scene's grid.
    assert np.allclose(det["times"], run.times)
    assert np.array_equal(run.colliding, det["distances"] < det["radius_sum"])
    hit = np.flatnonzero(run.colliding)
    assert (run.times[hit[0]], run.times[hit[-1]]) == pytest.approx(
        (det["first_collision_time"], det["last_collision_time"])
    )
    data = scene.to_json()
    assert json.loads(json.dumps(data))["runs"][0]["colliding"].count(1) == len(hit)


def test_decimation_keeps_every_colliding_instant_and_both_ends(plans: dict) -> None:
    full = run_from_plans("full", plans)
    thin = run_from_plans("thin", plans, max_frames=40)
    assert len(thin.times) < len(full.times)
    assert thin.colliding.sum() == full.colliding.sum()
    assert thin.times[0] == full.times[0] and thin.times[-1] == full.times[-1]


def test_location_rows_follow_the_planner(plans: dict) -> None:
    robot = armduet.Puma560()
    traj = armduet.plan_line(
        robot,
        armduet.THESIS_START,
        armduet.THESIS_END,
        period=0.01,
        method="thesis",
        flags=armduet.THESIS_FLAGS,
    )
    s = traj.summary()
    rows = {r[0]: r for r in sections.location_rows(traj)}
    assert list(rows) == [
        "Initial point",
        "Break point (ACC-DEC)",
        "Final search point",
        "Relaxed point",
        "Final point",
    ]
    bp = s["break_points"][0]
    assert rows["Break point (ACC-DEC)"][7] == pytest.approx(bp * 0.01)
    fsp = s["thesis"][0]["final_search_point"]
    assert rows["Final search point"][1:4] == pytest.approx(fsp["position_m"], abs=1e-12)
    assert rows["Final search point"][4:7] == pytest.approx(fsp["euler_deg"], abs=1e-9)
    assert rows["Final point"][1:4] == pytest.approx([0.0, 0.44, 0.48])


def test_table_checks_its_shape() -> None:
    rep = Report("t")
    with pytest.raises(armduet.InvalidInputError, match="row 0 has 1 cells for 2 columns"):
        rep.add_table("x", ["a", "b"], [[1]])
    with pytest.raises(armduet.InvalidInputError, match="thesis row 0 has 2 values for 1 columns"):
        rep.add_table("x", ["a", "b"], [[1, 2]], thesis=[[1, 2]])
    with pytest.raises(armduet.InvalidInputError, match="neither .svg nor .png"):
        rep.add_figure("x.txt", "c")


@pytest.fixture(scope="module")
def written(cell: workcell.Workcell, tmp_path_factory: pytest.TempPathFactory) -> Path:
    # A second cell whose robot 2 works 0.5 m further away stands in for a
    # resolved plan here: only the report's plumbing of "after" is under test.
    data = tomllib.loads(SCENARIO.read_text())
    far = copy.deepcopy(data)
    far["robot"][1]["base"]["position"] = [0.0, 1.6, 0.0]
    resolved = workcell.scenario_from_mapping(far, "test").plan_all()
    rep = scenario_report(
        cell, resolved=resolved, resolved_note="Test stand-in for a resolved plan.", quiet=True
    )
    return rep.write(tmp_path_factory.mktemp("rep") / "report.html")


def test_report_is_one_self_contained_file_with_figures_beside_it(written: Path) -> None:
    text = written.read_text()
    assert written.stat().st_size < 5e6
    # Nothing to fetch: no external script, style, image or link target.
    assert not re.search(r"<script[^>]+src=", text)
    assert not re.search(r"<link[^>]+rel=\"stylesheet\"", text)
    srcs = re.findall(r"<img[^>]+src=\"([^\"]+)\"", text)
    assert srcs and all(s.startswith("data:image/") for s in srcs)
    assert not re.search(r"(src|href)=\"https?:", text)
    assert "url(http" not in text and "@import" not in text
    for needle in ('id="armduet-canvas"', 'id="armduet-slider"', 'id="armduet-play"', "armduet-scene-data"):
        assert needle in text
    figs = sorted((written.parent / "figures").iterdir())
    stems = {p.stem for p in figs}
    assert {p.suffix for p in figs} == {".png", ".svg"}
    assert all(
        (written.parent / "figures" / f"{s}.png").exists()
        and (written.parent / "figures" / f"{s}.svg").exists()
        for s in stems
    )
    for must in (
        "collision_map_before",
        "collision_map_after",
        "robot1_joint1",
        "robot2_traveled_length",
        "robot1_torques",
    ):
        assert must in stems
    assert len(srcs) == len(stems)
    scene = json.loads(re.search(r'id="armduet-scene-data">(.*?)</script>', text, re.DOTALL).group(1))
    assert [r["name"] for r in scene["runs"]] == ["original plan", "resolved plan"]
    assert 1 in scene["runs"][0]["colliding"] and 1 not in scene["runs"][1]["colliding"]


def test_thesis_tables_hold_ours_and_the_thesis_values(written: Path) -> None:
    tables = {t["title"]: t for t in json.loads(written.with_suffix(".tables.json").read_text())}
    t63 = tables["Table 6.3: comparison of several break points"]
    rows = {r[0]: (r, th) for r, th in zip(t63["rows"], t63["thesis"])}
    ours84, theirs84 = rows[84]
    assert theirs84 == [True, *thesis_values.TABLE_6_3[84]]
    assert ours84[1] is True and not rows[83][0][1]  # 84 is the first reachable break point, as in the thesis
    # Ours: the planner's own numbers for the chosen break point.
    s = armduet.plan_line(
        armduet.Puma560(),
        armduet.THESIS_START,
        armduet.THESIS_END,
        period=0.01,
        method="thesis",
        flags=armduet.THESIS_FLAGS,
    ).summary()
    fsp = s["thesis"][0]["final_search_point"]
    assert ours84[2] == pytest.approx(fsp["position_error_mm"])
    t64 = tables["Table 6.4: effects of various break points on the final search point"]
    r = next(r for r in t64["rows"] if r[0] == 84 and r[1].startswith("p "))
    assert r[2:5] == pytest.approx(fsp["position_m"])
    t66 = tables["Table 6.6: connected straight line segment location information"]
    assert t66["thesis"][0] == list(thesis_values.TABLE_6_6[0][2:])
    html_text = written.read_text()
    assert "0.041" in html_text and "303" in html_text  # the thesis's break point 84 row


def test_cli_report_writes_the_page(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from armduet.cli import main

    assert main(["report", "two_pumas_table", "--out", str(tmp_path), "--quiet", "--no-thesis-tables"]) == 0
    assert (tmp_path / "report.html").exists()
    assert "report.html" in capsys.readouterr().out
    assert main(["report", str(tmp_path / "missing.toml"), "--out", str(tmp_path)]) == 2
    assert "no such scenario file" in capsys.readouterr().err


class _Tty(io.StringIO):
    def isatty(self) -> bool:
        return True


def test_progress_is_quiet_off_a_terminal_and_counts_on_one(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("ARMDUET_QUIET", raising=False)
    pipe = io.StringIO()
    assert quiet_by_default(pipe)
    with Progress(3, "cases", stream=pipe) as bar:
        for _ in range(3):
            bar.update()
    assert pipe.getvalue() == ""
    tty = _Tty()
    assert not quiet_by_default(tty)
    with Progress(4, "cases", stream=tty, interval=0.0) as bar:
        for _ in range(4):
            bar.update(message="x")
    out = tty.getvalue()
    assert "cases: 4/4 (100%) x" in out and out.endswith("\n")
    monkeypatch.setenv("ARMDUET_QUIET", "1")
    assert quiet_by_default(_Tty())
    assert list(progress(range(5), "n", quiet=True)) == [0, 1, 2, 3, 4]
