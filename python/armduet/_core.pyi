"""Typed stubs of armduet's compiled extension (crates/armduet-py/src/*.rs).

SI units and radians throughout: m, rad, s, kg, N m. Joint arguments take
one state of shape (6,) or a batch of shape (N, 6); results follow the
input's shape. tests/test_stubs.py checks that these names match the
runtime module exactly and runs mypy's stubtest on the signatures.
"""

from typing import Any, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str
__all__ = [
    "__version__",
    "Error",
    "InvalidInputError",
    "JointLimitError",
    "UnreachableError",
    "NoSolutionError",
    "SingularError",
    "ParameterError",
    "PathError",
    "InfeasibleError",
    "ConflictError",
    "resolve_conflict",
    "resolve_cell",
    "Controller",
    "control_reference",
    "control_operation_counts",
    "CollisionMap",
    "detect_spheres",
    "detect_swept",
    "chord_deviation",
    "chord_deviation_from_samples",
    "collision_map",
    "stationary_crossing",
    "stationary_detour",
    "via_count",
    "corner_angle",
    "Puma560",
    "Payload",
    "IkSolution",
    "Trajectory",
    "plan_path",
    "verify_trajectory",
    "table_6_2",
    "rotation_from_euler",
    "euler_from_rotation",
    "angular_velocity_map",
    "euler_rate_map",
]

_F = NDArray[np.float64]

# ----------------------------------------------------------------------------- errors (errors.rs)

class Error(Exception):
    """Base class of every armduet error."""

class InvalidInputError(Error):
    """An argument is NaN/infinite or has the wrong shape."""

class JointLimitError(Error):
    """A joint value is outside its allowed range."""

class UnreachableError(Error):
    """A pose lies outside the arm's workspace."""

class NoSolutionError(Error):
    """A reachable pose has no solution with the requested flags or ranges."""

class SingularError(Error):
    """A map is singular where it was evaluated."""

class ParameterError(Error):
    """Model or limit parameters are invalid."""

class PathError(Error):
    """A path leaves the workspace or a joint range, crosses a singularity, or needs a branch change."""

class InfeasibleError(Error):
    """No trajectory meets the bounds (a planner's answer, not a crash)."""

class ConflictError(Error):
    """No collision-free construction or plan exists under the given constraints."""

# ----------------------------------------------------------------------------- robot (robot.rs)

@final
class Payload:
    """A load held rigidly by the hand: mass (kg), centre of mass (m, hand
    frame), inertia about the centre of mass (kg m^2, hand-frame axes)."""

    def __new__(
        cls, mass: float, com: ArrayLike | None = None, inertia: ArrayLike | None = None
    ) -> Payload: ...
    @property
    def mass(self) -> float:
        """Mass (kg)."""
    @property
    def com(self) -> _F:
        """Centre of mass in the hand frame (m), shape (3,)."""
    @property
    def inertia(self) -> _F:
        """Inertia about the centre of mass (kg m^2), shape (3, 3)."""

@final
class IkSolution:
    """One inverse-kinematics solution: joint vector (rad) and the flags ARM, ELBOW, WRIST (+1 or -1)."""

    @property
    def q(self) -> _F:
        """Joint vector (rad), shape (6,)."""
    @property
    def arm(self) -> int:
        """ARM: +1 right arm, -1 left arm."""
    @property
    def elbow(self) -> int:
        """ELBOW: +1 above, -1 below."""
    @property
    def wrist(self) -> int:
        """WRIST: +1 when sin q5 >= 0, else -1."""
    @property
    def wrist_singular(self) -> bool:
        """True when sin q5 ~ 0 and q4 was held at the reference (or 0)."""
    @property
    def flags(self) -> tuple[int, int, int]:
        """(ARM, ELBOW, WRIST)."""

