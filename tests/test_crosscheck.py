"""Cross-checks of the PUMA 560 model against pinocchio and Robotics Toolbox.

pinocchio: a model is built here from armduet's own published parameters
(``dh``, ``link_masses``, ``link_coms``, ``link_inertias``,
``reflected_inertias`` as ``armature``, ``gravity_vector``), independently of
armduet's code, and every dynamics and kinematics quantity is compared on the
1,000 seeded states of ``conftest.random_states``, with and without a payload.
Measured (pinocchio 4.1; without / with the 2.5 kg payload): the largest
disagreement is 2.1e-14 / 4.3e-14 N m for inverse dynamics (torques up to
73 / 111 N m), 1.4e-14 N m for gravity, 1.9e-14 / 3.3e-14 N m for Coriolis,
1.8e-15 / 3.6e-15 kg m^2 for D(q), 1.4e-13 / 1.7e-13 rad/s^2 for forward
dynamics (accelerations up to 290 rad/s^2), 4.4e-16 for FK and 2.2e-16 for
the Jacobian: rounding only.

Robotics Toolbox for Python (``rtb.models.DH.Puma560``, CAH94 parameters,
Paul's DH convention) under the mapping of the project notes:
q_toolbox = q + (0, +180, -180, 0, 0, 0) deg, toolbox world = ours rotated
180 deg about z and raised by its 0.67183 m pedestal, toolbox frame 6 = our
hand frame rotated 180 deg about z and moved back by d6.

- With the toolbox's own lengths (a2 0.4318, d3 0.15005, a3 0.0203,
  d4 0.4318 m against our 0.432, 0.1485, 0.02032, 0.432), gravity torques
  differ by at most 0.0487 N m on joint 2 (1.06e-3 of its largest torque,
  46.1 N m) and 0.0027 N m on joint 3 (3.1e-4 of 8.78 N m); joints 1, 4-6
  agree to rounding. The bound asserted is what the length differences alone
  can cause (0.0496 and 0.0036 N m); the hand positions differ by at most
  1.6 mm against a bound of 1.97 mm, orientations agree to rounding.
- With the toolbox's link lengths set to ours, gravity torques (``gravload``)
  agree to 2.1e-14 N m, the inertia matrix (``inertia``, whose diagonal
  includes G^2 Jm, checked below) to 1.8e-15 kg m^2 and the hand pose to 5.6e-16.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest
import roboticstoolbox as rtb

import armduet

# Rounding bounds. Torques reach about 100 N m and each side evaluates a
# recursion of a few hundred floating-point operations, so rounding alone
# gives about 1e-13 N m; 1e-9 N m leaves three decades of margin while a
# modelling error (a 1 um length, a 1e-6 kg m^2 inertia, a mis-placed
# inertia frame) shows up at 1e-6 N m or more.
TORQUE_TOL = 1e-9  # N m
INERTIA_TOL = 1e-11  # kg m^2, entries of D(q) are at most about 6
# D(q) >= the reflected rotor inertia (0.17 kg m^2) on its diagonal, so
# D^-1 amplifies a 1e-13 N m residual by at most about 10.
ACCEL_TOL = 1e-9  # rad/s^2
FK_TOL = 1e-12  # m, and for rotation entries
JACOBIAN_TOL = 1e-12  # m/rad and 1

# A payload with a centre of mass off every axis and non-zero products of
# inertia, so that a wrong frame or a transposed tensor cannot pass.
PAYLOAD_MASS = 2.5  # kg
PAYLOAD_COM = np.array([0.012, -0.021, 0.055])  # m, hand frame
PAYLOAD_INERTIA = np.array(
    [[0.012, 0.001, -0.0005], [0.001, 0.015, 0.0008], [-0.0005, 0.0008, 0.009]]
)  # kg m^2 about the centre of mass, hand-frame axes

# Robotics Toolbox mapping (verified numerically below by FK on 1,000 states).
Q_TOOLBOX_OFFSET = np.radians([0.0, 180.0, -180.0, 0.0, 0.0, 0.0])
RZ_PI = np.diag([-1.0, -1.0, 1.0])


def _rz(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _rx(t: float) -> np.ndarray:
    c, s = np.cos(t), np.sin(t)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def _dh_tail(a: float, alpha: float, d: float, offset: float) -> pin.SE3:
    """Frame i in joint i's frame: Rz(offset) Tz(d) Tx(a) Rx(alpha)."""
    return (
        pin.SE3(_rz(offset), np.zeros(3))
        * pin.SE3(np.eye(3), np.array([a, 0.0, d]))
        * pin.SE3(_rx(alpha), np.zeros(3))
    )


