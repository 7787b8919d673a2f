"""Typed stubs of armduet's compiled extension (crates/armduet-py/src/*.rs).

SI units and radians throughout: m, rad, s, kg, N m. Joint arguments take
one state of shape (6,) or a batch of shape (N, 6); results follow the
input's shape. tests/test_stubs.py checks that these names match the
runtime module exactly and runs mypy's stubtest on the signatures. The
dicts the extension returns and reads are TypedDicts in armduet.core_types.
"""

import os
from collections.abc import Sequence
from typing import Literal, TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet.core_types import (
    ArmDescription,
    ArmObstacleDistance,
    ArmPairDistance,
    BaselineGain,
    CellResolution,
    CellRobotSpec,
    ConflictResolution,
    Crossing,
    CurveCheck,
    Detour,
    MapData,
    MapRegion,
    ObstacleSpec,
    OperationCounts,
    Part,
    PartSpec,
    PosedParts,
    Separation,
    SmoothnessLimits,
    SphereDetection,
    Summary,
    SweptDetection,
    SweptWholeArm,
    TorqueEnvelope,
    VerifierReport,
)

__version__: str
__all__ = [
    "Arm",
    "ArmGeometry",
    "CollisionMap",
    "ConflictError",
    "Controller",
    "Error",
    "IkSolution",
    "InfeasibleError",
    "InternalError",
    "InvalidInputError",
    "JointLimitError",
    "ModelError",
    "NoSolutionError",
    "ParameterError",
    "PathError",
    "Payload",
    "SingularError",
    "Trajectory",
    "UnreachableError",
    "__version__",
    "angular_velocity_map",
    "arm_distance",
    "arm_names",
    "arm_obstacle_distance",
    "capsule_box_distance",
    "capsule_distance",
    "capsule_half_space_distance",
    "capsule_sphere_distance",
    "chord_deviation",
    "chord_deviation_from_samples",
    "chord_deviation_of_accelerations",
    "collision_map",
    "control_operation_counts",
    "control_reference",
    "corner_angle",
    "detect_spheres",
    "detect_swept",
    "detect_swept_whole_arm",
    "detour_orientations",
    "euler_from_rotation",
    "euler_rate_map",
    "jacobian_condition",
    "path_lengths",
    "plan_path",
    "points_at_lengths",
    "resample_lengths",
    "resolve_cell",
    "resolve_pair",
    "rotation_from_euler",
    "stationary_crossing",
    "stationary_detour",
    "table_6_2",
    "tracking_errors",
    "tune_baseline_gain",
    "verify_trajectory",
    "via_count",
]

_F: TypeAlias = NDArray[np.float64]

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

class ModelError(ParameterError):
    """A robot description cannot be used; the message names the element."""

