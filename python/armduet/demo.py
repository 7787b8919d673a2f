"""``armduet demo``: the built-in thesis scenario.

Until the planner lands this is the robot-model demo of the thesis start
pose: every inverse-kinematics solution with its flags, the Jacobian's
condition number at each, and the gravity torques.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

import armduet


def run(pose_m_deg: Sequence[float], payload_kg: float = 0.0) -> int:
    """Prints the model demo for a pose given as (x, y, z) m and (alpha, beta, gamma) deg."""
    robot = armduet.Puma560()
    pose = armduet.pose_from_euler_deg(pose_m_deg[:3], pose_m_deg[3:])
    payload = armduet.Payload(payload_kg) if payload_kg > 0 else None
    print(f"armduet {armduet.__version__}: {robot.name} model demo")
    x, y, z, a, b, g = pose_m_deg
    print(f"hand pose: p = ({x}, {y}, {z}) m, (alpha, beta, gamma) = ({a}, {b}, {g}) deg")
    if payload is not None:
        print(f"payload: {payload_kg} kg at the hand origin")
    solutions = robot.ik(pose)
    print(f"{len(solutions)} in-range inverse-kinematics solution(s) (joint angles in deg):")
    header = "  ARM ELBOW WRIST" + "".join(f"{'q' + str(i + 1):>9}" for i in range(6))
    print(header + "   cond(J)" + "".join(f"{'c' + str(i + 1):>9}" for i in range(6)) + "  (gravity torques, N m)")
    for s in solutions:
        cond = np.linalg.cond(robot.jacobian(s.q))
        c = robot.gravity(s.q, payload=payload)
        c = np.where(np.abs(c) < 5e-4, 0.0, c)  # print no "-0.000"
        print(
            f"  {s.arm:+3d} {s.elbow:+5d} {s.wrist:+5d}"
            + "".join(f"{v:9.2f}" for v in np.degrees(s.q))
            + f"{cond:10.2f}"
            + "".join(f"{v:9.3f}" for v in c)
        )
    return 0
