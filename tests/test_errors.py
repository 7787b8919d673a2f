"""Bad input gets a typed error that names the problem."""

from __future__ import annotations

import numpy as np
import pytest

import armduet


def test_nan_and_inf_are_named(robot: armduet.Arm) -> None:
    with pytest.raises(armduet.InvalidInputError, match=r"q\[2\] is NaN"):
        robot.fk([0, 0, np.nan, 0, 0, 0])
    batch = np.zeros((4, 6))
    batch[3, 5] = np.inf
    with pytest.raises(armduet.InvalidInputError, match=r"row 3: q\[5\] is inf"):
        robot.jacobian(batch)
    with pytest.raises(armduet.InvalidInputError, match=r"qd\[0\]"):
        robot.inverse_dynamics(np.zeros(6), [np.nan, 0, 0, 0, 0, 0], np.zeros(6))


def test_wrong_shapes(robot: armduet.Arm) -> None:
    with pytest.raises(armduet.InvalidInputError, match=r"shape \[5\]"):
        robot.fk(np.zeros(5))
    with pytest.raises(armduet.InvalidInputError, match="row"):
        robot.inverse_dynamics(np.zeros((3, 6)), np.zeros((2, 6)), np.zeros((3, 6)))
    with pytest.raises(armduet.InvalidInputError, match=r"\(4, 4\)"):
        robot.ik(np.eye(3))
    with pytest.raises(armduet.InvalidInputError, match="cannot read"):
        robot.fk("not a number")


def test_out_of_range_joint_names_joint_value_and_limit(robot: armduet.Arm) -> None:
    q = np.zeros(6)
    q[4] = np.radians(120.0)
    with pytest.raises(
        armduet.JointLimitError,
        match=r"joint 5 position \[rad\] is 2\.094395, outside \[-1\.745329, 1\.745329\]",
    ):
        robot.fk(q)
    # Opting out is explicit.
    assert robot.fk(q, check_range=False).shape == (4, 4)


def test_unreachable_pose_says_how_far(robot: armduet.Arm) -> None:
    pose = armduet.pose_from_euler_deg([1.5, 0.0, 0.0], [0, 0, 0])
    with pytest.raises(armduet.UnreachableError, match=r"beyond the arm's reach, by 0\.\d{6} m"):
        robot.ik(pose)


def test_not_a_rotation(robot: armduet.Arm) -> None:
    pose = np.eye(4)
    pose[0, 0] = 1.1
    with pytest.raises(armduet.InvalidInputError, match="not a rotation"):
        robot.ik(pose)


def test_flags_that_exclude_every_solution(robot: armduet.Arm) -> None:
    pose = armduet.pose_from_euler(armduet.THESIS_START[:3], armduet.THESIS_START[3:])
    with pytest.raises(armduet.NoSolutionError, match=r"arm=-1, elbow=\+1, wrist=\+1"):
        robot.ik(pose, arm=-1, elbow=1, wrist=1)
    with pytest.raises(armduet.InvalidInputError, match="arm must be"):
        robot.ik(pose, arm=2)


def test_bad_payload() -> None:
    with pytest.raises(armduet.ParameterError, match="payload.mass"):
        armduet.Payload(-1.0)
    with pytest.raises(armduet.ParameterError, match="not symmetric"):
        armduet.Payload(1.0, inertia=[[1, 2, 0], [0, 1, 0], [0, 0, 1]])
