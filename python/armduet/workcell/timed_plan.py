"""A robot's planned task on the cell's servo grid (:class:`TimedPlan`):
joint rows, world-frame sphere centres and traveled length of every sample."""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from armduet import _core
from armduet.workcell.robot import Move, Robot, StandStill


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

    def joined(self, name: str, per_move: Any) -> NDArray[np.float64]:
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
            self.joined(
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
        return self.joined("centres", lambda _, traj: self.robot.placement.to_world(traj.p))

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
            w = self.robot.placement.to_world(p[:3])[0]
            if not verts or not np.array_equal(w, verts[-1]):
                verts.append(w)
        return np.array(verts)

    def traveled_length(self) -> NDArray[np.float64]:
        """Traveled length along the task's path (m) at every sample of
        :meth:`centres`: each trajectory's own traveled length (computed by the
        planner), offset by the lengths of the moves before it."""
        move_lengths = [
            float(_core.path_lengths(np.array([p[:3] for p in m.poses()]))[-1]) for m in self.moves
        ]
        offsets = list(itertools.accumulate(move_lengths, initial=0.0))
        return self.joined("length", lambda i, traj: offsets[i] + np.asarray(traj.length))
