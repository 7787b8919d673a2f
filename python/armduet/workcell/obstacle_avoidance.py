"""Fixed obstacles in the whole-arm model: where a planned move comes too
close to one, and via points around it (Section 4.2's construction,
generalised). A part of :class:`armduet.workcell.Workcell`."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet import _core
from armduet.errors import ObstacleError, ScenarioError
from armduet.trajectory import Trajectory
from armduet.workcell.robot import Robot
from armduet.workcell.stationary import detour_poses
from armduet.workcell.timed_plan import TimedPlan


class ObstacleAvoidance:
    """The fixed-obstacle methods of :class:`armduet.workcell.Workcell`."""

    def obstacle_contact(self, r: Robot, traj: Trajectory) -> dict[str, Any] | None:
        """Where ``r``'s planned trajectory comes closer to a fixed obstacle
        than the required clearance ([resolve].clearance), by the whole-arm
        swept check; None when it keeps clear. The dict names the set point k
        of least distance within the first contact, the part, the obstacle,
        the path ratio lambda, its segment, the time (s, within the move),
        the distance (m) there, the unit normal from the obstacle towards
        the part (world) and the penetration (m, > 0: clearance less the
        distance, or less the swept lower bound where the set points are clear)."""
        from armduet.geometry import whole_arm_check

        clearance = self.resolve.clearance
        single = TimedPlan(r, [traj], [0.0], self.period)
        sw = whole_arm_check(single, None, self.obstacles, clearance)["obstacles"]
        if sw is None or not sw["collides"]:
            return None
        geometry = r.collision_geometry()
        frames = r.placement.arm.link_frames(np.asarray(traj.q), check_range=False)
        d = _core.arm_obstacle_distance(
            geometry, frames, [o.to_core() for o in self.obstacles], base=r.placement.base_matrix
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
        inv = r.placement.base_rotation.T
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
