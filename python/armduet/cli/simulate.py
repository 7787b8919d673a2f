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
            "summary.json (errors, torque use, sphere clearances, planned and executed for every pair) and "
            "figures (errors, torques, estimates)."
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
    failed = False
    for kind, wa in info.get("whole_arm_clearance", {}).items():
        for e in wa["pairs"]:
            print(
                f"{kind:16s} whole-arm clearance {e['robots'][0]}-{e['robots'][1]}: executed "
                f"{e['min_distance_m'] * 1e3:.2f} mm ({e['closest'][0]} - {e['closest'][1]}) at {e['time_s']:.2f} s"
            )
        for e in wa["obstacles"]:
            print(
                f"{kind:16s} whole-arm clearance {e['robot']}-{e['obstacle']}: executed "
                f"{e['min_distance_m'] * 1e3:.2f} mm ({e['closest_part']}) at {e['time_s']:.2f} s"
            )
        failed = failed or bool(wa["negative"])
    print(f"wrote {len(files)} files to {args.out}")
    if failed:
        print("FAILED: an executed whole-arm clearance is negative (parts overlapped)")
        return 1
    return 0