class InternalError(Error):
    """A bug in armduet (a Rust panic caught at the binding boundary)."""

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
        """ARM: +1 right arm, -1 left arm (the shoulder flag)."""
    @property
    def shoulder(self) -> int:
        """Shoulder: +1 front, -1 back (= arm)."""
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
class Arm:
    """A six-axis arm: the thesis's PUMA 560, a built-in one, or one from a
    URDF file, a data file, a DH table or OPW parameters. SI units and radians."""

    @staticmethod
    def puma560(*, motor_inertia: bool = True, friction: bool = False, gravity: float = 9.81) -> Arm:
        """The thesis's PUMA 560 (Appendix A geometry, CAH94 inertias, AKB86 / Corke 1996 envelope)."""
    @staticmethod
    def builtin(
        name: str, *, motor_inertia: bool = True, friction: bool = False, gravity: float = 9.81
    ) -> Arm:
        """A built-in arm by name (arm_names())."""
    @staticmethod
    def from_urdf(
        path: str | os.PathLike[str],
        *,
        base_link: str | None = None,
        tip_link: str | None = None,
        motor_inertia: bool = True,
        gravity: float = 9.81,
    ) -> Arm:
        """An arm from a URDF file between base_link and tip_link (six revolute joints)."""
    @staticmethod
    def from_urdf_string(
        text: str,
        *,
        base_link: str | None = None,
        tip_link: str | None = None,
        source: str = "urdf",
        motor_inertia: bool = True,
        gravity: float = 9.81,
    ) -> Arm:
        """As from_urdf, from URDF text."""
    @staticmethod
    def from_file(path: str | os.PathLike[str], *, motor_inertia: bool = True, gravity: float = 9.81) -> Arm:
        """An arm from a data file in the registry's TOML format."""
    @staticmethod
    def from_dh(
        table: ArrayLike,
        *,
        modified: bool = False,
        joint_ranges: ArrayLike | None = None,
        masses: ArrayLike | None = None,
        coms: ArrayLike | None = None,
        inertias: ArrayLike | None = None,
        armature: ArrayLike | None = None,
        name: str = "DH arm",
        gravity: float = 9.81,
    ) -> Arm:
        """An arm from a (6, 4) DH table (a, alpha, d, offset), standard or modified."""
    @staticmethod
    def from_opw(
        a1: float,
        a2: float,
        b: float,
        c1: float,
        c2: float,
        c3: float,
        c4: float,
        *,
        offsets: Sequence[float] | None = None,
        sign_corrections: Sequence[int] | None = None,
        joint_ranges: ArrayLike | None = None,
        masses: ArrayLike | None = None,
        coms: ArrayLike | None = None,
        inertias: ArrayLike | None = None,
        armature: ArrayLike | None = None,
        name: str = "OPW arm",
        gravity: float = 9.81,
    ) -> Arm:
        """An arm from the seven OPW parameters (m), offsets (rad) and sign corrections."""
    def with_numeric_ik(self) -> Arm:
        """The same arm with its inverse kinematics by damped least squares."""
    def fk(self, q: ArrayLike, *, check_range: bool = True) -> _F:
        """Hand pose(s) in the base frame: (4, 4) or (N, 4, 4); q in rad."""
    def link_frames(self, q: ArrayLike, *, check_range: bool = True) -> _F:
        """Base frame and link frames 1..6: (7, 4, 4) or (N, 7, 4, 4)."""
    def skeleton(self, q: ArrayLike, *, check_range: bool = False) -> _F:
        """Points that draw the arm (m, base frame): (14, 3) or (N, 14, 3)."""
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
    def ik_branches(self, pose: ArrayLike) -> tuple[_F, NDArray[np.int8], NDArray[np.bool_]]:
        """Every branch of (4, 4) or (N, 4, 4) poses: q (8, 6) or (N, 8, 6) rad, flags (8, 3), found (8,) or (N, 8)."""
    def configuration(self, q: ArrayLike) -> tuple[int, int, int]:
        """Flags (arm/shoulder, elbow, wrist) of a joint vector (6,) rad."""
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
    def describe(self) -> ArmDescription:
        """Sources, notes, names, links without inertial, estimates, collision capsules."""
    def to_urdf(self, name: str | None = None) -> str:
        """The arm as URDF text (canonical frames)."""
    @property
    def torque_envelope(self) -> TorqueEnvelope:
        """peak, stall (N m) and no_load_speed (rad/s), each (6,)."""
    @property
    def smoothness_limits(self) -> SmoothnessLimits | None:
        """velocity, acceleration, jerk bounds (rad/s, rad/s^2, rad/s^3) of the arm's data, or None."""
    @property
    def dh(self) -> _F:
        """Standard DH table (6, 4): a (m), alpha (rad), d (m), offset (rad)."""
    @property
    def joint_limits(self) -> _F:
        """Joint ranges (rad), (6, 2): [min, max]."""
    @property
    def joint_origins(self) -> _F:
        """Joint frames X_i in the previous body frame, (6, 4, 4)."""
    @property
    def joint_offsets(self) -> _F:
        """Constant joint offsets (rad), (6,)."""
    @property
    def tip_frame(self) -> _F:
        """The hand frame in body frame 6, (4, 4)."""
    @property
    def link_in_body(self) -> _F:
        """Link frame i in body frame i, (6, 4, 4)."""
    @property
    def link_masses(self) -> _F:
        """Link masses (kg), (6,)."""
    @property
    def link_coms(self) -> _F:
        """Link centres of mass in their link frames (m), (6, 3)."""
    @property
    def link_inertias(self) -> _F:
        """Link inertias about their centres of mass, link-frame axes (kg m^2), (6, 3, 3)."""
    @property
    def body_coms(self) -> _F:
        """Link centres of mass in their body frames (m), (6, 3)."""
    @property
    def body_inertias(self) -> _F:
        """Link inertias about their centres of mass, body-frame axes (kg m^2), (6, 3, 3)."""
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
    @property
    def key(self) -> str:
        """The registry name or file stem."""
    @property
    def family(self) -> str:
        """The inverse-kinematics solver: puma560, opw, ur or numeric."""

