"""Typed stubs of armduet's compiled extension (crates/armduet-py/src/*.rs).

A stub package: this file re-exports every name of the extension from one
stub per part of the bindings (_errors, _robot, _plan, _pose, _collide,
_resolve, _control, _numerics). The folder holds no .py file, so at run
time ``armduet._core`` is still the compiled module (the import system
takes a module file over a folder without ``__init__.py``); only type
checkers read it. The names below are re-exported by being in ``__all__``.

SI units and radians throughout: m, rad, s, kg, N m. Joint arguments take
one state of shape (6,) or a batch of shape (N, 6); results follow the
input's shape. tests/test_stubs.py checks that these names match the
runtime module exactly and runs mypy's stubtest on the signatures. The
dicts the extension returns and reads are TypedDicts in armduet.core_types.
"""

from armduet._core._collide import (
    ArmGeometry,
    CollisionMap,
    arm_distance,
    arm_obstacle_distance,
    capsule_box_distance,
    capsule_distance,
    capsule_half_space_distance,
    capsule_sphere_distance,
    chord_deviation,
    chord_deviation_from_samples,
    collision_map,
    corner_angle,
    detect_spheres,
    detect_swept,
    detect_swept_whole_arm,
    stationary_crossing,
    stationary_detour,
    via_count,
)
from armduet._core._control import (
    Controller,
    control_operation_counts,
    control_reference,
    tune_baseline_gain,
)
from armduet._core._errors import (
    ConflictError,
    Error,
    InfeasibleError,
    InternalError,
    InvalidInputError,
    JointLimitError,
    ModelError,
    NoSolutionError,
    ParameterError,
    PathError,
    SingularError,
    UnreachableError,
)
from armduet._core._numerics import (
    chord_deviation_of_accelerations,
    detour_orientations,
    jacobian_condition,
    link_tracking_error,
    path_lengths,
    points_at_lengths,
    resample_lengths,
    tracking_errors,
)
from armduet._core._plan import (
    Trajectory,
    plan_path,
    table_6_2,
    verify_trajectory,
)
from armduet._core._pose import (
    angular_velocity_map,
    euler_from_rotation,
    euler_rate_map,
    rotation_from_euler,
)
from armduet._core._resolve import (
    resolve_cell,
    resolve_pair,
)
from armduet._core._robot import (
    Arm,
    IkSolution,
    Payload,
    arm_names,
)

__version__: str
__all__ = [
    "Arm",
    "ArmGeometry",
    "CollisionMap",
    "ConflictError",
    "Controller",
    "Error",
    "IkSolution",
    "InfeasibleError",
    "InternalError",
    "InvalidInputError",
    "JointLimitError",
    "ModelError",
    "NoSolutionError",
    "ParameterError",
    "PathError",
    "Payload",
    "SingularError",
    "Trajectory",
    "UnreachableError",
    "__version__",
    "angular_velocity_map",
    "arm_distance",
    "arm_names",
    "arm_obstacle_distance",
    "capsule_box_distance",
    "capsule_distance",
    "capsule_half_space_distance",
    "capsule_sphere_distance",
    "chord_deviation",
    "chord_deviation_from_samples",
    "chord_deviation_of_accelerations",
    "collision_map",
    "control_operation_counts",
    "control_reference",
    "corner_angle",
    "detect_spheres",
    "detect_swept",
    "detect_swept_whole_arm",
    "detour_orientations",
    "euler_from_rotation",
    "euler_rate_map",
    "jacobian_condition",
    "link_tracking_error",
    "path_lengths",
    "plan_path",
    "points_at_lengths",
    "resample_lengths",
    "resolve_cell",
    "resolve_pair",
    "rotation_from_euler",
    "stationary_crossing",
    "stationary_detour",
    "table_6_2",
    "tracking_errors",
    "tune_baseline_gain",
    "verify_trajectory",
    "via_count",
]
