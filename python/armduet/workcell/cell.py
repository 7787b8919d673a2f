"""Robots sharing one workspace (:class:`Workcell`): validation, and the
planning of every robot's task."""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet import _core
from armduet.errors import ScenarioError
from armduet.geometry import Obstacle
from armduet.planning import plan_path
from armduet.trajectory import Trajectory
from armduet.workcell.obstacle_avoidance import ObstacleAvoidance
from armduet.workcell.robot import Move, Robot, StandStill
from armduet.workcell.settings import ResolveSettings
from armduet.workcell.timed_plan import TimedPlan


@dataclass
class Workcell(ObstacleAvoidance):
    """Robots sharing one workspace, with a common servo period (s)."""

    robots: list[Robot]
    period: float = 0.01
    name: str = "workcell"
    resolve: ResolveSettings = field(default_factory=ResolveSettings)
    #: "whole_arm" (capsules per link, tools, fixed obstacles) or
    #: "wrist_sphere" (the thesis's model, Section 2.4); every robot carries it too.
    collision: str = "wrist_sphere"
    #: Fixed obstacles (world frame), checked in the whole-arm model.
    obstacles: list[Obstacle] = field(default_factory=list)

    @property
    def whole_arm(self) -> bool:
        """Whether collisions are checked on whole arms (and fixed obstacles)."""
        return self.collision == "whole_arm"

    def robot(self, name: str) -> Robot:
        """The robot called ``name`` (ScenarioError naming the robots if none is)."""
        for r in self.robots:
            if r.name == name:
                return r
        raise ScenarioError(f"no robot named {name!r}; robots are {[r.name for r in self.robots]}")

    def describe(self) -> dict[str, Any]:
        """The workcell as recorded in every output (base poses, sphere radii, tasks)."""
        return {
            "name": self.name,
            "period_s": self.period,
            "collision": self.collision,
            "obstacles": [o.describe() for o in self.obstacles],
            "robots": [r.describe() for r in self.robots],
            "resolve": self.resolve.describe(),
        }

    def validate(self, source: str | None = None) -> None:
        """Checks that every pose is reachable and that no two spheres overlap
        where both robots stand still: at their start poses and at their final
        poses. ``source`` (a file name) prefixes the messages."""
        try:
            self._validate()
        except ScenarioError as err:
            if source:
                raise ScenarioError(f"{source}: {err}") from None
            raise

    def _validate(self) -> None:
        for r in self.robots:
            for i, m in enumerate(r.moves):
                for which, pose in (
                    ("start", m.start),
                    ("end", m.end),
                    *((f"via[{j}]", v) for j, v in enumerate(m.via)),
                ):
                    try:
                        r.placement.arm.ik(armduet.pose_from_euler(pose[:3], pose[3:]))
                    except armduet.Error as err:
                        raise ScenarioError(f"robot {r.name!r} move {i + 1} {which}: {err}") from None
        if self.whole_arm:
            # Whole arms: which inverse-kinematics branch a robot stands in is
            # the planner's choice, so overlaps at rest are found on the plans
            # (the resolver and the final check), not here.
            return
        for a_i, a in enumerate(self.robots):
            for b in self.robots[a_i + 1 :]:
                for label, pa, pb in (
                    ("start", a.moves[0].start, b.moves[0].start),
                    ("final", a.moves[-1].end, b.moves[-1].end),
                ):
                    ca = a.placement.to_world(pa[:3])[0]
                    cb = b.placement.to_world(pb[:3])[0]
                    d = math.dist(ca, cb)
                    if d < a.sphere_radius + b.sphere_radius:
                        raise ScenarioError(
                            f"wrist spheres of {a.name!r} and {b.name!r} overlap at their {label} poses: centres "
                            f"{np.round(ca, 4).tolist()} and {np.round(cb, 4).tolist()} m (world) are {d:.4f} m apart, "
                            f"less than the radius sum {a.sphere_radius + b.sphere_radius:.4f} m"
                        )

    def rest_joints(self, robot: Robot, pose: NDArray[np.float64]) -> NDArray[np.float64]:
        """The joint vector (rad) a robot holds at ``pose`` (base frame): the
        inverse kinematics solution of its ``flags``, or the first one."""
        flags = dict(zip(("arm", "elbow", "wrist"), robot.flags)) if robot.flags else {}
        sols = robot.placement.arm.ik(armduet.pose_from_euler(pose[:3], pose[3:]), **flags)
        return np.asarray(sols[0].q, dtype=float)

    def _validate_whole_arm(self) -> None:
        """Whole arms: no two robots and no robot and fixed obstacle overlap
        where they stand still, at their start and at their final poses."""

        for label, which in (("start", lambda r: r.moves[0].start), ("final", lambda r: r.moves[-1].end)):
            frames = {r.name: r.placement.arm.link_frames(self.rest_joints(r, which(r))) for r in self.robots}
            for a_i, a in enumerate(self.robots):
                ga = a.collision_geometry()
                if self.obstacles:
                    d = _core.arm_obstacle_distance(
                        ga,
                        frames[a.name],
                        [o.to_core() for o in self.obstacles],
                        base=a.placement.base_matrix,
                    )
                    if d["distance"] < 0:
                        part = ga.parts[d["part"]]["kind"]
                        raise ScenarioError(
                            f"robot {a.name!r}'s {part} overlaps obstacle {self.obstacles[d['obstacle']].name!r} at "
                            f"its {label} pose by {-d['distance'] * 1e3:.1f} mm (point "
                            f"{np.round(d['point_a'], 4).tolist()} m, world)"
                        )
                for b in self.robots[a_i + 1 :]:
                    gb = b.collision_geometry()
                    d = _core.arm_distance(
                        ga,
                        frames[a.name],
                        gb,
                        frames[b.name],
                        base_a=a.placement.base_matrix,
                        base_b=b.placement.base_matrix,
                    )
                    if d["distance"] < 0:
                        raise ScenarioError(
                            f"robots {a.name!r} ({ga.parts[d['part_a']]['kind']}) and {b.name!r} "
                            f"({gb.parts[d['part_b']]['kind']}) overlap at their {label} poses by "
                            f"{-d['distance'] * 1e3:.1f} mm (near {np.round(d['point_a'], 4).tolist()} m, world)"
                        )

    def plan(self, robot: Robot | str, avoid_obstacles: bool = False) -> TimedPlan:
        """Plans every move of one robot (the planner's verifier runs on each).
        Each move after the first starts at the previous move's last joint
        vector, so the arm keeps one configuration through its task. When the
        configuration the planner picks for the first move cannot be kept to
        the end (a later move leaves a joint range) and the robot has no
        ``flags``, the first move's other branches are tried in turn (ARM,
        ELBOW, WRIST = +1/-1, in the order of ``itertools.product``); the
        first error is raised when none works.

        In the whole-arm model a move that comes closer to a fixed obstacle
        than the clearance is refused with :class:`ObstacleError` (naming the
        link, the obstacle, lambda and the penetration), unless
        ``avoid_obstacles`` and the robot ``may_change_path``: then via points
        around the obstacle are tried (:meth:`plan_around_obstacles`)."""
        r = self.robot(robot) if isinstance(robot, str) else robot
        try:
            return self._plan_task(r, r.flags, avoid_obstacles)
        except armduet.Error as first:
            if r.flags is not None or len(r.moves) < 2:
                raise
            for flags in itertools.product((1, -1), repeat=3):
                try:
                    return self._plan_task(r, flags, avoid_obstacles)
                except armduet.Error:
                    continue
            raise first from None

    def _plan_task(
        self, r: Robot, first_flags: tuple[int, int, int] | None, avoid_obstacles: bool = False
    ) -> TimedPlan:
        trajs: list[Any] = []
        starts: list[float] = []
        t = 0.0
        # Each move of the list is planned once; later cycles run the same plan.
        planned: dict[int, Any] = {}
        # Moves whose path goes around a fixed obstacle: their new corners.
        detoured: dict[int, Move] = {}
        task = r.task()
        for i, m in enumerate(task):
            start = m.start_time if m.start_time is not None else t
            if start < t - 1e-9:
                raise ScenarioError(
                    f"robot {r.name!r} move {i + 1}: start_time {start} s is before the previous move and its "
                    f"dwell are over ({t:.4f} s)"
                )
            poses = m.poses()
            if all(np.array_equal(poses[0], p) for p in poses[1:]):
                # A robot that holds its pose: a stationary obstacle (Section 4.2).
                trajs.append(StandStill(m.start[None, :3], self.period, q_rest=self.rest_joints(r, m.start)))
                starts.append(start)
                t = start + m.dwell if m.dwell else t
                continue
            key = i % len(r.moves)
            if key not in planned:
                # A move after another starts where the previous one ended, in joint space too: from the
                # previous move's last joint vector (the same pose), so that the arm never switches IK
                # branch between moves.
                prev = trajs[-1] if trajs and not isinstance(trajs[-1], StandStill) else None
                flags = first_flags if prev is None else None
                q_start = None if prev is None else np.asarray(prev.q)[-1]
                tr = self._plan_move(r, m.poses(), flags, q_start)
                if self.whole_arm and self.obstacles:
                    contact = self.obstacle_contact(r, tr)
                    if contact is not None:
                        if not (avoid_obstacles and r.may_change_path):
                            raise self._obstacle_error(r, key, contact)
                        tr = self.plan_around_obstacles(r, key, contact, flags=flags, q_start=q_start)
                        wps = np.asarray(tr.native.waypoints)
                        detoured[key] = Move(wps[0], wps[-1], list(wps[1:-1]), None, r.moves[key].dwell)
                planned[key] = tr
            tr = planned[key]
            if i == len(r.moves) and trajs and not isinstance(trajs[-1], StandStill):
                # The next cycle reuses the first cycle's plans: the task must come back to its first
                # joint vector, not only to its first pose (1e-6 rad: far above the rounding of a tracked
                # IK solution, far below any change of branch or a 2 pi turn).
                gap = np.abs(np.asarray(trajs[-1].q)[-1] - np.asarray(tr.q)[0])
                if gap.max() > 1e-6:
                    j = int(gap.argmax())
                    raise ScenarioError(
                        f"robot {r.name!r} cycles: the task ends in another arm configuration than it starts "
                        f"(joint {j + 1} differs by {gap[j]:.4f} rad), so the cycle cannot repeat"
                    )
            trajs.append(tr)
            starts.append(start)
            # Dwells are whole servo periods, as every time on the grid.
            t = start + tr.duration + round(m.dwell / self.period) * self.period
        # A detoured move runs through its new corners (in every cycle), with
        # the task's start time and dwell.
        moves = [
            dataclasses.replace(detoured[i % len(r.moves)], start_time=m.start_time, dwell=m.dwell)
            if i % len(r.moves) in detoured
            else m
            for i, m in enumerate(task)
        ]
        return TimedPlan(r, trajs, starts, self.period, moves=moves)

    def _plan_move(
        self,
        r: Robot,
        poses: list[NDArray[np.float64]],
        flags: tuple[int, int, int] | None,
        q_start: NDArray[np.float64] | None,
    ) -> Trajectory:
        """One move through ``poses``: from the IK branch ``flags`` (the
        task's first move) or from the joint vector ``q_start`` (a later
        move: the previous move's last)."""
        return plan_path(
            r.placement.arm,
            poses,
            period=self.period,
            limits=r.limits,
            method=r.method,
            payload=r.payload(),
            flags=flags,
            q_start=q_start,
        )

    def plan_all(self, avoid_obstacles: bool = False) -> dict[str, TimedPlan]:
        """Every robot's :meth:`plan`, by robot name (times in s, centres in m, world frame)."""
        return {r.name: self.plan(r, avoid_obstacles) for r in self.robots}
