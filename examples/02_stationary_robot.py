"""Section 4.2.4 on our numbers: plan robot 1's thesis line around the
stationary robot 2 of `scenarios/stationary_robot.toml` by Measure (1) and
Measure (2), for several allowable deviations, and compare via-point counts
and traveling times. Every path is verified by the planner and by the swept
check against the stationary sphere.

    python examples/02_stationary_robot.py
"""

from __future__ import annotations

from armduet import workcell


def main() -> None:
    cell = workcell.load_scenario(workcell.scenario_path("stationary_robot"))
    r1, r2 = cell.robot("robot1"), cell.robot("robot2")
    obstacle = r2.placement.to_world(r2.moves[0].start[:3])[0]
    print(
        f"{'measure':>8} {'allowable (mm)':>15} {'via points':>11} {'time (s)':>9} {'verified':>9} {'swept margin (mm)':>18}"
    )
    for allowable in (0.005, 0.002, 0.001):
        for measure in ("curve", "path"):
            res = workcell.avoid_stationary(
                r1, r1.moves[0], obstacle, r2.sphere_radius, measure=measure, allowable=allowable
            )
            print(
                f"{measure:>8} {allowable * 1e3:15.1f} {res['via_count']:11d} {res['traveling_time_s']:9.2f} "
                f"{'yes' if res['verified'] else 'NO':>9} {res['swept']['min_margin'] * 1e3:18.3f}"
            )


if __name__ == "__main__":
    main()