@final
class Puma560:
    """The thesis's PUMA 560 (Appendix A geometry, CAH94 inertias, AKB86 /
    Corke 1996 torque envelope). SI units and radians."""

    def __new__(
        cls, *, motor_inertia: bool = True, friction: bool = False, gravity: float = 9.81
    ) -> Puma560: ...
    def fk(self, q: ArrayLike, *, check_range: bool = True) -> _F:
        """Hand pose(s) in the base frame: (4, 4) or (N, 4, 4); q in rad."""
    def ik(
        self,
        pose: ArrayLike,
        *,
        arm: int | None = None,
        elbow: int | None = None,
        wrist: int | None = None,
        nearest: ArrayLike | None = None,
        ignore_ranges: bool = False,
    ) -> list[IkSolution]:
        """Every in-range solution of one (4, 4) pose (m), filtered by flags, nearest-first to ``nearest`` (rad)."""
    def ik_branches(self, pose: ArrayLike) -> tuple[_F, NDArray[np.int8]]:
        """All eight branches of (4, 4) or (N, 4, 4) poses: q (8, 6) or (N, 8, 6) rad, flags (8, 3)."""
    def configuration(self, q: ArrayLike) -> tuple[int, int, int]:
        """Flags (ARM, ELBOW, WRIST) of a joint vector (6,) rad."""
    def jacobian(self, q: ArrayLike, *, check_range: bool = True) -> _F:
        """Geometric Jacobian (v; Omega) at the hand origin, base frame, eq. (2.6): (6, 6) or (N, 6, 6)."""
    def jdot_qdot(self, q: ArrayLike, qd: ArrayLike, *, check_range: bool = True) -> _F:
        """Jdot(q, qd) qd (m/s^2, rad/s^2), eq. (2.7): (6,) or (N, 6)."""
    def inverse_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        *,
        payload: Payload | None = None,
        check_range: bool = True,
    ) -> _F:
        """Joint torques (N m) by Newton-Euler for q (rad), qd (rad/s), qdd (rad/s^2)."""
    def mass_matrix(self, q: ArrayLike, *, payload: Payload | None = None, check_range: bool = True) -> _F:
        """Inertia matrix D(q) (kg m^2), eq. (3.20): (6, 6) or (N, 6, 6)."""
    def gravity(self, q: ArrayLike, *, payload: Payload | None = None, check_range: bool = True) -> _F:
        """Gravity torques c(q) (N m): (6,) or (N, 6)."""
    def coriolis(
        self, q: ArrayLike, qd: ArrayLike, *, payload: Payload | None = None, check_range: bool = True
    ) -> _F:
        """Coriolis and centrifugal torques h(q, qd) (N m): (6,) or (N, 6)."""
    def forward_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        tau: ArrayLike,
        *,
        payload: Payload | None = None,
        check_range: bool = True,
    ) -> _F:
        """Joint accelerations (rad/s^2) for applied torques tau (N m)."""
    def torque_limits(self, q: ArrayLike, qd: ArrayLike) -> tuple[_F, _F]:
        """(tau_min, tau_max) (N m) at (q, qd), eq. (3.23)."""
    def set_torque_envelope(self, peak: ArrayLike, stall: ArrayLike, no_load_speed: ArrayLike) -> None:
        """Replaces the envelope: peak tau_I, stall tau_0 (N m), no-load speed (rad/s), each (6,)."""
    @property
    def torque_envelope(self) -> dict[str, _F]:
        """peak, stall (N m) and no_load_speed (rad/s), each (6,)."""
    @property
    def dh(self) -> _F:
        """Standard DH table (6, 4): a (m), alpha (rad), d (m), offset (rad)."""
    @property
    def joint_limits(self) -> _F:
        """Joint ranges (rad), (6, 2): [min, max]."""
    @property
    def link_masses(self) -> _F:
        """Link masses (kg), (6,)."""
    @property
    def link_coms(self) -> _F:
        """Link centres of mass in their DH frames (m), (6, 3)."""
    @property
    def link_inertias(self) -> _F:
        """Link inertias about their centres of mass (kg m^2), (6, 3, 3)."""
    @property
    def motor_inertias(self) -> _F:
        """Rotor inertias, motor side (kg m^2), (6,)."""
    @property
    def gear_ratios(self) -> _F:
        """Gear ratios (motor angle / joint angle), (6,)."""
    @property
    def reflected_inertias(self) -> _F:
        """G^2 Jm (kg m^2), (6,); zeros when motor_inertia is off."""
    @property
    def friction_parameters(self) -> _F:
        """(6, 3): viscous (N m s/rad), Coulomb + and - (N m), joint side."""
    @property
    def motor_inertia(self) -> bool:
        """Whether rotor inertia is included."""
    @property
    def friction(self) -> bool:
        """Whether friction is included."""
    @property
    def gravity_vector(self) -> _F:
        """Gravity in the base frame (m/s^2), (3,)."""
    @property
    def name(self) -> str:
        """The arm's name."""

