"""Wrist spheres, whole-arm capsules, detection and the collision map (crates/armduet-py/src/collide/).
Part of the stubs of armduet._core: see __init__.pyi."""

from collections.abc import Sequence
from typing import TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet._core._robot import Arm
from armduet.core_types import (
    ArmObstacleDistance,
    ArmPairDistance,
    Crossing,
    CurveCheck,
    Detour,
    MapData,
    MapRegion,
    ObstacleSpec,
    Part,
    PartSpec,
    PosedParts,
    Separation,
    SphereDetection,
    SweptDetection,
    SweptWholeArm,
)

_F: TypeAlias = NDArray[np.float64]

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
