"""Wrist-sphere collision geometry of two robots (thesis Sections 2.4-2.5, 4.2-4.3).

Thin re-exports of the Rust core (``armduet._core``); numpy arrays in and out,
SI units (m, s, rad). Point sets have shape ``(N, 3)``.

Detection (Sections 2.4-2.5)
    :func:`detect_spheres` -- centre distances at every instant of the common
    time grid of two sampled tracks (the union of both sets of sample times;
    each track interpolated linearly between its samples and at rest outside
    its span); first/last colliding instant and the minimum margin.
    :func:`detect_swept` -- the closed-form check between instants, with the
    radii enlarged by chord-deviation bounds (:func:`chord_deviation`,
    :func:`chord_deviation_from_samples`), so that no collision hides between
    samples.

Collision map (Section 4.3.3, eq. 4.29)
    :func:`collision_map` returns a :class:`CollisionMap`: per servo instant
    of robot 1, the traveled-length intervals of robot 2's path within
    r1 + r2, the regions and their windows (k_s, k_e, l_s, l_e), and
    :meth:`CollisionMap.check_curve` for robot 2's traveled-length curve.

Stationary robot (Section 4.2)
    :func:`stationary_crossing` (A, B, tangent planes), :func:`stationary_detour`
    (via points by Measure (1) ``"curve"`` or Measure (2) ``"path"``),
    :func:`via_count` (eqs. 4.20, 4.25), :func:`corner_angle` (eq. 4.22).

A collision is a centre distance strictly below the radius sum; the map uses
closed intervals, so touching shows as a zero-width interval. Errors are
:class:`armduet.Error` subclasses naming the argument
(``InvalidInputError`` for NaN/infinity/shape, ``ParameterError`` for a value
out of range).
"""

from __future__ import annotations

from typing import Literal

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet import _core
from armduet._core import (
    CollisionMap,
    chord_deviation,
    chord_deviation_from_samples,
    collision_map,
    corner_angle,
    detect_spheres,
    detect_swept,
    stationary_crossing,
    stationary_detour,
    via_count,
)

Measure = Literal["curve", "path"]

__all__ = [
    "CollisionMap",
    "Measure",
    "chord_deviation",
    "chord_deviation_from_samples",
    "collision_map",
    "corner_angle",
    "detect_spheres",
    "detect_swept",
    "path_lengths",
    "point_at_length",
    "stationary_crossing",
    "stationary_detour",
    "via_count",
]


def _vertices(vertices: ArrayLike) -> NDArray[np.float64]:
    v = np.asarray(vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 3 or len(v) == 0:
        from armduet._core import InvalidInputError

        raise InvalidInputError(f"vertices has shape {list(v.shape)}; expected (V, 3) with V >= 1")
    return v


def path_lengths(vertices: ArrayLike) -> NDArray[np.float64]:
    """Cumulative traveled length (m) at each vertex of a polyline ``(V, 3)``
    (m): the length coordinate of :class:`CollisionMap`, 0 at the first vertex
    (the core's ``Polyline``)."""
    return np.asarray(_core.path_lengths(_vertices(vertices)))


def point_at_length(vertices: ArrayLike, lengths: ArrayLike) -> NDArray[np.float64]:
    """Points (m) at traveled lengths ``lengths`` (m, clamped to the path) of
    the polyline ``vertices`` ``(V, 3)``; shape ``lengths.shape + (3,)``.
    Converts a map interval's ``lo``/``hi`` back to positions (the core's
    ``Polyline::point_at``)."""
    s = np.asarray(lengths, dtype=np.float64)
    flat = np.asarray(_core.points_at_lengths(_vertices(vertices), s.ravel()))
    return flat.reshape(s.shape + (3,))
