"""Executing plans: the core's controllers (Chapter 5 and the baselines)
closing the loop around an independent plant (MuJoCo), one controller per
robot, every robot at once, with payloads the controllers are not told of.

Units: SI and radians (m, rad, s, kg, N m); errors are reported in mm and
deg where a key says so.

The entry point :func:`simulate` takes any set of timed plans
(:class:`ArmPlan`: joint arrays at period T, base pose, wrist-sphere radius,
start time), so resolved plans from the conflict-resolution stage can be fed
as they are. The controller is called every servo period T on the measured
q, qd; MuJoCo steps finer (1 ms by default) in between.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet import _core
from armduet.mujoco_plant import ArmSpec, MujocoPlant, core_payload

CONTROLLERS = ("adaptive", "feedforward", "pd", "computed_torque")

#: The payload cases of ``examples/03_adaptive_control.py`` on the thesis line:
#: (label, keyword arguments of :func:`simulate`). Each runs without and with
#: :data:`SENSOR_NOISE`; the targets are :data:`TARGET_MM` and :data:`TARGET_DEG`.
CASES: tuple[tuple[str, dict[str, float]], ...] = (
    ("unknown 2.5 kg from the start", {"payload_kg": 2.5}),
    ("0 -> 2.5 kg picked up mid-move at 0.8 s", {"payload_kg": 2.5, "pick_time": 0.8}),
    ("wrong nominal payload: believes 2.5 kg, holds none", {"payload_kg": 0.0, "nominal_payload_kg": 2.5}),
    ("no payload, nominal model", {"payload_kg": 0.0}),
)
#: Joint sensor noise of the noisy runs: standard deviations in rad and rad/s.
SENSOR_NOISE = {"noise_q": 1e-5, "noise_qd": 1e-3}
#: The issue's tracking targets: maximum hand position (mm) and orientation (deg) error.
TARGET_MM, TARGET_DEG = 1.0, 0.1


@dataclass
class ArmPlan:
    """One robot's timed plan: joint positions q (N, 6) (rad) at period T (s)
    from ``start_time`` (s), optional planner velocities/accelerations (kept
    for reference; the feedforward uses central differences of q), base position (m) and yaw (rad) in the world
    frame, wrist-sphere radius (m), and the arm (None: the simulation's default arm)."""

    name: str
    q: NDArray[np.float64]
    period: float
    start_time: float = 0.0
    qd: NDArray[np.float64] | None = None
    qdd: NDArray[np.float64] | None = None
    base_position: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    base_yaw: float = 0.0
    sphere_radius: float = 0.1
    robot: armduet.Arm | None = None

    def __post_init__(self) -> None:
        self.q = np.asarray(self.q, dtype=float)
        if self.q.ndim != 2 or self.q.shape[1] != 6 or len(self.q) < 2:
            raise armduet.InvalidInputError(
                f"plan {self.name}: q must have shape (N >= 2, 6), got {self.q.shape}"
            )
        if not np.all(np.isfinite(self.q)):
            raise armduet.InvalidInputError(f"plan {self.name}: q has non-finite entries")
        if not (math.isfinite(self.period) and self.period > 0):
            raise armduet.ParameterError(f"plan {self.name}: period must be > 0 s, got {self.period}")
        self.base_position = np.asarray(self.base_position, dtype=float)


def plans_from_workcell(plans: dict[str, Any], start_times: dict[str, float] | None = None) -> list[ArmPlan]:
    """ArmPlans from :meth:`armduet.workcell.Workcell.plan_all` output.
    ``start_times`` overrides a robot's start (s), e.g. to delay it."""
    out = []
    for name, tp in plans.items():
        if any(not hasattr(tr, "q") for tr in tp.trajectories):
            raise armduet.ParameterError(f"robot {name}: a stationary robot has no joint plan to execute")
        r = tp.robot
        if abs(r.base_euler[0]) > 1e-12 or abs(r.base_euler[1]) > 1e-12:
            raise armduet.ParameterError(
                f"robot {name}: only bases turned about z are simulated (gravity along -z)"
            )
        q = tp._joined("q", lambda _, traj: np.asarray(traj.q))
        start = (start_times or {}).get(name, tp.start)
        out.append(
            ArmPlan(
                name,
                q,
                tp.period,
                start,
                base_position=r.base_position,
                base_yaw=float(r.base_euler[2]),
                sphere_radius=r.sphere_radius,
                robot=r.model,
            )
        )
    return out


@dataclass
class RobotRun:
    """What one robot did: per servo instant on the common grid."""

    name: str
    controller: str
    t: NDArray[np.float64]
    q: NDArray[np.float64]
    qd: NDArray[np.float64]
    q_n: NDArray[np.float64]
    torque: NDArray[np.float64]
    nominal: NDArray[np.float64]
    position_error: NDArray[np.float64]  # m
    orientation_error: NDArray[np.float64]  # rad
    centres: NDArray[np.float64]  # world, measured
    centres_n: NDArray[np.float64]  # world, planned
    saturated: NDArray[np.int64]
    prediction_error: NDArray[np.float64] | None = None  # (N, 12)
    bias: NDArray[np.float64] | None = None  # E estimates (N, 12)
    g_change: NDArray[np.float64] | None = None  # |G(k) - G(0)|_F / |G(0)|_F
    omega: float | None = None  # rad/s: a baseline's bandwidth, tuned at the period unless given
    peak: NDArray[np.float64] | None = None  # N m: this robot's peak torques

    def metrics(self, peak: NDArray[np.float64] | None = None) -> dict[str, Any]:
        peak = self.peak if self.peak is not None else peak
        return {
            "controller": self.controller,
            "omega_rad_s": self.omega,
            "max_position_error_mm": float(self.position_error.max() * 1e3),
            "rms_position_error_mm": float(np.sqrt(np.mean(self.position_error**2)) * 1e3),
            "max_orientation_error_deg": float(np.degrees(self.orientation_error.max())),
            "rms_orientation_error_deg": float(np.degrees(np.sqrt(np.mean(self.orientation_error**2)))),
            "rms_torque_Nm": np.sqrt(np.mean(self.torque**2, axis=0)).tolist(),
            "max_torque_over_peak": float(np.max(np.abs(self.torque) / peak)),
            "saturated_periods": int(np.count_nonzero(self.saturated)),
            # RMS over the last 20 periods of the position rows' one-step prediction error (mm).
            "final_prediction_error_position_mm": None
            if self.prediction_error is None
            else float(np.sqrt(np.mean(np.sum(self.prediction_error[-20:, :3] ** 2, axis=1))) * 1e3),
        }


@dataclass
class Simulation:
    """All robots of one run with one controller kind."""

    controller: str
    period: float
    payload_kg: float
    pick_time: float
    robots: list[RobotRun]
    plan_clearance: float | None  # m: min over k of |c1 - c2| - r1 - r2, planned
    executed_clearance: float | None  # m: the same, executed
    #: Every pair: its robots, and its planned and executed clearance (m), as above.
    pairs: list[dict[str, Any]] = field(default_factory=list)

    def summary(self, peak: NDArray[np.float64] | None = None) -> dict[str, Any]:
        out: dict[str, Any] = {
            "controller": self.controller,
            "period_s": self.period,
            "payload_kg": self.payload_kg,
            "pick_time_s": self.pick_time,
            "robots": {r.name: r.metrics(peak) for r in self.robots},
        }
        if self.plan_clearance is not None:
            err = sum(float(r.position_error.max()) for r in self.robots)
            out["sphere_clearance"] = {
                "plan_min_m": self.plan_clearance,
                "executed_min_m": self.executed_clearance,
                "sum_of_max_position_errors_m": err,
                "bound_m": self.plan_clearance - err,
                "holds": bool(self.executed_clearance >= self.plan_clearance - err - 1e-12),
            }
            out["pair_clearances"] = self.pairs
        return out


def _yaw(angle: float) -> NDArray[np.float64]:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def _grid(plans: list[ArmPlan], hold: float) -> tuple[float, int, list[NDArray[np.float64]]]:
    """Every plan on one servo grid from the earliest start: at rest at its
    first set point before its start and at its last after its end."""
    period = plans[0].period
    for p in plans:
        if abs(p.period - period) > 1e-12:
            raise armduet.ParameterError(f"plan {p.name}: period {p.period} s differs from {period} s")
    t0 = min(p.start_time for p in plans)
    offsets = []
    for p in plans:
        k = (p.start_time - t0) / period
        if abs(k - round(k)) > 1e-6:
            raise armduet.ParameterError(
                f"plan {p.name}: start time {p.start_time} s is not on the {period} s grid"
            )
        offsets.append(int(round(k)))
    n = max(o + len(p.q) for o, p in zip(offsets, plans)) + int(round(hold / period))
    qs = []
    for o, p in zip(offsets, plans):
        q = np.empty((n, 6))
        q[:o] = p.q[0]
        q[o : o + len(p.q)] = p.q
        q[o + len(p.q) :] = p.q[-1]
        qs.append(q)
    return t0, n, qs


def make_controller(
    kind: str,
    period: float,
    q0: NDArray[np.float64],
    robot: armduet.Arm,
    payload: armduet.Payload | None,
    options: dict[str, Any] | None = None,
) -> Any:
    """A core controller of ``kind`` (one of :data:`CONTROLLERS`). ``options``
    go to :class:`armduet._core.Controller` (omega/zeta for the baselines,
    sigma, sigma_blocks, rho, q, r, ... for the adaptive one)."""
    opts = dict(options or {})
    if kind not in CONTROLLERS:
        raise armduet.InvalidInputError(
            f"unknown controller {kind!r}; expected one of {', '.join(CONTROLLERS)}"
        )
    if kind == "adaptive":
        opts.pop("omega", None)
        opts.pop("zeta", None)
        return _core.Controller(kind, period, robot, payload, **opts)
    keep = {k: v for k, v in opts.items() if k in ("omega", "zeta")}
    return _core.Controller(kind, period, robot, payload, q0=q0, **keep)


def simulate(
    plans: list[ArmPlan],
    controller: str = "adaptive",
    *,
    payload_kg: float = 2.5,
    pick_time: float = 0.0,
    nominal_payload_kg: float = 0.0,
    noise_q: float = 0.0,
    noise_qd: float = 0.0,
    timestep: float = 1e-3,
    hold: float = 0.2,
    options: dict[str, Any] | None = None,
    robot: armduet.Arm | None = None,
    seed: int = 0,
) -> Simulation:
    """Runs every plan at once, each robot with its own ``controller``, on one
    MuJoCo world holding all arms at their bases.

    Each hand picks up ``payload_kg`` (a 3 cm sphere 5 cm along the hand's
    approach axis) at ``pick_time`` (s from the earliest start); the
    controllers believe it holds ``nominal_payload_kg`` throughout.
    Set-point velocities and accelerations are central differences of the
    planned q (``armduet._core.control_reference`` says why the planner's
    backward differences are not used as feedforward). ``hold``: seconds simulated at the
    final set point after the last plan ends. ``noise_q`` (rad), ``noise_qd``
    (rad/s): Gaussian sensor noise.
    """
    if not plans:
        raise armduet.InvalidInputError("simulate needs at least one plan")
    robot = robot or armduet.arm("puma560")
    robots = [p.robot or robot for p in plans]
    period = plans[0].period
    t0, n, qs = _grid(plans, hold)
    specs = [ArmSpec(p.name, p.base_position, p.base_yaw, robot=r) for p, r in zip(plans, robots)]
    plant = MujocoPlant(robot, specs, timestep=timestep, noise_q=noise_q, noise_qd=noise_qd, seed=seed)
    refs = [_core.control_reference(q, period) for q in qs]
    nominal = core_payload(nominal_payload_kg, specs[0]) if nominal_payload_kg > 0 else None
    ctrls = [make_controller(controller, period, q[0], r, nominal, options) for q, r in zip(qs, robots)]
    for i, q in enumerate(qs):
        plant.set_state(i, q[0])
    m = len(plans)
    rec_q = np.zeros((m, n, 6))
    rec_qd = np.zeros((m, n, 6))
    rec_tau = np.zeros((m, n, 6))
    rec_nom = np.zeros((m, n, 6))
    rec_sat = np.zeros((m, n), dtype=np.int64)
    adaptive = controller == "adaptive"
    rec_pe = np.zeros((m, n, 12)) if adaptive else None
    rec_e = np.zeros((m, n, 12)) if adaptive else None
    rec_g = np.zeros((m, n)) if adaptive else None
    g0 = [None] * m
    picked = payload_kg <= 0
    for k in range(n):
        t = k * period
        if not picked and t >= pick_time - 0.5 * period:
            for i in range(m):
                plant.set_payload(i, payload_kg)
            picked = True
        taus = []
        for i in range(m):
            q_n, qd_n, qdd_n = refs[i][0][k], refs[i][1][k], refs[i][2][k]
            q, qd = plant.measure(i)
            tau = ctrls[i].step(q_n, qd_n, qdd_n, q, qd)
            rec_q[i, k], rec_qd[i, k] = plant.state(i)
            rec_tau[i, k] = tau
            rec_nom[i, k] = ctrls[i].nominal()
            rec_sat[i, k] = ctrls[i].saturated
            if adaptive:
                rec_pe[i, k] = ctrls[i].prediction_error()
                _, g, e = ctrls[i].estimates()
                if g0[i] is None:
                    g0[i] = g.copy()
                rec_e[i, k] = e
                rec_g[i, k] = np.linalg.norm(g - g0[i]) / np.linalg.norm(g0[i])
            taus.append(tau)
        plant.step(taus, period)
    runs = []
    tgrid = t0 + period * np.arange(n)
    for i, p in enumerate(plans):
        pose = robots[i].fk(rec_q[i], check_range=False)
        pose_n = robots[i].fk(qs[i], check_range=False)
        perr = np.linalg.norm(pose[:, :3, 3] - pose_n[:, :3, 3], axis=1)
        rel = np.einsum("nij,nkj->nik", pose[:, :3, :3], pose_n[:, :3, :3])
        oerr = np.arccos(np.clip((np.trace(rel, axis1=1, axis2=2) - 1) / 2, -1, 1))
        rot = _yaw(p.base_yaw)
        runs.append(
            RobotRun(
                p.name,
                controller,
                tgrid,
                rec_q[i],
                rec_qd[i],
                qs[i],
                rec_tau[i],
                rec_nom[i],
                perr,
                oerr,
                pose[:, :3, 3] @ rot.T + p.base_position,
                pose_n[:, :3, 3] @ rot.T + p.base_position,
                rec_sat[i],
                None if rec_pe is None else rec_pe[i],
                None if rec_e is None else rec_e[i],
                None if rec_g is None else rec_g[i],
                ctrls[i].omega,
                np.asarray(robots[i].torque_envelope["peak"]),
            )
        )
    plan_c = exec_c = None
    pairs = []
    if m >= 2:
        radii = [p.sphere_radius for p in plans]
        planned = _pair_clearances([r.centres_n for r in runs], radii, period)
        done = _pair_clearances([r.centres for r in runs], radii, period)
        plan_c, exec_c = min(planned.values()), min(done.values())
        pairs = [
            {
                "robots": [plans[a].name, plans[b].name],
                "plan_min_m": planned[a, b],
                "executed_min_m": done[a, b],
            }
            for a, b in planned
        ]
    return Simulation(controller, period, payload_kg, pick_time, runs, plan_c, exec_c, pairs)


def _pair_clearances(
    centres: list[NDArray[np.float64]], radii: list[float], period: float
) -> dict[tuple[int, int], float]:
    """Smallest |c_a - c_b| - r_a - r_b (m) over the servo instants of
    centre rows that share one grid, for every pair (a, b): the core's
    per-instant detection (:func:`armduet.collision.detect_spheres`)."""
    from armduet import collision

    return {
        (a, b): float(
            collision.detect_spheres(centres[a], period, 0.0, centres[b], period, 0.0, radii[a], radii[b])[
                "min_margin"
            ]
        )
        for a in range(len(centres))
        for b in range(a + 1, len(centres))
    }


def _min_clearance(centres: list[NDArray[np.float64]], radii: list[float], period: float) -> float:
    """Smallest |c_a - c_b| - r_a - r_b (m) over every pair (see :func:`_pair_clearances`)."""
    return min(_pair_clearances(centres, radii, period).values())


def thesis_line_plan(period: float = 0.01, robot: armduet.Arm | None = None) -> ArmPlan:
    """The thesis's line (Table 6.1) planned by the optimal method, as an ArmPlan."""
    robot = robot or armduet.arm("puma560")
    traj = armduet.plan_line(robot, armduet.THESIS_START, armduet.THESIS_END, period=period)
    return ArmPlan("robot1", np.asarray(traj.q), period)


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
    return ArmPlan(robot.key, q0 + np.outer(blend, q1 - q0), period, robot=robot)


def clearance(plans: list[ArmPlan], robot: armduet.Arm | None = None) -> float:
    """Smallest planned wrist-sphere clearance (m), min over k and pairs of
    |c_a - c_b| - r_a - r_b, on the common grid (at rest outside each plan)."""
    robot = robot or armduet.arm("puma560")
    _, _, qs = _grid(plans, 0.0)
    centres = [
        (p.robot or robot).fk(q, check_range=False)[:, :3, 3] @ _yaw(p.base_yaw).T + p.base_position
        for p, q in zip(plans, qs)
    ]
    return _min_clearance(centres, [p.sphere_radius for p in plans], plans[0].period)


def run_scenario(
    path: str,
    controllers: list[str],
    *,
    payload_kg: float = 2.5,
    pick_time: float = 0.0,
    noise_q: float = 0.0,
    noise_qd: float = 0.0,
    delays: dict[str, float] | None = None,
    resolve: bool = True,
    options: dict[str, Any] | None = None,
) -> tuple[list[ArmPlan], list[Simulation], dict[str, Any]]:
    """Plans a scenario, coordinates its robots when their plans collide
    (:func:`armduet.resolution.resolve`, when ``resolve``; two to eight robots),
    and simulates the resulting plans once per controller kind, every robot at
    once. ``delays`` (s by robot name) shift robots' starts further, after
    resolution.

    Raises :class:`armduet.ConflictError` when the plans collide and no
    resolution exists under the scenario's rules."""
    from armduet import resolution, scenario

    cell = scenario.load_scenario(scenario.scenario_path(path))
    # As `armduet plan`: a robot that may change its path goes around fixed obstacles.
    timed = cell.plan_all(avoid_obstacles=True)
    info: dict[str, Any] = {"scenario": str(path), "delays_s": {}}
    moving = [n for n, p in timed.items() if all(hasattr(t, "q") for t in p.trajectories)]
    if resolve and ((len(moving) >= 2 and len(moving) == len(timed)) or cell.resolve.windows):
        res = resolution.resolve(cell, timed, baselines=False)
        if any(a.conflict for a in res.attempts):
            res.require()
            d = res.decision
            alt = d.alternatives[d.chosen]
            info["resolution"] = {
                "yielding": d.yielding,
                "case": d.case,
                "strategy": alt.strategy,
                "start_delay_s": alt.start_delay,
                "arrival_s": alt.arrival,
                "order": res.order.robots if res.order else None,
                "waits_s": res.waits(),
                "makespan_s": res.makespan,
                "planned_swept_margin_m": [p["swept_min_margin_m"] for p in res.check["pairs"]],
            }
        timed = res.final
    plans = plans_from_workcell(timed)
    for name, d in (delays or {}).items():
        p = next(p for p in plans if p.name == name)
        p.start_time += d
        info["delays_s"][name] = d
    info["planned_clearance_m"] = clearance(plans) if len(plans) > 1 else None
    sims = [
        simulate(
            plans,
            c,
            payload_kg=payload_kg,
            pick_time=pick_time,
            noise_q=noise_q,
            noise_qd=noise_qd,
            options=options,
        )
        for c in controllers
    ]
    if cell.whole_arm:
        info["whole_arm_clearance"] = {s.controller: executed_whole_arm_clearance(cell, s) for s in sims}
    return plans, sims, info


def executed_whole_arm_clearance(cell: Any, sim: Simulation) -> dict[str, Any]:
    """The executed whole-arm clearance (m) of one run (issue 14): the least
    exact distance between every pair of robots' capsules (and tools), and
    between each robot and each fixed obstacle, over the servo instants of
    the measured joint vectors, by the core's whole-arm swept check (the
    joints taken as moving linearly between the measured instants).
    ``negative`` lists what overlapped."""
    from armduet import _core
    from armduet.geometry import base_matrix

    runs = {r.name: r for r in sim.robots}
    names = list(runs)
    out: dict[str, Any] = {"pairs": [], "obstacles": [], "units": "m"}
    for i, a in enumerate(names):
        ra = cell.robot(a)
        common = {"period": sim.period, "base_a": base_matrix(ra), "start_a": float(runs[a].t[0])}
        if cell.obstacles:
            for ob in cell.obstacles:
                one = _core.detect_swept_whole_arm(
                    ra.model, ra.collision_geometry(), runs[a].q, obstacles=[ob.to_core()], **common
                )["obstacles"]
                out["obstacles"].append(
                    {
                        "robot": a,
                        "obstacle": ob.name,
                        "min_distance_m": one["min_distance"],
                        "time_s": one["min_distance_time"],
                        "closest_part": one["closest_names"][0],
                    }
                )
        for b in names[i + 1 :]:
            rb = cell.robot(b)
            d = _core.detect_swept_whole_arm(
                ra.model,
                ra.collision_geometry(),
                runs[a].q,
                arm_b=rb.model,
                geometry_b=rb.collision_geometry(),
                q_b=runs[b].q,
                base_b=base_matrix(rb),
                start_b=float(runs[b].t[0]),
                **common,
            )["pair"]
            out["pairs"].append(
                {
                    "robots": [a, b],
                    "min_distance_m": d["min_distance"],
                    "time_s": d["min_distance_time"],
                    "closest": list(d["closest_names"]),
                }
            )
    out["negative"] = [
        e
        for e in out["pairs"] + out["obstacles"]
        if e["min_distance_m"] is not None and e["min_distance_m"] < 0
    ]
    return out


def describe_runs(sims: list[Simulation]) -> list[str]:
    """One line per robot and controller (hand errors, max and RMS) and one per
    run for the wrist-sphere clearance, planned and executed."""
    lines = []
    for s in sims:
        for r in s.robots:
            lines.append(
                f"{s.controller:16s} {r.name}: hand error max {r.position_error.max() * 1e3:6.3f} mm, "
                f"{np.degrees(r.orientation_error.max()):6.4f} deg; RMS "
                f"{np.sqrt(np.mean(r.position_error**2)) * 1e3:6.3f} mm"
            )
        if s.plan_clearance is not None:
            lines.append(
                f"{'':16s} wrist-sphere clearance: planned {s.plan_clearance * 1e3:.2f} mm, executed "
                f"{s.executed_clearance * 1e3:.2f} mm"
            )
            if len(s.pairs) > 1:
                lines += [
                    f"{'':16s}   {p['robots'][0]}-{p['robots'][1]}: planned {p['plan_min_m'] * 1e3:.2f} mm, "
                    f"executed {p['executed_min_m'] * 1e3:.2f} mm"
                    for p in s.pairs
                ]
    return lines


def baseline_ratios(sims: list[Simulation]) -> list[dict[str, Any]]:
    """For each robot and each baseline run beside an adaptive run: the
    baseline's gain omega (rad/s; tuned at the period unless it was given)
    and the ratio of its RMS hand position error to the adaptive one's."""
    adaptive = next((s for s in sims if s.controller == "adaptive"), None)
    out: list[dict[str, Any]] = []
    if adaptive is None:
        return out
    for s in sims:
        if s.controller not in ("pd", "computed_torque"):
            continue
        for ra, rb in zip(adaptive.robots, s.robots):
            a = float(np.sqrt(np.mean(ra.position_error**2)))
            b = float(np.sqrt(np.mean(rb.position_error**2)))
            out.append(
                {
                    "robot": ra.name,
                    "baseline": s.controller,
                    "omega": rb.omega,
                    "adaptive_rms_mm": a * 1e3,
                    "baseline_rms_mm": b * 1e3,
                    "ratio": b / a if a > 0 else float("inf"),
                }
            )
    return out


def ratio_lines(sims: list[Simulation]) -> list[str]:
    """One line per robot and baseline: the RMS ratio against the adaptive run."""
    return [
        f"{r['baseline']:16s} {r['robot']}: at its tuned omega = {r['omega']:.1f} rad/s, RMS "
        f"{r['baseline_rms_mm']:.3f} mm against the adaptive {r['adaptive_rms_mm']:.3f} mm: "
        f"{r['ratio']:.1f}x the adaptive controller's"
        for r in baseline_ratios(sims)
    ]


def write_outputs(
    sims: list[Simulation], out_dir: str, info: dict[str, Any] | None = None, plots: bool = True
) -> list[str]:
    """tracking_<controller>.csv per run (one row per servo instant and robot),
    summary.json (metrics, clearances, inputs) and, with ``plots``, figures
    (errors over time, torques, estimates) as PNG and SVG. Each file is
    written atomically by :mod:`armduet.outputs`; a NaN or infinite value
    raises :class:`armduet.OutputError` naming it (``armduet simulate``
    stages the whole folder, so then nothing is written)."""
    from pathlib import Path

    from armduet import outputs

    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as err:
        raise armduet.OutputError(f"{out}: cannot create the folder ({err.strerror or err})") from None
    peak = np.asarray(armduet.arm("puma560").torque_envelope["peak"])
    written = []
    summary = {
        "inputs": info or {},
        "runs": [s.summary(peak) for s in sims],
        "baseline_ratios": baseline_ratios(sims),
        "columns": "robot,k,t(s),position_error(m),orientation_error(rad),q1..q6(rad),q_n1..q_n6(rad),"
        "tau1..tau6(N m),tau_n1..tau_n6(N m),saturated(mask),prediction_error_norm(-),E1..E12",
    }
    header = (
        ["robot", "k", "t", "position_error", "orientation_error"]
        + [f"q{i}" for i in range(1, 7)]
        + [f"q_n{i}" for i in range(1, 7)]
        + [f"tau{i}" for i in range(1, 7)]
        + [f"tau_n{i}" for i in range(1, 7)]
        + ["saturated", "prediction_error_norm"]
        + [f"E{i}" for i in range(1, 13)]
    )
    for s in sims:
        path = out / f"tracking_{s.controller}.csv"
        for r in s.robots:
            # The cells below are formatted text; the one CSV writer sees no
            # floats, so the finiteness of every number is checked here.
            numeric = np.column_stack(
                [r.t, r.position_error, r.orientation_error, r.q, r.q_n, r.torque, r.nominal]
                + ([] if r.prediction_error is None else [r.prediction_error])
                + ([] if r.bias is None else [r.bias])
            )
            cols = (
                header[2:29]
                + ([] if r.prediction_error is None else [f"prediction_error[{i}]" for i in range(12)])
                + ([] if r.bias is None else header[31:])
            )
            outputs.check_finite(f"{outputs.shown(path)} (robot {r.name})", cols, numeric)
        rows = []
        for r in s.robots:
            for k in range(len(r.t)):
                pe = "" if r.prediction_error is None else f"{np.linalg.norm(r.prediction_error[k]):.9g}"
                e = [""] * 12 if r.bias is None else [f"{v:.9g}" for v in r.bias[k]]
                rows.append(
                    [
                        r.name,
                        k,
                        f"{r.t[k]:.6f}",
                        f"{r.position_error[k]:.9g}",
                        f"{r.orientation_error[k]:.9g}",
                    ]
                    + [f"{v:.12g}" for v in r.q[k]]
                    + [f"{v:.12g}" for v in r.q_n[k]]
                    + [f"{v:.9g}" for v in r.torque[k]]
                    + [f"{v:.9g}" for v in r.nominal[k]]
                    + [int(r.saturated[k]), pe]
                    + e
                )
        outputs.write_csv(path, header, rows)
        written.append(str(path))
    jpath = out / "summary.json"
    outputs.write_json(jpath, summary)
    written.append(str(jpath))
    if plots:
        from armduet import control_plots

        written += [str(p) for p in control_plots.tracking_figures(sims, out)]
    return written


def case_table(
    plan: ArmPlan | None = None,
    *,
    baseline: str = "computed_torque",
    adaptive_options: dict[str, Any] | None = None,
    baseline_options: dict[str, Any] | None = None,
    noise: tuple[bool, ...] = (False, True),
) -> list[dict[str, Any]]:
    """Every case of :data:`CASES`, without and with :data:`SENSOR_NOISE`,
    under the adaptive controller (``adaptive_options``; default: its
    defaults) and under ``baseline`` at its tuned gain (``baseline_options``,
    e.g. ``{"omega": 20.0}``, override it), on MuJoCo along ``plan``
    (default: :func:`thesis_line_plan`). One dict per run: ``case``,
    ``noise``, ``adaptive`` and ``baseline`` (:meth:`RobotRun.metrics`), the
    baseline's ``omega`` (rad/s), ``ratio_rms`` (baseline RMS position error
    over the adaptive one's) and ``met`` (the adaptive run within
    :data:`TARGET_MM` and :data:`TARGET_DEG`)."""
    plan = plan or thesis_line_plan()
    peak = np.asarray(armduet.Puma560().torque_envelope["peak"])
    rows = []
    omega = (baseline_options or {}).get("omega")
    if omega is None:
        omega = _core.Controller(baseline, plan.period, armduet.Puma560(), None, q0=plan.q[0]).omega
    for label, kwargs in CASES:
        for noisy in noise:
            kw = dict(kwargs, **(SENSOR_NOISE if noisy else {}))
            a = simulate([plan], "adaptive", options=adaptive_options, **kw).robots[0].metrics(peak)
            b = simulate([plan], baseline, options=baseline_options, **kw).robots[0].metrics(peak)
            rows.append(
                {
                    "case": label,
                    "noise": noisy,
                    "adaptive": a,
                    "baseline": b,
                    "baseline_kind": baseline,
                    "omega": omega,
                    "ratio_rms": b["rms_position_error_mm"] / a["rms_position_error_mm"],
                    "met": a["max_position_error_mm"] <= TARGET_MM
                    and a["max_orientation_error_deg"] <= TARGET_DEG,
                }
            )
    return rows
