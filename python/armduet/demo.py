"""``armduet demo``: the built-in thesis scenario, end to end.

1. The robot model at the thesis start pose: every inverse-kinematics solution
   with its flags, the Jacobian's condition number and the gravity torques.
2. The thesis line (Table 6.1) planned by both methods at T = 10 ms, each
   verified independently; trajectory files, summaries and Figs. 6.1-6.7.
3. The built-in two-robot cell (``scenarios/two_pumas_table.toml``): both
   robots planned, their wrist-sphere conflict detected, the collision map
   (Section 4.3.3), the conflict resolved (Section 4.4) and the result
   verified again (verifier and swept check).
4. Both robots executing the resolved plans on the MuJoCo plant under the
   adaptive controller of Chapter 5 and under computed torque, each hand
   picking up 2.5 kg the controllers are not told of; hand errors and the
   wrist-sphere clearance during execution.
5. The report: one self-contained HTML file with the figures, the thesis's
   tables beside ours and the 3D view.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

import armduet
from armduet import _core


def _model(robot: armduet.Arm, pose_m_deg: Sequence[float], payload_kg: float) -> None:
    pose = armduet.pose_from_euler_deg(pose_m_deg[:3], pose_m_deg[3:])
    payload = armduet.Payload(payload_kg) if payload_kg > 0 else None
    x, y, z, a, b, g = pose_m_deg
    print(
        f"1. {robot.name} model at p = ({x}, {y}, {z}) m, (alpha, beta, gamma) = ({a}, {b}, {g}) deg"
        + (f", payload {payload_kg} kg" if payload else "")
    )
    solutions = robot.ik(pose)
    print(f"   {len(solutions)} in-range inverse-kinematics solution(s) (joint angles in deg):")
    header = "   ARM ELBOW WRIST" + "".join(f"{'q' + str(i + 1):>9}" for i in range(6))
    print(
        header
        + "   cond(J)"
        + "".join(f"{'c' + str(i + 1):>9}" for i in range(6))
        + "  (gravity torques, N m)"
    )
    for s in solutions:
        cond = _core.jacobian_condition(robot.jacobian(s.q))
        c = robot.gravity(s.q, payload=payload)
        c = np.where(np.abs(c) < 5e-4, 0.0, c)  # print no "-0.000"
        print(
            f"   {s.arm:+3d} {s.elbow:+5d} {s.wrist:+5d}"
            + "".join(f"{v:9.2f}" for v in np.degrees(s.q))
            + f"{cond:10.2f}"
            + "".join(f"{v:9.3f}" for v in c)
        )


def _lines(robot: armduet.Arm, start: Sequence[float], out: Path) -> None:
    from armduet import outputs, plots

    s_rad = np.concatenate([start[:3], np.radians(start[3:])])
    e_rad = armduet.THESIS_END
    print("2. The thesis line, T = 10 ms, bounds of Table 6.2, torque bounds off:")
    for method in ("optimal", "thesis"):
        traj = armduet.plan_line(robot, s_rad, e_rad, period=0.01, method=method)
        s = traj.summary()
        ver = s["verification"]
        print(
            f"   {method:8s} {s['set_points']:4d} set points, {s['duration_s']:.2f} s, break points {s['break_points']}, "
            f"relaxation points {s['relaxation_points']}, verified {'yes' if ver['passed'] else 'NO'}, "
            f"max distance from the line {ver['max_line_deviation_m']:.1e} m, {s['compute_time_s'] * 1e3:.0f} ms"
        )
        traj.to_csv(out / f"line_{method}.csv")
        outputs.write_json(out / f"line_{method}_summary.json", s)
        plots.joint_figures(traj, out / f"figures_{method}")


def _two_robots(out: Path) -> tuple[Any, Any]:
    from armduet import outputs, plots, resolve, scenario, workcell

    cell = scenario.load_scenario(scenario.scenario_path("two_pumas_table"))
    plans = cell.plan_all()
    a, b = plans["robot1"], plans["robot2"]
    det = workcell.detect(a, b)
    cmap = workcell.collision_map(a, b)
    curve = workcell.curve_on_grid(a, b)
    verified = all(t.summary()["verification"]["passed"] for plan in (a, b) for t in plan.trajectories)
    print(
        f"3. {cell.name}: robot1 {a.end - a.start:.2f} s, robot2 {b.end - b.start:.2f} s "
        f"(both verified: {'yes' if verified else 'NO'})"
    )
    if det["collides"]:
        print(
            f"   their wrist spheres collide from t = {det['first_collision_time']:.2f} s to "
            f"{det['last_collision_time']:.2f} s (minimum margin {det['min_margin'] * 1e3:.0f} mm)"
        )
    for i, (ks, ke, ls, le) in enumerate(np.asarray(cmap.windows)):
        print(
            f"   collision map region {i + 1}: window k_s = {int(ks)}, k_e = {int(ke)}, "
            f"l_s = {ls * 100:.1f} cm, l_e = {le * 100:.1f} cm"
        )
    outputs.write_json(
        out / "map.json",
        {
            "workcell": cell.describe(),
            "map": cmap.to_dict(),
            "curve_m": curve,
            "curve_check": cmap.check_curve(curve),
        },
    )
    plots.collision_map_figure(
        cmap,
        cell.period,
        out,
        curve=curve,
        name="map",
        title="Collision map: robot1 against the path of robot2",
    )
    res = resolve.resolve(cell, plans)
    res.write(out / "plan")
    print("   " + res.account().replace("\n", "\n   "))
    return cell, res


def _control(res: Any, out: Path) -> list[Any]:
    from armduet import control

    plans = control.plans_from_workcell(res.final)
    sims = [control.simulate(plans, kind, payload_kg=2.5) for kind in ("adaptive", "computed_torque")]
    control.write_outputs(
        sims, str(out / "control"), {"scenario": "two_pumas_table (resolved)", "payload_kg": 2.5}
    )
    print(
        "4. Executing the resolved plans on MuJoCo (T = 10 ms), 2.5 kg picked up at the start, unknown to the controllers:"
    )
    print("   " + "\n   ".join(control.describe_runs(sims) + control.ratio_lines(sims)))
    return sims


def _report(cell: Any, res: Any, sims: list[Any], out: Path) -> Path:
    from armduet.report import sections, write_scenario_report

    d = res.decision

    def extend(rep: Any) -> None:
        sections.add_resolution(rep, res)
        if sims:
            from armduet import control, control_plots

            rep.add_section(
                "Execution under control (Chapter 5)",
                "The resolved plans executed on the MuJoCo plant, each hand picking up 2.5 kg at the start "
                "that the controllers are not told of.",
            )
            rows = []
            for s in sims:
                for r in s.robots:
                    rows.append(
                        [
                            s.controller,
                            r.name,
                            r.position_error.max() * 1e3,
                            r.rms_position_error * 1e3,
                            np.degrees(r.orientation_error.max()),
                        ]
                    )
            rep.add_table(
                "Hand tracking errors",
                ["controller", "robot", "max position (mm)", "RMS position (mm)", "max orientation (deg)"],
                rows,
                formats=[None, None, ".3f", ".3f", ".4f"],
            )
            ratios = control.baseline_ratios(sims)
            if ratios:
                rep.add_table(
                    "The adaptive controller against the tuned baseline",
                    [
                        "baseline",
                        "robot",
                        "tuned omega (rad/s)",
                        "baseline RMS (mm)",
                        "adaptive RMS (mm)",
                        "ratio",
                    ],
                    [
                        [
                            r["baseline"],
                            r["robot"],
                            r["omega"],
                            r["baseline_rms_mm"],
                            r["adaptive_rms_mm"],
                            r["ratio"],
                        ]
                        for r in ratios
                    ],
                    formats=[None, None, ".1f", ".3f", ".3f", ".1f"],
                    note="The baseline's gain is the fastest-decaying stable one at the servo period on the nominal "
                    "model (armduet._core.tune_baseline_gain); ratio: its RMS hand position error over the "
                    "adaptive controller's.",
                )
            for p in control_plots.tracking_figures(sims, out / "control"):
                if p.suffix == ".svg" and p.stem.startswith("errors_"):
                    rep.add_figure(p, f"Hand errors over time: {p.stem[len('errors_') :]}")

    return write_scenario_report(
        cell,
        out,
        resolved=res.final if res.solved else None,
        resolved_note=f"The plans after conflict resolution: {d.yielding} yields (case {d.case})."
        if d is not None
        else "",
        hook=extend,
        quiet=True,
    )


def run(pose_m_deg: Sequence[float], payload_kg: float = 0.0, out_dir: str | Path = "armduet_demo") -> int:
    """Runs the demo and writes its files to ``out_dir``: staged, and moved
    there only when everything succeeded (:func:`armduet.outputs.transaction`)."""
    from armduet import outputs

    with outputs.transaction() as tx:
        out = tx.folder(out_dir, "demo output folder")
        robot = armduet.arm("puma560")
        print(f"armduet {armduet.__version__}: the thesis scenario")
        _model(robot, pose_m_deg, payload_kg)
        _lines(robot, pose_m_deg, out)
        cell, res = _two_robots(out)
        sims = _control(res, out) if res.solved else []
        report = _report(cell, res, sims, out)
        final = tx.final(report)
    print(f"5. Report: {final} (self-contained; open it in a browser)")
    print(f"wrote trajectories, decisions, tracking data and figures to {Path(out_dir).resolve()}")
    return 0 if res.solved and res.check["passed"] else 1
