"""The report in a real browser: headless Chromium (the distribution's
package, /usr/bin/chromium, driven by Playwright with that executable; no
browser is downloaded) opens the report of the built-in two-robot cell from
a file with the network blocked and checks:

- no console error and no uncaught page error, and no request leaves the page
  (every resource is inline: only the file itself and data: URIs load);
- the 3D view draws something (the canvas screenshot's pixel spread is far
  from a blank canvas's);
- moving the time slider changes the arms' pose (the screenshots differ), and
  an instant where the original plan collides shows red spheres.

Skips when Chromium or Playwright is missing, except under CI=true, where it fails.
"""

from __future__ import annotations

import io
import os
import shutil
from pathlib import Path

import numpy as np
import pytest

CHROMIUM = os.environ.get("ARMDUET_CHROMIUM") or shutil.which("chromium") or "/usr/bin/chromium"
IN_CI = os.environ.get("CI", "").lower() == "true"


def need_browser() -> None:
    reason = None
    if not Path(CHROMIUM).exists():
        reason = f"no Chromium at {CHROMIUM} (Debian: apt-get install chromium)"
    else:
        try:
            import playwright.sync_api  # noqa: F401
        except ImportError:
            reason = "the Python package playwright is not installed (pip install '.[test]')"
    if reason:
        if IN_CI:
            pytest.fail(f"CI=true but {reason}")
        pytest.skip(reason)


def browser_pixels(png: bytes) -> np.ndarray:
    import matplotlib.image as mpimg

    return mpimg.imread(io.BytesIO(png), format="png")[..., :3]


@pytest.fixture(scope="module")
def report(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from armduet import workcell
    from armduet.report import write_scenario_report

    cell = workcell.load_scenario(workcell.scenario_path("two_pumas_table"))
    out = tmp_path_factory.mktemp("report")
    # The thesis tables are tested in test_report.py; here only the page matters.
    return write_scenario_report(cell, out, thesis_tables=False, quiet=True)


def test_report_opens_without_errors_and_the_slider_moves_the_arms(report: Path, tmp_path: Path) -> None:
    need_browser()
    from playwright.sync_api import sync_playwright

    errors: list[str] = []
    requests: list[str] = []
    flags = [
        "--headless",
        "--no-sandbox",
        "--disable-gpu",
        "--disable-quic",
        "--no-first-run",
        "--disable-background-networking",
        "--disable-component-update",
        "--disable-sync",
    ]
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=flags,
            viewport={"width": 1200, "height": 900},
            offline=True,
        )
        try:
            page = ctx.new_page()
            page.on(
                "console",
                lambda m: errors.append(f"console {m.type}: {m.text}") if m.type == "error" else None,
            )
            page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
            page.on("request", lambda r: requests.append(r.url))
            page.goto(report.as_uri())
            page.wait_for_function("window.armduetView && window.armduetView.ready === true", timeout=15000)
            canvas = page.locator("#armduet-canvas")
            canvas.scroll_into_view_if_needed()
            state = page.evaluate("window.armduetView.state()")
            assert state["frames"] > 100, state
            shots = {}
            for name, t in (("start", 0.0), ("collision", 1.07), ("late", 1.6)):
                page.evaluate(f"window.armduetView.setTime({t})")
                shots[name] = canvas.screenshot(path=str(tmp_path / f"view_{name}.png"))
            assert (
                page.evaluate("window.armduetView.state().colliding") is True
            )  # 1.6 s: still colliding (last 1.61 s)
            page.evaluate("window.armduetView.setTime(1.07)")
            assert page.evaluate("window.armduetView.state().colliding") is True
            # The slider itself, as a user moves it: keyboard on the focused range input.
            slider = page.locator("#armduet-slider")
            slider.focus()
            page.keyboard.press("Home")
            home = canvas.screenshot(path=str(tmp_path / "view_slider_home.png"))
            for _ in range(60):
                page.keyboard.press("ArrowRight")
            moved = canvas.screenshot(path=str(tmp_path / "view_slider_moved.png"))
            assert page.evaluate("window.armduetView.state().frame") == 60
            assert page.locator("#armduet-time").inner_text().startswith("t = 0.60 s")
            ticks = page.locator(".armduet-tick").count()
            page.locator("#armduet-play").click()
            page.wait_for_timeout(300)
            playing = page.evaluate("window.armduetView.state()")
            page.locator("#armduet-play").click()
        finally:
            ctx.close()
    assert not errors, errors
    outside = [u for u in requests if not (u.startswith("data:") or u == report.as_uri())]
    assert not outside, f"the report fetched {outside}"

    start, collision = browser_pixels(shots["start"]), browser_pixels(shots["collision"])
    # A blank canvas has spread 0; the drawn view (grid, arms, spheres on a
    # light background) spreads far more than 0.01 (measured ~0.1).
    assert float(start.std()) > 0.01, start.std()
    changed = np.abs(start - collision).max(axis=2) > 0.1
    # The arms move by tens of cm between 0 and 1.07 s: thousands of pixels change.
    assert changed.sum() > 2000, changed.sum()

    # Red spheres (the original plan's collision) at 1.07 s, none at 0 s.
    def red(img: np.ndarray) -> int:
        return int(((img[..., 0] > 0.75) & (img[..., 1] < 0.45) & (img[..., 2] < 0.45)).sum())

    assert red(collision) > red(start) + 1000, (red(collision), red(start))
    assert (np.abs(browser_pixels(home) - browser_pixels(moved)).max(axis=2) > 0.1).sum() > 2000
    assert ticks == 1  # one colliding interval, 0.74-1.61 s
    assert playing["playing"] is True


def test_whole_arm_report_draws_red_capsules_where_the_arms_overlap(tmp_path: Path) -> None:
    """The 3D view of a whole-arm cell draws every capsule and turns
    red the links that overlap (whole_arm_reach_over's original plan at its
    deepest overlap, 1.34 s), none at t = 0; no page errors."""
    need_browser()
    from playwright.sync_api import sync_playwright

    from armduet import workcell
    from armduet.report import write_scenario_report

    cell = workcell.load_scenario(workcell.scenario_path("whole_arm_reach_over"))
    page_path = write_scenario_report(cell, tmp_path / "report", thesis_tables=False, quiet=True)
    errors: list[str] = []
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=["--headless", "--no-sandbox", "--disable-gpu", "--no-first-run"],
            viewport={"width": 1200, "height": 900},
            offline=True,
        )
        try:
            page = ctx.new_page()
            page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.goto(page_path.as_uri())
            page.wait_for_function("window.armduetView && window.armduetView.ready === true", timeout=15000)
            canvas = page.locator("#armduet-canvas")
            canvas.scroll_into_view_if_needed()
            page.evaluate("window.armduetView.setRun(0)")
            page.evaluate("window.armduetView.setTime(0)")
            start = browser_pixels(canvas.screenshot())
            page.evaluate("window.armduetView.setTime(1.34)")
            assert page.evaluate("window.armduetView.state().colliding") is True
            overlap = browser_pixels(canvas.screenshot())
        finally:
            ctx.close()
    assert not errors, errors

    def red(img: np.ndarray) -> int:
        return int(((img[..., 0] > 0.75) & (img[..., 1] < 0.45) & (img[..., 2] < 0.45)).sum())

    # Five capsules turn red (robot 1's upper arm and forearm, robot 2's wrist and hand): thousands of pixels.
    assert red(overlap) > red(start) + 1000, (red(overlap), red(start))
