"""The independent check of a resolved move, shared by the two-robot and the
cell tests: the verifier (limits, line) on the move's joint samples, outside
the resolver that produced them."""

from __future__ import annotations

from typing import Any

import armduet

#: A set point on the commanded line: 1e-9 m is the planner's line guarantee
#: (every set point within 1e-9 m of the line; relaxation points excepted).
PATH_TOLERANCE = 1e-9


def assert_move_verified(name: str, robot: Any, traj: Any) -> None:
    """Every set point of the timed move ``traj`` of ``robot`` (a
    ``workcell.Robot``) within its limits and on its line."""
    rep = armduet.check(
        robot.placement.arm,
        traj.q,
        period=traj.period,
        limits=traj.limits,
        waypoints=traj.native.waypoints,
        off_path=[p == "relaxation" for p in traj.phase],
    )
    assert rep["passed"], (name, rep["violations"][:3])
    assert rep["max_line_deviation_m"] <= PATH_TOLERANCE