def pinocchio_model(robot: armduet.Arm, payload: armduet.Payload | None = None) -> tuple[pin.Model, int]:
    """A pinocchio model of `robot` from its published parameters, and the hand frame's id.

    Joint i rotates about z_{i-1}; pinocchio's joint-i frame is DH frame i-1
    turned by q_i about z, so DH frame i is that frame times
    Rz(offset_i) Tz(d_i) Tx(a_i) Rx(alpha_i): this transform places both
    joint i+1 and link i's inertia (given in DH frame i).
    """
    model = pin.Model()
    parent, placement = 0, pin.SE3.Identity()
    masses, coms, inertias = robot.link_masses, robot.link_coms, robot.link_inertias
    for i, (a, alpha, d, offset) in enumerate(robot.dh):
        joint = model.addJoint(parent, pin.JointModelRZ(), placement, f"joint{i + 1}")
        tail = _dh_tail(a, alpha, d, offset)
        # Link 1 has mass 0 with a non-zero inertia, and link 3's inertia
        # violates the triangle inequality: pinocchio accepts both as given.
        model.appendBodyToJoint(joint, pin.Inertia(masses[i], coms[i], inertias[i]), tail)
        parent, placement = joint, tail
    if payload is not None:
        model.appendBodyToJoint(parent, pin.Inertia(payload.mass, payload.com, payload.inertia), placement)
    hand = model.addFrame(pin.Frame("hand", parent, placement, pin.FrameType.OP_FRAME))
    model.armature[:] = robot.reflected_inertias
    model.gravity.linear[:] = robot.gravity_vector
    return model, hand


@pytest.fixture(scope="module")
def payload() -> armduet.Payload:
    return armduet.Payload(PAYLOAD_MASS, com=PAYLOAD_COM, inertia=PAYLOAD_INERTIA)


@pytest.mark.parametrize("with_payload", [False, True], ids=["no-payload", "payload"])
def test_dynamics_match_pinocchio(
    robot: armduet.Arm,
    random_states: dict[str, np.ndarray],
    payload: armduet.Payload,
    with_payload: bool,
) -> None:
    load = payload if with_payload else None
    model, _ = pinocchio_model(robot, load)
    data = model.createData()
    q, qd, qdd = random_states["q"], random_states["qd"], random_states["qdd"]
    assert len(q) >= 1000
    tau_applied = np.random.default_rng(7).uniform(-50.0, 50.0, size=q.shape)

    ours = {
        "tau": robot.inverse_dynamics(q, qd, qdd, payload=load),
        "mass": robot.mass_matrix(q, payload=load),
        "grav": robot.gravity(q, payload=load),
        "cor": robot.coriolis(q, qd, payload=load),
        "acc": robot.forward_dynamics(q, qd, tau_applied, payload=load),
    }
    ref = {k: np.empty_like(v) for k, v in ours.items()}
    for k in range(len(q)):
        ref["tau"][k] = pin.rnea(model, data, q[k], qd[k], qdd[k])
        m = pin.crba(model, data, q[k])
        ref["mass"][k] = np.triu(m) + np.triu(m, 1).T  # crba fills the upper triangle
        ref["grav"][k] = pin.computeGeneralizedGravity(model, data, q[k])
        ref["cor"][k] = pin.nonLinearEffects(model, data, q[k], qd[k]) - ref["grav"][k]
        ref["acc"][k] = pin.aba(model, data, q[k], qd[k], tau_applied[k])

    err = {k: float(np.max(np.abs(ours[k] - ref[k]))) for k in ours}
    msg = "max |armduet - pinocchio|: " + ", ".join(f"{k} {v:.2e}" for k, v in err.items())
    assert err["tau"] < TORQUE_TOL, msg
    assert err["grav"] < TORQUE_TOL, msg
    assert err["cor"] < TORQUE_TOL, msg
    assert err["mass"] < INERTIA_TOL, msg
    assert err["acc"] < ACCEL_TOL, msg
    # The comparison is not vacuous: torques are tens of N m, and the payload
    # changes them by far more than the tolerance.
    assert np.max(np.abs(ours["tau"])) > 10.0
    if with_payload:
        assert np.max(np.abs(ours["tau"] - robot.inverse_dynamics(q, qd, qdd))) > 1.0


