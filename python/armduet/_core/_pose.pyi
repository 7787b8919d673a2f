"""Euler angles and rotations, eq. (2.2) (crates/armduet-py/src/pose.rs).
Part of the stubs of armduet._core: see __init__.pyi."""

from typing import TypeAlias

import numpy as np
from numpy.typing import ArrayLike, NDArray

_F: TypeAlias = NDArray[np.float64]

def rotation_from_euler(euler: ArrayLike) -> _F:
    """R = Rz(gamma) Ry(beta) Rx(alpha), eq. (2.2); euler (3,) or (N, 3) rad -> (3, 3) or (N, 3, 3)."""

def euler_from_rotation(rotation: ArrayLike, reference: ArrayLike | None = None) -> _F:
    """(alpha, beta, gamma) in rad of a rotation (Appendix C); alpha = 0 (or the reference's) at beta = +-90 deg."""

def angular_velocity_map(euler: ArrayLike) -> _F:
    """E(Phi) of eq. (2.12), (3, 3): Omega = E(Phi) Phidot; euler in rad."""

def euler_rate_map(euler: ArrayLike) -> _F:
    """M(Phi) of eq. (2.13), (3, 3): Phidot = M(Phi) Omega; raises SingularError at beta = +-90 deg."""
