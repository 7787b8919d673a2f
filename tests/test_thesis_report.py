"""``armduet thesis``: Chapter 6 reproduced whole in one self-contained page.

The report is written once per module through the command line. Checked:

- every figure number 6.1-6.38 and table number 6.1-6.7 is on the page, each
  figure also as ``figures/fig_6_N.png`` and ``.svg``, and the comparison
  tables carry the thesis's printed values and the differences;
- the numbers are the core's: the Table 6.1 row of forward search points
  and the control cases are recomputed here and must match;
- in headless Chromium, offline: no console or page error, no request leaves
  the file, every figure image decodes, and a screenshot of the figures
  shows them drawn (skipped without Chromium, except under CI=true).
"""

from __future__ import annotations

import io
import json
import re
from pathlib import Path

import pytest
from test_report_browser import CHROMIUM, browser_pixels, need_browser

import armduet
from armduet.report import thesis_values

FIGURES = [f"6.{n}" for n in range(1, 39)]
TABLES = [f"6.{n}" for n in range(1, 8)]


@pytest.fixture(scope="module")
def written(tmp_path_factory: pytest.TempPathFactory) -> Path:
    from armduet.cli import main

    out = tmp_path_factory.mktemp("thesis")
    assert main(["thesis", "--out", str(out), "--quiet"]) == 0
    return out / "report.html"


def _text(html: str) -> str:
    return re.sub(r"<[^>]+>", " ", re.sub(r"<(script|style)\b.*?</\1>", " ", html, flags=re.DOTALL))


def test_every_figure_and_table_of_chapter_6_is_there(written: Path) -> None:
    html = written.read_text()
    text = _text(html)
    for number in FIGURES:
        assert re.search(rf"Figure {re.escape(number)}:", text), f"Figure {number} missing"
        stem = "fig_" + number.replace(".", "_")
        for ext in ("png", "svg"):
            f = written.parent / "figures" / f"{stem}.{ext}"
            # A drawn figure is kilobytes; an empty axes is about 5 kB of SVG.
            assert f.exists() and f.stat().st_size > 8000, f
    for number in TABLES:
        assert re.search(rf"Table {re.escape(number)}:", text), f"Table {number} missing"
    assert "Table 5.1:" in text and "Table 5.2:" in text
    # Self-contained: nothing to fetch (figures inline as data: URIs).
    assert not re.search(r'(src|href)="(https?:)?//', html)
    assert html.count('src="data:image/svg+xml;base64,') >= len(FIGURES)
    # A reason wherever ours differ.
    assert text.count("Why ours differ:") >= 6  # 6.1.1, 6.1.2, 6.2, 6.3, 6.4, 5.5


def test_tables_hold_ours_the_thesis_and_the_difference(written: Path) -> None:
    tables = {t["title"]: t for t in json.loads(written.with_suffix(".tables.json").read_text())}
    t61 = tables["Table 6.1: data used in the computer simulation"]
    rows = {r[0]: (r, th, d) for r, th, d in zip(t61["rows"], t61["thesis"], t61["difference"])}
    ours, theirs, diff = rows["number of forward search points"]
    s = armduet.plan_line(
        armduet.Puma560(),
        armduet.THESIS_START,
        armduet.THESIS_END,
        period=0.01,
        method="thesis",
        flags=(-1, -1, 1),
        relaxation="printed",
    ).summary()
    assert ours[1] == s["thesis"][0]["forward_points"]
    assert theirs == [thesis_values.TABLE_6_1["forward_points"]] and diff == [ours[1] - 121]
    t65 = next(t for title, t in tables.items() if title.startswith("Table 6.5:"))
    assert t65["thesis"][0] == list(thesis_values.TABLE_6_5["A"]["pose"])
    t67 = next(t for title, t in tables.items() if title.startswith("Table 6.7:"))
    # Aligned by interpretation: the thesis's final point against ours, and its first break point.
    assert t67["rows"][-1][0] == "Final point" and t67["thesis"][-1] == list(thesis_values.TABLE_6_7[-1][2:])
    assert t67["thesis"][1] == list(thesis_values.TABLE_6_7[1][2:])
    t52 = next(t for title, t in tables.items() if title.startswith("Table 5.2:"))
    assert [th[0] for th in t52["thesis"][:3]] == [r[4] for r in thesis_values.TABLE_5_2]


def test_the_control_cases_meet_the_targets_against_the_tuned_baseline(written: Path) -> None:
    from armduet import control

    tables = {t["title"]: t for t in json.loads(written.with_suffix(".tables.json").read_text())}
    t = next(t for title, t in tables.items() if title.startswith("Control cases"))
    # Every case of example 03, without and with noise.
    assert len(t["rows"]) == 2 * len(control.CASES)
    for r in t["rows"]:
        assert r[2] <= control.TARGET_MM and r[3] <= control.TARGET_DEG and r[5] is True, r
    # The payload cases: the tuned computed torque's RMS is several times the adaptive one's (observed 11-29x).
    assert all(r[8] > 5 for r in t["rows"] if not r[0].startswith("no payload")), t["rows"]


