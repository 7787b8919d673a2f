"""Two different arms in one cell: the built-in
``ur5e_kr6_table`` scenario, a UR5e and a KUKA KR6 R900 sharing a table,
planned, its conflict resolved, verified, executed on MuJoCo under the
adaptive controller with an unknown 2 kg payload, and drawn in the report;
and the MuJoCo plant of every built-in arm against the core's dynamics.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest

import armduet
from armduet.mujoco_plant import ArmSpec, MujocoPlant, core_payload

#: The first two robot colours of python/armduet/report/viewer.js (COLORS), RGB.
VIEW_COLORS = [(0x2B, 0x6C, 0xB0), (0xC0, 0x56, 0x21)]


@pytest.mark.parametrize("name", [n for n in armduet.arm_names() if n != "puma560"])
def test_mujoco_plant_of_every_arm_matches_the_core(name: str) -> None:
    robot = armduet.arm(name)
    spec = ArmSpec(armduet.Placement("arm", robot))
    plant = MujocoPlant(robot, [spec])
    plant.set_payload(0, 1.3)
    payload = core_payload(1.3, spec)
    rng = np.random.default_rng(6)
    for _ in range(10):
        q, qd, qdd = rng.uniform(-2, 2, 6), rng.uniform(-2, 2, 6), rng.uniform(-5, 5, 6)
        m_core = robot.mass_matrix(q, payload=payload, check_range=False)
        # MuJoCo's CRBA on its own body tree against the core's: 1e-10 kg m^2 is
        # ~1e3 roundings of O(1) sums; a wrong frame, inertia or armature shows at >= 1e-4.
        assert np.abs(plant.mass_matrix(0, q) - m_core).max() < 1e-10, name
        t_core = robot.inverse_dynamics(q, qd, qdd, payload=payload, check_range=False)
        t_mj = plant.inverse_dynamics(0, q, qd, qdd)
        assert np.abs(t_mj - t_core).max() < 1e-9 * max(1.0, np.abs(t_core).max()), name
        # The plant's hand is the core's.
        plant.set_state(0, q)
        hand = plant.data.xpos[plant._payload_body[0]]
        assert np.abs(hand - robot.fk(q, check_range=False)[:3, 3]).max() < 1e-12


@pytest.fixture(scope="module")
def executed() -> tuple:
    from armduet.control import run_scenario

    return run_scenario("ur5e_kr6_table", ["adaptive"], payload_kg=2.0)


def test_ur5e_kr6_conflict_is_resolved_and_executed_within_a_millimetre(executed: tuple) -> None:
    plans, sims, info = executed
    assert {p.name: p.placement.arm.key for p in plans} == {"ur5e": "ur5e", "kr6": "kuka_kr6_r900"}
    # The original plans collide; the KUKA (lower priority) yields and the resolved plans are checked.
    assert info["resolution"]["yielding"] == "kr6", info
    assert info["resolution"]["strategy"] == "delay_at_start", info
    assert all(m > 0 for m in info["resolution"]["planned_swept_margin_m"]), info
    s = sims[0]
    assert s.plan_clearance > 0 and s.executed_clearance > 0
    for r in s.robots:
        # The bound: hand error <= 1 mm under the adaptive controller with an
        # unknown 2 kg payload picked up at t = 0.
        assert r.position_error.max() <= 1e-3, (r.name, r.position_error.max())
        # Orientation (observed UR5e 0.134 deg, KR6 0.049 deg, both in the first
        # periods after the unknown 2 kg is felt): 0.2 deg; the input matrix held
        # at G(0) gave the KR6 10.5 deg at the end of its 57 deg turn of joint 1.
        assert np.degrees(r.orientation_error.max()) <= 0.2, (r.name, np.degrees(r.orientation_error.max()))


def test_ur5e_kr6_report_draws_both_arms(tmp_path) -> None:
    from armduet import scenario
    from armduet.report import write_scenario_report
    from armduet.report.scene import link_points

    cell = scenario.load_scenario(scenario.scenario_path("ur5e_kr6_table"))
    page = write_scenario_report(cell, tmp_path, thesis_tables=False, quiet=True)
    text = page.read_text()
    assert "ur5e" in text and "kr6" in text
    # The drawing's last point is each arm's hand (the wrist-sphere centre), its first the base.
    for r in cell.robots:
        q = np.zeros(6)
        pts = link_points(r.placement.arm, q)[0]
        assert np.abs(pts[-1] - r.placement.arm.fk(q, check_range=False)[:3, 3]).max() < 1e-12
        assert np.abs(pts[0]).max() == 0.0


def test_ur5e_kr6_report_in_the_browser(tmp_path) -> None:
    """The 3D view of the two-model cell: both arms drawn, each in its colour."""
    from test_report_browser import CHROMIUM, browser_pixels, need_browser

    need_browser()
    from playwright.sync_api import sync_playwright

    from armduet import scenario
    from armduet.report import write_scenario_report

    cell = scenario.load_scenario(scenario.scenario_path("ur5e_kr6_table"))
    page_file = write_scenario_report(cell, tmp_path / "report", thesis_tables=False, quiet=True)
    errors: list[str] = []
    shot_path = os.environ.get("ARMDUET_SCREENSHOT_DIR")
    with sync_playwright() as pw:
        browser = pw.chromium.launch(
            executable_path=CHROMIUM, headless=True, args=["--no-sandbox", "--disable-gpu"]
        )
        try:
            page = browser.new_page(viewport={"width": 1200, "height": 900})
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.goto(page_file.as_uri())
            page.wait_for_function("window.armduetView && window.armduetView.ready === true", timeout=15000)
            canvas = page.locator("#armduet-canvas")
            canvas.scroll_into_view_if_needed()
            page.evaluate("window.armduetView.setTime(0.5)")
            png = canvas.screenshot()
            if shot_path:
                Path(shot_path, "ur5e_kr6_view.png").write_bytes(png)
        finally:
            browser.close()
    assert not errors, errors
    img = browser_pixels(png)
    # Both robots' colours (viewer.js COLORS[0], COLORS[1]) cover many pixels.
    for rgb in VIEW_COLORS:
        near = (np.abs(img - np.array(rgb) / 255.0).max(axis=2) < 0.08).sum()
        assert near > 500, (rgb, near)
