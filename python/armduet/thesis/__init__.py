"""Chapter 6 of the thesis reproduced whole, with ours beside it.

``armduet thesis --out DIR`` (and :func:`write_thesis_report`) writes one
self-contained HTML report, built by :class:`armduet.report.Report` like
``armduet report``, with

- every table of Chapter 6 (6.1-6.7) and every figure (6.1-6.38), the
  thesis's printed numbers beside ours with the difference, and a sentence
  on why wherever ours differ, naming the figure that shows it;
- the operation counts and the cycle time beside Tables 5.1 and 5.2;
- Chapter 5's control cases on MuJoCo against the tuned baseline;

and every figure again as PNG and SVG in ``DIR/figures/``.

Every number of ours is computed by the core when the report is built, so
the report follows the algorithms as they stand. Where the thesis and the
transcript disagree with themselves (Table 6.5's rows, Table 6.3's totals)
the report says so with the numbers. The printed values are in
:mod:`armduet.report.thesis_values`.
"""

from __future__ import annotations

import time
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Any

from armduet.progress import Progress
from armduet.report.builder import Report
from armduet.report.figures import FigurePool
from armduet.thesis import common
from armduet.thesis.common import CORNER_END, END, START, attempt, plan_line
from armduet.thesis.control import section_5_5, section_control
from armduet.thesis.paths import compute_eslt, section_6_2, section_6_3
from armduet.thesis.planning import section_6_1_1, section_6_1_2
from armduet.thesis.scheduling import compute_schedule, section_6_4


class _Lazy(dict):  # type: ignore[type-arg]
    """A dict whose values may be futures, resolved when first read."""

    def __getitem__(self, key: str) -> Any:
        v = super().__getitem__(key)
        if isinstance(v, Future):
            v = v.result()
            super().__setitem__(key, v)
        return v


def compute(quiet: bool | None = None, executor: ThreadPoolExecutor | None = None) -> dict[str, Any]:
    """Every plan and run the report needs, by the core as it stands. With
    ``executor`` the Table 6.5 attempts, the schedule of Section 6.4 and the
    control cases are only started (threads: the core releases the GIL while
    it plans) and the returned dict waits for each when it is read, so that
    the figures of Sections 6.1-6.3 are built meanwhile. Each computation is
    independent: the results are the same in any order."""
    from armduet import control

    bar = Progress(5, "thesis", quiet=quiet)
    ctx: dict[str, Any] = _Lazy()
    own = executor is None
    ex = executor or ThreadPoolExecutor(3)
    try:
        ctx["schedule"] = ex.submit(compute_schedule)
        ctx["control"] = ex.submit(control.case_table)
        eslt: dict[str, Any] = {}
        started = ex.submit(compute_eslt, eslt)
        for key in ("eslt_attempts", "eslt_used", "eslt_points", "branch_check"):
            ctx[key] = ex.submit(lambda k=key: (started.result(), eslt[k])[1])
        _compute_plans(ctx, bar)
    finally:
        if own:
            ex.shutdown(wait=True)
            ctx = _Lazy({k: ctx[k] for k in ctx})
    ctx["bar"] = bar
    return ctx


def _compute_plans(ctx: dict[str, Any], bar: Progress) -> None:
    """The plans of Sections 6.1-6.3 into ``ctx``."""
    ctx["line"] = plan_line([START, END], 0.01, relaxation="printed")
    ctx["line_stop"] = plan_line([START, END], 0.01)
    bar.update(1, "Section 6.1.1")
    ctx["periods"] = {
        p: attempt(plan_line, [START, END], p, relaxation="printed") for p in (0.01, 0.02, 0.03)
    }
    ctx["strict30"] = attempt(
        plan_line, [START, END], 0.03, relaxation="printed", tuning={"strict_estimate": True}
    )
    bar.update(1, "Section 6.1.2")
    ctx["path"] = plan_line([START, END, CORNER_END], 0.01)
    ctx["path_spline"] = attempt(plan_line, [START, END, CORNER_END], 0.01, relaxation="spline")
    bar.update(1, "Section 6.3")


def thesis_report(quiet: bool | None = None) -> Report:
    """The Chapter 6 report (see the module docstring); add to it, then write it.
    Its figures are rendered by a :class:`FigurePool` (worker processes) while
    the core computes and the next figures are built; :meth:`Report.write`
    waits for them."""
    pool = FigurePool()
    common.POOL = pool
    try:
        return _thesis_report(quiet)
    finally:
        common.POOL = None
        # Waits for the figures submitted (their results stay with the report).
        pool.close()


def _thesis_report(quiet: bool | None) -> Report:
    with ThreadPoolExecutor(3) as ex:
        return _build(compute(quiet, ex))


def _build(ctx: dict[str, Any]) -> Report:
    bar = ctx.pop("bar")
    rep = Report(
        "armduet: the thesis's Chapter 6 reproduced",
        subtitle="B. H. Lee, An Approach to Motion Planning and Motion Control of Two Robots in a Common Workspace, "
        "University of Michigan, 1985. Every table and figure of Chapter 6, the thesis's printed numbers beside ours.",
    )
    rep.add_section(
        "How to read this report",
        "Each table shows ours beside the thesis's printed value and the difference (ours minus thesis) where both "
        "are numbers. Below each comparison, 'Why ours differ' gives the reason with the figure that shows it. The "
        "thesis's figures are lost from the transcript; ours carry the thesis's printed instants as dotted red "
        "lines, and the path figures its printed points as hollow circles. Every number of ours is computed by "
        "armduet's core when this report is built.",
    )
    section_6_1_1(rep, ctx)
    section_6_1_2(rep, ctx)
    section_6_2(rep, ctx)
    section_6_3(rep, ctx)
    bar.update(1, "figures 6.1-6.28")
    section_6_4(rep, ctx)
    section_5_5(rep)
    section_control(rep, ctx["control"])
    bar.update(1, "figures 6.29-6.38, Chapter 5")
    bar.close()
    return rep


def write_thesis_report(out_dir: str | Path, quiet: bool | None = None) -> Path:
    """Writes ``out_dir/report.html`` (self-contained), ``out_dir/figures/``
    (every figure as PNG and SVG, ``fig_6_N``) and ``report.tables.json``;
    returns the HTML path."""
    return thesis_report(quiet).write(Path(out_dir) / "report.html")


# ------------------------------------------------------------------ command line
def add_cli_parser(sub: Any) -> None:
    """The ``armduet thesis`` subcommand's parser (wired in :mod:`armduet.cli`)."""
    p = sub.add_parser(
        "thesis",
        help="write the thesis's Chapter 6 reproduced whole: every table and figure beside ours",
        description=(
            "Plans, schedules and simulates everything Chapter 6 of the thesis reports (Tables 6.1-6.7, "
            "Figures 6.1-6.38) and Tables 5.1-5.2, and writes one self-contained HTML report with the thesis's "
            "printed numbers beside ours, the differences and why, to DIR/report.html, every figure as PNG and "
            "SVG to DIR/figures/, and the tables to DIR/report.tables.json."
        ),
    )
    p.add_argument("--out", default="thesis_out", help="output folder (default thesis_out)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")


def cli_main(args: Any) -> int:
    """Runs ``armduet thesis``; returns the exit status."""
    t0 = time.perf_counter()
    path = write_thesis_report(args.out, quiet=True if args.quiet else None)
    n = len(list((path.parent / "figures").glob("fig_6_*.svg")))
    print(
        f"wrote {path} ({n} figures of Chapter 6 in {path.parent / 'figures'}) in {time.perf_counter() - t0:.0f} s"
    )
    return 0
