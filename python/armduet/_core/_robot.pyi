"""Arms, payloads and IK solutions (crates/armduet-py/src/robot/).
Part of the stubs of armduet._core: see __init__.pyi."""

import os
from collections.abc import Sequence
from typing import TypeAlias, final

import numpy as np
from numpy.typing import ArrayLike, NDArray

from armduet.core_types import ArmDescription, SmoothnessLimits, TorqueEnvelope

_F: TypeAlias = NDArray[np.float64]

@final
class Payload:
    """A load held rigidly by the hand: mass (kg), centre of mass (m, hand
    frame), inertia about the centre of mass (kg m^2, hand-frame axes)."""

    def __new__(
        cls, mass: float, com: ArrayLike | None = None, inertia: ArrayLike | None = None
    ) -> Payload: ...
    @property
    def mass(self) -> float:
        """Mass (kg)."""
    @property
    def com(self) -> _F:
        """Centre of mass in the hand frame (m), shape (3,)."""
    @property
    def inertia(self) -> _F:
        """Inertia about the centre of mass (kg m^2), shape (3, 3)."""

@final
class IkSolution:
    """One inverse-kinematics solution: joint vector (rad) and the flags ARM, ELBOW, WRIST (+1 or -1)."""

    @property
    def q(self) -> _F:
        """Joint vector (rad), shape (6,)."""
    @property
    def arm(self) -> int:
        """ARM: +1 right arm, -1 left arm (the shoulder flag)."""
    @property
    def shoulder(self) -> int:
        """Shoulder: +1 front, -1 back (= arm)."""
    @property
    def elbow(self) -> int:
        """ELBOW: +1 above, -1 below."""
    @property
    def wrist(self) -> int:
        """WRIST: +1 when sin q5 >= 0, else -1."""
    @property
    def wrist_singular(self) -> bool:
        """True when sin q5 ~ 0 and q4 was held at the reference (or 0)."""
    @property
    def flags(self) -> tuple[int, int, int]:
        """(ARM, ELBOW, WRIST)."""

