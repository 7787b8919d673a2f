"""armduet: two industrial arms in one workspace.

Straight-line trajectory planning, two-robot collision scheduling and
resolved-motion adaptive control, after B. H. Lee, *An Approach to Motion
Planning and Motion Control of Two Robots in a Common Workspace* (University
of Michigan, 1985).

Units are SI and radians throughout (m, rad, s, kg, N m); degrees appear only
where a name says so. Orientation is R = Rz(gamma) Ry(beta) Rx(alpha), the
thesis's eq. (2.2), with Euler angles ordered (alpha, beta, gamma).

Every error raised by armduet derives from :class:`armduet.Error`.
"""

from armduet._core import (
    ConflictError,
    Error,
    IkSolution,
    InfeasibleError,
    InvalidInputError,
    JointLimitError,
    NoSolutionError,
    ParameterError,
    PathError,
    Payload,
    Puma560,
    SingularError,
    UnreachableError,
    __version__,
    angular_velocity_map,
    euler_from_rotation,
    euler_rate_map,
    rotation_from_euler,
)
from armduet.errors import InputFileError, OutputError, ScenarioError, SimulationError
from armduet.planning import Limits, LimitsError, Trajectory, check, plan_line, plan_path, read_csv
from armduet.poses import euler_deg, pose_from_euler, pose_from_euler_deg

__all__ = [
    "ConflictError",
    "Error",
    "Limits",
    "LimitsError",
    "Trajectory",
    "check",
    "plan_line",
    "plan_path",
    "read_csv",
    "IkSolution",
    "InfeasibleError",
    "InputFileError",
    "InvalidInputError",
    "JointLimitError",
    "NoSolutionError",
    "OutputError",
    "ParameterError",
    "PathError",
    "Payload",
    "Puma560",
    "ScenarioError",
    "SimulationError",
    "SingularError",
    "UnreachableError",
    "__version__",
    "angular_velocity_map",
    "euler_deg",
    "euler_from_rotation",
    "euler_rate_map",
    "pose_from_euler",
    "pose_from_euler_deg",
    "rotation_from_euler",
]
