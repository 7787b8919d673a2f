"""An independent plant: any six-axis arm in MuJoCo, its model file generated
from the core's own chain and published parameters.

The MJCF is written from :class:`armduet.Arm`'s accessors (``joint_origins``,
``joint_offsets``, ``link_in_body``, ``tip_frame``, ``link_masses``,
``link_coms``, ``link_inertias``, ``body_coms``, ``body_inertias``,
``reflected_inertias``, ``gravity_vector``), so MuJoCo and the core describe
the same arm but compute its dynamics with unrelated code (MuJoCo's CRBA /
RNE on its own body tree). Arms of different models share one world.

How the parameters are passed
-----------------------------
* Bodies. MuJoCo puts a hinge's axis in its own body frame. Body
  ``link{i}`` is the chain's body frame B_i: the joint frame X_i (in body
  i-1, its z axis the joint axis) turned by the joint's constant offset, so
  that MuJoCo's q is the core's; its hinge is its z axis through its
  origin. For a standard-DH chain (the PUMA 560) X_i is the constant DH part
  S_{i-1} = Tz(d) Tx(a) Rx(alpha) of the previous link, as in the thesis.
* Inertias. Where a link's published inertia is diagonal in its own link
  frame (DH frame, URDF link frame), MuJoCo gets the principal moments with
  the link frame's orientation in the body frame (``diaginertia`` +
  ``quat``), the published numbers themselves; otherwise the full tensor in
  the body frame (``fullinertia``). No product of inertia is lost.
* MuJoCo rejects inertias that violate the triangle inequality
  (A + B >= C) and massless moving bodies. Two published PUMA 560 links do
  (CAH94, kept as published in the core): link 1 is (0, 0.35, 0) kg m^2
  with mass 0, and link 3 is (0.066, 0.086, 0.0125) kg m^2. Link 1 only
  ever turns about its y axis (the joint-1 axis, a principal axis), so its
  moments about x and z never act: they are set to 0.35 (no change in the
  dynamics at all). Link 3 is completed by the smallest change that makes it
  physical, I_zz 0.0125 -> 0.020 kg m^2 (``LINK3_IZZ_FIX``, the PUMA's
  entry): this plant really differs from the controller's model there, one
  more model error the controller is not told of. The cross-check in the
  tests recovers the published link 3 exactly by linearity of the dynamics
  in the inertia (two MuJoCo models, I_zz = 0.020 and 0.0275, extrapolated
  to 0.0125). Any massless link gets 1e-9 kg at its origin
  (``LINK1_MASS_FIX``); any other arm's inertia that violates the triangle
  inequality is refused with the link named.
* Rotor inertia G^2 J_m enters as the hinge's ``armature``, which MuJoCo adds
  to the diagonal of its mass matrix exactly as the core does.
* Friction is off in the core's default model and absent here; gravity is
  the core's, along -z of the world (the bases are only turned about z).
* The payload is a body welded to link 6 at the hand frame, with a sphere's
  inertia; its mass and inertia are changed in ``model.body_mass`` /
  ``model.body_inertia`` while running (MuJoCo reads them at every step), so
  a pick-up mid-move is a change of the plant the controller is not told of.
* There are no geoms, hence no contacts; torques are applied as generalised
  forces (``qfrc_applied``), held over each servo period while MuJoCo steps
  with its RK4 integrator at ``timestep`` (default 1 ms, 10 steps per 10 ms period).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

import armduet
from armduet.placement import Placement

#: PUMA 560 link 3 I_zz passed to MuJoCo (kg m^2): the published 0.0125 violates
#: 0.066 + 0.0125 >= 0.086; 0.086 - 0.066 = 0.020 is the least change that satisfies it.
LINK3_IZZ_FIX = 0.020

#: MuJoCo's warnings in this process, newest last (at most 100). MuJoCo's
#: default handler prints them and appends them to MUJOCO_LOG.TXT in the
#: working directory, the user's folder; armduet takes them over instead
#: (:func:`_take_over_warnings`), and a plant that became unstable raises
#: :class:`armduet.SimulationError`.
WARNINGS: list[str] = []


def _take_over_warnings(mujoco: Any) -> None:
    def keep(message: str) -> None:
        WARNINGS.append(message)
        del WARNINGS[:-100]

    if getattr(_take_over_warnings, "done", False):
        return
    mujoco.set_mju_user_warning(keep)
    _take_over_warnings.done = True  # type: ignore[attr-defined]


#: Mass passed to MuJoCo for a massless link (kg), at its origin (the PUMA's link 1 is published as 0).
LINK1_MASS_FIX = 1e-9


def _quat_z(angle: float) -> tuple[float, float, float, float]:
    return (math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2))


def _quat(r: NDArray[np.float64]) -> tuple[float, float, float, float]:
    """MuJoCo quaternion (w, x, y, z) of a rotation matrix (Shepperd's method)."""
    t = np.trace(r)
    if t > 0:
        w = math.sqrt(1.0 + t) / 2
        return (
            w,
            (r[2, 1] - r[1, 2]) / (4 * w),
            (r[0, 2] - r[2, 0]) / (4 * w),
            (r[1, 0] - r[0, 1]) / (4 * w),
        )
    i = int(np.argmax(np.diag(r)))
    j, k = (i + 1) % 3, (i + 2) % 3
    v = math.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k]) / 2
    q = [0.0, 0.0, 0.0, 0.0]
    q[0] = (r[k, j] - r[j, k]) / (4 * v)
    q[1 + i] = v
    q[1 + j] = (r[j, i] + r[i, j]) / (4 * v)
    q[1 + k] = (r[k, i] + r[i, k]) / (4 * v)
    return (q[0], q[1], q[2], q[3])