# ----------------------------------------------------------------------------- planning (plan.rs)

@final
class Trajectory:
    """A planned trajectory: one row per servo instant k = 0 .. N-1."""

    def __len__(self) -> int: ...
    def summary(self) -> dict[str, Any]:
        """Duration, break points, the Table 6.3/6.4 quantities, bound use, verification, compute time."""
    @property
    def period(self) -> float:
        """Servo period T (s)."""
    @property
    def waypoints(self) -> _F:
        """The path's corners (V, 6): x, y, z (m), alpha, beta, gamma (rad), base frame."""
    @property
    def k(self) -> _F:
        """Servo index k, (N,)."""
    @property
    def t(self) -> _F:
        """Time t = k T (s), (N,)."""
    @property
    def lam(self) -> _F:
        """Path ratio lambda on each set point's segment, (N,)."""
    @property
    def segment(self) -> _F:
        """Segment index of each set point, (N,)."""
    @property
    def length(self) -> _F:
        """Traveled length along the path (m), (N,)."""
    @property
    def p(self) -> _F:
        """Hand position (m), (N, 3)."""
    @property
    def euler(self) -> _F:
        """Hand Euler angles (alpha, beta, gamma) (rad), (N, 3)."""
    @property
    def v(self) -> _F:
        """Hand linear velocity (m/s), (N, 3)."""
    @property
    def omega(self) -> _F:
        """Hand angular velocity (rad/s), (N, 3)."""
    @property
    def vdot(self) -> _F:
        """Hand linear acceleration (m/s^2), (N, 3)."""
    @property
    def omegadot(self) -> _F:
        """Hand angular acceleration (rad/s^2), (N, 3)."""
    @property
    def q(self) -> _F:
        """Joint positions (rad), (N, 6)."""
    @property
    def qd(self) -> _F:
        """Joint velocities, eq. (3.5) (rad/s), (N, 6)."""
    @property
    def qdd(self) -> _F:
        """Joint accelerations, eq. (3.6) (rad/s^2), (N, 6)."""
    @property
    def jerk(self) -> _F:
        """Joint jerks, eq. (3.7) (rad/s^3), (N, 6)."""
    @property
    def tau(self) -> _F:
        """Joint torques, eq. (3.21) (N m), (N, 6)."""
    @property
    def phase(self) -> list[str]:
        """Phase per set point: acceleration, deceleration, relaxation, dwell."""

def plan_path(
    robot: Puma560,
    waypoints: ArrayLike,
    *,
    period: float,
    velocity: ArrayLike,
    acceleration: ArrayLike,
    jerk: ArrayLike,
    torque: bool = False,
    payload: Payload | None = None,
    method: str = "optimal",
    relaxation: str = "stop",
    orientation: str = "euler",
    flags: tuple[int, int, int] | None = None,
    q_start: ArrayLike | None = None,
    hand_speed: float | None = None,
    hand_angular_speed: float | None = None,
    rho1_fw: float = 1.0,
    rho2_fw: float = 2.0,
    rho1_mfw: float = 0.0,
    rho2_mfw: float = 1.0,
    delta1: float = 1e-6,
    delta2: float = 1e-4,
    kd: float = 0.01,
    max_bisections: int = 14,
    strict_estimate: bool = False,
    max_periods: int = 20000,
) -> Trajectory:
    """Connected straight lines through waypoints (N, 6): x, y, z (m), alpha, beta, gamma (rad);
    period (s); bounds in rad/s, rad/s^2, rad/s^3; hand_speed m/s, hand_angular_speed rad/s."""

def verify_trajectory(
    robot: Puma560,
    q: ArrayLike,
    *,
    period: float,
    velocity: ArrayLike,
    acceleration: ArrayLike,
    jerk: ArrayLike,
    waypoints: ArrayLike | None = None,
    orientation: str = "euler",
    torque: bool = False,
    payload: Payload | None = None,
    off_path: list[bool] | None = None,
    rest_after: bool = True,
    hand_speed: float | None = None,
    hand_angular_speed: float | None = None,
) -> dict[str, Any]:
    """The independent verifier on q (N, 6) rad; returns passed, violations, deviations and bound use."""

def table_6_2() -> tuple[list[float], list[float], list[float]]:
    """Table 6.2's bounds: velocity (rad/s), acceleration (rad/s^2), jerk (rad/s^3), each 6 values."""

# ----------------------------------------------------------------------------- poses (pose.rs)

