"""What ``armduet plan`` writes for a resolution: the trajectories, the
decision, the collision map of every pair before and after, and the Gantt
chart of the schedule."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

from armduet import inputs
from armduet.errors import OutputError
from armduet.outputs import write_json
from armduet.workcell import StandStill, collision_map, curve_on_grid

if TYPE_CHECKING:
    from armduet.resolve.result import Resolution


def write(res: Resolution, out: Path, plots: bool) -> list[Path]:
    # File names come only from robot names that pass armduet.inputs.robot_name (checked again here,
    # for workcells built in Python), and two robots never write the same file.
    stems: dict[str, str] = {}
    for name, plan in res.final.items():
        inputs.robot_name(name, f"robot {name!r}", OutputError)
        for i in range(len(plan.trajectories)):
            stem = name if len(plan.trajectories) == 1 else f"{name}_move{i + 1}"
            if stem.casefold() in stems:
                raise OutputError(
                    f"{out}: robots {stems[stem.casefold()]!r} and {name!r} would both write {stem}.csv"
                )
            stems[stem.casefold()] = name
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise OutputError(f"{out}: cannot create the folder ({err.strerror or err})") from None
    written: list[Path] = []
    for name, plan in res.final.items():
        for i, (traj, start) in enumerate(zip(plan.trajectories, plan.start_times)):
            if isinstance(traj, StandStill):
                continue
            suffix = "" if len(plan.trajectories) == 1 else f"_move{i + 1}"
            written.append(traj.to_csv(out / f"{name}{suffix}.csv"))
            sidecar = out / f"{name}{suffix}.csv.json"
            meta = json.loads(sidecar.read_text())
            meta["start_time_s"] = start
            meta["note"] = (
                "t is the time within the move; the move starts at start_time_s on the workcell clock"
            )
            write_json(sidecar, meta)
    decision = out / "decision.json"
    write_json(decision, res.summary())
    written.append(decision)
    if plots:
        written += map_figures(res, out)
        if res.order is not None and len(res.original) >= 2:
            from armduet.report import cells

            written += cells.write_gantt(res, out, "schedule")
    return written


def pair_maps(res: Resolution, keeping: str, yielding: str) -> dict[str, Any]:
    """The collision map of ``keeping``'s timed trajectory against
    ``yielding``'s path with ``yielding``'s traveled-length curve, before and
    after resolution."""
    out = {}
    for label, plans in (("before", res.original), ("after", res.final)):
        keep, move = plans[keeping], plans[yielding]
        out[label] = {
            "map": collision_map(keep, move),
            "curve": curve_on_grid(keep, move),
            "start": keep.start,
            "period": keep.period,
            "robots": (keeping, yielding),
        }
    return out


def map_figures(res: Resolution, out: Path) -> list[Path]:
    """The maps before and after of the decision's pair (``map_before``,
    ``map_after``) for two robots; of every pair (``map_A_B_before``, ...) for more."""
    from armduet import plots

    paths: list[Path] = []
    if res.cell.resolve.windows or len(res.original) < 2 or res.cell.whole_arm:
        # The figures draw the wrist-sphere map (eq. 4.29); the whole-arm
        # map is not drawn yet.
        return paths
    if len(res.original) == 2:
        d = res.decision or (res.attempts[0] if res.attempts else None)
        if d is None or d.keeping is None:
            return paths
        todo = [(d.keeping, d.yielding, "map")]
    else:
        todo = [(a, b, f"map_{a}_{b}") for a, b in res.pairs()]
    for keeping, yielding, stem in todo:
        for label, m in pair_maps(res, keeping, yielding).items():
            title = f"Collision map {label} resolution: {keeping} against the path of {yielding}"
            paths += plots.collision_map_figure(
                m["map"],
                m["period"],
                out,
                curve=m["curve"],
                name=f"{stem}_{label}",
                title=title,
                start=m["start"],
            )
    return paths