def _fmt(values: Any) -> str:
    return " ".join(f"{float(v):.17g}" for v in np.ravel(values))


@dataclass
class ArmSpec:
    """One arm in the MuJoCo world: its placement (name, arm, base pose; the
    base turned about the world z axis only, so the core's gravity holds:
    :attr:`armduet.Placement.yaw`), the payload's centre (m, hand frame) and
    sphere radius (m)."""

    placement: Placement
    payload_com: NDArray[np.float64] = field(default_factory=lambda: np.array([0.0, 0.0, 0.05]))
    payload_radius: float = 0.03

    def __post_init__(self) -> None:
        if not isinstance(self.placement, Placement):
            raise armduet.InvalidInputError(
                f"ArmSpec: placement must be an armduet.Placement, got {type(self.placement).__name__}"
            )
        _ = self.placement.yaw  # a tilted base is refused here (gravity along -z of every base)

    @property
    def name(self) -> str:
        """The arm's name, the prefix of its MuJoCo bodies and joints (its placement's)."""
        return self.placement.name


def payload_inertia(mass: float, radius: float) -> NDArray[np.float64]:
    """Inertia (kg m^2) of a uniform sphere about its centre, as a 3x3 matrix."""
    return np.eye(3) * 0.4 * mass * radius * radius


def core_payload(mass: float, spec: ArmSpec) -> armduet.Payload:
    """The same payload as the MuJoCo body, for the core (hand frame)."""
    return armduet.Payload(mass, spec.payload_com, payload_inertia(mass, spec.payload_radius))


def _triangle_ok(d: NDArray[np.float64]) -> bool:
    a, b, c = d
    tol = 1e-12 * max(1.0, float(np.max(d)))
    return a + b >= c - tol and a + c >= b - tol and b + c >= a - tol


