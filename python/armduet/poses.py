"""Homogeneous poses from the thesis's (x, y, z, alpha, beta, gamma) notation."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet._core import euler_from_rotation, rotation_from_euler


def pose_from_euler(position: ArrayLike, euler: ArrayLike) -> NDArray[np.float64]:
    """4x4 pose from a position (m) and Euler angles (alpha, beta, gamma) in rad, eq. (2.2)."""
    pose = np.eye(4)
    pose[:3, :3] = rotation_from_euler(np.asarray(euler, dtype=float))
    pose[:3, 3] = np.asarray(position, dtype=float)
    return pose


def pose_from_euler_deg(position: ArrayLike, euler_deg: ArrayLike) -> NDArray[np.float64]:
    """4x4 pose from a position (m) and Euler angles in degrees, as the thesis's tables give them."""
    return pose_from_euler(position, np.radians(np.asarray(euler_deg, dtype=float)))


def euler_deg(pose_or_rotation: ArrayLike) -> NDArray[np.float64]:
    """Euler angles (alpha, beta, gamma) in degrees of a 4x4 pose or a 3x3 rotation."""
    m = np.asarray(pose_or_rotation, dtype=float)
    return np.degrees(euler_from_rotation(m[:3, :3]))
