"""Section 6.4: time scheduling, Procedure TS and conclusion (2) (Table 6.7, Figures 6.29-6.38)."""

from __future__ import annotations

from typing import Any

import numpy as np

from armduet.report import sections
from armduet.report import thesis_values as TV
from armduet.report.builder import Report
from armduet.thesis.common import add_numbered_figure, joint_set, path_figure, pyplot, why_ours_differ


def section_6_4(rep: Report, ctx: dict[str, Any]) -> None:
    r = ctx["schedule"]
    orig, delay, ts, T = r["orig"], r["delay"], r["ts"], r["period"]
    w = r["window"]
    tv = TV.SECTION_6_4
    rep.add_section(
        "6.4 Time scheduling of a straight line trajectory (Table 6.7, Figures 6.29-6.38)",
        "The thesis line (thesis method, thesis branch, T = 10 ms) against the thesis's assumed collision box: "
        "traveled lengths 4.9-10.8 cm during 0.42-0.74 s (the box came from no second robot). Our conflict "
        "resolution plans the pure delay at the start (OM1) and Procedure TS (speed reduction by segmenting l_s), "
        "each verified; the TS curve is tested at every servo instant against the box (step TS4). The thesis's "
        "times exclude the relaxation; ours end exactly at rest, so both are given.",
    )
    relax = r["relax"]
    rows = [
        ["original arrival without relaxation (s)", orig.duration - relax(orig) * T, tv["original_s"]],
        ["original arrival with relaxation to rest (s)", orig.duration, None],
        ["k_1: the last instant short of l_s (s)", r["k1"], tv["k1_s"]],
        ["required delay k_e - k_1 (s)", r["window_delay"], tv["delay_s"]],
        [
            "arrival by pure delay, without relaxation (s)",
            delay.arrival - relax(delay.trajectory) * T,
            tv["delay_arrival_s"],
        ],
        [
            "arrival by speed reduction (Procedure TS), without relaxation (s)",
            ts.arrival - relax(ts.trajectory) * T,
            tv["ts_arrival_s"],
        ],
        ["arrival by pure delay with relaxation (s)", delay.arrival, None],
        ["arrival by Procedure TS with relaxation (s)", ts.arrival, tv["ts_arrival_relaxed_s"]],
        ["TS curve's servo instants inside the box", str(r["inside"]), "0"],
    ]
    for label in ("C", "D"):
        c = r["regions"][label]
        ref = tv[label]
        rows += [
            [f"region {label}: k_1 (s)", c["k1"], ref["k1_s"]],
            [f"region {label}: k_2 (s)", c["k2"], ref["k2_s"]],
            [f"region {label}: pure delay (s)", c["delay"], ref["delay_s"]],
            [
                f"region {label}: arrival by pure delay, without relaxation (s)",
                c["arrival_bare"],
                ref["arrival_s"],
            ],
            [f"region {label}: arrival by pure delay, at rest (s)", c["arrival"], None],
            [f"region {label}: delay earlier than TS, arrivals at rest", c["delay_earlier"], label == "C"],
            [
                f"region {label}: delay earlier than TS, final search points",
                c["delay_earlier_bare"],
                label == "C",
            ],
        ]
    rep.add_table(
        "Section 6.4: arrivals by pure delay and by speed reduction, and conclusion (2)",
        ["quantity", "value"],
        [[a, b] for a, b, _ in rows],
        thesis=[[c] for _, _, c in rows],
        formats=[None, ".2f"],
        difference=True,
        note="Regions C and D of Figure 6.38 span the thesis's lengths (6.69-9.11 cm and 13.29-15.32 cm) from the "
        "instant the original curve enters the band until the instant before our TS curve reaches it; the pure "
        "delay of the original that clears each region is the least whole number of periods.",
    )
    sections.add_location_table(
        rep,
        ts.trajectory,
        "Table 6.7: time scheduled trajectory location information",
        thesis=TV.TABLE_6_7,
        start_time=ts.start_time,
        difference=True,
        corner_as="Break point (DEC-ACC)",
        note="The thesis prints A's z as 0.380000 (Table 6.1: 0.39). Rows are aligned by interpretation; our "
        "segments join at l_s without a stop as the thesis's do, so C is our DEC-ACC break point, MFW's final "
        "search point of the first segment just short of the cut at l_s - 1 mm.",
    )
    stops = r["ts_stops"]
    bare_ts = ts.arrival - relax(ts.trajectory) * T
    text = (
        f"our Procedure TS arrives at {bare_ts:.2f} s without relaxation against the thesis's 1.97 s"
        + (
            f" because its segments stop at rest at l_s ({stops} servo instants at rest between them) and the "
            "second segment starts from rest, while the thesis's joins them without a stop (Table 6.7's point C is "
            "a DEC-ACC break at 0.71 s): the curve never gains the time back (Figure 6.30)."
            if stops
            else "; its segments join without a stop as the thesis's do (Figure 6.30)."
        )
        + f" The original arrives at {orig.duration - relax(orig) * T:.2f} s without relaxation against 1.66 s for "
        "the reason under Table 6.3, which moves k_1 and every later time by the same periods (Figures 6.29 and 6.38)."
    )
    regions = r["regions"]

    def verdict_of(key: str) -> str:
        c, d = regions["C"][key], regions["D"][key]
        return "holds" if c and not d else ("shows only its first half" if c else "does not show")

    def order(key: str, label: str) -> str:
        return "before" if regions[label][key] else "after"

    text += (
        f" On our curves conclusion (2) {verdict_of('delay_earlier')} on the arrivals at rest on the final pose: "
        f"the pure delay arrives {order('delay_earlier', 'C')} TS for region C ({regions['C']['arrival']:.2f} s "
        f"against {ts.arrival:.2f} s) and {order('delay_earlier', 'D')} it for region D "
        f"({regions['D']['arrival']:.2f} s), as the thesis's 1.93 s and 2.03 s stand against its 1.97 s (Figure 6.38)."
    )
    orig_bare = orig.duration - relax(orig) * T
    if verdict_of("delay_earlier_bare") != verdict_of("delay_earlier"):
        dec = r["deceleration"]
        text += (
            f" On the final search points, the thesis's own measure, it {verdict_of('delay_earlier_bare')} "
            f"(region D by delay {regions['D']['arrival_bare']:.2f} s against TS {bare_ts:.2f} s). The thesis's "
            "relaxation is a fixed ramp of m - 1 periods, so its final search points compare like with like; ours "
            f"ends at rest on the final pose, and the original's MFW pass completes farther short of the end "
            f"({relax(orig)} relaxation periods) than TS's ({relax(ts.trajectory)}): its final deceleration takes "
            f"{dec['orig']:.2f} s (the thesis's 0.82 s) against TS's {dec['ts']:.2f} s (the thesis's 0.63 s, Table "
            f"6.7 D to E), and the original's final search point comes at {orig_bare:.2f} s against 1.66 s. Between "
            "the two the curves run nearly the same deceleration to the same end pose at the same bounds (at "
            f"13.29 cm the original moves at {r['speed_at_D']['orig'] * 100:.1f} cm/s, TS at "
            f"{r['speed_at_D']['ts'] * 100:.1f} cm/s), so TS gains its time back in the last approach to rest: "
            f"{regions['D']['arrival'] - orig.duration:.2f} s behind the original at region D, "
            f"{ts.arrival - orig.duration:.2f} s behind at rest."
        )
    why_ours_differ(rep, text)
    plt = pyplot()
    from matplotlib.patches import Rectangle

    def box(ax: Any, t0: float, t1: float, l0: float, l1: float, label: str, color: str = "C3") -> None:
        ax.add_patch(
            Rectangle((t0, l0 * 100), t1 - t0, (l1 - l0) * 100, alpha=0.25, color=color, label=label)
        )

    fig, ax = plt.subplots(figsize=(6.6, 4.3))
    box(ax, w["t_start"], w["t_end"], w["length_start"], w["length_end"], "collision box (assumed)")
    ax.plot(orig.t, orig.length * 100, "-", color="C0", label="original trajectory OM")
    ax.axvline(r["k1"], color="C0", ls=":", lw=1)
    ax.annotate(f"k_1 = {r['k1']:.2f} s", (r["k1"], 1), fontsize=8, color="C0")
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title("Figure 6.29: collision map with possible collision", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    add_numbered_figure(
        rep, fig, "6.29", "collision map with possible collision: the original curve crosses the assumed box"
    )
    fig, ax = plt.subplots(figsize=(6.6, 4.3))
    box(ax, w["t_start"], w["t_end"], w["length_start"], w["length_end"], "collision box (assumed)")
    ax.plot(orig.t, orig.length * 100, ":", color="C0", label="original OM")
    ax.plot(
        ts.start_time + ts.trajectory.t, ts.trajectory.length * 100, "-", color="C1", label="Procedure TS"
    )
    tt = ts.start_time + ts.trajectory.t
    ax.plot(tt[::5], ts.trajectory.length[::5] * 100, "o", color="C1", ms=2)
    ax.plot(
        delay.start_time + delay.trajectory.t,
        delay.trajectory.length * 100,
        "--",
        color="C2",
        label=f"pure delay {delay.start_delay:.2f} s (OM1)",
    )
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title("Figure 6.30: time scheduled collision map", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    add_numbered_figure(
        rep, fig, "6.30", "time scheduled collision map: the TS curve (markers every 50 ms) avoids the box"
    )
    rows7 = sections.location_rows(ts.trajectory, ts.start_time)
    pts = [(chr(ord("A") + i), rr[1:4]) for i, rr in enumerate(rows7) if rr[1] is not None]
    fig = path_figure(
        [ts.trajectory.waypoints[0][:3], ts.trajectory.waypoints[-1][:3]],
        pts,
        [(rr[0], rr[2:5]) for rr in TV.TABLE_6_7],
        "Figure 6.31: simulated straight line segment",
    )
    add_numbered_figure(
        rep,
        fig,
        "6.31",
        "simulated straight line segment: the time-scheduled trajectory's points (Table 6.7)",
    )
    tsp = ts.trajectory
    joint_set(
        rep,
        32,
        [(tsp, "ours: Procedure TS", "C1"), (orig, "original", "C0")],
        "time scheduled trajectory",
        [(1.97, "thesis: 1.97 s")],
    )
    fig, ax = plt.subplots(figsize=(6.8, 4.6))
    ax.plot(orig.t, orig.length * 100, "-", color="C0", label="OM (original)")
    ax.plot(tt, ts.trajectory.length * 100, "-", color="C1", label="OM^CD (Procedure TS)")
    for label, color in (("C", "C4"), ("D", "C5")):
        c = r["regions"][label]
        box(ax, c["box"][0], c["box"][1], c["box"][2], c["box"][3], f"region {label}", color)
        ax.plot(
            c["start_delay"] + orig.t,
            orig.length * 100,
            "--",
            color=color,
            lw=1,
            label=f"OM delayed {c['delay']:.2f} s: final search point {c['arrival_bare']:.2f} s "
            f"(thesis {tv[label]['arrival_s']:.2f}), at rest {c['arrival']:.2f} s",
        )
    ax.axvline(bare_ts, color="C1", ls=":", lw=1)
    ax.axvline(ts.arrival, color="C1", ls="--", lw=1, label=f"TS at rest {ts.arrival:.2f} s")
    ax.set_xlabel("servo time (s)")
    ax.set_ylabel("traveled length (cm)")
    ax.set_title("Figure 6.38: comparison of final arrival times", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7)
    add_numbered_figure(
        rep,
        fig,
        "6.38",
        "comparison of final arrival times: pure delay against speed reduction for regions C and D",
    )


# ------------------------------------------------------------------ computing
def compute_schedule() -> dict[str, Any]:
    """Section 6.4: the built-in scenario resolved, regions C and D of conclusion (2)."""
    from armduet import resolve, workcell

    cell = workcell.load_scenario(workcell.builtin_scenarios()["section_6_4"])
    res = resolve.resolve(cell)
    d = res.decision
    orig = res.original["robot2"].trajectories[0]
    by = {a.strategy: a for a in d.alternatives}
    delay, ts = by["delay_at_start"], by["speed_reduction_1"]
    T = cell.period
    w = d.window

    def relax(traj: Any) -> int:
        """Periods of the final relaxation (the thesis's times exclude it; a
        relaxation at an intermediate stop is part of the motion)."""
        phase = list(traj.phase)
        n = 0
        while n < len(phase) and phase[len(phase) - 1 - n] == "relaxation":
            n += 1
        return n

    t = ts.trajectory.t + ts.start_time
    length = ts.trajectory.length
    inside = int(
        (
            (t >= w["t_start"] - 1e-9)
            & (t <= w["t_end"] + 1e-9)
            & (length >= w["length_start"])
            & (length <= w["length_end"])
        ).sum()
    )
    phase = np.array(ts.trajectory.phase)
    seg = np.asarray(ts.trajectory.segment).astype(int)
    stops = int(np.count_nonzero((phase == "dwell") & (seg > 0)))
    regions = {}
    for label in ("C", "D"):
        lo, hi = (v / 100 for v in TV.SECTION_6_4[label]["length_cm"])
        t_orig = float(orig.t[np.argmax(orig.length >= lo)])
        t_ts = float(t[np.argmax(length >= lo)])
        bx = (t_orig, t_ts - T, lo, hi)
        sub = workcell.Workcell(
            cell.robots, cell.period, cell.name, workcell.ResolveSettings(windows=[bx], max_segments=1)
        )
        alt = {a.strategy: a for a in resolve.resolve(sub, res.original).decision.alternatives}[
            "delay_at_start"
        ]
        bare = alt.arrival - relax(alt.trajectory) * T
        regions[label] = {
            "box": bx,
            "k1": t_orig,
            "k2": t_ts - T,
            "delay": alt.start_delay,
            "start_delay": alt.start_time,
            "arrival_bare": bare,
            "arrival": alt.arrival,
            # The thesis compares final search points (its relaxation is a
            # fixed ramp of m - 1 periods); ours ends at rest on the final
            # pose after a relaxation whose length depends on how far short
            # of the end each MFW pass completed (26 periods on the original,
            # 13 on TS), so the arrival at rest is the like-for-like time.
            "delay_earlier": bool(alt.arrival < ts.arrival),
            "delay_earlier_bare": bool(bare < ts.arrival - relax(ts.trajectory) * T),
        }

    def deceleration(traj: Any) -> float:
        """Duration (s) of the last deceleration portion: from the last
        ACC-DEC break point to the final search point."""
        ph = list(traj.phase)
        breaks = [k for k in range(len(ph) - 1) if ph[k] == "acceleration" and ph[k + 1] == "deceleration"]
        final = max(k for k in range(len(ph)) if ph[k] == "deceleration")
        return (final - breaks[-1]) * T if breaks else float("nan")

    def speed_at(traj: Any, length: float) -> float:
        """The hand's speed (m/s, the core's v) at the first set point at or past ``length``."""
        k = int(np.argmax(traj.length >= length))
        return float(np.hypot.reduce(traj.v[k]))

    lo_d = TV.SECTION_6_4["D"]["length_cm"][0] / 100
    return {
        "speed_at_D": {"orig": speed_at(orig, lo_d), "ts": speed_at(ts.trajectory, lo_d)},
        "orig": orig,
        "delay": delay,
        "ts": ts,
        "deceleration": {"orig": deceleration(orig), "ts": deceleration(ts.trajectory)},
        "period": T,
        "window": w,
        "window_delay": d.window_delay,
        "k1": w["t_end"] - d.window_delay,
        "relax": relax,
        "inside": inside,
        "ts_stops": stops,
        "regions": regions,
    }