def arm_names() -> list[str]:
    """Names of the built-in arms, puma560 first."""

# ----------------------------------------------------------------------------- planning (plan.rs)

@final
class Trajectory:
    """A planned trajectory: one row per servo instant k = 0 .. N-1."""

    def __len__(self) -> int: ...
    def summary(self) -> Summary:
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
    robot: Arm,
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
    robot: Arm,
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
) -> VerifierReport:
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
    def regions(self) -> list[MapRegion]:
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
    def check_curve(self, lengths: ArrayLike) -> CurveCheck:
        """Robot 2's traveled-length curve (m, (K+1,)) against the map: touches, enters, first contact, contacts."""
    def to_dict(self) -> MapData:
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
) -> SphereDetection:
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
) -> SweptDetection:
    """The continuous check between instants with chord-deviation allowances (m)."""

def chord_deviation(period: float, max_accel: float) -> float:
    """period^2 / 8 * max_accel (m) for period (s) and max_accel (m/s^2)."""

def chord_deviation_from_samples(period: float, accelerations: ArrayLike, max_jerk: float) -> float:
    """chord_deviation (m) from sampled accelerations (N, 3) m/s^2 and a jerk bound (m/s^3)."""

def collision_map(centres: ArrayLike, path_vertices: ArrayLike, radius_sum: float) -> CollisionMap:
    """The map of robot 1's centres (K+1, 3) m against robot 2's path (V, 3) m for r1 + r2 (m)."""

def stationary_crossing(
    start: ArrayLike, end: ArrayLike, centre: ArrayLike, radius_sum: float, side: ArrayLike | None = None
) -> Crossing | None:
    """Where a line (m) crosses the pseudo-sphere (m) about a resting centre, eqs. (4.5)-(4.11); None if it misses."""

def stationary_detour(
    start: ArrayLike,
    end: ArrayLike,
    centre: ArrayLike,
    radius_sum: float,
    measure: str,
    allowable: float,
    side: ArrayLike | None = None,
) -> Detour:
    """Via points (m) around a resting sphere by Measure (1) "curve" or (2) "path" within ``allowable`` (m)."""

def via_count(measure: str, phi: float, radius_sum: float, allowable: float) -> int:
    """Via-point count of eq. (4.20) ("curve") or (4.25) ("path"); phi rad, radius_sum and allowable m."""

def corner_angle(radius_sum: float, allowable: float) -> float:
    """Measure (2)'s corner angle delta (rad), eq. (4.22); radius_sum and allowable in m."""

# ----------------------------------------------------------------------------- whole arms (collide.rs)

def capsule_distance(
    a0: ArrayLike, a1: ArrayLike, radius_a: ArrayLike, b0: ArrayLike, b1: ArrayLike, radius_b: ArrayLike
) -> Separation:
    """Exact signed distance (m) of capsules a0-a1 and b0-b1 ((3,) or (N, 3); radii scalar or (N,)): distance,
    point_a, point_b, normal (from b towards a); negative = minus the penetration depth. a0 = a1 is a sphere."""

def capsule_sphere_distance(
    a0: ArrayLike, a1: ArrayLike, radius_a: ArrayLike, centre: ArrayLike, radius_b: ArrayLike
) -> Separation:
    """Exact signed distance (m) of capsules and spheres, as capsule_distance."""

def capsule_box_distance(
    a0: ArrayLike, a1: ArrayLike, radius_a: ArrayLike, box_pose: ArrayLike, half_extents: ArrayLike
) -> Separation:
    """Exact signed distance (m) of capsules and boxes (pose (4, 4) or (N, 4, 4), half extents m)."""

def capsule_half_space_distance(
    a0: ArrayLike, a1: ArrayLike, radius_a: ArrayLike, normal: ArrayLike, offset: ArrayLike
) -> Separation:
    """Exact signed distance (m) of capsules and half-spaces {x : normal . x <= offset}."""

