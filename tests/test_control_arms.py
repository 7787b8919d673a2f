"""The adaptive controller on every built-in arm (MuJoCo plant, unknown 2 kg
payload), along a move that turns joint 1 by 90 deg
(:func:`armduet.control.turn_plan`): the regression that made the KR6 of
``ur5e_kr6_table`` miss by 20 mm, the input matrix G(0) of eq. (5.34) held
while the arm turned, cannot come back silently. About 1.5 s of CPU in all.
"""

from __future__ import annotations

import numpy as np
import pytest

import armduet
from armduet.control import simulate, turn_plan


def _run(name: str, **options: object) -> dict:
    robot = armduet.arm(name)
    plan = turn_plan(robot, 90.0)
    # The move really turns joint 1 by 90 deg (same branch, the short way).
    assert abs(np.degrees(abs(plan.q[-1, 0] - plan.q[0, 0])) - 90.0) < 1.0, name
    sim = simulate([plan], "adaptive", payload_kg=2.0, options=options or None, robot=robot)
    return sim.robots[0].metrics()


@pytest.mark.parametrize("name", armduet.arm_names())
def test_adaptive_control_of_every_arm_stays_within_a_millimetre_through_a_90_degree_turn(name: str) -> None:
    m = _run(name)
    # The position target, 1 mm (observed 0.03 to 0.50 mm; UR5e the largest).
    assert m["max_position_error_mm"] <= 1.0, (name, m)
    # Orientation: the first periods after the unknown 2 kg is felt dominate
    # (UR5e 0.14 deg at t = 0.03 s, the others <= 0.095 deg; later <= 0.005 deg).
    # 0.2 deg keeps that start-up transient inside and fails on any instability
    # (the stale G(0) gives 2.8 to 179 deg).
    assert m["max_orientation_error_deg"] <= 0.2, (name, m)
    assert m["saturated_periods"] == 0, (name, m)


@pytest.mark.parametrize("name", ["kuka_kr6_r900", "ur5e"])
def test_a_held_input_matrix_loses_the_arm_through_the_same_turn(name: str) -> None:
    # The thesis's form (G identified from G(0), not scheduled by J D^-1)
    # on the same move: KR6 1291 mm, UR5e 22 mm; what the test above guards.
    m = _run(name, schedule_input=False)
    assert m["max_position_error_mm"] > 10.0, (name, m)
