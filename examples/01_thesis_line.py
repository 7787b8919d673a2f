"""Chapter 6 on our numbers: the thesis line (Tables 6.1, 6.2) planned by both
methods at 10, 20 and 30 ms, and the thesis method's break-point comparison
(Table 6.3) beside the thesis's own figures.

    python examples/01_thesis_line.py
"""

from __future__ import annotations

import armduet

START, END = armduet.THESIS_START, armduet.THESIS_END  # Table 6.1

# Table 6.3 (10 ms): break point -> (position mm, orientation deg, velocity mm/s,
# acceleration mm/s^2, set points, relaxation points, total).
TABLE_6_3 = {
    84: (0.041, 0.006, 11.2, 303, 167, 4, 171),
    85: (0.056, 0.008, 57.3, 308, 164, 3, 167),
    86: (0.789, 0.115, 85.6, 302, 147, 3, 150),
    87: (0.399, 0.058, 100.5, 303, 144, 3, 147),
}
THESIS_DURATION = {
    0.01: "1.71 s (121/121 search points, break point 84)",
    0.02: "1.62 s (break point 42)",
    0.03: "search fails; ESLT",
}


def main() -> None:
    robot = armduet.Puma560()
    print("Both methods from the named configuration (-57.83, -99.07, 6.91, 86.57, 32.23, 94.05) deg:")
    for period in (0.01, 0.02, 0.03):
        for method in ("optimal", "thesis"):
            s = armduet.plan_line(robot, START, END, period=period, method=method).summary()
            extra = ""
            if method == "thesis":
                th = s["thesis"][0]
                extra = (
                    f"; FW {th['forward_points']} / BW {th['backward_points']} search points, "
                    f"ESLT {'yes' if th['eslt'] else 'no'}, relaxation {th['relaxation_used']}"
                )
            print(
                f"  T = {period * 1e3:2.0f} ms {method:8s} {s['duration_s']:.2f} s, verified "
                f"{'yes' if s['verification']['passed'] else 'NO'}{extra}"
            )
        print(f"            thesis reports: {THESIS_DURATION[period]}")
    print("\nThe thesis's own branch (89.03, 4.91, 6.91, 0.99, 78.18, -0.20) deg, T = 10 ms, method thesis:")
    tr = armduet.plan_line(robot, START, END, period=0.01, method="thesis", flags=(-1, -1, 1))
    th = tr.summary()["thesis"][0]
    print(
        f"  forward / backward search points {th['forward_points']} / {th['backward_points']} (thesis 121 / 121), "
        f"best break point k = {th['break_points'][0]}, i.e. the {th['break_points'][0] + 1}th set point (thesis: 84th)"
    )
    print(
        "  Table 6.3, ours | thesis (errors before relaxation; set points; m - 1 relaxation points of eq. 3.76):"
    )
    print(
        f"  {'bp':>4} {'reach':>6} {'mm':>7} {'deg':>6} {'mm/s':>7} {'mm/s2':>6} {'points':>7} {'relax':>6} {'total':>6} |"
        f" {'mm':>6} {'deg':>6} {'mm/s':>6} {'mm/s2':>6} {'points':>6} {'relax':>5} {'total':>5}"
    )
    for c in sorted(th["break_point_candidates"], key=lambda c: c["break_point"]):
        n = c["break_point"] + 1  # the thesis counts set points from 1
        ref = TABLE_6_3.get(n)
        ours = (
            f"  {n:4d} {'yes' if c['reachable'] else 'no':>6} {c['position_error_mm']:7.3f} {c['orientation_error_deg']:6.3f} "
            f"{c['velocity_error_mm_s']:7.1f} {c['acceleration_error_mm_s2']:6.0f} {c['set_points']:7d} "
            f"{c['relaxation_points']:6d} {c['total_set_points']:6d} |"
        )
        theirs = (" " + " ".join(f"{v:>6}" for v in ref)) if ref else ("  NOT-REACHABLE" if n < 84 else "")
        print(ours + theirs)


if __name__ == "__main__":
    main()
