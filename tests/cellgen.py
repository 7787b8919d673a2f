"""Seeded random cells and the exact optimum over waits, for the cell tests
and ``bench/bench_cells.py``.

:func:`random_cell` places 3 or 4 PUMA 560s at equal angles around a table,
each with 2 to 4 connected straight moves over it. :func:`milp_optimum` is
the optimality check of the cell study: with delays only (every robot may wait
before each of its moves, nothing else changes), the smallest makespan over
all waits, as a mixed-integer program over the pairs' collision windows,
solved by ``scipy.optimize.milp`` (HiGHS). It is independent of the core's
resolver: its collision sets are recomputed here, with numpy, from the
planned sphere centres.

The program. Time is counted in servo steps; step t is the interval between
instants t and t + 1, during which every robot either moves along one chord
of one move or rests at one pose. Two robots collide exactly when, at some
step, their states come within R = r_a + r_b + both chord-deviation bounds +
the clearance (the swept check's criterion). So every pair of states gives a
set of forbidden relative timings:

- move i of a against move j of b: the offsets s_bj - s_ai (steps) for which
  some simultaneous pair of chords is closer than R (the collision map of the
  two moves, in the plane of their own times), each run of such offsets a
  window [lo, hi] that the offset must avoid;
- move i of a against b resting at a pose: the runs of a's chords closer than
  R to that pose, which must not fall inside b's rest;
- two rests closer than R: their intervals must not overlap.

Each window is a disjunction ("before or after", plus "the rest is empty" for
a rest without dwell) with one binary per side and a big-M. The waits are the
integer start steps s_ri >= the previous move's end plus its dwell.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet.limits import Limits
from armduet.placement import Placement
from armduet.workcell import Move, ResolveSettings, Robot, StandStill, TimedPlan, Workcell, chord_deviation

#: Orientation of every pose (deg): the hand along the base's y axis, as in the built-in scenarios.
EULER = np.radians([0.0, 90.0, 90.0])


def random_cell(
    rng: np.random.Generator,
    n: int,
    delays_only: bool,
    period: float = 0.02,
    name: str = "random cell",
    radius: float | None = None,
    move_count: int | None = None,
) -> Workcell:
    """``n`` robots at equal angles on a circle of radius 0.62 to 0.72 m about
    the table's centre, each facing it, with 2 to 4 connected moves across the
    table (base frame x in [-0.25, 0.25] m, z in [0.15, 0.5] m, y alternating
    between [0.25, 0.40] m on the robot's side and [0.55, 0.75] m beyond the
    centre, the first and last point on its side) and dwells of 0 to 0.3 s. Rules:
    ``delays_only`` (no speed reduction, no path change), else speed
    reduction allowed and, for one robot in three, path changes too; the
    order is searched (``yield = "auto"``). ``radius`` (m) overrides the
    circle's, ``move_count`` the number of moves of each robot."""
    radius = rng.uniform(0.62, 0.72) if radius is None else radius
    robots = []
    for k in range(n):
        phi = 360.0 * k / n - 90.0
        base = radius * np.array([math.cos(math.radians(phi)), math.sin(math.radians(phi)), 0.0])
        count = int(rng.integers(2, 5)) if move_count is None else move_count
        # Across the table and back: the points alternate between the robot's
        # own side and beyond the table's centre, so that the moves cross the
        # middle, where all robots work; the task starts and ends on its own
        # side, out of the others' way.
        points = [
            np.array(
                [
                    rng.uniform(-0.25, 0.25),
                    rng.uniform(0.25, 0.40) if i % 2 == 0 or i == count else rng.uniform(0.55, 0.75),
                    rng.uniform(0.15, 0.5),
                ]
            )
            for i in range(count + 1)
        ]
        moves = [
            Move(
                np.concatenate([a, EULER]),
                np.concatenate([b, EULER]),
                [],
                None,
                int(rng.integers(0, 16)) * period,
            )
            for a, b in itertools.pairwise(points)
        ]
        rules: dict[str, Any] = (
            {"may_reduce_speed": False} if delays_only else {"may_change_path": bool(rng.integers(0, 3) == 0)}
        )
        robots.append(
            Robot(
                Placement(f"r{k}", armduet.arm("puma560"), base, np.radians([0.0, 0.0, phi + 90.0])),
                0.1,
                Limits.table_6_2(),
                moves,
                **rules,
            )
        )
    settings = ResolveSettings(yield_mode="auto", bisections=3)
    return Workcell(robots, period, name, settings)