def test_rotor_inertia_is_pinocchio_armature(
    robot: armduet.Arm, random_states: dict[str, np.ndarray]
) -> None:
    """Without rotor inertia armduet matches pinocchio with zero armature."""
    bare = armduet.Puma560(motor_inertia=False)
    model, _ = pinocchio_model(bare)
    assert np.all(model.armature == 0.0)
    data = model.createData()
    q, qd, qdd = (random_states[k][:200] for k in ("q", "qd", "qdd"))
    tau = bare.inverse_dynamics(q, qd, qdd)
    mass = bare.mass_matrix(q)
    for k in range(len(q)):
        assert np.max(np.abs(pin.rnea(model, data, q[k], qd[k], qdd[k]) - tau[k])) < TORQUE_TOL
        m = pin.crba(model, data, q[k])
        assert np.max(np.abs(np.triu(m) + np.triu(m, 1).T - mass[k])) < INERTIA_TOL
    diag = np.diagonal(robot.mass_matrix(q) - mass, axis1=1, axis2=2)
    assert np.allclose(diag, robot.reflected_inertias, rtol=0, atol=1e-14)


def test_kinematics_match_pinocchio(robot: armduet.Arm, random_states: dict[str, np.ndarray]) -> None:
    model, hand = pinocchio_model(robot)
    data = model.createData()
    q = random_states["q"]
    poses = robot.fk(q)
    jac = robot.jacobian(q)
    fk_err = jac_err = 0.0
    for k in range(len(q)):
        pin.framesForwardKinematics(model, data, q[k])
        fk_err = max(fk_err, float(np.max(np.abs(data.oMf[hand].homogeneous - poses[k]))))
        # LOCAL_WORLD_ALIGNED: velocity of the hand origin and angular velocity,
        # both in base-frame axes, i.e. armduet's rows (v; Omega).
        j = pin.computeFrameJacobian(model, data, q[k], hand, pin.LOCAL_WORLD_ALIGNED)
        jac_err = max(jac_err, float(np.max(np.abs(j - jac[k]))))
    assert fk_err < FK_TOL, f"max |fk - pinocchio| = {fk_err:.3e}"
    assert jac_err < JACOBIAN_TOL, f"max |jacobian - pinocchio| = {jac_err:.3e}"


# --- Robotics Toolbox for Python -------------------------------------------


def _toolbox_with_lengths(a2: float, d3: float, a3: float, d4: float) -> rtb.DHRobot:
    """The toolbox's Puma560 with its link lengths replaced, everything else kept."""
    tb = rtb.models.DH.Puma560()
    lengths = {1: {"a": a2}, 2: {"d": d3, "a": a3}, 3: {"d": d4}}
    links = []
    for i, link in enumerate(tb.links):
        p = {"d": link.d, "a": link.a, "alpha": link.alpha, "offset": link.offset}
        p.update(lengths.get(i, {}))
        links.append(
            rtb.RevoluteDH(
                **p, m=link.m, r=link.r, I=link.I, Jm=link.Jm, G=link.G, B=link.B, Tc=link.Tc, qlim=link.qlim
            )
        )
    return rtb.DHRobot(links, name="Puma 560, armduet lengths")


def _thesis_lengths(robot: armduet.Arm) -> dict[str, float]:
    dh = robot.dh
    # Our (a3 < 0, alpha3 = +90 deg) is the toolbox's (a3 > 0, alpha3 = -90 deg):
    # its x3 is our -x3. Our shoulder offset d2 is its d3 (same line, z1 = z2).
    return {"a2": dh[1, 0], "d3": dh[1, 2], "a3": -dh[2, 0], "d4": dh[3, 2]}


def _toolbox_hand(tb: rtb.DHRobot, q: np.ndarray, d6: float) -> np.ndarray:
    """Our hand pose predicted from the toolbox: undo its world and frame-6 conventions."""
    world = np.eye(4)
    world[:3, :3] = RZ_PI
    world[2, 3] = tb.links[0].d  # pedestal
    tool = np.eye(4)
    tool[:3, :3] = RZ_PI
    tool[2, 3] = d6
    return np.array([np.linalg.inv(world) @ t.A @ tool for t in tb.fkine(q + Q_TOOLBOX_OFFSET)])


