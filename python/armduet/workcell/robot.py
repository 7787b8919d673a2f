"""A robot of a workcell: its placement in the world
(:class:`armduet.Placement`), collision geometry, limits and task
(:class:`Robot`, :class:`Move`), and the set point of a robot that does not
move (:class:`StandStill`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet import _core
from armduet.geometry import Tool, arm_geometry
from armduet.limits import Limits
from armduet.placement import Placement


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
    """One arm of a workcell: its placement (name, arm, base pose in the
    world frame; :class:`armduet.Placement`), wrist-sphere radius (m),
    limits, payload, planner options and its task (a list of moves)."""

    placement: Placement
    sphere_radius: float
    limits: Limits
    moves: list[Move]
    payload_kg: float = 0.0
    method: str = "optimal"
    flags: tuple[int, int, int] | None = None
    priority: int = 0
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

    @property
    def name(self) -> str:
        """The robot's name in its cell (its placement's)."""
        return self.placement.name

    def collision_geometry(self) -> _core.ArmGeometry:
        """The geometry collisions are checked with: the wrist sphere of
        ``sphere_radius`` (the thesis's model), or the whole arm (capsules
        per link and the tool)."""
        if self._geometry is None:
            if self.collision == "wrist_sphere":
                self._geometry = _core.ArmGeometry.wrist_sphere(self.sphere_radius)
            else:
                self._geometry = arm_geometry(self.placement.arm, self.capsules, self.tool)
        return self._geometry

    def task(self) -> list[Move]:
        """Its moves in the order they run: the list of moves ``cycles`` times
        (a move's ``start_time`` holds for the first cycle only)."""
        later = [Move(m.start, m.end, m.via, None, m.dwell) for m in self.moves]
        return list(self.moves) + later * (self.cycles - 1)

    def payload(self) -> armduet.Payload | None:
        """The point-mass payload of ``payload_kg`` (kg) at the hand origin, or None."""
        return armduet.Payload(self.payload_kg) if self.payload_kg > 0 else None

    def describe(self) -> dict[str, Any]:
        """What an independent checker needs: base pose, sphere, limits, task."""
        return {
            **self.placement.describe(),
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
