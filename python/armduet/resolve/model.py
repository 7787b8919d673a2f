"""What conflict resolution records: each alternative of one move, each
resolution of one robot's move against the robots before it (an attempt),
and each order of the robots tried.

Units: s, m; positions in the world frame unless a name says ``base``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from armduet.trajectory import Trajectory
from armduet.workcell import TimedPlan


@dataclass
class Alternative:
    """One alternative of Fig. 4.12 or Section 4.4.2, planned and judged.

    ``strategy`` names it (``delay_at_start``, ``speed_reduction_2``,
    ``speed_reduction_1_wait_at_ls``, ``detour_c2``, ``path_modification``,
    ``around_settled_robot``, ...). When ``ok``: the new trajectory (base
    frame; only for the order kept), its start time and start delay (s), any
    wait at an intermediate point (s) and the traveled length there (m), the
    arrival time (s), the corner of a modified path (world, m) and its
    deviation from the original path (m), the swept margin beyond the
    required clearance (m), and whether the rules' limits hold
    (``admissible``, else ``inadmissible`` says why). Otherwise ``error`` says
    why there is no such plan."""

    strategy: str
    ok: bool
    error: str | None = None
    trajectory: Trajectory | None = None
    start_time: float | None = None
    start_delay: float | None = None
    wait: float | None = None
    wait_length: float | None = None
    arrival: float | None = None
    via: list[float] | None = None
    deviation: float = 0.0
    clear: bool = False
    margin: float | None = None
    min_distance: float | None = None
    verified: bool = False
    admissible: bool = False
    inadmissible: str | None = None

    def describe(self) -> dict[str, Any]:
        d = {
            k: getattr(self, k)
            for k in (
                "strategy",
                "ok",
                "error",
                "start_time",
                "start_delay",
                "wait",
                "wait_length",
                "arrival",
                "via",
                "deviation",
                "clear",
                "margin",
                "min_distance",
                "verified",
                "admissible",
                "inadmissible",
            )
        }
        d["units"] = "s, m (world frame)"
        if self.trajectory is not None:
            d["duration"] = self.trajectory.duration
            d["set_points"] = len(self.trajectory)
        return d


@dataclass
class Attempt:
    """One robot's move resolved against what it must keep clear of: the
    robots before it in an order (``obstacles``; ``keeping`` is the one its
    original plan came closest to), or assumed windows (``keeping`` None)."""

    yielding: str
    keeping: str | None
    case: int
    conflict: bool
    window: dict[str, float] | None
    window_delay: float | None
    alternatives: list[Alternative]
    chosen: int | None
    reason: str | None
    geometry: dict[str, Any] | None
    plans: dict[str, TimedPlan] = field(default_factory=dict)
    move: int = 0
    obstacles: list[str] = field(default_factory=list)
    order: int = 0

    @property
    def solved(self) -> bool:
        return self.chosen is not None

    @property
    def makespan(self) -> float:
        """The latest arrival of the robots (s) with this attempt's order; infinite when unsolved."""
        if not self.solved or not self.plans:
            return float("inf")
        return max(p.end for p in self.plans.values())

    def describe(self) -> dict[str, Any]:
        return {
            "yielding": self.yielding,
            "keeping": self.keeping,
            "move": self.move,
            "obstacles": self.obstacles,
            "case": self.case,
            "conflict": self.conflict,
            "window": self.window,
            "window_delay_s": self.window_delay,
            "chosen": None if self.chosen is None else self.alternatives[self.chosen].strategy,
            "reason": self.reason,
            "makespan_s": self.makespan if self.solved and self.plans else None,
            "geometry": self.geometry,
            "alternatives": [a.describe() for a in self.alternatives],
        }


@dataclass
class Failure:
    """Why an order cannot be completed: the robot, its move (None for a
    robot standing still), the robot in its way, whether that one is at rest
    for good, and why (``kind``: "unresolved", "standing" or "deadline")."""

    robot: str
    move: int | None
    blocking: str | None
    settled: bool
    kind: str
    reason: str

    def describe(self) -> dict[str, Any]:
        return {
            "robot": self.robot,
            "move": self.move,
            "blocking": self.blocking,
            "settled": self.settled,
            "kind": self.kind,
            "reason": self.reason,
        }

    def line(self) -> str:
        what = f"{self.robot}" + ("" if self.move is None else f" move {self.move + 1}")
        pair = f" (in the way: {self.blocking})" if self.blocking else ""
        return f"{what}{pair}: {self.reason}"


@dataclass
class Order:
    """One order of the robots: the first keeps its plan, each later one is
    resolved against all before it. ``attempts`` are its robots' move
    resolutions; ``plans`` the timed plans when it completes (``makespan``,
    s), else ``failure``."""

    robots: list[str]
    attempts: list[Attempt]
    makespan: float | None
    failure: Failure | None
    plans: dict[str, TimedPlan] = field(default_factory=dict)
    waits: dict[str, list[float]] = field(default_factory=dict)
    #: Per robot, its moves as run: start, earliest, arrival, wait, strategy,
    #: deviation, wait_inside (s) and wait_inside_length (m) of each (s, m).
    timelines: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    #: How it was made: "order" (robot after robot, each against all before
    #: it), "interleaved" (moves first come, first served, ties by the order)
    #: or "refined" (the best schedule, each robot resolved again against all
    #: the others).
    kind: str = "order"

    @property
    def refined(self) -> bool:
        return self.kind == "refined"

    @property
    def solved(self) -> bool:
        return self.makespan is not None

    @property
    def label(self) -> str:
        """The order as text, e.g. "a > b > c", "a > b > c (refined)"."""
        order = " > ".join(self.robots)
        if self.kind == "interleaved":
            return f"moves first come, first served (ties: {order})"
        return order + (" (refined)" if self.kind == "refined" else "")

    def describe(self) -> dict[str, Any]:
        return {
            "order": self.robots,
            "kind": self.kind,
            "solved": self.solved,
            "makespan_s": self.makespan,
            "failure": None if self.failure is None else self.failure.describe(),
            "waits_s": self.waits,
            "attempts": [a.describe() for a in self.attempts if a.conflict],
        }