def arm_mjcf(spec: ArmSpec, link3_izz: float = LINK3_IZZ_FIX) -> str:
    """The MJCF ``<body>`` tree of one arm, its placement's (see the module docstring)."""
    robot = spec.placement.arm
    origins = np.asarray(robot.joint_origins)
    offsets = np.asarray(robot.joint_offsets)
    link_in_body = np.asarray(robot.link_in_body)
    masses = np.asarray(robot.link_masses)
    coms = np.asarray(robot.link_coms)
    inertias = np.asarray(robot.link_inertias)
    body_coms = np.asarray(robot.body_coms)
    body_inertias = np.asarray(robot.body_inertias)
    tip = np.asarray(robot.tip_frame)
    armature = np.asarray(robot.reflected_inertias) if robot.motor_inertia else np.zeros(6)
    missing = robot.describe()["missing_inertials"]
    if missing:
        raise armduet.ModelError(
            f"{robot.key}: links {missing} have no inertial; MuJoCo needs every link's mass"
        )
    puma = robot.family == "puma560"
    n = spec.name
    base = spec.placement
    lines = [f'<body name="{n}_base" pos="{_fmt(base.base_position)}" quat="{_fmt(_quat_z(base.yaw))}">']
    indent = 1
    for i in range(6):
        x = origins[i]
        c, s = math.cos(offsets[i]), math.sin(offsets[i])
        rot = x[:3, :3] @ np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        mass = masses[i]
        diag = np.diag(inertias[i]).copy()
        if not np.count_nonzero(inertias[i] - np.diag(diag)):
            a = link_in_body[i]
            com = a[:3, 3] + a[:3, :3] @ coms[i]
            if puma and i == 0:
                # The joint-1 axis is link 1's y axis: x and z moments never act.
                diag = np.array([max(diag[0], diag[1]), diag[1], max(diag[2], diag[1])])
            if puma and i == 2:
                diag[2] = link3_izz
            if not _triangle_ok(diag):
                raise armduet.ParameterError(
                    f"{robot.key}: link {i + 1} inertia {diag.tolist()} kg m^2 violates the triangle inequality; "
                    "MuJoCo refuses such a body"
                )
            inertial = f'pos="{_fmt(com)}" mass="{{mass}}" diaginertia="{_fmt(diag)}" quat="{_fmt(_quat(a[:3, :3]))}"'
        else:
            t = body_inertias[i]
            # MuJoCo-side input validation, not a model computation: MuJoCo refuses a body whose
            # principal moments break the triangle inequality, which the core deliberately does
            # not require (Newton-Euler does not need it; LinkInertia::validate).
            if not _triangle_ok(np.linalg.eigvalsh(t)):
                raise armduet.ParameterError(
                    f"{robot.key}: link {i + 1} inertia violates the triangle inequality; MuJoCo refuses such a body"
                )
            full = [t[0, 0], t[1, 1], t[2, 2], t[0, 1], t[0, 2], t[1, 2]]
            inertial = f'pos="{_fmt(body_coms[i])}" mass="{{mass}}" fullinertia="{_fmt(full)}"'
        if mass <= 0:
            mass = LINK1_MASS_FIX
        pad = "  " * indent
        lines.append(f'{pad}<body name="{n}_link{i + 1}" pos="{_fmt(x[:3, 3])}" quat="{_fmt(_quat(rot))}">')
        lines.append(
            f'{pad}  <joint name="{n}_q{i + 1}" type="hinge" axis="0 0 1" pos="0 0 0" armature="{armature[i]:.17g}" damping="0" limited="false"/>'
        )
        lines.append(f"{pad}  <inertial {inertial.format(mass=f'{mass:.17g}')}/>")
        indent += 1
    pad = "  " * indent
    # The hand frame F_6 = body link6 * tip; the payload is fixed there.
    lines.append(f'{pad}<body name="{n}_payload" pos="{_fmt(tip[:3, 3])}" quat="{_fmt(_quat(tip[:3, :3]))}">')
    lines.append(f'{pad}  <inertial pos="{_fmt(spec.payload_com)}" mass="1" diaginertia="1e-3 1e-3 1e-3"/>')
    lines.append(f"{pad}</body>")
    for i in range(6, -1, -1):
        lines.append("  " * i + "</body>")
    return "\n".join(lines)


