"""Report parts for a cell of several robots: the schedule as a Gantt chart
(who moves, waits and dwells when), the order of the robots and the orders
tried, the baselines beside ours, and a collision map per pair before and
after coordination."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from armduet.plots import pyplot
from armduet.report.builder import Report

#: Colours of the Gantt chart's bars.
COLOURS = {
    "move": "#2b6cb0",
    "changed": "#6b46c1",
    "wait": "#a0aec0",
    "dwell": "#dd6b20",
    "inside": "#718096",
}


def schedule_rows(res: Any) -> list[dict[str, Any]]:
    """Per robot of the kept order (in that order): its bars as
    (kind, start s, end s, label), kind one of "move", "changed" (a move on a
    new timing or path: speed reduction, a detour), "wait" (before a move,
    beyond its dwell), "dwell", "inside" (a wait inside a move, at l_s)."""
    o = res.order
    if o is None:
        return []
    rows = []
    for name in o.robots:
        plan = res.final[name]
        moves = o.timelines.get(name, [])
        bars = []
        for i, m in enumerate(moves):
            if m["wait"] > 1e-9:
                bars.append(("wait", m["earliest"], m["start"], f"wait {m['wait']:.2f} s"))
            # A delay shows as the wait before the move; "changed" is a new timing or path of the move itself.
            kind = "move" if m["strategy"] in ("original", "delay_at_start") else "changed"
            bars.append((kind, m["start"], m["arrival"], f"move {i + 1}: {m['strategy']}"))
            if m.get("wait_inside"):
                mid = m["start"] + 0.5 * (m["arrival"] - m["start"])
                bars.append(("inside", mid, mid, f"waits {m['wait_inside']:.2f} s inside"))
            dwell = plan.moves[i].dwell if i < len(plan.moves) else 0.0
            if dwell > 0:
                bars.append(("dwell", m["arrival"], m["arrival"] + dwell, f"dwell {dwell:.2f} s"))
        rows.append({"robot": name, "bars": bars})
    return rows


def gantt_figure(res: Any) -> Any:
    """The Gantt chart of the kept schedule: a row per robot, bars for moves
    (changed ones in violet), waits (grey), dwells (orange); the makespan and
    the baselines' as lines."""
    plt = pyplot()
    rows = schedule_rows(res)
    fig, ax = plt.subplots(figsize=(9, 0.6 * len(rows) + 1.8))
    for y, row in enumerate(reversed(rows)):
        for kind, a, b, _label in row["bars"]:
            if kind == "inside":
                ax.plot([a], [y], marker="|", ms=14, color=COLOURS[kind])
                continue
            ax.barh(y, b - a, left=a, height=0.55, color=COLOURS[kind], edgecolor="white", lw=0.5)
    ax.set_yticks(range(len(rows)), [r["robot"] for r in reversed(rows)])
    lines = [("ours", res.makespan, "k", "-")]
    for name, style in (("sequential", ":"), ("interlocks", "--")):
        b = res.baselines.get(name) if res.baselines else None
        if b is not None and b.get("makespan") is not None:
            lines.append((name, b["makespan"], "C3", style))
    for label, t, colour, style in lines:
        if t is not None:
            ax.axvline(t, color=colour, ls=style, lw=1.0, label=f"{label}: {t:.2f} s")
    from matplotlib.patches import Patch

    handles = [Patch(color=COLOURS[k], label=k) for k in ("move", "changed", "wait", "dwell")]
    ax.legend(
        handles=handles + ax.get_legend_handles_labels()[0],
        fontsize=8,
        loc="upper left",
        bbox_to_anchor=(1, 1),
    )
    ax.set_xlabel("time (s)")
    o = res.order
    if o is not None and o.kind == "interleaved":
        ax.set_title(f"Schedule: {o.label}")
    else:
        ax.set_title(f"Schedule (order {o.label if o else ''}; the first keeps its plan)")
    ax.grid(axis="x", alpha=0.3)
    fig.tight_layout()
    return fig


