"""Conflict resolution (Section 4.4) and the coordination of a cell: what ``resolve_pair``
and ``resolve_cell`` return, and the robot and move specifications ``resolve_cell`` reads."""

from typing import TYPE_CHECKING, Any, Literal, NotRequired, TypedDict

if TYPE_CHECKING:
    from armduet._core import Arm, Trajectory


class Window(TypedDict):
    """A collision window: times (s) and traveled lengths (m)."""

    t_start: float
    t_end: float
    length_start: float
    length_end: float


class DetourGeometry(TypedDict):
    """The C2 construction of Section 4.4.2 (m, world)."""

    k1: list[float]
    k2: list[float]
    direction: list[float]
    d1: float
    d2: float
    c2: list[float]
    c2_bar: list[float]
    lambda_bar: float
    d_act: float


class RejectedCandidate(TypedDict):
    """An alternative with no plan: ``error`` says why."""

    strategy: str
    ok: Literal[False]
    error: str


class PlannedCandidate(TypedDict):
    """A planned alternative; ``trajectory`` None where the plan was not kept with it."""

    strategy: str
    ok: Literal[True]
    trajectory: "Trajectory | None"
    start_time: float
    start_delay: float
    wait: float | None
    wait_length: float | None
    arrival: float
    via: list[float] | None
    deviation: float
    clear: bool
    margin: float | None
    first_contact: float | None
    min_distance: float | None
    verified: bool
    admissible: bool
    inadmissible: str | None


Candidate = PlannedCandidate | RejectedCandidate


class ConflictResolution(TypedDict):
    """:func:`resolve_pair <armduet._core.resolve_pair>`."""

    case: int
    conflict: bool
    window: Window | None
    window_delay: float | None
    chosen: int | None
    reason: str | None
    geometry: DetourGeometry | None
    candidates: list[Candidate]


class MoveResolution(TypedDict):
    """One move of a cell resolved against the robots before it: a resolution, then the move and its obstacles."""

    case: int
    conflict: bool
    window: Window | None
    window_delay: float | None
    chosen: int | None
    reason: str | None
    geometry: DetourGeometry | None
    candidates: list[Candidate]
    move: int
    obstacles: list[str]
    blocking: str | None
    span_from: float | None
    span_hold: float | None


class CellMoveSpec(TypedDict):
    """A move given to :func:`resolve_cell <armduet._core.resolve_cell>`."""

    trajectory: "Trajectory"
    dwell: NotRequired[float]
    earliest_start: NotRequired[float | None]
    plan: NotRequired[int]


class CellRobotSpec(TypedDict):
    """A robot given to :func:`resolve_cell <armduet._core.resolve_cell>` (see there)."""

    name: str
    model: "Arm"
    base_position: Any
    base_rotation: Any
    radius: float
    start_time: NotRequired[float]
    moves: list[CellMoveSpec]
    stands_at: NotRequired[Any]
    may_retime: NotRequired[bool]
    may_change_path: NotRequired[bool]
    may_reduce_speed: NotRequired[bool]
    max_start_delay: NotRequired[float | None]
    deadline: NotRequired[float | None]
    max_segments: NotRequired[int]
    bisections: NotRequired[int]
    detour_allowance: NotRequired[float]


class CellFailure(TypedDict):
    """Why a robot's task, or an order, could not be completed."""

    robot: str
    move: int | None
    blocking: str | None
    settled: bool
    kind: Literal["unresolved", "standing", "deadline"]
    reason: str


class TimedMove(TypedDict):
    """One move of a resolved timeline (s, m); ``trajectory`` None outside the kept order."""

    trajectory: "Trajectory | None"
    start: float
    earliest: float
    arrival: float
    wait: float
    strategy: str
    deviation: float
    wait_inside: float | None
    wait_inside_length: float | None


class Timeline(TypedDict):
    moves: list[TimedMove]
    start: float
    end: float
    deviation: float


class RobotOutcome(TypedDict):
    robot: str
    resolutions: list[MoveResolution]
    chunks: list[tuple[int, int, float]]
    timeline: Timeline | None
    failure: CellFailure | None


class OrderOutcome(TypedDict):
    order: list[str]
    outcomes: list[int]
    makespan: float | None
    kind: Literal["order", "refined", "interleaved"]
    failure: CellFailure | None


class PairMargin(TypedDict):
    robots: list[str]
    margin: float
    min_distance: float
    at: float


class BaselineSchedule(TypedDict):
    """One robot at a time, or interference zones with interlocks: waits (s) by robot name."""

    makespan: float | None
    order: list[str]
    waits: dict[str, float]
    clear: bool
    failure: str | None


class CellResolution(TypedDict):
    """:func:`resolve_cell <armduet._core.resolve_cell>`: orders share outcomes (indices into ``outcomes``)."""

    orders: list[OrderOutcome]
    outcomes: list[RobotOutcome]
    kept: int | None
    lower_bound: float
    deadlock: bool
    pairs: list[PairMargin]
    sequential: BaselineSchedule | None
    interlocks: BaselineSchedule | None
