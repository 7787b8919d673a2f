"""The timed plans the controllers execute: one robot's joint arrays at the
servo period with its placement (:class:`ArmPlan`), built from a workcell's
plans, the thesis line, or a joint-1 turn of any arm."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet.placement import Placement


@dataclass
class ArmPlan:
    """One robot's timed plan: its placement (name, arm, base pose; the
    simulator takes bases turned about z only, :attr:`Placement.yaw`), joint
    positions q (N, 6) (rad) at period T (s) from ``start_time`` (s),
    optional planner velocities/accelerations (kept for reference; the
    feedforward uses central differences of q) and its wrist-sphere radius (m)."""

    placement: Placement
    q: NDArray[np.float64]
    period: float
    start_time: float = 0.0
    qd: NDArray[np.float64] | None = None
    qdd: NDArray[np.float64] | None = None
    sphere_radius: float = 0.1

    @property
    def name(self) -> str:
        """The robot's name (its placement's)."""
        return self.placement.name

    def __post_init__(self) -> None:
        if not isinstance(self.placement, Placement):
            raise armduet.InvalidInputError(
                f"ArmPlan: placement must be an armduet.Placement, got {type(self.placement).__name__}"
            )
        # The simulator's gravity acts along -z of every base: a tilted base is refused
        # here, where the plan is made.
        _ = self.placement.yaw
        self.q = np.asarray(self.q, dtype=float)
        if self.q.ndim != 2 or self.q.shape[1] != 6 or len(self.q) < 2:
            raise armduet.InvalidInputError(
                f"plan {self.name}: q must have shape (N >= 2, 6), got {self.q.shape}"
            )
        if not np.all(np.isfinite(self.q)):
            raise armduet.InvalidInputError(f"plan {self.name}: q has non-finite entries")
        if not (math.isfinite(self.period) and self.period > 0):
            raise armduet.ParameterError(f"plan {self.name}: period must be > 0 s, got {self.period}")


def plans_from_workcell(plans: dict[str, Any], start_times: dict[str, float] | None = None) -> list[ArmPlan]:
    """ArmPlans from :meth:`armduet.workcell.Workcell.plan_all` output.
    ``start_times`` overrides a robot's start (s), e.g. to delay it."""
    out = []
    for name, tp in plans.items():
        r = tp.robot
        q = tp.joints()[0]
        if len(q) < 2:
            # A robot that stands still for its whole task holds its rest joints (the
            # controller still works against gravity and the payload).
            q = np.repeat(q, 2, axis=0)
        start = (start_times or {}).get(name, tp.start)
        out.append(ArmPlan(r.placement, q, tp.period, start, sphere_radius=r.sphere_radius))
    return out


def thesis_line_plan(period: float = 0.01, robot: armduet.Arm | None = None) -> ArmPlan:
    """The thesis's line (Table 6.1) planned by the optimal method, as an ArmPlan."""
    robot = robot or armduet.arm("puma560")
    traj = armduet.plan_line(robot, armduet.THESIS_START, armduet.THESIS_END, period=period)
    return ArmPlan(Placement("robot1", robot), np.asarray(traj.q), period)


def turn_plan(robot: armduet.Arm, turn_deg: float = 90.0, period: float = 0.01, seed: int = 0) -> ArmPlan:
    """A move of any arm that turns joint 1 by about ``turn_deg`` (deg), from
    the arm's own data: the hand, pointing down, goes between the ends of a
    horizontal chord in front of the arm, at 0.6 of the arm's horizontal reach
    and the height of joint 2's frame, seen from the base under +-turn_deg/2.
    The reach is the largest horizontal distance of the hand over 2000
    configurations drawn uniformly in the joint ranges (``seed``). The joints
    move between inverse-kinematics solutions of the two ends on one branch,
    the branch of the shortest move (least largest joint change), by a quintic blend, at rest at
    both ends, whose duration keeps every joint within half its velocity and
    acceleration bounds (:meth:`armduet.Limits.of_arm`; quintic peaks
    1.875 dq / t and 5.77 dq / t^2). This is the move that made the adaptive
    controller's input matrix G(0) of eq. (5.34) go stale (see
    ``AdaptiveOptions::schedule_input`` in the core)."""
    rng = np.random.default_rng(seed)
    lim = np.asarray(robot.joint_limits)
    hands = robot.fk(rng.uniform(lim[:, 0], lim[:, 1], size=(2000, 6)), check_range=False)[:, :3, 3]
    reach = float(np.max(np.hypot(hands[:, 0], hands[:, 1])))
    height = float(np.asarray(robot.link_frames(np.zeros(6)))[2][2, 3])
    radius, half = 0.6 * reach, math.radians(turn_deg) / 2
    ends = []
    for side in (-1.0, 1.0):
        pose = np.eye(4)
        pose[:3, :3] = np.diag([1.0, -1.0, -1.0])  # the hand's approach axis down
        pose[:3, 3] = [radius * math.cos(half), side * radius * math.sin(half), height]
        ends.append(pose)
    moves = []
    for start in robot.ik(ends[0]):
        q0 = np.asarray(start.q)
        try:
            q1 = np.asarray(
                robot.ik(ends[1], arm=start.arm, elbow=start.elbow, wrist=start.wrist, nearest=q0)[0].q
            )
        except armduet.Error:
            continue
        moves.append((float(np.max(np.abs(q1 - q0))), q0, q1))
    if not moves:
        raise armduet.UnreachableError(
            f"{robot.key}: no branch reaches both ends of the {turn_deg} deg chord"
        )
    _, q0, q1 = min(moves, key=lambda m: m[0])
    dq = np.abs(q1 - q0)
    bounds = armduet.Limits.of_arm(robot)
    duration = max(
        float(np.max(1.875 * dq / (0.5 * np.asarray(bounds.velocity)))),
        float(np.sqrt(np.max(5.7735 * dq / (0.5 * np.asarray(bounds.acceleration))))),
    )
    n = max(2, math.ceil(duration / period))
    s = np.arange(n + 1) / n
    blend = s**3 * (10 - 15 * s + 6 * s**2)
    return ArmPlan(Placement(robot.key, robot), q0 + np.outer(blend, q1 - q0), period)
