"""armduet.Placement, the one placed-robot type: its frame arithmetic against
independent formulas, its immutability and input checks, and the workcell's
robots, the controllers' plans and the MuJoCo plant's arms holding the same
placement."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import armduet
from armduet.control import ArmPlan, plans_from_workcell
from armduet.mujoco_plant import ArmSpec, MujocoPlant, arm_mjcf
from armduet.workcell import load_scenario

RNG_SEED = 17


def _rz_ry_rx(alpha: float, beta: float, gamma: float) -> np.ndarray:
    """R = Rz(gamma) Ry(beta) Rx(alpha), eq. (2.2), written out independently."""
    ca, sa, cb, sb, cg, sg = (f(v) for v in (alpha, beta, gamma) for f in (math.cos, math.sin))
    rx = np.array([[1, 0, 0], [0, ca, -sa], [0, sa, ca]])
    ry = np.array([[cb, 0, sb], [0, 1, 0], [-sb, 0, cb]])
    rz = np.array([[cg, -sg, 0], [sg, cg, 0], [0, 0, 1]])
    return rz @ ry @ rx


def test_frames_match_the_written_out_rotation_and_round_trip() -> None:
    rng = np.random.default_rng(RNG_SEED)
    arm = armduet.arm("ur5e")
    for _ in range(50):
        position, euler = rng.uniform(-2, 2, 3), rng.uniform(-math.pi, math.pi, 3)
        p = armduet.Placement("r", arm, position, euler)
        # 1e-15: two products of three rotations of unit-size entries differ by a few roundings.
        np.testing.assert_allclose(p.base_rotation, _rz_ry_rx(*euler), rtol=0, atol=1e-15)
        m = p.base_matrix
        assert m.shape == (4, 4) and np.array_equal(m[3], [0, 0, 0, 1])
        points = rng.uniform(-1, 1, (20, 3))
        world = p.to_world(points)
        np.testing.assert_array_equal(world, points @ p.base_rotation.T + position)
        # 1e-14 m: a rotation and its transpose applied to points within 2 m of the origin.
        np.testing.assert_allclose(p.to_base(world), points, rtol=0, atol=1e-14)
        np.testing.assert_allclose((m @ np.append(points[0], 1.0))[:3], world[0], rtol=0, atol=1e-15)
    assert armduet.Placement("r", arm).to_world([0.1, 0.2, 0.3]).shape == (1, 3)


def test_yaw_is_the_z_turn_and_a_tilted_base_is_refused() -> None:
    arm = armduet.Puma560()
    assert armduet.Placement("r", arm, base_euler=[0, 0, 1.25]).yaw == 1.25
    tilted = armduet.Placement("tilted", arm, base_euler=[0, math.radians(10), 0])
    with pytest.raises(armduet.ParameterError, match=r"robot tilted: only bases turned about z.*10\.0"):
        _ = tilted.yaw
    with pytest.raises(armduet.ParameterError, match="tilted"):
        ArmPlan(tilted, np.zeros((2, 6)), 0.01)
    with pytest.raises(armduet.ParameterError, match="tilted"):
        ArmSpec(tilted)


def test_frozen_read_only_and_checked() -> None:
    arm = armduet.Puma560()
    position = np.array([0.0, 1.1, 0.0])
    p = armduet.Placement("r", arm, position, [0, 0, math.pi])
    position[1] = 5.0  # the placement holds its own copy
    assert p.base_position[1] == 1.1
    with pytest.raises(dataclasses.FrozenInstanceError):
        p.name = "s"  # type: ignore[misc]
    for a in (p.base_position, p.base_euler, p.base_rotation):
        with pytest.raises(ValueError, match="read-only"):
            a[0] = 1.0
    assert p == armduet.Placement("r", arm, [0.0, 1.1, 0.0], [0, 0, math.pi])
    assert p != armduet.Placement("r", arm, [0.0, 1.2, 0.0], [0, 0, math.pi])
    assert len({p, armduet.Placement("r", arm, [0.0, 1.1, 0.0], [0, 0, math.pi])}) == 1
    with pytest.raises(armduet.InvalidInputError, match=r"placement r: base_position \(m\)\[1\] is nan"):
        armduet.Placement("r", arm, [0, float("nan"), 0])
    with pytest.raises(armduet.InvalidInputError, match="base_euler.*3 entries"):
        armduet.Placement("r", arm, base_euler=[0, 0])
    with pytest.raises(armduet.InvalidInputError, match="armduet.Arm"):
        armduet.Placement("r", "puma560")  # type: ignore[arg-type]
    assert p.describe() == {
        "name": "r",
        "model": "puma560",
        "base_position_m": [0.0, 1.1, 0.0],
        "base_euler_deg": [0.0, 0.0, 180.0],
    }


def test_the_robot_its_plan_and_its_mujoco_arm_hold_one_placement() -> None:
    cell = load_scenario(armduet.workcell.builtin_scenarios()["two_pumas_table"])
    robot = cell.robot("robot2")
    plans = plans_from_workcell(cell.plan_all())
    plan = next(p for p in plans if p.name == "robot2")
    assert plan.placement is robot.placement
    assert robot.describe()["base_position_m"] == [0.0, 1.1, 0.0]
    spec = ArmSpec(plan.placement)
    xml = arm_mjcf(spec)
    # The MuJoCo base body: the placement's position and its yaw as a quaternion about z.
    half = plan.placement.yaw / 2
    assert f'quat="{math.cos(half):.17g} 0 0 {math.sin(half):.17g}"' in xml
    plant = MujocoPlant(None, [ArmSpec(p.placement) for p in plans])
    base = plant.model.body("robot2_base")
    np.testing.assert_array_equal(base.pos, robot.placement.base_position)