@final
class ArmGeometry:
    """An arm's collision capsules in its link frames (0 = base .. 6 = hand), a tool, or the wrist sphere."""

    def __new__(cls, parts: Sequence[PartSpec | Part]) -> ArmGeometry: ...
    def __len__(self) -> int: ...
    @staticmethod
    def puma560() -> ArmGeometry:
        """The PUMA 560's six link capsules (Appendix A frames; fitted to the toolbox meshes, 5 mm margin)."""
    @staticmethod
    def puma560_pedestal() -> Part:
        """The PUMA 560's base column as a part dict on frame 0."""
    @staticmethod
    def wrist_sphere(radius: float) -> ArmGeometry:
        """The thesis's model: one sphere of radius (m) at the hand origin."""
    def with_tool_capsule(self, a: ArrayLike, b: ArrayLike, radius: float) -> ArmGeometry:
        """This geometry with a tool capsule a-b (m, hand frame)."""
    def with_tool_sphere(self, centre: ArrayLike, radius: float) -> ArmGeometry:
        """This geometry with a tool sphere (m, hand frame)."""
    def with_part(self, part: PartSpec | Part) -> ArmGeometry:
        """This geometry with one more part {frame, a, b, radius, kind}."""
    @property
    def parts(self) -> list[Part]:
        """The parts {kind, frame, a, b, radius}, in the order distances report."""
    def pose(self, frames: ArrayLike, base: ArrayLike | None = None) -> PosedParts:
        """The parts in the world from frames (7, 4, 4) or (N, 7, 4, 4) and base (4, 4): a, b, radius, kind."""

def arm_distance(
    geometry_a: ArmGeometry,
    frames_a: ArrayLike,
    geometry_b: ArmGeometry,
    frames_b: ArrayLike,
    base_a: ArrayLike | None = None,
    base_b: ArrayLike | None = None,
) -> ArmPairDistance:
    """Exact whole-arm distance (m) over all part pairs: distance, part_a, part_b, point_a, point_b, normal."""

def arm_obstacle_distance(
    geometry: ArmGeometry, frames: ArrayLike, obstacles: Sequence[ObstacleSpec], base: ArrayLike | None = None
) -> ArmObstacleDistance:
    """Exact distance (m) from an arm's moving parts to fixed obstacles: distance, part, obstacle, points, normal."""

def detect_swept_whole_arm(
    arm_a: Arm,
    geometry_a: ArmGeometry,
    q_a: ArrayLike,
    *,
    period: float,
    base_a: ArrayLike | None = None,
    start_a: float = 0.0,
    qd_a: ArrayLike | None = None,
    qdd_a: ArrayLike | None = None,
    jerk_a: ArrayLike | None = None,
    arm_b: Arm | None = None,
    geometry_b: ArmGeometry | None = None,
    q_b: ArrayLike | None = None,
    base_b: ArrayLike | None = None,
    start_b: float = 0.0,
    qd_b: ArrayLike | None = None,
    qdd_b: ArrayLike | None = None,
    jerk_b: ArrayLike | None = None,
    obstacles: Sequence[ObstacleSpec] | None = None,
    clearance: float = 0.0,
) -> SweptWholeArm:
    """Whole-arm swept check of joint trajectories (N, 6) against another arm and fixed obstacles:
    {"pair", "obstacles"}, each with collides, min_distance, min_distance_time, closest(_names), lower_bound, contacts."""

def resolve_pair(
    robot: Arm,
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
    geometry: ArmGeometry | None = None,
    obstacle_arm: Arm | None = None,
    obstacle_geometry: ArmGeometry | None = None,
    obstacle_base: ArrayLike | None = None,
    obstacle_q: ArrayLike | None = None,
    obstacle_qd: ArrayLike | None = None,
    obstacle_qdd: ArrayLike | None = None,
    obstacle_jerk: ArrayLike | None = None,
    fixed_obstacles: Sequence[ObstacleSpec] | None = None,
) -> ConflictResolution:
    """Section 4.4 for one yielding robot against another robot's track (world, m, s) or assumed windows
    (t_start, t_end, length_start, length_end in s and m); every alternative planned, swept-checked and
    verified; "no solution" is an answer (chosen None, reason), not an exception."""

