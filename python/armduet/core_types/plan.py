"""A plan's summary and the verifier's report (``Trajectory.summary``, ``verify_trajectory``)."""

from typing import NotRequired, TypedDict


class Violation(TypedDict):
    """One violation the verifier found at servo instant k; joint counts from 1 (None for the path)."""

    k: int
    joint: int | None
    bound: str
    value: float
    limit: float
    message: str


class BoundUse(TypedDict):
    """How much of one bound a joint uses: peak ratio, its instant, binding instants as [first, last]."""

    peak_ratio: float
    peak_k: int
    binding_k: list[tuple[int, int]]


class JointUsage(TypedDict):
    """One joint's bound use (joint counts from 1); torque only when torques were checked."""

    joint: int
    velocity: BoundUse
    acceleration: BoundUse
    jerk: BoundUse
    torque: NotRequired[BoundUse]


class VerifierReport(TypedDict):
    """:func:`verify_trajectory <armduet._core.verify_trajectory>` and a summary's ``verification``."""

    passed: bool
    violations: list[Violation]
    max_line_deviation_m: float
    max_orientation_error_rad: float
    usage: list[JointUsage]


# Functional form: "lambda" (the break point's path ratio) is a Python keyword.
FinalSearchPoint = TypedDict(
    "FinalSearchPoint",
    {
        "break_point": int,
        "reachable": bool,
        "k": int,
        "lambda": float,
        "position_error_mm": float,
        "orientation_error_deg": float,
        "velocity_error_mm_s": float,
        "acceleration_error_mm_s2": float,
        "position_m": list[float],
        "euler_deg": list[float],
        "qd_deg_s": list[float],
        "qdd_deg_s2": list[float],
        "m_eq_3_76": int,
        "set_points": int,
        "relaxation_points": int,
        "total_set_points": int,
        "after_printed_relaxation_mm": float,
        "after_printed_relaxation_deg": float,
    },
)
"""A final search point of the Thesis method (Tables 6.3/6.4), in the units its keys name."""


class ThesisSegment(TypedDict):
    """One segment planned by the Thesis method: FW and BW points, break points, ESLT, the passes' log."""

    forward_points: int
    backward_points: int | None
    break_points: list[int]
    eslt: bool
    passes: list[str]
    relaxation_used: int
    final_search_point: FinalSearchPoint | None
    break_point_candidates: list[FinalSearchPoint]


class OptimalSegment(TypedDict):
    """One segment planned by the optimal method: the periods tried (count, feasible) and the LP solves."""

    periods_tried: list[tuple[int, bool]]
    lp_solves: int


class Summary(TypedDict):
    """:meth:`Trajectory.summary <armduet._core.Trajectory.summary>`."""

    method: str
    period_s: float
    duration_s: float
    set_points: int
    periods: int
    configuration: tuple[int, int, int]
    q_start_deg: list[float]
    break_points: list[int]
    relaxation_points: int
    verification: VerifierReport
    segment_end_errors_m_deg: list[tuple[float, float]]
    compute_time_s: float
    thesis: list[ThesisSegment]
    optimal: list[OptimalSegment]
