"""What an arm says about itself: its description, torque envelope and smoothness limits."""

from typing import TypedDict

import numpy as np
from numpy.typing import NDArray

_F = NDArray[np.float64]


class ArmCapsule(TypedDict):
    """A collision capsule of an arm's data: link (0 the base), a, b (m, link frame), radius (m)."""

    link: int
    a: list[float]
    b: list[float]
    radius: float


class ArmDescription(TypedDict):
    """:meth:`Arm.describe <armduet._core.Arm.describe>`."""

    name: str
    key: str
    family: str
    sources: list[str]
    notes: list[str]
    joint_names: list[str]
    link_names: list[str]
    tip_link: str
    missing_inertials: list[str]
    inertia_estimated: bool
    capsules: list[ArmCapsule]


class TorqueEnvelope(TypedDict):
    """Peak and stall torques (N m) and no-load speeds (rad/s), each (6,)."""

    peak: _F
    stall: _F
    no_load_speed: _F


class SmoothnessLimits(TypedDict):
    """Velocity, acceleration and jerk bounds (rad/s, rad/s^2, rad/s^3), each (6,)."""

    velocity: _F
    acceleration: _F
    jerk: _F