def _gravity_error_bound(robot: armduet.Arm, tb: rtb.DHRobot) -> np.ndarray:
    """Largest gravity-torque change (N m) per joint that the length differences can cause.

    A length change moves every mass beyond it by at most that much, changing
    a joint's gravity torque by at most g m |dl| per mass. a2 carries link 2's
    centre of mass (given relative to frame 2, at the end of a2) and links 3-6;
    a3 links 3-6; d4 links 4-6. The shoulder offset (d2 against d3) shifts links
    3-6 and the axes of joints 4-6 together along z1, parallel to the axes of
    joints 2 and 3, and changes no gravity torque; joint 1's is zero.
    """
    ours = _thesis_lengths(robot)
    theirs = {"a2": tb.links[1].a, "d3": tb.links[2].d, "a3": tb.links[2].a, "d4": tb.links[3].d}
    m = robot.link_masses
    g = float(np.linalg.norm(robot.gravity_vector))
    da2, da3, dd4 = (abs(ours[k] - theirs[k]) for k in ("a2", "a3", "d4"))
    beyond_a2 = da2 * m[1:].sum() + da3 * m[2:].sum() + dd4 * m[3:].sum()
    beyond_a3 = da3 * m[2:].sum() + dd4 * m[3:].sum()
    # Joints 4-6: their axes move with every mass beyond them, so only rounding.
    rounding = 1e-12
    return g * np.array([0.0, beyond_a2, beyond_a3, 0.0, 0.0, 0.0]) + rounding


def test_toolbox_mapping_is_exact_with_our_lengths(
    robot: armduet.Arm, random_states: dict[str, np.ndarray]
) -> None:
    """With our lengths the toolbox describes the same arm: FK, gravity and D(q) agree to rounding."""
    tb = _toolbox_with_lengths(**_thesis_lengths(robot))
    q = random_states["q"]
    d6 = robot.dh[5, 2]

    fk_err = float(np.max(np.abs(_toolbox_hand(tb, q, d6) - robot.fk(q))))
    assert fk_err < FK_TOL, f"FK under the mapping differs by {fk_err:.3e}"

    # gravload: the torque that holds the arm still, as armduet's gravity().
    g_err = float(np.max(np.abs(tb.gravload(q + Q_TOOLBOX_OFFSET) - robot.gravity(q))))
    assert g_err < TORQUE_TOL, f"gravity torques differ by {g_err:.3e} N m"

    # The toolbox's inertia() includes G^2 Jm on its diagonal (it is rne with
    # unit accelerations), so it matches our default, rotor inertia included.
    qs = q[:200]
    d_tb = tb.inertia(qs + Q_TOOLBOX_OFFSET)
    d_err = float(np.max(np.abs(d_tb - robot.mass_matrix(qs))))
    assert d_err < INERTIA_TOL, f"inertia matrices differ by {d_err:.3e} kg m^2"
    bare = armduet.Puma560(motor_inertia=False).mass_matrix(qs)
    jm_g2 = np.array([link.Jm * link.G**2 for link in tb.links])
    assert np.allclose(np.diagonal(d_tb - bare, axis1=1, axis2=2), jm_g2, rtol=0, atol=1e-12)


def test_toolbox_own_lengths(robot: armduet.Arm, random_states: dict[str, np.ndarray]) -> None:
    """With the toolbox's own lengths, the disagreement is what those lengths explain."""
    tb = rtb.models.DH.Puma560()
    q = random_states["q"]

    ours = robot.gravity(q)
    diff = np.max(np.abs(tb.gravload(q + Q_TOOLBOX_OFFSET) - ours), axis=0)
    scale = np.max(np.abs(ours), axis=0)
    bound = _gravity_error_bound(robot, tb)
    rel = np.where(scale > 1e-9, diff / np.maximum(scale, 1e-300), 0.0)
    msg = (
        f"max |gravload - gravity| per joint {np.array2string(diff, precision=4)} N m, "
        f"relative to max |gravity| {np.array2string(rel, precision=3)}, "
        f"bound from the length differences {np.array2string(bound, precision=4)} N m"
    )
    assert np.all(diff <= bound), msg
    # The bound is tight enough to mean something: the differences are not rounding.
    assert diff[1] > 0.5 * bound[1], msg

    # Hand positions: each differing length moves the hand by at most itself.
    ours_len = _thesis_lengths(robot)
    theirs = {"a2": tb.links[1].a, "d3": tb.links[2].d, "a3": tb.links[2].a, "d4": tb.links[3].d}
    pos_bound = sum(abs(ours_len[k] - theirs[k]) for k in ours_len) + 1e-12
    predicted = _toolbox_hand(tb, q, robot.dh[5, 2])
    poses = robot.fk(q)
    pos_err = float(np.max(np.linalg.norm(predicted[:, :3, 3] - poses[:, :3, 3], axis=1)))
    rot_err = float(np.max(np.abs(predicted[:, :3, :3] - poses[:, :3, :3])))
    assert pos_err <= pos_bound, f"hand positions differ by {pos_err:.4e} m > {pos_bound:.4e} m"
    assert rot_err < FK_TOL, f"orientations differ by {rot_err:.3e}"
