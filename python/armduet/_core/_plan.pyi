"""Planning and the verifier (crates/armduet-py/src/plan/).
Part of the stubs of armduet._core: see __init__.pyi."""

from typing import TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet._core._robot import Arm, Payload
from armduet.core_types import Summary, VerifierReport

_F: TypeAlias = NDArray[np.float64]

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
