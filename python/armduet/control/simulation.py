"""The closed loop: every plan at once on one MuJoCo world, each robot with
its own core controller (:func:`simulate`), what each robot did
(:class:`RobotRun`, :class:`Simulation`) and the wrist-sphere clearances."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

import armduet
from armduet import _core
from armduet.control.plans import ArmPlan
from armduet.mujoco_plant import ArmSpec, MujocoPlant, core_payload

CONTROLLERS = ("adaptive", "feedforward", "pd", "computed_torque")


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

    @property
    def rms_position_error(self) -> float:
        """Root mean square of the hand position error over the run (m): the figure
        every report of a run quotes beside the largest error."""
        return float(np.sqrt(np.mean(self.position_error**2)))

    def metrics(self, peak: NDArray[np.float64] | None = None) -> dict[str, Any]:
        peak = self.peak if self.peak is not None else peak
        return {
            "controller": self.controller,
            "omega_rad_s": self.omega,
            "max_position_error_mm": float(self.position_error.max() * 1e3),
            "rms_position_error_mm": self.rms_position_error * 1e3,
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
    robots = [p.placement.arm for p in plans]
    period = plans[0].period
    t0, n, qs = _grid(plans, hold)
    specs = [ArmSpec(p.placement) for p in plans]
    plant = MujocoPlant(None, specs, timestep=timestep, noise_q=noise_q, noise_qd=noise_qd, seed=seed)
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
                rec_g[i, k] = math.hypot(*(g - g0[i]).ravel()) / math.hypot(*g0[i].ravel())
            taus.append(tau)
        plant.step(taus, period)
    runs = []
    tgrid = t0 + period * np.arange(n)
    for i, p in enumerate(plans):
        pose = robots[i].fk(rec_q[i], check_range=False)
        pose_n = robots[i].fk(qs[i], check_range=False)
        # The hand's position and orientation errors, as the core's closed loop records them.
        perr, oerr = (np.asarray(e) for e in _core.tracking_errors(robots[i], rec_q[i], qs[i]))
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
                p.placement.to_world(pose[:, :3, 3]),
                p.placement.to_world(pose_n[:, :3, 3]),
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


def clearance(plans: list[ArmPlan]) -> float:
    """Smallest planned wrist-sphere clearance (m), min over k and pairs of
    |c_a - c_b| - r_a - r_b, on the common grid (at rest outside each plan)."""
    _, _, qs = _grid(plans, 0.0)
    centres = [
        p.placement.to_world(p.placement.arm.fk(q, check_range=False)[:, :3, 3]) for p, q in zip(plans, qs)
    ]
    return _min_clearance(centres, [p.sphere_radius for p in plans], plans[0].period)