@final
class Arm:
    """A six-axis arm: the thesis's PUMA 560, a built-in one, or one from a
    URDF file, a data file, a DH table or OPW parameters. SI units and radians."""

    @staticmethod
    def puma560(*, motor_inertia: bool = True, friction: bool = False, gravity: float = 9.81) -> Arm:
        """The thesis's PUMA 560 (Appendix A geometry, CAH94 inertias, AKB86 / Corke 1996 envelope)."""
    @staticmethod
    def builtin(
        name: str, *, motor_inertia: bool = True, friction: bool = False, gravity: float = 9.81
    ) -> Arm:
        """A built-in arm by name (arm_names())."""
    @staticmethod
    def from_urdf(
        path: str | os.PathLike[str],
        *,
        base_link: str | None = None,
        tip_link: str | None = None,
        motor_inertia: bool = True,
        gravity: float = 9.81,
    ) -> Arm:
        """An arm from a URDF file between base_link and tip_link (six revolute joints)."""
    @staticmethod
    def from_urdf_string(
        text: str,
        *,
        base_link: str | None = None,
        tip_link: str | None = None,
        source: str = "urdf",
        motor_inertia: bool = True,
        gravity: float = 9.81,
    ) -> Arm:
        """As from_urdf, from URDF text."""
    @staticmethod
    def from_file(path: str | os.PathLike[str], *, motor_inertia: bool = True, gravity: float = 9.81) -> Arm:
        """An arm from a data file in the registry's TOML format."""
    @staticmethod
    def from_dh(
        table: ArrayLike,
        *,
        modified: bool = False,
        joint_ranges: ArrayLike | None = None,
        masses: ArrayLike | None = None,
        coms: ArrayLike | None = None,
        inertias: ArrayLike | None = None,
        armature: ArrayLike | None = None,
        name: str = "DH arm",
        gravity: float = 9.81,
    ) -> Arm:
        """An arm from a (6, 4) DH table (a, alpha, d, offset), standard or modified."""
    @staticmethod
    def from_opw(
        a1: float,
        a2: float,
        b: float,
        c1: float,
        c2: float,
        c3: float,
        c4: float,
        *,
        offsets: Sequence[float] | None = None,
        sign_corrections: Sequence[int] | None = None,
        joint_ranges: ArrayLike | None = None,
        masses: ArrayLike | None = None,
        coms: ArrayLike | None = None,
        inertias: ArrayLike | None = None,
        armature: ArrayLike | None = None,
        name: str = "OPW arm",
        gravity: float = 9.81,
    ) -> Arm:
        """An arm from the seven OPW parameters (m), offsets (rad) and sign corrections."""
    def with_numeric_ik(self) -> Arm:
        """The same arm with its inverse kinematics by damped least squares."""
    def fk(self, q: ArrayLike, *, check_range: bool = True) -> _F:
        """Hand pose(s) in the base frame: (4, 4) or (N, 4, 4); q in rad."""
    def link_frames(self, q: ArrayLike, *, check_range: bool = True) -> _F:
        """Base frame and link frames 1..6: (7, 4, 4) or (N, 7, 4, 4)."""
    def skeleton(self, q: ArrayLike, *, check_range: bool = False) -> _F:
        """Points that draw the arm (m, base frame): (14, 3) or (N, 14, 3)."""
    def ik(
        self,
        pose: ArrayLike,
        *,
        arm: int | None = None,
        elbow: int | None = None,
        wrist: int | None = None,
        nearest: ArrayLike | None = None,
        ignore_ranges: bool = False,
    ) -> list[IkSolution]:
        """Every in-range solution of one (4, 4) pose (m), filtered by flags, nearest-first to ``nearest`` (rad)."""
    def ik_branches(self, pose: ArrayLike) -> tuple[_F, NDArray[np.int8], NDArray[np.bool_]]:
        """Every branch of (4, 4) or (N, 4, 4) poses: q (8, 6) or (N, 8, 6) rad, flags (8, 3), found (8,) or (N, 8)."""
    def configuration(self, q: ArrayLike) -> tuple[int, int, int]:
        """Flags (arm/shoulder, elbow, wrist) of a joint vector (6,) rad."""
    def jacobian(self, q: ArrayLike, *, check_range: bool = True) -> _F:
        """Geometric Jacobian (v; Omega) at the hand origin, base frame, eq. (2.6): (6, 6) or (N, 6, 6)."""
    def jdot_qdot(self, q: ArrayLike, qd: ArrayLike, *, check_range: bool = True) -> _F:
        """Jdot(q, qd) qd (m/s^2, rad/s^2), eq. (2.7): (6,) or (N, 6)."""
    def inverse_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        qdd: ArrayLike,
        *,
        payload: Payload | None = None,
        check_range: bool = True,
    ) -> _F:
        """Joint torques (N m) by Newton-Euler for q (rad), qd (rad/s), qdd (rad/s^2)."""
    def mass_matrix(self, q: ArrayLike, *, payload: Payload | None = None, check_range: bool = True) -> _F:
        """Inertia matrix D(q) (kg m^2), eq. (3.20): (6, 6) or (N, 6, 6)."""
    def gravity(self, q: ArrayLike, *, payload: Payload | None = None, check_range: bool = True) -> _F:
        """Gravity torques c(q) (N m): (6,) or (N, 6)."""
    def coriolis(
        self, q: ArrayLike, qd: ArrayLike, *, payload: Payload | None = None, check_range: bool = True
    ) -> _F:
        """Coriolis and centrifugal torques h(q, qd) (N m): (6,) or (N, 6)."""
    def forward_dynamics(
        self,
        q: ArrayLike,
        qd: ArrayLike,
        tau: ArrayLike,
        *,
        payload: Payload | None = None,
        check_range: bool = True,
    ) -> _F:
        """Joint accelerations (rad/s^2) for applied torques tau (N m)."""
    def torque_limits(self, q: ArrayLike, qd: ArrayLike) -> tuple[_F, _F]:
        """(tau_min, tau_max) (N m) at (q, qd), eq. (3.23)."""
    def set_torque_envelope(self, peak: ArrayLike, stall: ArrayLike, no_load_speed: ArrayLike) -> None:
        """Replaces the envelope: peak tau_I, stall tau_0 (N m), no-load speed (rad/s), each (6,)."""
    def describe(self) -> ArmDescription:
        """Sources, notes, names, links without inertial, estimates, collision capsules."""
    def to_urdf(self, name: str | None = None) -> str:
        """The arm as URDF text (canonical frames)."""
    @property
    def torque_envelope(self) -> TorqueEnvelope:
        """peak, stall (N m) and no_load_speed (rad/s), each (6,)."""
    @property
    def smoothness_limits(self) -> SmoothnessLimits | None:
        """velocity, acceleration, jerk bounds (rad/s, rad/s^2, rad/s^3) of the arm's data, or None."""
    @property
    def dh(self) -> _F:
        """Standard DH table (6, 4): a (m), alpha (rad), d (m), offset (rad)."""
    @property
    def joint_limits(self) -> _F:
        """Joint ranges (rad), (6, 2): [min, max]."""
    @property
    def joint_origins(self) -> _F:
        """Joint frames X_i in the previous body frame, (6, 4, 4)."""
    @property
    def joint_offsets(self) -> _F:
        """Constant joint offsets (rad), (6,)."""
    @property
    def tip_frame(self) -> _F:
        """The hand frame in body frame 6, (4, 4)."""
    @property
    def link_in_body(self) -> _F:
        """Link frame i in body frame i, (6, 4, 4)."""
    @property
    def link_masses(self) -> _F:
        """Link masses (kg), (6,)."""
    @property
    def link_coms(self) -> _F:
        """Link centres of mass in their link frames (m), (6, 3)."""
    @property
    def link_inertias(self) -> _F:
        """Link inertias about their centres of mass, link-frame axes (kg m^2), (6, 3, 3)."""
    @property
    def body_coms(self) -> _F:
        """Link centres of mass in their body frames (m), (6, 3)."""
    @property
    def body_inertias(self) -> _F:
        """Link inertias about their centres of mass, body-frame axes (kg m^2), (6, 3, 3)."""
    @property
    def motor_inertias(self) -> _F:
        """Rotor inertias, motor side (kg m^2), (6,)."""
    @property
    def gear_ratios(self) -> _F:
        """Gear ratios (motor angle / joint angle), (6,)."""
    @property
    def reflected_inertias(self) -> _F:
        """G^2 Jm (kg m^2), (6,); zeros when motor_inertia is off."""
    @property
    def friction_parameters(self) -> _F:
        """(6, 3): viscous (N m s/rad), Coulomb + and - (N m), joint side."""
    @property
    def motor_inertia(self) -> bool:
        """Whether rotor inertia is included."""
    @property
    def friction(self) -> bool:
        """Whether friction is included."""
    @property
    def gravity_vector(self) -> _F:
        """Gravity in the base frame (m/s^2), (3,)."""
    @property
    def name(self) -> str:
        """The arm's name."""
    @property
    def key(self) -> str:
        """The registry name or file stem."""
    @property
    def family(self) -> str:
        """The inverse-kinematics solver: puma560, opw, ur or numeric."""

def arm_names() -> list[str]:
    """Names of the built-in arms, puma560 first."""
