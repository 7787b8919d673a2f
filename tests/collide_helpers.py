"""Helpers of the collision-binding tests: the union of two servo grids, a
track interpolated at given times, the distance from a segment to points,
and the interval of a line inside a sphere, all by brute force."""

from __future__ import annotations

import math

import numpy as np

# ---------------------------------------------------------------- helpers


def grid_union(n_a: int, t_a: float, s_a: float, n_b: int, t_b: float, s_b: float) -> np.ndarray:
    """Union of both sample-time sets, coincident within 1e-9 of the shorter period merged."""
    times = np.sort(np.concatenate([s_a + t_a * np.arange(n_a), s_b + t_b * np.arange(n_b)]))
    keep = np.concatenate([[True], np.diff(times) > 1e-9 * min(t_a, t_b)])
    return times[keep]


def interp_track(points: np.ndarray, period: float, start: float, times: np.ndarray) -> np.ndarray:
    """Linear between samples, at rest before the first and after the last (np.interp clamps)."""
    ts = start + period * np.arange(len(points))
    return np.stack([np.interp(times, ts, points[:, i]) for i in range(3)], axis=1)


def segment_point_distance(p0: np.ndarray, p1: np.ndarray, q: np.ndarray) -> np.ndarray:
    """Distance from q to each segment p0[i]-p1[i]."""
    d = p1 - p0
    dd = np.einsum("ij,ij->i", d, d)
    lam = np.where(dd > 0, np.einsum("ij,ij->i", q - p0, d) / np.where(dd > 0, dd, 1.0), 0.0)
    lam = np.clip(lam, 0.0, 1.0)
    return np.linalg.norm(p0 + d * lam[:, None] - q, axis=1)


def line_sphere_interval(p0, p1, c, radius):
    """Eq. (4.29) by hand: lambda of |p0 + lambda (p1 - p0) - c| <= R, clipped to [0, 1], or None."""
    d = p1 - p0
    w = c - p0
    a = d @ d
    b = w @ d
    disc = b * b - a * (w @ w - radius * radius)
    if disc < 0:
        return None
    lo, hi = (b - math.sqrt(disc)) / a, (b + math.sqrt(disc)) / a
    if hi < 0 or lo > 1:
        return None
    return max(lo, 0.0), min(hi, 1.0)