def rotation_from_euler(euler: ArrayLike) -> _F:
    """R = Rz(gamma) Ry(beta) Rx(alpha), eq. (2.2); euler (3,) or (N, 3) rad -> (3, 3) or (N, 3, 3)."""

def euler_from_rotation(rotation: ArrayLike, reference: ArrayLike | None = None) -> _F:
    """(alpha, beta, gamma) in rad of a rotation (Appendix C); alpha = 0 (or the reference's) at beta = +-90 deg."""

def angular_velocity_map(euler: ArrayLike) -> _F:
    """E(Phi) of eq. (2.12), (3, 3): Omega = E(Phi) Phidot; euler in rad."""

def euler_rate_map(euler: ArrayLike) -> _F:
    """M(Phi) of eq. (2.13), (3, 3): Phidot = M(Phi) Omega; raises SingularError at beta = +-90 deg."""

# ----------------------------------------------------------------------------- collision (collide.rs)

@final
class CollisionMap:
    """The collision map of Section 4.3.3 (eq. 4.29): per servo instant of robot 1, the traveled-length
    intervals (m) of robot 2's path within the radius sum, grouped into regions with windows."""

    def __len__(self) -> int: ...
    @property
    def intervals(self) -> _F:
        """(n, 4) rows [k, lo m, hi m, region]."""
    @property
    def regions(self) -> list[dict[str, Any]]:
        """k_start, k_end, length_start, length_end (m), intervals (count) per region."""
    @property
    def windows(self) -> _F:
        """(R, 4) rows [k_s, k_e, l_s m, l_e m] (Fig. 4.9)."""
    @property
    def path_length(self) -> float:
        """Length l_f of robot 2's path (m)."""
    @property
    def radius_sum(self) -> float:
        """r1 + r2 (m)."""
    @property
    def steps(self) -> int:
        """Number of servo instants K + 1."""
    def check_curve(self, lengths: ArrayLike) -> dict[str, Any]:
        """Robot 2's traveled-length curve (m, (K+1,)) against the map: touches, enters, first contact, contacts."""
    def to_dict(self) -> dict[str, Any]:
        """The map as JSON-ready data (m, instants)."""

def detect_spheres(
    centres_a: ArrayLike,
    period_a: float,
    start_a: float,
    centres_b: ArrayLike,
    period_b: float,
    start_b: float,
    radius_a: float,
    radius_b: float,
) -> dict[str, Any]:
    """Wrist-sphere distances (m) at every instant (s) of the two tracks' common grid; collisions, margins."""

def detect_swept(
    centres_a: ArrayLike,
    period_a: float,
    start_a: float,
    centres_b: ArrayLike,
    period_b: float,
    start_b: float,
    radius_a: float,
    radius_b: float,
    deviation_a: float = 0.0,
    deviation_b: float = 0.0,
) -> dict[str, Any]:
    """The continuous check between instants with chord-deviation allowances (m)."""

def chord_deviation(period: float, max_accel: float) -> float:
    """period^2 / 8 * max_accel (m) for period (s) and max_accel (m/s^2)."""

def chord_deviation_from_samples(period: float, accelerations: ArrayLike, max_jerk: float) -> float:
    """chord_deviation (m) from sampled accelerations (N, 3) m/s^2 and a jerk bound (m/s^3)."""

def collision_map(centres: ArrayLike, path_vertices: ArrayLike, radius_sum: float) -> CollisionMap:
    """The map of robot 1's centres (K+1, 3) m against robot 2's path (V, 3) m for r1 + r2 (m)."""

def stationary_crossing(
    start: ArrayLike, end: ArrayLike, centre: ArrayLike, radius_sum: float, side: ArrayLike | None = None
) -> dict[str, Any] | None:
    """Where a line (m) crosses the pseudo-sphere (m) about a resting centre, eqs. (4.5)-(4.11); None if it misses."""

def stationary_detour(
    start: ArrayLike,
    end: ArrayLike,
    centre: ArrayLike,
    radius_sum: float,
    measure: str,
    allowable: float,
    side: ArrayLike | None = None,
) -> dict[str, Any]:
    """Via points (m) around a resting sphere by Measure (1) "curve" or (2) "path" within ``allowable`` (m)."""

def via_count(measure: str, phi: float, radius_sum: float, allowable: float) -> int:
    """Via-point count of eq. (4.20) ("curve") or (4.25) ("path"); phi rad, radius_sum and allowable m."""

