"""Conflict resolution step by step (Section 4.4) on the built-in case 1 and
case 2 cells: plan both robots, detect, map, resolve, and check the result
independently.

    python examples/05_conflict_resolution.py [OUT_DIR]
"""

from __future__ import annotations

import sys
from pathlib import Path

from armduet import resolve, workcell


def show(name: str, out: Path) -> bool:
    cell = workcell.load_scenario(workcell.builtin_scenarios()[name])
    plans = cell.plan_all()  # each robot planned and verified
    a, b = (plans[r.name] for r in cell.robots)
    det = workcell.detect(a, b)  # per instant and swept
    print(f"== {cell.name}")
    print(
        f"   planned: {a.robot.name} {a.start:.2f}-{a.end:.2f} s, {b.robot.name} {b.start:.2f}-{b.end:.2f} s; "
        f"collide {det['first_collision_time']:.2f}-{det['last_collision_time']:.2f} s, "
        f"minimum margin {det['min_margin'] * 1e3:.0f} mm"
    )
    res = resolve.resolve(cell, plans)
    d = res.decision
    w = d.window
    print(
        f"   {d.yielding} yields, case {d.case}; window l_s = {w['length_start'] * 100:.1f} cm, "
        f"l_e = {w['length_end'] * 100:.1f} cm, {w['t_start']:.2f}-{w['t_end']:.2f} s; k_e - k_1 = {d.window_delay:.2f} s"
    )
    for alt in d.alternatives[1:]:
        if alt.ok:
            note = "" if alt.admissible else f"  [not admissible: {alt.inadmissible}]"
            print(
                f"   {alt.strategy:38s} arrives {alt.arrival:5.2f} s, start delay {alt.start_delay:4.2f} s, "
                f"deviation {alt.deviation * 100:5.1f} cm, swept margin {alt.margin * 1e3:5.2f} mm{note}"
            )
        else:
            print(f"   {alt.strategy:38s} -- {alt.error}")
    chosen = d.alternatives[d.chosen]
    pair = res.check["pairs"][0]
    print(
        f"   chosen: {chosen.strategy}; final check: verified {all(res.check['verified'].values())}, "
        f"swept margin {pair['swept_min_margin_m'] * 1e3:.2f} mm -> {'PASSED' if res.check['passed'] else 'FAILED'}"
    )
    res.write(out / name)
    return bool(res.check["passed"])


def main() -> int:
    out = Path(sys.argv[1]) if len(sys.argv) > 1 else Path("conflict_out")
    ok = [show(n, out) for n in ("case1_delay", "case2_path_modification")]
    print(f"wrote CSVs, decision.json and maps to {out}/")
    return 0 if all(ok) else 1


if __name__ == "__main__":
    raise SystemExit(main())