def world_mjcf(
    robot: armduet.Arm, arms: list[ArmSpec], timestep: float = 1e-3, link3_izz: float = LINK3_IZZ_FIX
) -> str:
    """A MuJoCo model with every arm of ``arms`` in one world (each its
    placement's arm), under ``robot``'s gravity, which every arm must share."""
    g = np.asarray(robot.gravity_vector)
    for s in arms:
        if not np.allclose(np.asarray(s.placement.arm.gravity_vector), g, rtol=0, atol=1e-12):
            raise armduet.ParameterError(
                f"arm {s.name}: its gravity differs from the world's {g.tolist()} m/s^2"
            )
    bodies = "\n".join(arm_mjcf(s, link3_izz) for s in arms)
    return (
        '<mujoco model="armduet">\n'
        f'  <option timestep="{timestep:.17g}" integrator="RK4" gravity="{_fmt(g)}"/>\n'
        "  <worldbody>\n" + bodies + "\n  </worldbody>\n</mujoco>\n"
    )


class MujocoPlant:
    """One or more arms simulated by MuJoCo (each its spec's placement's arm),
    under ``robot``'s gravity (default: the first spec's arm); without
    ``arms``, one arm "arm" of ``robot`` (default the PUMA 560) at the origin.

    ``step(torques, duration)`` holds each arm's torques (N m) for
    ``duration`` (s) in MuJoCo steps of ``timestep``; ``measure(i)`` returns
    arm i's (q, qd), with Gaussian noise of standard deviation ``noise_q``
    (rad) and ``noise_qd`` (rad/s) when given; ``set_payload(i, mass)`` changes
    the mass (kg) held by arm i's hand, unknown to any controller.
    """

    def __init__(
        self,
        robot: armduet.Arm | None = None,
        arms: list[ArmSpec] | None = None,
        timestep: float = 1e-3,
        noise_q: float = 0.0,
        noise_qd: float = 0.0,
        seed: int = 0,
        link3_izz: float = LINK3_IZZ_FIX,
    ) -> None:
        import mujoco  # the plant's only dependency; imported here so the package imports without it

        self._mj = mujoco
        _take_over_warnings(mujoco)
        self.robot = robot or (arms[0].placement.arm if arms else armduet.arm("puma560"))
        self.arms = arms or [ArmSpec(Placement("arm", self.robot))]
        if not (math.isfinite(timestep) and timestep > 0):
            raise armduet.ParameterError(f"timestep must be > 0 s, got {timestep}")
        for name, v in (("noise_q", noise_q), ("noise_qd", noise_qd)):
            if not (math.isfinite(v) and v >= 0):
                raise armduet.ParameterError(f"{name} must be >= 0, got {v}")
        self.xml = world_mjcf(self.robot, self.arms, timestep, link3_izz)
        self.model = mujoco.MjModel.from_xml_string(self.xml)
        self.data = mujoco.MjData(self.model)
        self.noise_q, self.noise_qd = noise_q, noise_qd
        self._rng = np.random.default_rng(seed)
        self._dofs = []
        self._payload_body = []
        for s in self.arms:
            ids = [self.model.joint(f"{s.name}_q{j + 1}").dofadr[0] for j in range(6)]
            self._dofs.append(np.array(ids))
            self._payload_body.append(self.model.body(f"{s.name}_payload").id)
        for i in range(len(self.arms)):
            self.set_payload(i, 0.0)
        mujoco.mj_forward(self.model, self.data)

    @property
    def timestep(self) -> float:
        return float(self.model.opt.timestep)

    def set_payload(self, arm: int, mass: float) -> None:
        """Arm ``arm``'s hand holds ``mass`` kg from now on (sphere of the spec's radius)."""
        if not (math.isfinite(mass) and mass >= 0):
            raise armduet.ParameterError(f"payload mass must be >= 0 kg, got {mass}")
        b = self._payload_body[arm]
        self.model.body_mass[b] = mass
        self.model.body_inertia[b] = np.diag(payload_inertia(mass, self.arms[arm].payload_radius))

    def set_state(self, arm: int, q: ArrayLike, qd: ArrayLike | None = None) -> None:
        d = self._dofs[arm]
        self.data.qpos[d] = np.asarray(q, dtype=float)
        self.data.qvel[d] = 0.0 if qd is None else np.asarray(qd, dtype=float)
        self._mj.mj_forward(self.model, self.data)

    def state(self, arm: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """True (q, qd) of arm ``arm``."""
        d = self._dofs[arm]
        return self.data.qpos[d].copy(), self.data.qvel[d].copy()

    def measure(self, arm: int) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Measured (q, qd): the true state plus the sensor noise."""
        q, qd = self.state(arm)
        if self.noise_q > 0:
            q = q + self._rng.normal(0.0, self.noise_q, 6)
        if self.noise_qd > 0:
            qd = qd + self._rng.normal(0.0, self.noise_qd, 6)
        return q, qd

    def step(self, torques: list[ArrayLike], duration: float) -> None:
        """Hold ``torques[i]`` on arm i for ``duration`` s (a whole number of MuJoCo steps)."""
        n = int(round(duration / self.timestep))
        if n < 1 or abs(n * self.timestep - duration) > 1e-9 * max(1.0, duration):
            raise armduet.ParameterError(
                f"duration {duration} s is not a whole number of MuJoCo steps of {self.timestep} s"
            )
        self.data.qfrc_applied[:] = 0.0
        for d, tau in zip(self._dofs, torques):
            self.data.qfrc_applied[d] = np.asarray(tau, dtype=float)
        for _ in range(n):
            self._mj.mj_step(self.model, self.data)
        self._check_stable()

    def _check_stable(self) -> None:
        """Raises :class:`armduet.SimulationError` if MuJoCo found NaN, infinite
        or huge positions, velocities or accelerations (it then resets the
        state to the model's reference pose and carries on, which would make
        every later sample wrong)."""
        mj = self._mj
        for kind in (
            mj.mjtWarning.mjWARN_BADQACC,
            mj.mjtWarning.mjWARN_BADQVEL,
            mj.mjtWarning.mjWARN_BADQPOS,
        ):
            w = self.data.warning[kind]
            if w.number > 0:
                dof = int(w.lastinfo)
                where = next(
                    (
                        f"{s.name} joint {list(d).index(dof) + 1}"
                        for s, d in zip(self.arms, self._dofs)
                        if dof in d
                    ),
                    f"degree of freedom {dof}",
                )
                raise armduet.SimulationError(
                    f"the MuJoCo plant became unstable at t = {self.data.time:.4f} s ({where}): "
                    f"{WARNINGS[-1] if WARNINGS else kind.name}; the torques or the payload are beyond what it can integrate"
                )

    def mass_matrix(self, arm: int, q: ArrayLike) -> NDArray[np.float64]:
        """MuJoCo's joint-space inertia of arm ``arm`` at q (kg m^2), armature included."""
        self.set_state(arm, q)
        full = np.zeros((self.model.nv, self.model.nv))
        self._mj.mj_fullM(self.model, self.data, full)
        d = self._dofs[arm]
        return full[np.ix_(d, d)]

    def inverse_dynamics(self, arm: int, q: ArrayLike, qd: ArrayLike, qdd: ArrayLike) -> NDArray[np.float64]:
        """MuJoCo's inverse dynamics (mj_inverse) of arm ``arm`` (N m)."""
        d = self._dofs[arm]
        self.data.qpos[d] = np.asarray(q, dtype=float)
        self.data.qvel[d] = np.asarray(qd, dtype=float)
        self.data.qacc[:] = 0.0
        self.data.qacc[d] = np.asarray(qdd, dtype=float)
        self._mj.mj_inverse(self.model, self.data)
        return self.data.qfrc_inverse[d].copy()