def apart(cell: Workcell, margin: float = 0.01) -> bool:
    """Whether every two robots' spheres are apart by the radius sum plus
    ``margin`` (m) at their start poses and at their final poses."""
    for i, a in enumerate(cell.robots):
        for b in cell.robots[i + 1 :]:
            for pa, pb in ((a.moves[0].start, b.moves[0].start), (a.moves[-1].end, b.moves[-1].end)):
                d = np.linalg.norm(a.placement.to_world(pa[:3])[0] - b.placement.to_world(pb[:3])[0])
                if d < a.sphere_radius + b.sphere_radius + margin:
                    return False
    return True


@dataclass
class _Robot:
    centres: list[NDArray[np.float64]]  # per move, (D + 1, 3) world
    steps: list[int]  # D per move
    dwells: list[int]  # steps
    start: int  # steps
    radius: float
    deviation: float


def _robots(plans: dict[str, TimedPlan]) -> list[_Robot]:
    out = []
    for plan in plans.values():
        trajs = [t for t in plan.trajectories if not isinstance(t, StandStill)]
        moves = [m for t, m in zip(plan.trajectories, plan.moves) if not isinstance(t, StandStill)]
        out.append(
            _Robot(
                [plan.robot.placement.to_world(np.asarray(t.p)) for t in trajs],
                [len(t) - 1 for t in trajs],
                [round(m.dwell / plan.period) for m in moves],
                round(plan.start / plan.period),
                plan.robot.sphere_radius,
                chord_deviation(plan.period, np.vstack([t.vdot for t in trajs])),
            )
        )
    return out


def _runs(values: NDArray[np.int64]) -> list[tuple[int, int]]:
    """Maximal runs [lo, hi] of consecutive integers in sorted unique ``values``."""
    if len(values) == 0:
        return []
    breaks = np.flatnonzero(np.diff(values) > 1)
    starts = np.concatenate([[0], breaks + 1])
    ends = np.concatenate([breaks, [len(values) - 1]])
    return [(int(values[s]), int(values[e])) for s, e in zip(starts, ends)]


def _chord_distance(r0: NDArray[np.float64], r1: NDArray[np.float64]) -> NDArray[np.float64]:
    """Distance from the origin to the segments r0 -> r1 (..., 3): the closest
    approach of two points moving linearly over one step."""
    e = r1 - r0
    ee = np.einsum("...i,...i->...", e, e)
    tau = np.clip(-np.einsum("...i,...i->...", r0, e) / np.where(ee > 0, ee, 1.0), 0.0, 1.0)
    return np.linalg.norm(r0 + tau[..., None] * e, axis=-1)


@dataclass
class Optimum:
    """The exact optimum over waits: makespan (s), every move's start (s) by
    robot name, the number of binaries, and the solver's status message."""

    makespan: float | None
    starts: dict[str, list[float]]
    binaries: int
    message: str


