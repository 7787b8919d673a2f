"""The core's numerics on arrays (crates/armduet-py/src/numerics.rs).
Part of the stubs of armduet._core: see __init__.pyi."""

from collections.abc import Sequence
from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet._core._collide import ArmGeometry
from armduet._core._robot import Arm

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

def link_tracking_error(
    arm: Arm, geometry: ArmGeometry, q: ArrayLike, q_ref: ArrayLike, base: ArrayLike | None = None
) -> float:
    """Largest distance (m) between an executed and a planned end point of any of the geometry's parts,
    posed from the arm's link frames at q (N, 6) and q_ref (N, 6) rad with the base at ``base`` (4, 4)."""

def jacobian_condition(jacobian: ArrayLike) -> float:
    """2-norm condition number of a (6, 6) Jacobian (infinite at a singularity)."""

def detour_orientations(
    start: Sequence[float], end: Sequence[float], points: ArrayLike, rule: Literal["length", "projection"]
) -> NDArray[np.float64]:
    """Euler angles (rad) of a detour's points (N, 3) on the line from pose start to pose end, by the
    fraction of the detour's length travelled ("length") or by each point's projection on the line
    ("projection"), flattened (3 N,)."""
