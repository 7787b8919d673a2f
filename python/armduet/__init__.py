"""armduet: two industrial arms in one workspace.

Straight-line trajectory planning, two-robot collision scheduling and
resolved-motion adaptive control, after B. H. Lee, *An Approach to Motion
Planning and Motion Control of Two Robots in a Common Workspace* (University
of Michigan, 1985).

Units are SI and radians throughout (m, rad, s, kg, N m); degrees appear only
where a name says so. Orientation is R = Rz(gamma) Ry(beta) Rx(alpha), the
thesis's eq. (2.2), with Euler angles ordered (alpha, beta, gamma).

Every error raised by armduet derives from :class:`armduet.Error`.

Robots are values of one class, :class:`armduet.Arm`: ``armduet.arm("ur5e")``
(the built-in ones: :func:`armduet.arm_names`), ``armduet.Puma560()`` (the
thesis's arm, a shorthand for ``armduet.arm("puma560")``),
``armduet.Arm.from_urdf(path)``, ``Arm.from_dh(table)``, ``Arm.from_opw(...)``.
An arm placed in the world (name, arm, base pose) is a :class:`armduet.Placement`,
the one placement the workcell's robots, the controllers' plans and the MuJoCo
plant's arms hold.
"""

from armduet._core import (
    Arm,
    ConflictError,
    Error,
    IkSolution,
    InfeasibleError,
    InternalError,
    InvalidInputError,
    JointLimitError,
    ModelError,
    NoSolutionError,
    ParameterError,
    PathError,
    Payload,
    SingularError,
    UnreachableError,
    __version__,
    angular_velocity_map,
    arm_names,
    euler_from_rotation,
    euler_rate_map,
    rotation_from_euler,
)
from armduet.errors import InputFileError, LimitsError, OutputError, ScenarioError, SimulationError
from armduet.limits import Limits
from armduet.placement import Placement
from armduet.planning import check, plan_line, plan_path, read_csv
from armduet.poses import (
    SECTION_6_3_END,
    THESIS_END,
    THESIS_FLAGS,
    THESIS_START,
    euler_deg,
    pose_from_euler,
    pose_from_euler_deg,
)
from armduet.trajectory import Trajectory


def arm(name: str, *, motor_inertia: bool = True, friction: bool = False, gravity: float = 9.81) -> Arm:
    """A built-in arm by name (:func:`arm_names`: "puma560", "ur5e", "ur10e",
    "kuka_kr6_r900", "abb_irb2400"); :class:`ModelError` lists the names for
    an unknown one. ``motor_inertia``: reflected rotor inertia in the
    dynamics; ``friction``: joint friction (the PUMA's); ``gravity`` (m/s^2)
    along -z of the base."""
    return Arm.builtin(name, motor_inertia=motor_inertia, friction=friction, gravity=gravity)


def Puma560(*, motor_inertia: bool = True, friction: bool = False, gravity: float = 9.81) -> Arm:
    """The thesis's PUMA 560 (shorthand for ``arm("puma560")``)."""
    return Arm.puma560(motor_inertia=motor_inertia, friction=friction, gravity=gravity)


__all__ = [
    "SECTION_6_3_END",
    "THESIS_END",
    "THESIS_FLAGS",
    "THESIS_START",
    "Arm",
    "ConflictError",
    "Error",
    "IkSolution",
    "InfeasibleError",
    "InputFileError",
    "InternalError",
    "InvalidInputError",
    "JointLimitError",
    "Limits",
    "LimitsError",
    "ModelError",
    "NoSolutionError",
    "OutputError",
    "ParameterError",
    "PathError",
    "Payload",
    "Placement",
    "Puma560",
    "ScenarioError",
    "SimulationError",
    "SingularError",
    "Trajectory",
    "UnreachableError",
    "__version__",
    "angular_velocity_map",
    "arm",
    "arm_names",
    "check",
    "euler_deg",
    "euler_from_rotation",
    "euler_rate_map",
    "plan_line",
    "plan_path",
    "pose_from_euler",
    "pose_from_euler_deg",
    "read_csv",
    "rotation_from_euler",
]
