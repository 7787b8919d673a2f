"""Section 6.4 of the thesis reproduced: time scheduling of the thesis line
against the assumed collision box (traveled lengths 4.9-10.8 cm during
0.42-0.74 s), by pure delay and by Procedure TS (speed reduction), with our
figures beside the thesis's.

    python examples/04_section_6_4.py [OUT_DIR]

The thesis's times exclude the relaxation (1.66 s without, Section 6.1.1);
ours end exactly at rest on the final pose (the `stop` relaxation), so both
are printed: with it, and without its periods.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from armduet import plots, resolve, workcell

THESIS = {"k_1": 0.60, "delay": 0.14, "delay_arrival": 1.80, "ts_arrival": 1.97, "original": 1.66}


def relaxation_periods(traj) -> int:
    return int(np.count_nonzero(np.array(traj.phase) == "relaxation"))


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("section_6_4_out")
    cell = workcell.load_scenario(workcell.builtin_scenarios()["section_6_4"])
    res = resolve.resolve(cell)
    d = res.decision
    orig = res.original["robot2"].trajectories[0]
    by = {a.strategy: a for a in d.alternatives}
    delay, ts = by["delay_at_start"], by["speed_reduction_1"]
    T = cell.period
    w = d.window
    k1 = w["t_end"] - d.window_delay
    print(
        f"Box: {w['length_start'] * 100:.1f}-{w['length_end'] * 100:.1f} cm during {w['t_start']:.2f}-{w['t_end']:.2f} s"
    )
    print(f"{'quantity':46s} {'ours':>8s} {'ours w/o relax.':>16s} {'thesis':>8s}")
    rows = [
        (
            "original arrival (s)",
            orig.duration,
            orig.duration - relaxation_periods(orig) * T,
            THESIS["original"],
        ),
        ("k_1: last instant short of l_s (s)", k1, k1, THESIS["k_1"]),
        ("required delay k_e - k_1 (s)", d.window_delay, d.window_delay, THESIS["delay"]),
        (
            "arrival by pure delay (s)",
            delay.arrival,
            delay.arrival - relaxation_periods(delay.trajectory) * T,
            THESIS["delay_arrival"],
        ),
        (
            "arrival by speed reduction, Procedure TS (s)",
            ts.arrival,
            ts.arrival - relaxation_periods(ts.trajectory) * T,
            THESIS["ts_arrival"],
        ),
    ]
    for name, ours, bare, thesis in rows:
        print(f"{name:46s} {ours:8.2f} {bare:16.2f} {thesis:8.2f}")
    t = ts.trajectory.t
    inside = (
        (t >= w["t_start"])
        & (t <= w["t_end"])
        & (ts.trajectory.length >= w["length_start"])
        & (ts.trajectory.length <= w["length_end"])
    )
    print(
        f"TS curve inside the box at {int(inside.sum())} servo instants; TS verified: {ts.verified}; "
        f"delay verified: {delay.verified}"
    )
    print(
        f"conclusion (1) of Section 6.4: pure delay arrives {'earlier' if delay.arrival < ts.arrival else 'LATER'} "
        f"than speed reduction on l_s ({delay.arrival:.2f} s vs {ts.arrival:.2f} s), as eq. (4.34) says"
    )
    # Conclusion (2), on our curves (Fig. 6.38): a region that the TS curve
    # avoids but the original crosses. For a band of lengths [lo, hi], the
    # box runs from when the original enters the band until just before the
    # TS curve reaches it. Pure delay of the original must clear the box.
    extra = ts.arrival - orig.duration
    print(f"conclusion (2): regions the TS curve avoids; TS arrives {extra:.2f} s after the original")
    verdicts = []
    for label, lo, hi in (("C", 0.0669, 0.0911), ("D", 0.1329, 0.1532)):
        t_orig = float(orig.t[np.argmax(orig.length >= lo)])
        t_ts = float(ts.trajectory.t[np.argmax(ts.trajectory.length >= lo)])
        box = (t_orig, t_ts - T, lo, hi)
        sub = workcell.Workcell(
            cell.robots, cell.period, cell.name, workcell.ResolveSettings(windows=[box], max_segments=1)
        )
        alt = {a.strategy: a for a in resolve.resolve(sub, res.original).decision.alternatives}[
            "delay_at_start"
        ]
        better = "delay" if alt.arrival < ts.arrival else "speed reduction"
        verdicts.append(better)
        print(
            f"  region {label}: lengths {lo * 100:.2f}-{hi * 100:.2f} cm during {box[0]:.2f}-{box[1]:.2f} s; pure delay "
            f"{alt.start_delay:.2f} s arrives {alt.arrival:.2f} s, TS {ts.arrival:.2f} s: {better} is earlier"
        )
    print(
        f"  thesis: region C by delay 1.93 s < TS 1.97 s; region D by delay 2.03 s > TS 1.97 s; "
        f"ours: C {verdicts[0]}, D {verdicts[1]}"
    )
    # Fig. 6.30 in our numbers: the box and both curves.
    plt = plots.pyplot()
    from matplotlib.patches import Rectangle

    fig, ax = plt.subplots(figsize=(7, 4.5))
    ax.add_patch(
        Rectangle(
            (w["t_start"], w["length_start"] * 100),
            w["t_end"] - w["t_start"],
            (w["length_end"] - w["length_start"]) * 100,
            fill=True,
            alpha=0.25,
            color="C3",
            label="assumed box",
        )
    )
    ax.plot(orig.t, orig.length * 100, label="original (OM)")
    ax.plot(
        delay.start_time + delay.trajectory.t,
        delay.trajectory.length * 100,
        label=f"pure delay {delay.start_delay:.2f} s (OM1)",
    )
    ax.plot(ts.trajectory.t, ts.trajectory.length * 100, label="Procedure TS, l_s split once")
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title("Section 6.4: time scheduling against the assumed collision box")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    out.mkdir(parents=True, exist_ok=True)
    paths = plots.save_figure(fig, out, "section_6_4_collision_map")
    print(f"wrote {', '.join(str(p) for p in paths)}")
    return 0 if (delay.verified and ts.verified and not inside.any()) else 1


if __name__ == "__main__":
    raise SystemExit(main())
