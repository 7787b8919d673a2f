"""Every scenario shipped in scenarios/ runs and verifies: each robot's plan
passes the verifier, and where the scenario has a conflict to resolve (two
robots or more, or assumed collision windows) the resolution is solved and its
final check passes."""

from __future__ import annotations

import pytest

from armduet import workcell

NAMES = sorted(workcell.builtin_scenarios())


def test_the_chapter_6_and_two_robot_scenarios_are_all_there() -> None:
    expected = {
        "table_6_1_line",
        "section_6_2_eslt",
        "section_6_3_connected",
        "section_6_4",
        "case1_delay",
        "case2_path_modification",
        "case3_deadline",
        "case4_other_yields",
        "stationary_robot",
        "two_pumas_table",
        "three_pumas_table",
        "four_arms_conveyor",
    }
    assert expected <= set(NAMES)


@pytest.mark.parametrize("name", NAMES)
def test_scenario_runs_and_verifies(name: str, resolved_scenario) -> None:
    cell = workcell.load_scenario(workcell.builtin_scenarios()[name])
    # Robots that may change their path go around fixed obstacles, as `armduet plan` does.
    plans = cell.plan_all(avoid_obstacles=True)
    for plan in plans.values():
        for traj in plan.trajectories:
            if isinstance(traj, workcell.StandStill):
                continue
            v = traj.summary()["verification"]
            assert v["passed"], (name, v["violations"][:3])
    moving = [
        n for n, p in plans.items() if not all(isinstance(t, workcell.StandStill) for t in p.trajectories)
    ]
    if cell.resolve.windows or (len(plans) >= 2 and moving):
        res = resolved_scenario(name)[2]
        assert res.solved, res.reason
        assert res.check["passed"], res.check
    if name == "section_6_2_eslt":
        assert plans["robot1"].trajectories[0].summary()["thesis"][0]["eslt"]
