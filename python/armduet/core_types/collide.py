"""Collision geometry: wrist spheres on tracks, the collision map, via points around a
stationary robot (Section 4.2), whole-arm distances and swept checks; the obstacle and part
specifications the whole-arm functions read."""

from typing import Any, Literal, NotRequired, TypedDict

import numpy as np
from numpy.typing import NDArray

_F = NDArray[np.float64]
_I = NDArray[np.int64]


class SphereDetection(TypedDict):
    """:func:`detect_spheres <armduet._core.detect_spheres>`: the common grid (s), distances (m), margins."""

    times: _F
    distances: _F
    index_a: _I
    index_b: _I
    radius_sum: float
    collides: bool
    first_collision_index: int | None
    first_collision_time: float | None
    last_collision_index: int | None
    last_collision_time: float | None
    min_margin: float
    min_margin_index: int
    min_margin_time: float


class SweptDetection(TypedDict):
    """:func:`detect_swept <armduet._core.detect_swept>`: contacts (K, 2) as [start, end] times (s)."""

    clearance: float
    min_distance: float
    min_distance_time: float
    min_margin: float
    collides: bool
    contacts: _F


class MapRegion(TypedDict):
    """A region of the collision map: servo instants and traveled lengths (m), interval count."""

    k_start: int
    k_end: int
    length_start: float
    length_end: float
    intervals: int


class CurveCheck(TypedDict):
    """:meth:`CollisionMap.check_curve <armduet._core.CollisionMap.check_curve>`."""

    touches: bool
    enters: bool
    first_contact_k: int | None
    first_contact_length: float | None
    regions: list[int]
    contacts: _F


class MapData(TypedDict):
    """:meth:`CollisionMap.to_dict <armduet._core.CollisionMap.to_dict>`: rows [k, lo, hi, region] and
    [k_s, k_e, l_s, l_e] as lists (instants as ints, lengths in m)."""

    radius_sum: float
    path_length: float
    steps: int
    intervals: list[list[int | float]]
    regions: list[MapRegion]
    windows: list[list[int | float]]


# ----------------------------------------------------------------------------- a stationary robot (Section 4.2)


class Plane(TypedDict):
    """A plane normal . x = offset (m)."""

    normal: _F
    offset: float


class Crossing(TypedDict):
    """:func:`stationary_crossing <armduet._core.stationary_crossing>` (values None in a detour that misses)."""

    crosses: bool
    A: _F | None
    B: _F | None
    lambda_a: float | None
    lambda_b: float | None
    phi: float | None
    normal: _F | None
    plane_a: Plane | None
    plane_b: Plane | None
    plane_q: Plane | None
    tangent_meet: _F | None
    through_centre: bool | None


class Detour(Crossing):
    """:func:`stationary_detour <armduet._core.stationary_detour>`: the crossing's keys, then the detour's."""

    measure: str
    allowable: float
    via_count: int
    via_points: _F
    tangent_points: _F
    points: _F
    departure: _F | None
    rejoin: _F | None
    arc: float
    deviation: float


# ----------------------------------------------------------------------------- whole arms


class Separation(TypedDict):
    """The capsule distances: distance (float, or (N,) for a batch), closest points, normal (from b to a)."""

    distance: float | _F
    point_a: _F
    point_b: _F
    normal: _F


class ArmPairDistance(Separation):
    """:func:`arm_distance <armduet._core.arm_distance>`: the separation and the closest pair of parts."""

    part_a: int | _I
    part_b: int | _I


class ArmObstacleDistance(Separation):
    """:func:`arm_obstacle_distance <armduet._core.arm_obstacle_distance>`: the closest part and obstacle."""

    part: int | _I
    obstacle: int | _I


class PartSpec(TypedDict):
    """A part given to :class:`ArmGeometry <armduet._core.ArmGeometry>`: frame, a, b (m), radius (m),
    kind ("link", "tool", "wrist_sphere", or a name ``parts`` reports)."""

    frame: int
    a: Any
    b: Any
    radius: float
    kind: NotRequired[str]


class Part(TypedDict):
    """A part as :attr:`ArmGeometry.parts <armduet._core.ArmGeometry.parts>` gives it."""

    kind: str
    frame: int
    a: _F
    b: _F
    radius: float


class PosedParts(TypedDict):
    """:meth:`ArmGeometry.pose <armduet._core.ArmGeometry.pose>`: axis ends (P, 3) or (N, P, 3) (m)."""

    a: _F
    b: _F
    radius: _F
    kind: list[str]


class SphereObstacle(TypedDict):
    type: Literal["sphere"]
    centre: Any
    radius: float


class CapsuleObstacle(TypedDict):
    type: Literal["capsule"]
    a: Any
    b: Any
    radius: float


class BoxObstacle(TypedDict):
    type: Literal["box"]
    pose: Any
    half_extents: Any


class HalfSpaceObstacle(TypedDict):
    type: Literal["half_space"]
    normal: Any
    offset: float


ObstacleSpec = SphereObstacle | CapsuleObstacle | BoxObstacle | HalfSpaceObstacle
"""A fixed obstacle (m, world frame), as the whole-arm functions read it."""


class SweptContact(TypedDict):
    """An interval (s) of a swept check with the distance below the clearance, by part."""

    start: float
    end: float
    first: int
    second: int
    first_name: str
    second_name: str
    lower_bound: float


class SweptArmCheck(TypedDict):
    """One whole-arm swept check; distances None where no instant is in common."""

    collides: bool
    clearance: float
    min_distance: float | None
    min_margin: float | None
    min_distance_time: float
    lower_bound: float | None
    closest: tuple[int, int]
    closest_names: tuple[str, str]
    contacts: list[SweptContact]


class SweptWholeArm(TypedDict):
    """:func:`detect_swept_whole_arm <armduet._core.detect_swept_whole_arm>`."""

    pair: SweptArmCheck | None
    obstacles: SweptArmCheck | None