def corner_angle(radius_sum: float, allowable: float) -> float:
    """Measure (2)'s corner angle delta (rad), eq. (4.22); radius_sum and allowable in m."""

def resolve_conflict(
    robot: Puma560,
    original: Trajectory,
    *,
    base_position: ArrayLike,
    base_rotation: ArrayLike,
    start_time: float = 0.0,
    radius: float,
    obstacle_centres: ArrayLike | None = None,
    obstacle_period: float | None = None,
    obstacle_start: float = 0.0,
    obstacle_path: ArrayLike | None = None,
    obstacle_radius: float | None = None,
    obstacle_deviation: float = 0.0,
    windows: list[tuple[float, float, float, float]] | None = None,
    clearance: float = 1e-3,
    may_retime: bool = True,
    may_change_path: bool = False,
    max_start_delay: float | None = None,
    deadline: float | None = None,
    max_segments: int = 3,
    bisections: int = 6,
    detour_allowance: float = 0.02,
) -> dict[str, Any]:
    """Section 4.4 for one yielding robot against another robot's track (world, m, s) or assumed windows
    (t_start, t_end, length_start, length_end in s and m); every alternative planned, swept-checked and
    verified; "no solution" is an answer (chosen None, reason), not an exception."""

def resolve_cell(
    robots: list[dict[str, Any]],
    *,
    order: list[int],
    search: str = "first_solved",
    clearance: float = 1e-3,
    max_orders: int = 32,
    baselines: bool = True,
) -> dict[str, Any]:
    """Coordinates the robots of a cell (2 to 8, each with a task of moves): each robot of an order resolved
    against all before it, move by move; orders from ``order`` (robot indices) by ``search`` ("first_solved"
    or "best"); with ``baselines``, also one robot at a time and interference zones with interlocks. "No
    order works" is an answer (kept None, a failure per order), not an exception."""

# ----------------------------------------------------------------------------- control (control.rs)

@final
class Controller:
    """A joint-torque controller for one PUMA 560, stepped once per servo period T (s): "adaptive"
    (Chapter 5), "feedforward", "pd" or "computed_torque". ``payload`` is what it believes the hand holds."""

    def __new__(
        cls,
        kind: str,
        period: float,
        robot: Puma560 | None = None,
        payload: Payload | None = None,
        *,
        q0: ArrayLike | None = None,
        omega: float = 20.0,
        zeta: float = 1.0,
        sigma: float | None = None,
        sigma_blocks: ArrayLike | None = None,
        rho: float | None = None,
        q: ArrayLike | None = None,
        r: ArrayLike | None = None,
        bias_in_control: bool = True,
        adapt: bool = True,
        trace_bound: float | None = None,
    ) -> Controller: ...
    @property
    def name(self) -> str:
        """The controller's kind."""
    def step(
        self, q_n: ArrayLike, qd_n: ArrayLike, qdd_n: ArrayLike, q: ArrayLike, qd: ArrayLike
    ) -> NDArray[np.float64]:
        """Torques (6,) N m for set point (q_n, qd_n, qdd_n) and measured (q, qd), rad and rad/s."""
    def nominal(self) -> NDArray[np.float64]:
        """The last step's nominal (feedforward) torques (6,) N m."""
    @property
    def saturated(self) -> int:
        """Bit mask of the joints the torque envelope clipped in the last step."""
    def estimates(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Adaptive only: the identified F (12, 12), G (12, 6) and bias E (12,)."""
    def prediction_error(self) -> NDArray[np.float64]:
        """Adaptive only: the one-step prediction error of the perturbation model (12,)."""
    def state_error(self) -> NDArray[np.float64]:
        """Adaptive only: the Cartesian state error (12,): m, rad, m/s, rad/s."""
    def covariance_trace(self) -> float:
        """Adaptive only: trace of the RLS covariance P."""
    @property
    def ill_conditioned_steps(self) -> int:
        """Steps whose control solve was ill-conditioned."""
    def reset(self) -> None:
        """Back to the initial estimates and covariance."""

def control_reference(
    q: ArrayLike, period: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Set-point q, qd, qdd (N, 6) for a planned q (N, 6) rad at period T (s), by central differences."""

def control_operation_counts() -> dict[str, Any]:
    """Multiplications and additions per stage of one control cycle, ours beside Table 5.1's."""
