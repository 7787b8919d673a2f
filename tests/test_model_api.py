"""The Python API of the robot model: shapes, batch forms, identities."""

from __future__ import annotations

import numpy as np
import pytest

import armduet

THESIS_START = armduet.pose_from_euler(armduet.THESIS_START[:3], armduet.THESIS_START[3:])
# The thesis names this in-range solution of its start pose (deg, two decimals).
THESIS_START_Q_DEG = np.array([-57.83, -99.07, 6.91, 86.57, 32.23, 94.05])


def test_version_and_error_hierarchy() -> None:
    assert armduet.__version__
    for cls in (
        armduet.InvalidInputError,
        armduet.JointLimitError,
        armduet.UnreachableError,
        armduet.NoSolutionError,
        armduet.SingularError,
        armduet.ParameterError,
        armduet.PathError,
        armduet.InfeasibleError,
    ):
        assert issubclass(cls, armduet.Error)


def test_thesis_start_pose_solution(robot: armduet.Arm) -> None:
    sols = robot.ik(THESIS_START)
    degs = np.array([np.degrees(s.q) for s in sols])
    # 0.005 deg: the thesis prints two decimals.
    assert np.any(np.all(np.abs(degs - THESIS_START_Q_DEG) < 0.005, axis=1)), degs
    chosen = robot.ik(THESIS_START, arm=1, elbow=1, wrist=1, nearest=np.radians(THESIS_START_Q_DEG))[0]
    assert np.allclose(np.degrees(chosen.q), THESIS_START_Q_DEG, atol=0.005)
    assert chosen.flags == (1, 1, 1)


def test_batch_matches_single(robot: armduet.Arm, random_states: dict[str, np.ndarray]) -> None:
    q, qd, qdd = (random_states[k][:50] for k in ("q", "qd", "qdd"))
    fk = robot.fk(q)
    jac = robot.jacobian(q)
    tau = robot.inverse_dynamics(q, qd, qdd)
    mm = robot.mass_matrix(q)
    assert (
        fk.shape == (50, 4, 4) and jac.shape == (50, 6, 6) and tau.shape == (50, 6) and mm.shape == (50, 6, 6)
    )
    for i in range(0, 50, 7):
        # Bitwise equal: the batch runs the same core function per row.
        assert np.array_equal(fk[i], robot.fk(q[i]))
        assert np.array_equal(jac[i], robot.jacobian(q[i]))
        assert np.array_equal(tau[i], robot.inverse_dynamics(q[i], qd[i], qdd[i]))
        assert np.array_equal(mm[i], robot.mass_matrix(q[i]))


def test_ik_round_trip_batch(robot: armduet.Arm, random_states: dict[str, np.ndarray]) -> None:
    q = random_states["q"]
    poses = robot.fk(q)
    branches, flags, found = robot.ik_branches(poses)
    assert found.all()  # the PUMA (no shoulder offset a1) always has all eight branches
    assert branches.shape == (len(q), 8, 6) and flags.shape == (8, 3)
    # Every branch reaches the pose: 1e-10 m (the core tests bound it at 1e-10 too).
    reached = robot.fk(branches.reshape(-1, 6), check_range=False).reshape(len(q), 8, 4, 4)
    assert np.max(np.abs(reached[..., :3, 3] - poses[:, None, :3, 3])) < 1e-10
    assert np.max(np.abs(reached[..., :3, :3] - poses[:, None, :3, :3])) < 1e-10
    # The original q is among the branches once angles are wrapped.
    wrapped = np.angle(np.exp(1j * q))
    diff = np.angle(np.exp(1j * (branches - wrapped[:, None, :])))
    assert np.max(np.min(np.linalg.norm(diff, axis=2), axis=1)) < 1e-7


def test_dynamics_identities(robot: armduet.Arm, random_states: dict[str, np.ndarray]) -> None:
    q, qd, qdd = random_states["q"], random_states["qd"], random_states["qdd"]
    load = armduet.Payload(2.5, com=[0.0, 0.0, 0.05], inertia=np.diag([1e-3, 1e-3, 5e-4]))
    tau = robot.inverse_dynamics(q, qd, qdd, payload=load)
    d = robot.mass_matrix(q, payload=load)
    h = robot.coriolis(q, qd, payload=load)
    c = robot.gravity(q, payload=load)
    # 1e-9 N m: torques are O(100) N m and each term is a few hundred flops.
    assert np.max(np.abs(tau - (np.einsum("nij,nj->ni", d, qdd) + h + c))) < 1e-9
    assert np.max(np.abs(robot.forward_dynamics(q, qd, tau, payload=load) - qdd)) < 1e-8
    assert np.all(np.linalg.eigvalsh(d) > 0)


def test_parameters_are_readable(robot: armduet.Arm) -> None:
    assert robot.dh.shape == (6, 4)
    assert np.allclose(robot.dh[:, 0], [0, 0.432, -0.02032, 0, 0, 0])
    assert np.allclose(robot.dh[:, 2], [0, 0.1485, 0, 0.432, 0, 0.0585])
    assert robot.link_masses[1] == 17.4
    assert robot.link_inertias.shape == (6, 3, 3)
    assert np.allclose(np.degrees(robot.joint_limits[5]), [-268, 268])
    env = robot.torque_envelope
    assert np.allclose(env["peak"], [97.6, 186.4, 89.4, 24.2, 20.1, 21.3])
    assert np.allclose(
        robot.reflected_inertias, np.array(robot.motor_inertias) * np.array(robot.gear_ratios) ** 2
    )


def test_torque_envelope_is_settable() -> None:
    robot = armduet.Puma560()
    robot.set_torque_envelope(np.full(6, 10.0), np.full(6, 20.0), np.full(6, 2.0))
    lo, hi = robot.torque_limits(np.zeros(6), np.full(6, 1.5))
    assert np.allclose(hi, 5.0) and np.allclose(lo, -10.0)
    with pytest.raises(armduet.ParameterError, match=r"stall\[2\]"):
        robot.set_torque_envelope(np.full(6, 10.0), [20, 5, 20, 20, 20, 20], np.full(6, 2.0))


def test_euler_helpers() -> None:
    e = np.array([0.3, -0.2, 1.1])
    r = armduet.rotation_from_euler(e)
    assert np.allclose(armduet.euler_from_rotation(r), e, atol=1e-12)
    m = armduet.euler_rate_map(e)
    assert np.allclose(m @ armduet.angular_velocity_map(e), np.eye(3), atol=1e-14)
    with pytest.raises(armduet.SingularError, match="beta = 90"):
        armduet.euler_rate_map(np.radians([0, 90, 90]))
    assert np.allclose(armduet.euler_deg(THESIS_START), [0, 90, 90], atol=1e-12)


def test_non_contiguous_input_reads_the_same(
    robot: armduet.Arm, random_states: dict[str, np.ndarray]
) -> None:
    q = random_states["q"][:20]
    fortran = np.asfortranarray(q)
    strided = np.repeat(q, 2, axis=0)[::2]
    assert np.array_equal(robot.fk(fortran), robot.fk(q))
    assert np.array_equal(robot.jacobian(strided), robot.jacobian(q))
