"""The thesis's printed values that the report sets beside ours.

Source: B. H. Lee, *An Approach to Motion Planning and Motion Control of Two
Robots in a Common Workspace*, University of Michigan, 1985, Chapter 6
(Tables 6.3, 6.4, 6.6, 6.7). Values are copied as printed, misprints
included; where a printed value contradicts the thesis's own arithmetic,
the note beside it says so.
"""

from __future__ import annotations

#: Table 6.3 (T = 10 ms, the thesis line of Table 6.1): break point (the
#: thesis counts set points from 1) -> position error (mm), orientation error
#: (deg), velocity error (mm/s), acceleration error (mm/s^2) before
#: relaxation; set points, relaxation points, total; position (mm) and
#: orientation (deg) errors after relaxation.
TABLE_6_3: dict[int, tuple[float, float, float, float, int, int, int, float, float]] = {
    84: (0.041, 0.006, 11.2, 303, 167, 4, 171, 0.274, 0.040),
    85: (0.056, 0.008, 57.3, 308, 164, 3, 157, 1.190, 0.170),  # printed 157; 164 + 3 = 167
    86: (0.789, 0.115, 85.6, 302, 147, 3, 150, 1.581, 0.321),
    87: (0.399, 0.058, 100.5, 303, 144, 3, 147, 2.207, 0.376),
}

#: Table 6.4: break point -> final search point p (m) and Euler angles (deg),
#: joint velocity (deg/s) and acceleration (deg/s^2) there.
TABLE_6_4: dict[int, dict[str, tuple[float, ...]]] = {
    84: {
        "pose": (-0.000028, 0.440024, 0.479982, 29.994048, 60.005951, 60.005951),
        "qd": (-1.043653, -0.596488, 0.054300, -2.537757, -0.638623, 1.227129),
        "qdd": (28.618493, 16.452218, -1.5068543, 69.975288, 17.621888, -33.715521),
    },
    85: {
        "pose": (-0.000037, 0.440032, 0.479976, 29.992112, 60.007891, 60.007891),
        "qd": (-5.315253, -3.039434, 0.274248, -12.943550, -3.258000, 6.250477),
        "qdd": (27.389059, 15.860980, -0.320165, 69.906986, 18.373209, -31.529861),
    },
    86: {
        "pose": (-0.000538, 0.440462, 0.478654, 29.894615, 60.115384, 60.115384),
        "qd": (-7.908676, -4.527156, 0.385591, -19.327386, -4.878804, 9.285301),
        "qdd": (25.749813, 15.382867, 1.094965, 69.906986, 16.919624, -28.592879),
    },
    87: {
        "pose": (-0.000272, 0.440233, 0.479825, 29.941750, 60.056250, 60.056250),
        # qd4 printed without its sign (the neighbours' are negative).
        "qd": (-9.297253, -5.319864, 0.462254, 22.690571, -5.722332, 10.921216),
        "qdd": (24.725286, 14.960249, 1.961011, 70.009439, 19.397737, -26.859719),
    },
    88: {
        "pose": (-0.000731, 0.440627, 0.478630, 29.843251, 60.156748, 60.156748),
        "qd": (-11.066272, -6.338767, 0.522947, -27.094677, -6.848314, 12.981799),
        "qdd": (23.086039, 14.471463, 3.467388, 69.872835, 19.749247, -23.751983),
    },
}

#: Table 6.6 (Section 6.3, connected segments, T = 10 ms): rows (point,
#: interpretation, x, y, z (m), alpha, beta, gamma (deg), travel time (s) or
#: None where the thesis leaves it blank).
TABLE_6_6: list[tuple[str, str, float, float, float, float, float, float, float | None]] = [
    ("A", "Initial point", -0.140000, 0.560000, 0.390000, 0.000000, 90.000000, 90.000000, 0.0),
    ("B", "Break point (ACC-DEC)", -0.073779, 0.503239, 0.432570, 14.190130, 75.809888, 75.809888, 0.84),
    # z printed 0.479882; Table 6.4 gives 0.479982 for the same point.
    ("C", "Final search point", -0.000028, 0.440024, 0.479882, 29.994048, 60.005951, 60.005951, 1.66),
    ("D", "Relaxed point", 0.000187, 0.439840, 0.480120, 30.040067, 59.959956, 59.959956, 1.71),
    ("E", "Corner point", 0.000000, 0.440000, 0.480000, 30.000000, 60.000000, 60.000000, None),
    ("F", "Break point (ACC-DEC)", 0.000097, 0.391912, 0.480062, 37.221604, 50.378154, 55.178670, 2.30),
    ("G", "Final search point", 0.000000, 0.340036, 0.480000, 44.994643, 40.007147, 50.003566, 2.81),
    ("H", "Relaxed point", -0.000001, 0.339297, 0.479999, 45.105306, 39.859365, 49.929683, 2.81),
    ("I", "Final point", 0.000000, 0.340000, 0.480000, 45.000000, 40.000000, 50.000000, None),
]

#: Table 6.7 (Section 6.4, the thesis line time-scheduled around the assumed
#: collision box of Fig. 6.29: 4.9-10.8 cm during 0.42-0.74 s). Same columns
#: as TABLE_6_6. A's z is printed 0.380000 (Table 6.1: 0.39).
TABLE_6_7: list[tuple[str, str, float, float, float, float, float, float, float | None]] = [
    ("A", "Initial point", -0.140000, 0.560000, 0.380000, 0.000000, 90.000000, 90.000000, 0.0),
    ("B", "Break point (ACC-DEC)", -0.123641, 0.545978, 0.400516, 3.505483, 86.494517, 86.494517, 0.42),
    ("C", "Break point (DEC-ACC)", -0.107964, 0.532540, 0.410594, 6.884926, 83.135075, 83.135075, 0.71),
    ("D", "Break point (ACC-DEC)", -0.056855, 0.488818, 0.443388, 17.795375, 72.204634, 72.204634, 1.34),
    ("E", "Final search point", -0.000046, 0.440039, 0.479971, 29.990182, 60.009817, 60.009817, 1.97),
    ("F", "Relaxed point", 0.001157, 0.439006, 0.480745, 30.247780, 59.751724, 59.751465, 2.02),
    ("G", "Final point", 0.000000, 0.440000, 0.480000, 30.000000, 60.000000, 60.000000, None),
]

#: Section 6.1 and 6.1.2: durations and search results the text reports.
SECTION_6_1 = {
    "forward_points": 121,
    "backward_points": 121,
    "best_break_point": 84,
    "duration_10ms_s": 1.71,
    "duration_20ms_s": 1.62,
    "break_point_20ms": 42,
}
