"""The controller's helpers: operation counts of one cycle, the baselines' bandwidth tuning."""

from typing import TypedDict

import numpy as np
from numpy.typing import NDArray

_F = NDArray[np.float64]


class StageCount(TypedDict):
    stage: str
    mul: int
    add: int


class OperationCounts(TypedDict):
    """:func:`control_operation_counts <armduet._core.control_operation_counts>`."""

    armduet: list[StageCount]
    table_5_1: list[StageCount]


class BaselineGain(TypedDict):
    """:func:`tune_baseline_gain <armduet._core.tune_baseline_gain>`: scan (N, 2) rows [omega, radius]."""

    kind: str
    period_s: float
    zeta: float
    omega: float
    spectral_radius: float
    stability_limit: float | None
    scan: _F