def resolve_cell(
    robots: list[CellRobotSpec],
    *,
    order: list[int],
    search: str = "first_solved",
    clearance: float = 1e-3,
    max_orders: int = 32,
    baselines: bool = True,
) -> CellResolution:
    """Coordinates the robots of a cell (2 to 8, each with a task of moves): each robot of an order resolved
    against all before it, move by move; orders from ``order`` (robot indices) by ``search`` ("first_solved"
    or "best"); with ``baselines``, also one robot at a time and interference zones with interlocks. "No
    order works" is an answer (kept None, a failure per order), not an exception."""

# ----------------------------------------------------------------------------- control (control.rs)

@final
class Controller:
    """A joint-torque controller for one PUMA 560, stepped once per servo period T (s): "adaptive"
    (Chapter 5), "feedforward", "pd" or "computed_torque". ``payload`` is what it believes the hand holds.
    ``omega`` None: the baseline's tuned bandwidth at the period (:func:`tune_baseline_gain`).
    ``printed``: start the adaptive options from the thesis's printed forms."""

    def __new__(
        cls,
        kind: str,
        period: float,
        robot: Arm | None = None,
        payload: Payload | None = None,
        *,
        q0: ArrayLike | None = None,
        omega: float | None = None,
        zeta: float = 1.0,
        printed: bool = False,
        sigma: float | None = None,
        sigma_blocks: ArrayLike | None = None,
        rho: float | None = None,
        q: ArrayLike | None = None,
        r: ArrayLike | None = None,
        bias_in_control: bool | None = None,
        adapt: bool = True,
        trace_bound: float | None = None,
        gain_model: str | None = None,
        bias_drift: float | None = None,
        schedule_input: bool | None = None,
    ) -> Controller: ...
    @property
    def name(self) -> str:
        """The controller's kind."""
    @property
    def omega(self) -> float | None:
        """The bandwidth (rad/s) of a pd or computed_torque baseline, tuned or given; None otherwise."""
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

def control_operation_counts() -> OperationCounts:
    """Multiplications and additions per stage of one control cycle, ours beside Table 5.1's."""

def tune_baseline_gain(
    kind: str,
    period: float,
    robot: Arm | None = None,
    payload: Payload | None = None,
    *,
    q0: ArrayLike | None = None,
    zeta: float = 1.0,
) -> BaselineGain:
    """The pd or computed_torque bandwidth whose nominal closed loop decays fastest at period T (s):
    {kind, period_s, zeta, omega, spectral_radius, stability_limit, scan (N, 2)}."""

# ----------------------------------------------------------------------------- numerics (numerics.rs)

def path_lengths(vertices: ArrayLike) -> NDArray[np.float64]:
    """Cumulative traveled length (m) at each vertex of a polyline (V, 3) (m); 0 at the first."""

def points_at_lengths(
    vertices: ArrayLike, lengths: Sequence[float] | NDArray[np.float64]
) -> NDArray[np.float64]:
    """Points (m) at traveled lengths (m, clamped to the path) of a polyline (V, 3), flattened (3 L,)."""

def resample_lengths(
    lengths: Sequence[float] | NDArray[np.float64],
    period: float,
    start: float,
    grid_period: float,
    grid_start: float,
    count: int,
) -> NDArray[np.float64]:
    """A traveled-length curve (m, at start + i period) on the grid grid_start + k grid_period:
    linear between samples, at rest outside them; (count,)."""

def chord_deviation_of_accelerations(period: float, accelerations: ArrayLike) -> float:
    """Chord-deviation bound (m) from sampled hand accelerations (N, 3) and their largest
    finite-difference jerk."""

def tracking_errors(
    arm: Arm, q: ArrayLike, q_ref: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Hand position (m) and orientation (rad) errors of executed q (N, 6) against planned q_ref (N, 6)."""

def jacobian_condition(jacobian: ArrayLike) -> float:
    """2-norm condition number of a (6, 6) Jacobian (infinite at a singularity)."""

def detour_orientations(
    start: Sequence[float], end: Sequence[float], points: ArrayLike, rule: Literal["length", "projection"]
) -> NDArray[np.float64]:
    """Euler angles (rad) of a detour's points (N, 3) on the line from pose start to pose end, by the
    fraction of the detour's length travelled ("length") or by each point's projection on the line
    ("projection"), flattened (3 N,)."""
