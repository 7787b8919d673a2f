"""``armduet simulate``: execute a scenario's plans on MuJoCo under the controllers."""

from __future__ import annotations

import argparse
from typing import Any

from armduet import inputs
from armduet.cli.common import PAYLOAD, number


def add(sub: Any) -> None:
    sim = sub.add_parser(
        "simulate",
        help="execute a scenario's plans on MuJoCo with the adaptive controller and/or the baselines",
        description=(
            "Plans every robot of SCENARIO.toml, then runs all robots at once on one MuJoCo world, each "
            "with its own controller called every servo period on measured q, qd. Each hand picks up "
            "--payload kg at --pick-time s, which no controller is told of. If the plans' wrist spheres "
            "collide, the robots are coordinated first (as armduet plan does). Writes tracking_<controller>.csv, "
            "summary.json (errors, torque use, sphere clearances, planned and executed for every pair; for a "
            "whole-arm cell the executed whole-arm clearance per robot pair and robot-obstacle pair and each "
            "robot's link tracking error) and figures (errors, torques, estimates). Exits 1 when an executed "
            "whole-arm clearance of the adaptive controller is negative; the baselines' are reported, not judged."
        ),
    )
    sim.add_argument("scenario", help="scenario TOML file, or a built-in name (e.g. two_pumas_apart)")
    sim.add_argument("--out", default="simulate_out", help="output folder (default simulate_out)")
    sim.add_argument(
        "--controller",
        choices=["adaptive", "feedforward", "pd", "computed_torque", "all"],
        default="all",
        help="controller(s) to run (default all)",
    )
    sim.add_argument(
        "--payload", type=PAYLOAD, default=2.5, metavar="KG", help="payload picked up, unknown (default 2.5)"
    )
    sim.add_argument(
        "--pick-time",
        type=number("s", 0.0, inputs.MAX_TIME_S),
        default=0.0,
        metavar="S",
        help="time of the pick-up (default 0)",
    )
    sim.add_argument(
        "--noise",
        type=number("", 0.0, inputs.MAX_NOISE),
        nargs=2,
        default=(0.0, 0.0),
        metavar=("Q_RAD", "QD_RAD_S"),
        help="standard deviations of the joint position and velocity sensor noise (default 0 0)",
    )
    sim.add_argument("--no-plots", action="store_true", help="skip the figures")
    sim.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from armduet import control, outputs

    kinds = list(control.CONTROLLERS) if args.controller == "all" else [args.controller]
    # Staged, and moved into --out only when everything was written (armduet.outputs).
    with outputs.transaction() as tx:
        out = tx.folder(args.out, "--out folder")
        _, sims, info = control.run_scenario(
            args.scenario,
            kinds,
            payload_kg=args.payload,
            pick_time=args.pick_time,
            noise_q=args.noise[0],
            noise_qd=args.noise[1],
        )
        files = control.write_outputs(sims, str(out), info, plots=not args.no_plots)
    if "resolution" in info:
        r = info["resolution"]
        if r.get("order") and len(r["order"]) > 2:
            print(
                f"robots coordinated first: order {' > '.join(r['order'])}, makespan {r['makespan_s']:.2f} s"
            )
        else:
            print(f"conflict resolved first: {r['yielding']} yields by {r['strategy']} (case {r['case']})")
    print("\n".join(control.describe_runs(sims) + control.ratio_lines(sims)))
    failed = []
    judged = [k for k in info.get("whole_arm_clearance", {}) if k in control.JUDGED_CONTROLLERS]
    for kind, wa in info.get("whole_arm_clearance", {}).items():
        role = "judged" if kind in control.JUDGED_CONTROLLERS else "reported"
        for e in wa["pairs"]:
            print(
                f"{kind:16s} whole-arm clearance {e['robots'][0]}-{e['robots'][1]}: executed "
                f"{e['min_distance_m'] * 1e3:.2f} mm ({e['closest'][0]} - {e['closest'][1]}) at "
                f"{e['time_s']:.2f} s [{role}]"
            )
        for e in wa["obstacles"]:
            print(
                f"{kind:16s} whole-arm clearance {e['robot']}-{e['obstacle']}: executed "
                f"{e['min_distance_m'] * 1e3:.2f} mm ({e['closest_part']}) at {e['time_s']:.2f} s [{role}]"
            )
        errs = ", ".join(f"{n} {v * 1e3:.3f} mm" for n, v in wa["link_tracking_error_m"].items())
        print(f"{kind:16s} link tracking error (largest capsule end displacement): {errs}")
        if role == "judged" and wa["negative"]:
            failed.append(kind)
    print(f"wrote {len(files)} files to {args.out}")
    if "whole_arm_clearance" in info:
        others = [k for k in info["whole_arm_clearance"] if k not in judged]
        print(
            f"judged: {', '.join(judged) or 'none'} (exit 1 if an executed whole-arm clearance is negative; the "
            f"required clearance is derived from the adaptive controller's tracking)"
            + (f"; reported only: {', '.join(others)}" if others else "")
        )
    if failed:
        print(
            f"FAILED: an executed whole-arm clearance of {', '.join(failed)} is negative (parts overlapped)"
        )
        return 1
    return 0
