"""The decision for a workcell: every order of the robots tried, the one
kept, the plans before and after, the baselines, and the independent check.

Units: s, m; positions in the world frame unless a name says ``base``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from armduet import _core
from armduet.resolve.model import Attempt, Order
from armduet.workcell import TimedPlan, Workcell

# No collision-free plan under the constraints; raised by the core for a
# construction that does not exist, and by :meth:`Resolution.require`.
ConflictError = _core.ConflictError


@dataclass
class Resolution:
    """The decision for a workcell: the order kept (``orders[kept]``), every
    order tried (each robot resolved against all before it, move by move),
    the plans before and after, the baselines run beside it (``baselines``:
    ``sequential`` and ``interlocks``, each with its makespan, s), and the
    independent check of the final plans."""

    cell: Workcell
    original: dict[str, TimedPlan]
    orders: list[Order]
    kept: int | None
    check: dict[str, Any]
    baselines: dict[str, Any] = field(default_factory=dict)
    lower_bound: float | None = None
    deadlock: bool = False

    @property
    def solved(self) -> bool:
        return self.kept is not None

    @property
    def attempts(self) -> list[Attempt]:
        """Every move resolution made, order by order, in the order tried."""
        return [a for o in self.orders for a in o.attempts]

    @property
    def order(self) -> Order | None:
        """The kept order."""
        return None if self.kept is None else self.orders[self.kept]

    @property
    def decision(self) -> Attempt | None:
        """The kept order's first move resolution that had a conflict (else its first)."""
        o = self.order
        if o is None or not o.attempts:
            return None
        return next((a for a in o.attempts if a.conflict), o.attempts[0])

    @property
    def final(self) -> dict[str, TimedPlan]:
        """The plans to run: the kept order's, or the originals when unsolved."""
        o = self.order
        if o is None:
            return self.original
        return {n: o.plans.get(n, p) for n, p in self.original.items()}

    @property
    def makespan(self) -> float | None:
        """The latest arrival of the kept order (s)."""
        return None if self.order is None else self.order.makespan

    @property
    def reason(self) -> str | None:
        if self.solved:
            return None
        lines = []
        for o in self.orders:
            if o.failure is not None:
                f = o.failure
                move = "" if f.move is None or self.move_count(f.robot) == 1 else f" (move {f.move + 1})"
                pair = f" [in the way: {f.blocking}]" if f.blocking and len(self.original) > 2 else ""
                lines.append(f"with {f.robot!r} yielding{move}{pair}: {f.reason}")
            else:
                lines.extend(f"with {a.yielding!r} yielding: {a.reason}" for a in o.attempts if a.reason)
        text = "; ".join(lines) or "no robot may yield"
        if self.deadlock:
            text = "deadlock: in every order a robot is blocked by another at rest; " + text
        return text

    def move_count(self, name: str) -> int:
        """How many moves robot ``name`` makes (standing still is none)."""
        return sum(1 for t in self.original[name].trajectories if hasattr(t, "q"))

    def require(self) -> Resolution:
        """Self, or :class:`ConflictError` when there is no solution."""
        if not self.solved:
            raise ConflictError(f"no collision-free plan for {self.cell.name!r}: {self.reason}")
        return self

    def waits(self) -> dict[str, list[float]]:
        """Each robot's wait before each of its moves beyond its dwell (s), in the kept order."""
        return {} if self.order is None else self.order.waits

    def account(self) -> str:
        """A short account for a terminal: the decision (for two robots with
        one move each, the alternatives that worked; for a cell, the order and
        each robot's waits and changed moves), the baselines, and the final
        check of each pair."""
        lines = []
        d = self.decision
        first = self.attempts[0] if self.attempts else None
        o = self.order
        conflicting = [a for a in (o.attempts if o else []) if a.conflict]
        simple = len(self.original) <= 2 and all(self.move_count(n) <= 1 for n in self.original)
        if first is not None and not first.conflict and not conflicting:
            lines.append(
                "no conflict: the planned trajectories are clear (swept check)"
                if self.solved
                else f"NO SOLUTION under the constraints: {self.reason}"
            )
        elif d is None or o is None:
            lines.append(f"NO SOLUTION under the constraints: {self.reason}")
        elif simple:
            lines.append(_attempt_line(d, False))
            ok = [a for a in d.alternatives[1:] if a.ok]
            lines.append(
                "alternatives: "
                + ", ".join(
                    f"{a.strategy} {a.arrival:.2f} s{'' if a.admissible else ' (inadmissible)'}" for a in ok
                )
            )
        else:
            lines.append(
                f"order: {o.label}; makespan {o.makespan:.2f} s (no order can finish before {self.lower_bound:.2f} s)"
            )
            for name in o.robots:
                parts = []
                for i, m in enumerate(o.timelines.get(name, [])):
                    bits = []
                    if m["wait"] > 1e-9:
                        bits.append(f"waits {m['wait']:.2f} s")
                    if m["strategy"] != "original":
                        bits.append(m["strategy"])
                    if m.get("wait_inside"):
                        bits.append(f"waits {m['wait_inside']:.2f} s on the way")
                    if bits:
                        parts.append(f"move {i + 1} {', '.join(bits)}")
                end = self.final[name].end
                lines.append(f"  {name}: {'; '.join(parts) or 'its plan as it was'}; done at {end:.2f} s")
        for name, b in self.baselines.items():
            if b is not None:
                span = "-" if b["makespan"] is None else f"{b['makespan']:.2f} s"
                lines.append(
                    f"baseline {name}: makespan {span}" + ("" if b["clear"] else f" ({b['failure']})")
                )
        chk = self.check
        if chk.get("collision") == "whole_arm":
            for pair in chk["pairs"]:
                lines.append(
                    f"final check {pair['robots'][0]}-{pair['robots'][1]} (whole arms): closest "
                    f"{pair['swept_min_distance_m'] * 1e3:.1f} mm ({pair['closest'][0]} - {pair['closest'][1]}) at "
                    f"{pair['swept_min_distance_time_s']:.2f} s, required {chk['required_clearance_m'] * 1e3:.1f} mm; "
                    f"{'PASSED' if not pair['swept_collides'] else 'FAILED'}"
                )
            for ob in chk["obstacles"]:
                lines.append(
                    f"final check {ob['robot']}-obstacles: closest {ob['min_distance_m'] * 1e3:.1f} mm "
                    f"({ob['closest'][0]} - {ob['closest'][1]}) at {ob['min_distance_time_s']:.2f} s; "
                    f"{'PASSED' if not ob['swept_collides'] else 'FAILED'}"
                )
            lines.append(
                f"verified {all(chk['verified'].values())}; {'PASSED' if chk['passed'] else 'FAILED'}"
            )
            return "\n".join(lines)
        for pair in chk["pairs"]:
            lines.append(
                f"final check {pair['robots'][0]}-{pair['robots'][1]}: swept margin {pair['swept_min_margin_m'] * 1e3:.2f} mm, "
                f"closest {pair['swept_min_distance_m'] * 1e3:.1f} mm at {pair['swept_min_distance_time_s']:.2f} s; "
                f"verified {all(chk['verified'].values())}; {'PASSED' if chk['passed'] else 'FAILED'}"
            )
        return "\n".join(lines)

    def summary(self) -> dict[str, Any]:
        """Everything recorded in decision.json: the workcell (base poses,
        sphere radii, rules), every order tried with its failure or makespan,
        the kept order with every robot's waits, each attempt with every
        alternative, the choice, durations before and after, the baselines,
        every pair's margin, and the final check."""
        before = {n: {"start_s": p.start, "end_s": p.end} for n, p in self.original.items()}
        after = {n: {"start_s": p.start, "end_s": p.end} for n, p in self.final.items()}
        o = self.order
        return {
            "workcell": self.cell.describe(),
            "solved": self.solved,
            "reason": self.reason,
            "deadlock": self.deadlock,
            "order": None if o is None else o.robots,
            "waits_s": self.waits(),
            "schedule": None if o is None else o.timelines,
            "decision": None if self.decision is None else self.decision.describe(),
            "attempts": [a.describe() for a in self.attempts],
            "orders": [x.describe() for x in self.orders],
            "before": before,
            "after": after,
            "makespan_before_s": max(p.end for p in self.original.values()),
            "makespan_after_s": max(p.end for p in self.final.values()),
            "lower_bound_s": self.lower_bound,
            "baselines": self.baselines,
            "pairs": [
                {"robots": p["robots"], "swept_min_margin_m": p["swept_min_margin_m"]}
                for p in self.check["pairs"]
            ],
            "check": self.check,
        }

    def write(self, out_dir: str | Path, plots: bool = True) -> list[Path]:
        """Writes ``<robot>.csv`` (with ``.json`` sidecars) for each final
        trajectory, ``decision.json``, and, when ``plots``, the collision maps
        before and after (PNG and SVG) of every pair and the schedule's Gantt
        chart. Each file is written atomically; file names come only from robot
        names that pass :func:`armduet.inputs.robot_name` (checked again here,
        for workcells built in Python), and two robots never write the same
        file. ``armduet plan`` stages the whole folder
        (:func:`armduet.outputs.transaction`)."""
        from armduet.resolve import files

        return files.write(self, Path(out_dir), plots)

    def maps(self) -> dict[str, Any]:
        """The collision map of the keeping robot's timed trajectory against
        the yielding robot's path, with the yielder's traveled-length curve,
        before and after (``{}`` for a one-robot scenario with windows)."""
        from armduet.resolve import files

        d = self.decision or (self.attempts[0] if self.attempts else None)
        if d is None or d.keeping is None or self.cell.whole_arm:
            # The figures draw the wrist-sphere map (eq. 4.29); the whole-arm
            # map is not drawn yet.
            return {}
        return files.pair_maps(self, d.keeping, d.yielding)

    def pairs(self) -> list[tuple[str, str]]:
        """Every pair of robots as (earlier, later) in the kept (else the first) order."""
        names = (
            self.order.robots
            if self.order
            else (self.orders[0].robots if self.orders else list(self.original))
        )
        return [(a, b) for i, a in enumerate(names) for b in names[i + 1 :]]

    def map_figures(self, out: Path) -> list[Path]:
        from armduet.resolve import files

        return files.map_figures(self, out)


def _attempt_line(a: Attempt, several: bool) -> str:
    alt = a.alternatives[a.chosen] if a.chosen is not None else None
    who = f"{a.yielding}" + (f" move {a.move + 1}" if several else "")
    if alt is None:
        return f"case {a.case}: {who} finds no plan: {a.reason}"
    extra = []
    if alt.start_delay:
        extra.append(f"start delay {alt.start_delay:.2f} s")
    if alt.wait:
        extra.append(f"wait {alt.wait:.2f} s at {alt.wait_length * 100:.1f} cm")
    if alt.deviation:
        extra.append(f"path deviation {alt.deviation * 100:.1f} cm")
    tail = f"; makespan {a.makespan:.2f} s" if a.plans else ""
    return (
        f"case {a.case}: {who} yields by {alt.strategy}"
        + (f" ({', '.join(extra)})" if extra else "")
        + f"; arrives {alt.arrival:.2f} s{tail}"
    )
