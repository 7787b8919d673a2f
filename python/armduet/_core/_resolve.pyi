"""Conflict resolution for two robots and for cells (crates/armduet-py/src/resolve.rs, cell/).
Part of the stubs of armduet._core: see __init__.pyi."""

from collections.abc import Sequence

from numpy.typing import ArrayLike

from armduet._core._collide import ArmGeometry
from armduet._core._plan import Trajectory
from armduet._core._robot import Arm
from armduet.core_types import CellResolution, CellRobotSpec, ConflictResolution, ObstacleSpec

def resolve_pair(
    robot: Arm,
    original: Trajectory,
    *,
    base_position: ArrayLike,
    base_rotation: ArrayLike,
    start_time: float = 0.0,
    radius: float,
    obstacle_centres: ArrayLike | None = None,
    obstacle_period: float | None = None,
    obstacle_start: float = 0.0,
    obstacle_path: ArrayLike | None = None,
    obstacle_radius: float | None = None,
    obstacle_deviation: float = 0.0,
    windows: list[tuple[float, float, float, float]] | None = None,
    clearance: float = 1e-3,
    may_retime: bool = True,
    may_change_path: bool = False,
    max_start_delay: float | None = None,
    deadline: float | None = None,
    max_segments: int = 3,
    bisections: int = 6,
    detour_allowance: float = 0.02,
    geometry: ArmGeometry | None = None,
    obstacle_arm: Arm | None = None,
    obstacle_geometry: ArmGeometry | None = None,
    obstacle_base: ArrayLike | None = None,
    obstacle_q: ArrayLike | None = None,
    obstacle_qd: ArrayLike | None = None,
    obstacle_qdd: ArrayLike | None = None,
    obstacle_jerk: ArrayLike | None = None,
    fixed_obstacles: Sequence[ObstacleSpec] | None = None,
) -> ConflictResolution:
    """Section 4.4 for one yielding robot against another robot's track (world, m, s) or assumed windows
    (t_start, t_end, length_start, length_end in s and m); every alternative planned, swept-checked and
    verified; "no solution" is an answer (chosen None, reason), not an exception."""

def resolve_cell(
    robots: list[CellRobotSpec],
    *,
    order: list[int],
    search: str = "first_solved",
    clearance: float = 1e-3,
    max_orders: int = 32,
    baselines: bool = True,
) -> CellResolution:
    """Coordinates the robots of a cell (2 to 8, each with a task of moves): each robot of an order resolved
    against all before it, move by move; orders from ``order`` (robot indices) by ``search`` ("first_solved"
    or "best"); with ``baselines``, also one robot at a time and interference zones with interlocks. "No
    order works" is an answer (kept None, a failure per order), not an exception."""
