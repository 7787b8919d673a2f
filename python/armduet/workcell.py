"""Two (or more) robots in one workcell: scenario files, planning of every
robot's task, wrist-sphere detection between them and the collision map.

Frames: each robot has a base pose in the world frame. A robot's task poses
are given in its own base frame (that is what its inverse kinematics
solves); wrist-sphere centres (the hand-frame origins, thesis Section 2.4)
are reported in the world frame. Units: m, s, rad inside; scenario files
give angles in degrees where a key ends in ``_deg``.

The scenario file format is :mod:`armduet.scenario`'s.
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import armduet
from armduet import _core, collision
from armduet.errors import ObstacleError, ScenarioError
from armduet.geometry import Obstacle, Tool, arm_geometry
from armduet.limits import Limits
from armduet.planning import plan_path
from armduet.trajectory import Trajectory


def _rotation(euler: ArrayLike) -> NDArray[np.float64]:
    return np.asarray(_core.rotation_from_euler(np.asarray(euler, dtype=float)))


@dataclass
class Move:
    """A straight-line move (or connected lines) in the robot's base frame.
    Poses are (x, y, z, alpha, beta, gamma) in m and rad; ``start_time`` (s)
    is the earliest start (default: when the previous move and its dwell are
    over), ``dwell`` (s) the rest after the move (a pick, a place, a gripper
    action)."""

    start: NDArray[np.float64]
    end: NDArray[np.float64]
    via: list[NDArray[np.float64]] = field(default_factory=list)
    start_time: float | None = None
    dwell: float = 0.0

    def poses(self) -> list[NDArray[np.float64]]:
        """Start, corners and end as (x, y, z, alpha, beta, gamma) in m and rad, base frame."""
        return [self.start, *self.via, self.end]


@dataclass
class Robot:
    """One arm of a workcell: base pose in the world frame (position m, Euler
    angles rad), wrist-sphere radius (m), limits, payload, planner options and
    its task (a list of moves)."""

    name: str
    base_position: NDArray[np.float64]
    base_euler: NDArray[np.float64]
    sphere_radius: float
    limits: Limits
    moves: list[Move]
    payload_kg: float = 0.0
    method: str = "optimal"
    flags: tuple[int, int, int] | None = None
    priority: int = 0
    model: armduet.Arm = field(default_factory=lambda: armduet.arm("puma560"))
    may_retime: bool = True
    may_change_path: bool = False
    max_start_delay: float | None = None
    deadline: float | None = None
    cycles: int = 1
    may_reduce_speed: bool = True
    #: The cell's collision model: "whole_arm" (capsules, tool) or "wrist_sphere" (Section 2.4).
    collision: str = "wrist_sphere"
    #: Capsules given in the scenario (part dicts {frame, a, b, radius}, link frames, m); None: the model's.
    capsules: list[dict[str, Any]] | None = None
    #: The tool or workpiece at the hand (whole-arm model).
    tool: Tool | None = None
    _geometry: Any = field(default=None, init=False, repr=False, compare=False)

    def collision_geometry(self) -> _core.ArmGeometry:
        """The geometry collisions are checked with: the wrist sphere of
        ``sphere_radius`` (the thesis's model), or the whole arm (capsules
        per link and the tool)."""
        if self._geometry is None:
            if self.collision == "wrist_sphere":
                self._geometry = _core.ArmGeometry.wrist_sphere(self.sphere_radius)
            else:
                self._geometry = arm_geometry(self.model, self.capsules, self.tool)
        return self._geometry

    def task(self) -> list[Move]:
        """Its moves in the order they run: the list of moves ``cycles`` times
        (a move's ``start_time`` holds for the first cycle only)."""
        later = [Move(m.start, m.end, m.via, None, m.dwell) for m in self.moves]
        return list(self.moves) + later * (self.cycles - 1)

    @property
    def base_rotation(self) -> NDArray[np.float64]:
        """Rotation (3, 3) of the base frame in the world frame, from ``base_euler`` (rad, eq. 2.2)."""
        return _rotation(self.base_euler)

    def to_world(self, points: ArrayLike) -> NDArray[np.float64]:
        """Points (N, 3) in the base frame to the world frame."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        return p @ self.base_rotation.T + self.base_position

    def payload(self) -> armduet.Payload | None:
        """The point-mass payload of ``payload_kg`` (kg) at the hand origin, or None."""
        return armduet.Payload(self.payload_kg) if self.payload_kg > 0 else None

    def describe(self) -> dict[str, Any]:
        """What an independent checker needs: base pose, sphere, limits, task."""
        return {
            "name": self.name,
            "model": self.model.key,
            "base_position_m": self.base_position.tolist(),
            "base_euler_deg": np.degrees(self.base_euler).tolist(),
            "sphere_radius_m": self.sphere_radius,
            "limits": self.limits.to_dict(),
            "payload_kg": self.payload_kg,
            "method": self.method,
            "flags": self.flags,
            "priority": self.priority,
            "may_retime": self.may_retime,
            "may_change_path": self.may_change_path,
            "may_reduce_speed": self.may_reduce_speed,
            "max_start_delay_s": self.max_start_delay,
            "deadline_s": self.deadline,
            "collision": self.collision,
            "geometry": self.collision_geometry_description(),
            "tool": None if self.tool is None else self.tool.describe(),
            "cycles": self.cycles,
            "moves": [
                {
                    "start": m.start.tolist(),
                    "end": m.end.tolist(),
                    "via": [v.tolist() for v in m.via],
                    "start_time_s": m.start_time,
                    "dwell_s": m.dwell,
                    "units": "x, y, z in m; alpha, beta, gamma in rad; base frame",
                }
                for m in self.moves
            ],
        }

    def collision_geometry_description(self) -> list[dict[str, Any]]:
        """The parts of :meth:`collision_geometry` (kind, frame, a, b in m, radius in m)."""
        return [
            {k: (np.asarray(v).tolist() if k in ("a", "b") else v) for k, v in part.items()}
            for part in self.collision_geometry().parts
        ]


@dataclass
class StandStill:
    """The 'trajectory' of a robot that does not move: one set point (base
    frame), and its joint vector ``q_rest`` (rad) for the whole-arm model."""

    p: NDArray[np.float64]
    period: float
    duration: float = 0.0
    q_rest: NDArray[np.float64] | None = None

    def joint_rows(self, name: str) -> NDArray[np.float64]:
        """``"q"``: the joint vector (1, 6) rad; ``"qd"``, ``"qdd"``, ``"jerk"``: zeros (1, 6).
        (No ``q`` attribute: callers tell a moving trajectory by having one.)"""
        if name == "q":
            return np.zeros((1, 6)) if self.q_rest is None else self.q_rest[None, :]
        return np.zeros((1, 6))

    @property
    def vdot(self) -> NDArray[np.float64]:
        """Hand acceleration (m/s^2), (1, 3): zero."""
        return np.zeros((1, 3))

    @property
    def length(self) -> NDArray[np.float64]:
        """Traveled length (m), (1,): zero."""
        return np.zeros(1)


@dataclass
class TimedPlan:
    """A robot's planned task: one trajectory per move, with its start time (s),
    and the wrist-sphere centres in the world frame at every servo instant."""

    robot: Robot
    trajectories: list[Any]
    start_times: list[float]
    period: float
    #: Corner positions (V, 3) in the base frame when the path is not the
    #: robot's task as written (a path changed by conflict resolution).
    path_override: NDArray[np.float64] | None = None
    #: The moves the trajectories run, one each (default: the robot's task,
    #: :meth:`Robot.task`); a resolved plan gives the moves with its new corners.
    moves: list[Move] | None = None
    _cache: dict[str, NDArray[np.float64]] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        if self.moves is None:
            self.moves = self.robot.task()

    def _joined(self, name: str, per_move: Any) -> NDArray[np.float64]:
        """Per-move sample arrays joined on the task's servo grid (k = 0 .. N-1):
        a move's first sample is the previous move's last, and the robot rests
        (the last value repeats) while it waits for a move's start time."""
        if name not in self._cache:
            rows: list[Any] = []
            t = self.start_times[0]
            for i, (traj, start) in enumerate(zip(self.trajectories, self.start_times)):
                gap = int(round((start - t) / self.period))
                if rows and gap > 0:
                    rows.extend([rows[-1]] * gap)
                values = per_move(i, traj)
                rows.extend(values if not rows else values[1:])
                t = start + traj.duration
            self._cache[name] = np.array(rows)
        return self._cache[name]

    def joints(self) -> tuple[NDArray[np.float64], ...]:
        """Joint vectors, velocities, accelerations and jerks (N, 6) at the
        instants of :meth:`centres` (rad, rad/s, rad/s^2, rad/s^3), at rest
        between moves."""
        return tuple(
            self._joined(
                name,
                lambda _, traj, name=name: (
                    traj.joint_rows(name) if isinstance(traj, StandStill) else np.asarray(getattr(traj, name))
                ),
            )
            for name in ("q", "qd", "qdd", "jerk")
        )

    def centres(self) -> NDArray[np.float64]:
        """World-frame sphere centres at k = 0 .. N-1 of the whole task, at rest
        between moves; sample i is at time start + i T."""
        return self._joined("centres", lambda _, traj: self.robot.to_world(traj.p))

    @property
    def start(self) -> float:
        """Start time of the task (s)."""
        return self.start_times[0]

    @property
    def end(self) -> float:
        """Time of the task's last sample (s)."""
        return self.start + (len(self.centres()) - 1) * self.period

    def path_vertices(self) -> NDArray[np.float64]:
        """The task's path (all corner points) in the world frame, (V, 3)."""
        corners = (
            [p for m in self.moves for p in m.poses()]
            if self.path_override is None
            else list(self.path_override)
        )
        verts = []
        for p in corners:
            w = self.robot.to_world(p[:3])[0]
            if not verts or np.linalg.norm(w - verts[-1]) > 0:
                verts.append(w)
        return np.array(verts)

    def traveled_length(self) -> NDArray[np.float64]:
        """Traveled length along the task's path (m) at every sample of
        :meth:`centres`: each trajectory's own traveled length (computed by the
        planner), offset by the lengths of the moves before it."""
        move_lengths = [
            float(np.sum(np.linalg.norm(np.diff([p[:3] for p in m.poses()], axis=0), axis=1)))
            for m in self.moves
        ]
        offsets = np.concatenate([[0.0], np.cumsum(move_lengths)])
        return self._joined("length", lambda i, traj: offsets[i] + np.asarray(traj.length))


def _chord_deviation(period: float, hand_acceleration: NDArray[np.float64]) -> float:
    """Bound (m) on the hand's distance from the chord between servo instants,
    from its accelerations and their largest finite-difference jerk."""
    acc = np.atleast_2d(hand_acceleration)
    jerk = np.diff(acc, axis=0) / period if len(acc) > 1 else np.zeros((1, 3))
    return collision.chord_deviation_from_samples(period, acc, float(np.max(np.linalg.norm(jerk, axis=1))))


@dataclass
class ResolveSettings:
    """How conflicts are resolved (Section 4.4): who yields (``"priority"``:
    robots in order of priority, the lower yielding to the higher; ``"auto"``:
    try orders and keep the smallest makespan; or a robot's name: it yields to
    all others), the orders the search evaluates above four robots
    (``max_orders``), the swept margin required (m), the
    thesis's delta 4 (segments of Procedure TS) and delta 5 (bisections of
    Procedure PM), the via-point allowance around a settled robot (m), and
    collision windows given directly as (t_start, t_end, length_start,
    length_end) in s and m (Section 6.4's assumed box)."""

    yield_mode: str = "priority"
    clearance: float = 0.001
    max_segments: int = 3
    bisections: int = 6
    detour_allowance: float = 0.02
    max_orders: int = 32
    windows: list[tuple[float, float, float, float]] = field(default_factory=list)

    def describe(self) -> dict[str, Any]:
        return {
            "yield": self.yield_mode,
            "clearance_m": self.clearance,
            "max_segments": self.max_segments,
            "bisections": self.bisections,
            "detour_allowance_m": self.detour_allowance,
            "max_orders": self.max_orders,
            "windows": [{"t_s": [w[0], w[1]], "length_m": [w[2], w[3]]} for w in self.windows],
        }


@dataclass
class Workcell:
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
                        r.model.ik(armduet.pose_from_euler(pose[:3], pose[3:]))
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
                    ca = a.to_world(pa[:3])[0]
                    cb = b.to_world(pb[:3])[0]
                    d = float(np.linalg.norm(ca - cb))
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
        sols = robot.model.ik(armduet.pose_from_euler(pose[:3], pose[3:]), **flags)
        return np.asarray(sols[0].q, dtype=float)

    def _validate_whole_arm(self) -> None:
        """Whole arms: no two robots and no robot and fixed obstacle overlap
        where they stand still, at their start and at their final poses."""
        from armduet.geometry import base_matrix

        for label, which in (("start", lambda r: r.moves[0].start), ("final", lambda r: r.moves[-1].end)):
            frames = {r.name: r.model.link_frames(self.rest_joints(r, which(r))) for r in self.robots}
            for a_i, a in enumerate(self.robots):
                ga = a.collision_geometry()
                if self.obstacles:
                    d = _core.arm_obstacle_distance(
                        ga, frames[a.name], [o.to_core() for o in self.obstacles], base=base_matrix(a)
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
                        ga, frames[a.name], gb, frames[b.name], base_a=base_matrix(a), base_b=base_matrix(b)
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
            r.model,
            poses,
            period=self.period,
            limits=r.limits,
            method=r.method,
            payload=r.payload(),
            flags=flags,
            q_start=q_start,
        )

    def obstacle_contact(self, r: Robot, traj: Trajectory) -> dict[str, Any] | None:
        """Where ``r``'s planned trajectory comes closer to a fixed obstacle
        than the required clearance ([resolve].clearance), by the whole-arm
        swept check; None when it keeps clear. The dict names the set point k
        of least distance within the first contact, the part, the obstacle,
        the path ratio lambda, its segment, the time (s, within the move),
        the distance (m) there, the unit normal from the obstacle towards
        the part (world) and the penetration (m, > 0: clearance less the
        distance, or less the swept lower bound where the set points are clear)."""
        from armduet.geometry import base_matrix, whole_arm_check

        clearance = self.resolve.clearance
        single = TimedPlan(r, [traj], [0.0], self.period)
        sw = whole_arm_check(single, None, self.obstacles, clearance)["obstacles"]
        if sw is None or not sw["collides"]:
            return None
        geometry = r.collision_geometry()
        frames = r.model.link_frames(np.asarray(traj.q), check_range=False)
        d = _core.arm_obstacle_distance(
            geometry, frames, [o.to_core() for o in self.obstacles], base=base_matrix(r)
        )
        first = sw["contacts"][0]
        k0 = int(np.floor(first["start"] / self.period + 1e-9))
        k1 = int(np.ceil(first["end"] / self.period - 1e-9))
        k0, k1 = max(0, min(k0, len(traj) - 1)), max(0, min(k1, len(traj) - 1))
        k = k0 + int(np.argmin(d["distance"][k0 : k1 + 1]))
        dist = float(d["distance"][k])
        return {
            "k": k,
            "part": geometry.parts[int(d["part"][k])]["kind"],
            "obstacle": self.obstacles[int(d["obstacle"][k])].name,
            "obstacle_index": int(d["obstacle"][k]),
            "lambda": float(np.asarray(traj.lam)[k]),
            "segment": int(np.asarray(traj.segment)[k]),
            "time_s": k * self.period,
            "distance_m": dist,
            "normal_world": np.asarray(d["normal"][k], dtype=float),
            "penetration_m": clearance - min(dist, float(first["lower_bound"])),
            "clearance_m": clearance,
        }

    def _obstacle_error(self, r: Robot, move: int, c: dict[str, Any]) -> ObstacleError:
        return ObstacleError(
            f"robot {r.name!r} move {move + 1}: its {c['part']} hits obstacle {c['obstacle']!r} at lambda "
            f"{c['lambda']:.3f} of segment {c['segment'] + 1} (t = {c['time_s']:.2f} s into the move): "
            f"penetration {c['penetration_m'] * 1e3:.1f} mm beyond the {c['clearance_m'] * 1e3:.1f} mm clearance "
            f"(exact distance {c['distance_m'] * 1e3:.1f} mm at that set point)",
            robot=r.name,
            move=move + 1,
            part=c["part"],
            obstacle=c["obstacle"],
            lam=c["lambda"],
            segment=c["segment"],
            time=c["time_s"],
            penetration=c["penetration_m"],
        )

    def plan_around_obstacles(
        self,
        r: Robot,
        move: int,
        contact: dict[str, Any],
        attempts: int = 12,
        flags: tuple[int, int, int] | None = None,
        q_start: NDArray[np.float64] | None = None,
    ) -> Trajectory:
        """Via points around fixed obstacles (Section 4.2's construction,
        generalised from a sphere to any obstacle): at the set point of least
        distance in the contact, a via point is put where the hand was,
        lifted over the obstacle (world +z; away from a half-space, along
        its outward normal) by the penetration plus the clearance plus 1 cm;
        while the whole-arm check still finds a contact, the via point of
        that contact moves on by half as much again (or a new one is added
        for a contact elsewhere on the path), up to ``attempts`` plans.
        Orientations at via points follow the move's by the fraction of
        length travelled. Each plan starts from the IK branch ``flags`` or
        the joint vector ``q_start``, as :meth:`plan` plans the move. Raises
        :class:`ObstacleError` (the last contact) when no plan keeps clear."""
        m = r.moves[move]
        inv = r.base_rotation.T
        corners = [np.asarray(p, dtype=float) for p in m.poses()]
        vias: list[dict[str, Any]] = []
        traj = self._plan_move(r, corners, flags, q_start)
        c = contact
        for _ in range(attempts):
            p_hand = np.asarray(traj.p)[c["k"]]
            obstacle = self.obstacles[c["obstacle_index"]]
            # Over a bounded obstacle (world +z: a fixture on a table is
            # passed above it); away from a half-space along its normal.
            up = (
                np.asarray(obstacle.params["normal"])
                if obstacle.kind == "half_space"
                else np.array([0.0, 0.0, 1.0])
            )
            push = inv @ up * (c["penetration_m"] + c["clearance_m"] + 0.01)
            s_hand = float(np.asarray(traj.length)[c["k"]])
            near = [v for v in vias if abs(v["length"] - s_hand) < 0.1]
            if near:
                near[0]["offset"] = near[0]["offset"] * 1.5 + push
            else:
                vias.append(
                    {"anchor": p_hand, "offset": push, "length": float(np.asarray(traj.length)[c["k"]])}
                )
            pts = [corners[0][:3]]
            for v in sorted(vias, key=lambda v: v["length"]):
                pts.append(v["anchor"] + v["offset"])
            pts.append(corners[-1][:3])
            poses = detour_poses(corners[0], corners[-1], np.array(pts))
            try:
                traj = self._plan_move(r, poses, flags, q_start)
            except armduet.Error as err:
                raise ScenarioError(
                    f"robot {r.name!r} move {move + 1}: no plan through via points around obstacle "
                    f"{c['obstacle']!r}: {err}"
                ) from None
            nxt = self.obstacle_contact(r, traj)
            if nxt is None:
                return traj
            c = nxt
        raise self._obstacle_error(r, move, c)

    def plan_all(self, avoid_obstacles: bool = False) -> dict[str, TimedPlan]:
        """Every robot's :meth:`plan`, by robot name (times in s, centres in m, world frame)."""
        return {r.name: self.plan(r, avoid_obstacles) for r in self.robots}


def detect(a: TimedPlan, b: TimedPlan) -> dict[str, Any]:
    """Sphere-centre distances of two timed plans at every instant of their
    common time grid, the first and last colliding instants and the minimum
    margin (:func:`armduet.collision.detect_spheres`), plus the swept check
    between instants with chord-deviation bounds from each plan's hand accelerations."""
    ca, cb = a.centres(), b.centres()
    at = collision.detect_spheres(
        ca, a.period, a.start, cb, b.period, b.start, a.robot.sphere_radius, b.robot.sphere_radius
    )
    dev = [_chord_deviation(plan.period, np.vstack([t.vdot for t in plan.trajectories])) for plan in (a, b)]
    swept = collision.detect_swept(
        ca,
        a.period,
        a.start,
        cb,
        b.period,
        b.start,
        a.robot.sphere_radius,
        b.robot.sphere_radius,
        deviation_a=dev[0],
        deviation_b=dev[1],
    )
    at["swept"] = swept
    at["chord_deviation_m"] = dev
    return at


def collision_map(moving: TimedPlan, other: TimedPlan) -> collision.CollisionMap:
    """The collision map (Section 4.3.3) of ``moving``'s timed trajectory
    against ``other``'s path: at every servo instant of ``moving``, the
    traveled-length intervals of ``other``'s path within r1 + r2 (eq. 4.29)."""
    return collision.collision_map(
        moving.centres(), other.path_vertices(), moving.robot.sphere_radius + other.robot.sphere_radius
    )


def curve_on_grid(moving: TimedPlan, other: TimedPlan) -> NDArray[np.float64]:
    """``other``'s traveled length at each servo instant of ``moving`` (resting before and after its own span)."""
    lengths = other.traveled_length()
    times = moving.start + np.arange(len(moving.centres())) * moving.period
    own = other.start + np.arange(len(lengths)) * other.period
    return np.interp(times, own, lengths)


def map_report(cell: Workcell, moving: str, other: str) -> dict[str, Any]:
    """Plans both robots, detects, builds the map of ``moving`` against
    ``other``'s path, and checks ``other``'s traveled-length curve."""
    a, b = cell.plan(moving), cell.plan(other)
    det = detect(a, b)
    cmap = collision_map(a, b)
    curve = curve_on_grid(a, b)
    check = cmap.check_curve(curve)
    return {"plans": (a, b), "detection": det, "map": cmap, "curve": curve, "curve_check": check}


# ----------------------------------------------------------------------------- stationary robot (Section 4.2)


def detour_poses(
    start: NDArray[np.float64], end: NDArray[np.float64], points: NDArray[np.float64]
) -> list[NDArray[np.float64]]:
    """Full poses for a detour's corner points: positions from ``points``, Euler
    angles interpolated from ``start`` to ``end`` by the fraction of the
    detour's length travelled (so the orientation still arrives with the position)."""
    pts = np.asarray(points, dtype=float)
    seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    frac = np.concatenate([[0.0], np.cumsum(seg)]) / max(seg.sum(), 1e-300)
    poses = [np.concatenate([p, start[3:] + f * (end[3:] - start[3:])]) for p, f in zip(pts, frac)]
    poses[0], poses[-1] = start.copy(), end.copy()
    return poses


def avoid_stationary(
    robot: Robot,
    move: Move,
    obstacle_world: ArrayLike,
    obstacle_radius: float,
    *,
    measure: collision.Measure = "curve",
    allowable: float = 0.005,
    period: float = 0.01,
    clearance: float = 0.001,
) -> dict[str, Any]:
    """Plans ``robot``'s straight ``move`` around a stationary robot whose wrist
    sphere (centre in the world frame, radius m) sits in the way (Section 4.2):
    the collision start and end points A and B, the tangent planes, via points
    by Measure (1) ``"curve"`` (eqs. 4.12-4.20) or Measure (2) ``"path"``
    (eqs. 4.21-4.25) for the ``allowable`` deviation (m), then the connected
    segments through them planned and verified by the planner, and the swept
    check of the result against the stationary sphere.

    Returns the detour, the trajectory, the via-point count, the traveling
    time and the swept-check margin. The detour is built for the radius sum
    plus ``clearance`` (m): its tangent segments touch that enlarged sphere, so
    the swept check, which also allows for the hand's deviation from the chord
    between servo instants, keeps a positive margin."""
    centre_world = np.asarray(obstacle_world, dtype=float)
    centre_base = (centre_world - robot.base_position) @ robot.base_rotation
    radius_sum = robot.sphere_radius + obstacle_radius
    detour = collision.stationary_detour(
        move.start[:3], move.end[:3], centre_base, radius_sum + clearance, measure, allowable
    )
    if not detour["crosses"]:
        poses = move.poses()
    else:
        poses = detour_poses(move.start, move.end, detour["points"])
    traj = plan_path(
        robot.model,
        poses,
        period=period,
        limits=robot.limits,
        method=robot.method,
        payload=robot.payload(),
        flags=robot.flags,
    )
    centres = robot.to_world(traj.p)
    dev = _chord_deviation(period, traj.vdot)
    swept = collision.detect_swept(
        centres,
        period,
        0.0,
        centre_world[None, :],
        period,
        0.0,
        robot.sphere_radius,
        obstacle_radius,
        deviation_a=dev,
        deviation_b=0.0,
    )
    at_instants = collision.detect_spheres(
        centres, period, 0.0, centre_world[None, :], period, 0.0, robot.sphere_radius, obstacle_radius
    )
    return {
        "measure": measure,
        "allowable_m": allowable,
        "detour": detour,
        "via_count": int(detour["via_count"]) if detour["crosses"] else 0,
        "poses": poses,
        "trajectory": traj,
        "traveling_time_s": traj.duration,
        "verified": traj.summary()["verification"]["passed"],
        "min_margin_at_instants_m": at_instants["min_margin"],
        "swept": swept,
        "obstacle": {
            "centre_world_m": centre_world.tolist(),
            "radius_m": obstacle_radius,
            "radius_sum_m": radius_sum,
            "clearance_m": clearance,
        },
        "robot": robot.describe(),
    }


# The scenario reader moved to :mod:`armduet.scenario`; these names stay
# reachable here (imported on first use, since the reader builds workcells).
_SCENARIO_NAMES = ("builtin_scenarios", "load_scenario", "scenario_from_mapping", "scenario_path")


def __getattr__(name: str) -> Any:
    if name in _SCENARIO_NAMES:
        from armduet import scenario

        return getattr(scenario, name)
    if name in ("to_jsonable", "write_json"):
        from armduet import outputs

        return getattr(outputs, name)
    raise AttributeError(f"module 'armduet.workcell' has no attribute {name!r}")
