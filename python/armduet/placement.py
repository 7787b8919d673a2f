"""An arm placed in the world (:class:`Placement`): its name, its model and
its base pose. The one type the planner's robots
(:class:`armduet.workcell.Robot`), the controllers' plans
(:class:`armduet.control.ArmPlan`) and the MuJoCo plant's arms
(:class:`armduet.mujoco_plant.ArmSpec`) hold their placement in.

Units: base position in m, base Euler angles in rad, R = Rz(gamma) Ry(beta)
Rx(alpha) (eq. 2.2)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet import _core
from armduet._core import Arm, InvalidInputError, ParameterError

#: Largest |alpha|, |beta| (rad) of a base still taken as turned about z only
#: (:attr:`Placement.yaw`): the simulator's gravity acts along -z of the world
#: and of every base, so any tilt is refused; 1e-12 rad only forgives the
#: rounding of angles written in degrees.
YAW_ONLY_TOLERANCE = 1e-12


def _vector3(name: str, owner: str, value: ArrayLike) -> NDArray[np.float64]:
    v = np.array(value, dtype=float).reshape(-1)
    if v.shape != (3,):
        raise InvalidInputError(f"{owner}: {name} must have 3 entries, got shape {np.shape(value)}")
    bad = np.flatnonzero(~np.isfinite(v))
    if bad.size:
        raise InvalidInputError(f"{owner}: {name}[{bad[0]}] is {v[bad[0]]}, not a finite number")
    v.setflags(write=False)
    return v


@dataclass(frozen=True, eq=False)
class Placement:
    """One arm placed in the world: ``name`` (the robot's name in its cell,
    plan or MuJoCo world), ``arm`` (its model, :class:`armduet.Arm`),
    ``base_position`` (3,) in m and ``base_euler`` (3,) (alpha, beta, gamma)
    in rad of its base frame in the world frame.

    Frozen: the arrays are read-only copies, so a placement shared by a
    robot, its plan and its MuJoCo body cannot drift apart. Equal when the
    names, the arm (the same object) and the base poses are equal."""

    name: str
    arm: Arm
    base_position: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))
    base_euler: NDArray[np.float64] = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name:
            raise InvalidInputError(f"placement: name must be a non-empty string, got {self.name!r}")
        if not isinstance(self.arm, Arm):
            raise InvalidInputError(
                f"placement {self.name}: arm must be an armduet.Arm, got {type(self.arm).__name__}"
            )
        owner = f"placement {self.name}"
        position = _vector3("base_position (m)", owner, self.base_position)
        euler = _vector3("base_euler (rad)", owner, self.base_euler)
        rotation = np.asarray(_core.rotation_from_euler(euler))
        rotation.setflags(write=False)
        object.__setattr__(self, "base_position", position)
        object.__setattr__(self, "base_euler", euler)
        object.__setattr__(self, "_rotation", rotation)

    @property
    def base_rotation(self) -> NDArray[np.float64]:
        """Rotation (3, 3) of the base frame in the world frame, from ``base_euler`` (eq. 2.2)."""
        return self._rotation  # type: ignore[attr-defined,no-any-return]

    @property
    def base_matrix(self) -> NDArray[np.float64]:
        """The base pose in the world frame as a (4, 4) homogeneous matrix."""
        m = np.eye(4)
        m[:3, :3] = self.base_rotation
        m[:3, 3] = self.base_position
        return m

    @property
    def yaw(self) -> float:
        """The base's turn about the world z axis (rad), for the simulator
        (its gravity acts along -z of every base). Raises
        :class:`armduet.ParameterError` when the base is also turned about x
        or y (|alpha| or |beta| over :data:`YAW_ONLY_TOLERANCE`)."""
        alpha, beta, gamma = self.base_euler
        if abs(alpha) > YAW_ONLY_TOLERANCE or abs(beta) > YAW_ONLY_TOLERANCE:
            raise ParameterError(
                f"robot {self.name}: only bases turned about z are simulated (gravity along -z); "
                f"its base Euler angles are {np.degrees(self.base_euler).round(6).tolist()} deg"
            )
        return float(gamma)

    def to_world(self, points: ArrayLike) -> NDArray[np.float64]:
        """Points (N, 3) (or one (3,), returned as (1, 3)) in the base frame to the world frame (m)."""
        p = np.atleast_2d(np.asarray(points, dtype=float))
        return p @ self.base_rotation.T + self.base_position

    def to_base(self, points: ArrayLike) -> NDArray[np.float64]:
        """Points (N, 3) or one (3,) in the world frame to the base frame (m), in the shape given."""
        return (np.asarray(points, dtype=float) - self.base_position) @ self.base_rotation

    def describe(self) -> dict[str, Any]:
        """Name, model key, base position (m) and base Euler angles (deg), as a scenario writes them."""
        return {
            "name": self.name,
            "model": self.arm.key,
            "base_position_m": self.base_position.tolist(),
            "base_euler_deg": np.degrees(self.base_euler).tolist(),
        }

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Placement):
            return NotImplemented
        return (
            self.name == other.name
            and self.arm is other.arm
            and np.array_equal(self.base_position, other.base_position)
            and np.array_equal(self.base_euler, other.base_euler)
        )

    def __hash__(self) -> int:
        return hash((self.name, id(self.arm), tuple(self.base_position), tuple(self.base_euler)))

    def __repr__(self) -> str:
        p = ", ".join(f"{v:.6g}" for v in self.base_position)
        e = ", ".join(f"{math.degrees(v):.6g}" for v in self.base_euler)
        return f"Placement({self.name!r}, {self.arm.key}, base_position=[{p}] m, base_euler=[{e}] deg)"
