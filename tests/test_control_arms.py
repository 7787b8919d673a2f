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
from armduet import _core
from armduet.control import simulate, turn_plan
from armduet.mujoco_plant import ArmSpec, core_payload


def _run(name: str, **options: object) -> dict:
    robot = armduet.arm(name)
    plan = turn_plan(robot, 90.0)
    # The move really turns joint 1 by 90 deg (same branch, the short way).
    assert abs(np.degrees(abs(plan.q[-1, 0] - plan.q[0, 0])) - 90.0) < 1.0, name
    sim = simulate([plan], "adaptive", payload_kg=2.0, options=options or None)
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
    # on the same move: what the test above guards. The KR6 is lost (1,073 to
    # 1,286 mm for payloads of 1.99 to 2.01 kg); the UR5e's error is chaotic
    # in the last bits of the model: 5.2 to 21.3 mm over 13 payloads from 1.9
    # to 2.1 kg (22 mm, then 8.3 mm at 2 kg after a change of the model's
    # rounding), always with 93 to 153 saturated periods. So: at least 3x the
    # 1 mm target and saturated drives, which the scheduled controller never has.
    m = _run(name, schedule_input=False)
    assert m["max_position_error_mm"] > 3.0, (name, m)
    assert m["saturated_periods"] > 0, (name, m)


def _linearisation(robot, ref, k, payload=None, schedule=False):
    """F, G of eq. (5.34) at set point k (the core's own, read from a fresh
    controller's estimates after one step), of the arm holding ``payload``."""
    c = _core.Controller(
        "adaptive",
        0.01,
        robot,
        payload,
        adapt=False,
        gain_model="believed" if payload is not None else "unloaded",
        schedule_input=schedule,
    )
    q, qd, qdd = ref[0][k], ref[1][k], ref[2][k]
    c.step(q, qd, qdd, q, qd)
    f, g, _ = c.estimates()
    return np.asarray(f), np.asarray(g)


def test_the_cause_a_held_input_matrix_turns_away_from_the_plants():
    # Linear analysis of the one-step law along the KR6's 90 deg turn, no
    # simulation: the plant's F_k, G_k (2 kg held) closed by the law's gain
    # K = (G^T Q G + R)^-1 G^T Q F. With G(0) held, pinv(G(0)) G_k gains
    # eigenvalues of argument about the joint-1 turn and the loop's spectral
    # radius passes 1 (observed 0.753 at the start, 2.54 at the end); with
    # G(k) = G_w(0) M(k) and F(0) held it stays at the start's value
    # (observed 0.7527 at the end).
    robot = armduet.arm("kuka_kr6_r900")
    plan = turn_plan(robot, 90.0)
    ref = _core.control_reference(plan.q, 0.01)
    payload = core_payload(2.0, ArmSpec(armduet.Placement("a", robot)))
    weights = np.diag([4 / 0.01**2] * 6 + [1.0] * 6)

    def input_map(k):
        # M = J D^-1 of the unloaded model at set point k.
        j = np.asarray(robot.jacobian(ref[0][k], check_range=False))
        return j @ np.linalg.inv(np.asarray(robot.mass_matrix(ref[0][k], check_range=False)))

    def gain(f, g):
        return np.linalg.solve(g.T @ weights @ g + 1e-9 * np.eye(6), g.T @ weights @ f)

    f0, g0 = _linearisation(robot, ref, 0)
    held = gain(f0, g0)
    # G_w(0) M(0) is G(0) itself: eq. (5.34)'s G is linear in B = [0; M]
    # (1e-12 relative: rounding of the two products).
    _, g_sched = _linearisation(robot, ref, 0, schedule=True)
    assert np.abs(g_sched - g0).max() < 1e-12 * np.abs(g0).max()
    radius = {}
    for k in (0, len(plan.q) - 1):
        fk, gk = _linearisation(robot, ref, k, payload)
        # The scheduled model at k: F(0) held, G = G_w(0) M(k) = G(0) M(0)^-1 M(k).
        scheduled = gain(f0, g_sched @ np.linalg.inv(input_map(0)) @ input_map(k))
        radius[k] = (
            max(abs(np.linalg.eigvals(fk - gk @ held))),
            max(abs(np.linalg.eigvals(fk - gk @ scheduled))),
        )
        turn = np.degrees(np.max(np.abs(np.angle(np.linalg.eigvals(np.linalg.pinv(g0) @ gk)))))
        assert abs(turn - np.degrees(abs(ref[0][k][0] - ref[0][0][0]))) < 5.0, (k, turn)
    end = len(plan.q) - 1
    assert radius[0][0] < 0.8 and radius[0][1] < 0.8, radius
    # Held G(0): unstable at the end of the turn; scheduled: as at the start (1e-2).
    assert radius[end][0] > 1.2, radius
    assert abs(radius[end][1] - radius[0][1]) < 1e-2, radius