def test_the_page_in_a_browser_offline(written: Path, tmp_path: Path) -> None:
    need_browser()
    from playwright.sync_api import sync_playwright

    errors: list[str] = []
    requests: list[str] = []
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"),
            executable_path=CHROMIUM,
            headless=True,
            args=[
                "--headless",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--disable-background-networking",
            ],
            viewport={"width": 1200, "height": 900},
            offline=True,
        )
        try:
            page = ctx.new_page()
            page.on("console", lambda m: errors.append(f"console: {m.text}") if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(f"page error: {e}"))
            page.on("request", lambda r: requests.append(r.url))
            page.goto(written.as_uri())
            page.wait_for_load_state("load")
            text = page.inner_text("body")
            missing = [n for n in FIGURES if f"Figure {n}:" not in text]
            missing += [f"Table {n}" for n in TABLES if f"Table {n}:" not in text]
            decoded = page.evaluate(
                "Array.from(document.querySelectorAll('figure img')).map(i => [i.alt, i.complete && i.naturalWidth])"
            )
            fig = page.locator("figure", has_text="Figure 6.4:")
            fig.scroll_into_view_if_needed()
            shot = fig.screenshot(path=str(tmp_path / "figure_6_4.png"))
            page.locator("figure", has_text="Figure 6.38:").screenshot(path=str(tmp_path / "figure_6_38.png"))
            page.screenshot(path=str(tmp_path / "page.png"), full_page=False)
        finally:
            ctx.close()
    assert not errors, errors
    assert not [u for u in requests if not (u.startswith("data:") or u == written.as_uri())], requests
    assert not missing, missing
    assert len(decoded) >= len(FIGURES) and all(w and w > 100 for _, w in decoded), decoded
    img = browser_pixels(shot)
    # A drawn figure: curves, markers and text on white; a blank one has spread 0
    # (measured ~0.15 for Figure 6.4), and dark pixels (lines, text) cover > 1 %.
    assert float(img.std()) > 0.05, img.std()
    assert float((img.mean(axis=2) < 0.5).mean()) > 0.01
    assert io.BytesIO(shot).getbuffer().nbytes > 10000


def test_section_6_4_procedure_ts_as_printed(written: Path) -> None:
    tables = {t["title"]: t for t in json.loads(written.with_suffix(".tables.json").read_text())}
    t = tables["Section 6.4: arrivals by pure delay and by speed reduction, and conclusion (2)"]
    rows = {r[0]: (r[1], th[0] if th else None) for r, th in zip(t["rows"], t["thesis"])}
    assert rows["TS curve's servo instants inside the box"][0] == "0"
    ts = rows["arrival by speed reduction (Procedure TS), without relaxation (s)"][0]
    delay = rows["arrival by pure delay, without relaxation (s)"][0]
    # Conclusion (1): TS on l_s later than the pure delay; and TS gains time
    # back since its segments join: 2.10 s when measured, where stopping at
    # rest at l_s took 2.34 s (the thesis's 1.97 s); 2.2 s separates the two.
    assert delay < ts < 2.2
    # Conclusion (2) on the arrivals at rest on the final pose: for region C
    # the pure delay beats TS, for region D TS beats it, as printed (the
    # thesis's 1.93 s and 2.03 s against its 1.97 s). Measured: 2.20 s and
    # 2.31 s against TS's 2.23 s, three and eight periods apart.
    assert rows["region C: delay earlier than TS, arrivals at rest"][0] is True
    assert rows["region D: delay earlier than TS, arrivals at rest"][0] is False
    arrive_c = rows["region C: arrival by pure delay, at rest (s)"][0]
    arrive_d = rows["region D: arrival by pure delay, at rest (s)"][0]
    ts_rest = rows["arrival by Procedure TS with relaxation (s)"][0]
    assert arrive_c < ts_rest < arrive_d
    t67 = tables["Table 6.7: time scheduled trajectory location information"]
    points = [r[0] for r in t67["rows"]]
    # C is the DEC-ACC hand-over, one final search point (the second segment's).
    assert points.count("Break point (DEC-ACC)") == 1 and points.count("Final search point") == 1
    c = t67["rows"][points.index("Break point (DEC-ACC)")]
    # C stands short of l_s, so its time is free of the box: 0.75 s when
    # measured against the thesis's 0.71 s; 0.6-0.8 s brackets both.
    assert 0.6 <= c[7] <= 0.8