def milp_optimum(cell: Workcell, plans: dict[str, TimedPlan], time_limit: float = 120.0) -> Optimum:
    """The smallest makespan over waits before every move (see the module doc)."""
    from scipy.optimize import Bounds, LinearConstraint, milp

    names = list(plans)
    rob = _robots(plans)
    period = cell.period
    clearance = cell.resolve.clearance
    # Variables: s[r][i] (start steps), then z (makespan), then the binaries.
    index: list[list[int]] = []
    nvar = 0
    for r in rob:
        index.append(list(range(nvar, nvar + len(r.steps))))
        nvar += len(r.steps)
    z = nvar
    nvar += 1
    horizon = sum(sum(r.steps) + sum(r.dwells) for r in rob) + max(r.start for r in rob) + 10
    big = 2 * horizon + max(max(r.steps) for r in rob) + 10
    rows: list[tuple[dict[int, float], float, float]] = []  # (coefficients, lower, upper)
    binaries: list[int] = []

    def disjunction(options: list[tuple[dict[int, float], float]]) -> None:
        """At least one of: sum(coef * var) <= rhs."""
        nonlocal nvar
        ys = []
        for coef, rhs in options:
            y = nvar
            nvar += 1
            binaries.append(y)
            ys.append(y)
            row = dict(coef)
            row[y] = row.get(y, 0.0) + big
            rows.append((row, -np.inf, rhs + big))
        rows.append(({y: 1.0 for y in ys}, 1.0, np.inf))

    for r, ids in zip(rob, index):
        rows.append(({ids[0]: 1.0}, r.start, np.inf))
        for i in range(len(ids) - 1):
            rows.append(({ids[i + 1]: 1.0, ids[i]: -1.0}, r.steps[i] + r.dwells[i], np.inf))
        rows.append(({z: 1.0, ids[-1]: -1.0}, r.steps[-1], np.inf))

    def rests(r: _Robot, ids: list[int]) -> list[tuple[NDArray[np.float64], Any, Any, bool]]:
        """Each rest: pose, first step (var, offset) or None for -inf, last
        step (var, offset) or None for +inf, whether it can be empty."""
        out = [(r.centres[0][0], None, (ids[0], -1), False)]
        for i in range(len(ids) - 1):
            out.append((r.centres[i][-1], (ids[i], r.steps[i]), (ids[i + 1], -1), r.dwells[i] == 0))
        out.append((r.centres[-1][-1], (ids[-1], r.steps[-1]), None, False))
        return out

    for a in range(len(rob)):
        for b in range(a + 1, len(rob)):
            ra, rb = rob[a], rob[b]
            reach = ra.radius + rb.radius + ra.deviation + rb.deviation + clearance
            # Move against move.
            for i, ca in enumerate(ra.centres):
                for j, cb in enumerate(rb.centres):
                    r0 = ca[:-1, None, :] - cb[None, :-1, :]
                    r1 = ca[1:, None, :] - cb[None, 1:, :]
                    k, m = np.nonzero(_chord_distance(r0, r1) < reach)
                    # delta = s_bj - s_ai = k - m for a simultaneous pair (k of a, m of b).
                    for lo, hi in _runs(np.unique(k - m)):
                        sa, sb = index[a][i], index[b][j]
                        disjunction([({sb: 1.0, sa: -1.0}, lo - 1), ({sa: 1.0, sb: -1.0}, -(hi + 1))])
            # Move against rest, both ways.
            for rm, im, ro, io in ((ra, index[a], rb, index[b]), (rb, index[b], ra, index[a])):
                for i, c in enumerate(rm.centres):
                    for pose, first, last, can_be_empty in rests(ro, io):
                        d = _chord_distance(c[:-1] - pose, c[1:] - pose)
                        for klo, khi in _runs(np.flatnonzero(d < reach)):
                            s = im[i]
                            options = []
                            if first is not None:
                                # Its last bad step before the rest's first: s + khi <= first - 1.
                                v, off = first
                                options.append(({s: 1.0, v: -1.0}, off - 1 - khi))
                            if last is not None:
                                # Its first bad step after the rest's last: s + klo >= last + 1.
                                v, off = last
                                options.append(({v: 1.0, s: -1.0}, klo - 1 - off))
                            if can_be_empty:
                                (v0, o0), (v1, o1) = first, last
                                options.append(({v1: 1.0, v0: -1.0}, o0 - o1 - 1))
                            disjunction(options)
            # Rest against rest.
            for pa, fa, la, ea in rests(ra, index[a]):
                for pb, fb, lb, eb in rests(rb, index[b]):
                    if np.linalg.norm(pa - pb) >= reach:
                        continue
                    options = []
                    if la is not None and fb is not None:
                        options.append(({la[0]: 1.0, fb[0]: -1.0}, fb[1] - la[1] - 1))
                    if lb is not None and fa is not None:
                        options.append(({lb[0]: 1.0, fa[0]: -1.0}, fa[1] - lb[1] - 1))
                    for empty, f, l in ((ea, fa, la), (eb, fb, lb)):
                        if empty:
                            options.append(({l[0]: 1.0, f[0]: -1.0}, f[1] - l[1] - 1))
                    if not options:
                        return Optimum(None, {}, len(binaries), "two robots rest too close at -inf or +inf")
                    disjunction(options)
    a_mat = np.zeros((len(rows), nvar))
    lower = np.empty(len(rows))
    upper = np.empty(len(rows))
    for q, (coef, lo, hi) in enumerate(rows):
        for v, c in coef.items():
            a_mat[q, v] += c
        lower[q], upper[q] = lo, hi
    cost = np.zeros(nvar)
    cost[z] = 1.0
    integrality = np.zeros(nvar)
    integrality[:z] = 1
    integrality[binaries] = 1
    lb = np.zeros(nvar)
    ub = np.full(nvar, float(horizon))
    ub[binaries] = 1.0
    res = milp(
        cost,
        constraints=LinearConstraint(a_mat, lower, upper),
        integrality=integrality,
        bounds=Bounds(lb, ub),
        options={"time_limit": time_limit},
    )
    if res.x is None or res.status not in (0,):
        return Optimum(None, {}, len(binaries), res.message)
    x = np.round(res.x).astype(int)
    starts = {n: [float(x[v] * period) for v in ids] for n, ids in zip(names, index)}
    return Optimum(float(x[z] * period), starts, len(binaries), res.message)


def plans_at(plans: dict[str, TimedPlan], starts: dict[str, list[float]]) -> dict[str, TimedPlan]:
    """The plans with every move started at ``starts`` (s, by robot name)."""
    out = {}
    for name, plan in plans.items():
        trajs = [t for t in plan.trajectories if not isinstance(t, StandStill)]
        moves = [m for t, m in zip(plan.trajectories, plan.moves) if not isinstance(t, StandStill)]
        out[name] = TimedPlan(plan.robot, trajs, starts[name], plan.period, moves=moves)
    return out
