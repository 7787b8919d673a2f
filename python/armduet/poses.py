"""Homogeneous poses from the thesis's (x, y, z, alpha, beta, gamma) notation."""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet import inputs
from armduet._core import euler_from_rotation, rotation_from_euler
from armduet.inputs import boundary


@boundary
def pose_from_euler(position: ArrayLike, euler: ArrayLike) -> NDArray[np.float64]:
    """4x4 pose from a position (m) and Euler angles (alpha, beta, gamma) in rad, eq. (2.2)."""
    p = inputs.array(position, "position", shapes=((3,),), max_abs=inputs.MAX_POSITION_M)
    e = inputs.array(euler, "euler", shapes=((3,),), max_abs=inputs.MAX_ANGLE_RAD)
    pose = np.eye(4)
    pose[:3, :3] = rotation_from_euler(e)
    pose[:3, 3] = p
    return pose


@boundary
def pose_from_euler_deg(position: ArrayLike, euler_deg: ArrayLike) -> NDArray[np.float64]:
    """4x4 pose from a position (m) and Euler angles in degrees, as the thesis's tables give them."""
    e = inputs.array(euler_deg, "euler_deg", shapes=((3,),), max_abs=inputs.MAX_ANGLE_DEG)
    return pose_from_euler(position, np.radians(e))


@boundary
def euler_deg(pose_or_rotation: ArrayLike) -> NDArray[np.float64]:
    """Euler angles (alpha, beta, gamma) in degrees of a 4x4 pose or a 3x3 rotation."""
    m = inputs.array(pose_or_rotation, "pose_or_rotation", shapes=((4, 4), (3, 3)))
    return np.degrees(euler_from_rotation(m[:3, :3]))


#: The thesis line (Table 6.1): start and end poses (x, y, z, alpha, beta,
#: gamma) in m and rad, and the corner Section 6.3 adds after it. The one
#: home of these numbers in Python (the scenario files aside).
THESIS_START = np.array([-0.14, 0.56, 0.39, *np.radians([0.0, 90.0, 90.0])])
THESIS_END = np.array([0.0, 0.44, 0.48, *np.radians([30.0, 60.0, 60.0])])
SECTION_6_3_END = np.array([0.0, 0.34, 0.48, *np.radians([45.0, 40.0, 50.0])])
#: The branch the thesis's Chapter 6 numbers come from (ARM, ELBOW, WRIST),
#: q(0) = (89.03, 4.91, 6.91, 0.99, 78.18, -0.20) deg (see examples/01).
THESIS_FLAGS = (-1, -1, 1)
