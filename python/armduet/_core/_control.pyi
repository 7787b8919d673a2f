"""The controllers of Chapter 5 and the baselines (crates/armduet-py/src/control/).
Part of the stubs of armduet._core: see __init__.pyi."""

from typing import final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet._core._robot import Arm, Payload
from armduet.core_types import BaselineGain, OperationCounts

@final
class Controller:
    """A joint-torque controller for one PUMA 560, stepped once per servo period T (s): "adaptive"
    (Chapter 5), "feedforward", "pd" or "computed_torque". ``payload`` is what it believes the hand holds.
    ``omega`` None: the baseline's tuned bandwidth at the period (:func:`tune_baseline_gain`).
    ``printed``: start the adaptive options from the thesis's printed forms."""

    def __new__(
        cls,
        kind: str,
        period: float,
        robot: Arm | None = None,
        payload: Payload | None = None,
        *,
        q0: ArrayLike | None = None,
        omega: float | None = None,
        zeta: float = 1.0,
        printed: bool = False,
        sigma: float | None = None,
        sigma_blocks: ArrayLike | None = None,
        rho: float | None = None,
        q: ArrayLike | None = None,
        r: ArrayLike | None = None,
        bias_in_control: bool | None = None,
        adapt: bool = True,
        trace_bound: float | None = None,
        gain_model: str | None = None,
        bias_drift: float | None = None,
        schedule_input: bool | None = None,
    ) -> Controller: ...
    @property
    def name(self) -> str:
        """The controller's kind."""
    @property
    def omega(self) -> float | None:
        """The bandwidth (rad/s) of a pd or computed_torque baseline, tuned or given; None otherwise."""
    def step(
        self, q_n: ArrayLike, qd_n: ArrayLike, qdd_n: ArrayLike, q: ArrayLike, qd: ArrayLike
    ) -> NDArray[np.float64]:
        """Torques (6,) N m for set point (q_n, qd_n, qdd_n) and measured (q, qd), rad and rad/s."""
    def nominal(self) -> NDArray[np.float64]:
        """The last step's nominal (feedforward) torques (6,) N m."""
    @property
    def saturated(self) -> int:
        """Bit mask of the joints the torque envelope clipped in the last step."""
    def estimates(self) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
        """Adaptive only: the identified F (12, 12), G (12, 6) and bias E (12,)."""
    def prediction_error(self) -> NDArray[np.float64]:
        """Adaptive only: the one-step prediction error of the perturbation model (12,)."""
    def state_error(self) -> NDArray[np.float64]:
        """Adaptive only: the Cartesian state error (12,): m, rad, m/s, rad/s."""
    def covariance_trace(self) -> float:
        """Adaptive only: trace of the RLS covariance P."""
    @property
    def ill_conditioned_steps(self) -> int:
        """Steps whose control solve was ill-conditioned."""
    def reset(self) -> None:
        """Back to the initial estimates and covariance."""

def control_reference(
    q: ArrayLike, period: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Set-point q, qd, qdd (N, 6) for a planned q (N, 6) rad at period T (s), by central differences."""

def control_operation_counts() -> OperationCounts:
    """Multiplications and additions per stage of one control cycle, ours beside Table 5.1's."""

def tune_baseline_gain(
    kind: str,
    period: float,
    robot: Arm | None = None,
    payload: Payload | None = None,
    *,
    q0: ArrayLike | None = None,
    zeta: float = 1.0,
) -> BaselineGain:
    """The pd or computed_torque bandwidth whose nominal closed loop decays fastest at period T (s):
    {kind, period_s, zeta, omega, spectral_radius, stability_limit, scan (N, 2)}."""