def write_gantt(res: Any, out: Path, name: str) -> list[Path]:
    """The Gantt chart as ``name``.png and .svg in ``out``."""
    plt = pyplot()
    fig = gantt_figure(res)
    paths = []
    for ext in ("png", "svg"):
        p = out / f"{name}.{ext}"
        fig.savefig(p, dpi=120, bbox_inches="tight")
        paths.append(p)
    plt.close(fig)
    return paths


def add_cell(rep: Report, res: Any) -> None:
    """The coordination of the cell's robots: the order kept and why, every
    order tried, each robot's waits, the baselines, the Gantt chart, and a
    collision map per pair before and after."""
    from armduet.report.sections import add_collision_map

    if res.cell.resolve.windows or not res.orders:
        return
    o = res.order
    base = {k: v for k, v in (res.baselines or {}).items() if v is not None}
    if o is not None:
        text = (
            f"The robots in the order {o.label}: the first keeps its plan, each later one yields to "
            f"all before it, move by move"
            + (" (then, refined, each robot resolved again against all the others)" if o.refined else "")
            + f". Makespan {o.makespan:.2f} s"
            # The whole-arm pair resolver computes no lower bound.
            + (
                f" (no order can finish before {res.lower_bound:.2f} s, every robot's own arrival)."
                if res.lower_bound is not None
                else "."
            )
        )
    else:
        text = f"No order of the robots can be completed: {res.reason}"
    rep.add_section("Coordination of the cell", text)
    rows = [[x.label, x.makespan, None if x.failure is None else x.failure.line()[:200]] for x in res.orders]
    rep.add_table("Orders tried", ["order", "makespan (s)", "why not"], rows, formats=[None, ".2f", None])
    if base:
        rows = [["ours", res.makespan, True, ""]] + [
            [name, b["makespan"], b["clear"], b["failure"] or ""] for name, b in base.items()
        ]
        rep.add_table(
            "Makespan beside the baselines",
            ["schedule", "makespan (s)", "collision-free", "note"],
            rows,
            formats=[None, ".2f", None, None],
            note="sequential: one robot at a time; interlocks: interference zones from the swept volumes' "
            "overlaps, a robot waiting at the last set point before a zone another robot is in (instant stops: "
            "an optimistic baseline).",
        )
    if o is None:
        return
    rows = []
    for name in o.robots:
        for i, m in enumerate(o.timelines.get(name, [])):
            rows.append(
                [name, i + 1, m["start"], m["wait"], m["arrival"], m["strategy"], m["deviation"] * 100]
            )
    rep.add_table(
        "Schedule",
        ["robot", "move", "start (s)", "wait before (s)", "arrival (s)", "how", "path deviation (cm)"],
        rows,
        formats=[None, "d", ".2f", ".2f", ".2f", None, ".1f"],
    )
    fig = gantt_figure(res)
    rep.add_figure(fig, "Gantt chart of the schedule: moves, waits and dwells of every robot", name="gantt")
    pyplot().close(fig)
    rows = [
        [
            f"{p['robots'][0]}-{p['robots'][1]}",
            p["swept_min_margin_m"] * 1e3,
            p["swept_min_distance_m"] * 1e3,
            p["swept_min_distance_time_s"],
        ]
        for p in res.check.get("pairs", [])
    ]
    rep.add_table(
        "Every pair after coordination (independent swept check)",
        ["pair", "swept margin (mm)", "closest distance (mm)", "at (s)"],
        rows,
        formats=[None, ".2f", ".1f", ".2f"],
    )
    from armduet.resolve import files

    for a, b in res.pairs():
        for label, m in files.pair_maps(res, a, b).items():
            add_collision_map(
                rep,
                m["map"],
                m["period"],
                m["curve"],
                f"Collision map {label}: {a} against the path of {b}",
                f"Collision map {label} coordination: {a}'s servo time against the traveled length of {b}'s "
                f"path; windows dashed, {b}'s traveled-length curve solid",
                name=f"map_{a}_{b}_{label}",
                start=m["start"],
            )
