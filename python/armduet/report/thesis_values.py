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

#: Table 6.1 (Section 6.1.1): the inputs and the search's counts as printed.
TABLE_6_1 = {
    "initial_point_m": (-0.14, 0.56, 0.39),
    "initial_orientation_deg": (0.0, 90.0, 90.0),
    "final_point_m": (0.0, 0.44, 0.48),
    "final_orientation_deg": (30.0, 60.0, 60.0),
    "period_s": 0.01,
    "delta1": 1e-6,
    "delta2": 1e-4,
    "forward_points": 121,
    "backward_points": 121,
    "possible_break_point": 85,
    "actual_break_point": 84,
}

#: Table 6.2: jerk (deg/s^3), acceleration (deg/s^2) and velocity (deg/s)
#: bounds per joint. The transcript labels all three rows epsilon_i^0; the
#: text gives their order (jerk, acceleration, velocity).
TABLE_6_2 = {
    "jerk": (700, 500, 2100, 4000, 2100, 8100),
    "acceleration": (45, 40, 75, 70, 90, 80),
    "velocity": (100, 95, 100, 150, 130, 110),
}

#: Section 6.1.1's text and Section 6.1.2's list of findings, per servo
#: period (s): total time (s), break point (set point, counted from 1),
#: errors before relaxation (mm, deg), after relaxation (mm, deg), relaxation
#: points; None where the text gives nothing. At 30 ms the search fails.
SECTION_6_1_2 = {
    0.01: {
        "duration_s": 1.71,
        "break_point": 84,
        "before": (0.041, 0.006),
        "after": (0.274, 0.040),
        "relaxation": 4,
    },
    0.02: {
        "duration_s": 1.62,
        "break_point": 42,
        "before": (0.242, 0.036),
        "after": (1.749, 0.258),
        "relaxation": 3,
    },
    0.03: None,
}

#: Table 6.5 (Section 6.2, Procedure ESLT): point -> pose (p in m, Euler
#: angles in deg), joint velocity (deg/s) and acceleration (deg/s^2), as
#: printed. A's Euler angles are printed (30, 00, 00) and its p_z 0.200; see
#: :data:`TABLE_6_5_READING` for a reading on which the rows lie on one line.
TABLE_6_5: dict[str, dict[str, tuple[float, ...]]] = {
    "A": {
        "pose": (-0.140000, 0.500000, 0.200000, 30.000000, 0.000000, 0.000000),
        "qd": (0.0,) * 6,
        "qdd": (0.0,) * 6,
    },
    "B": {
        "pose": (-0.118803, 0.467905, 0.268803, 49.068454, 65.249221, 84.650783),
        "qd": (-4.447138, 2.314219, -16.853663, -41.101065, 33.945357, -5.582828),
        "qdd": (-13.799882, 14.172843, -24.810682, -89.258118, 42.961890, -38.575463),
    },
    "C": {
        "pose": (-0.100298, 0.440448, 0.250298, 49.850771, 69.925387, 80.074861),
        "qd": (-3.535689, 4.707196, -8.913738, -22.943288, 16.261314, -6.610428),
        "qdd": (2.650623, -14.121416, 28.345285, 79.009439, -57.032080, 13.165190),
    },
    "D": {
        "pose": (-0.091593, 0.427399, 0.241593, 54.203350, 72.101676, 77.898321),
        "qd": (-5.616465, 6.529499, -11.944806, -31.332810, 20.110128, -10.877418),
        "qdd": (-17.485284, 15.197171, -25.188323, -88.984911, 30.667549, -34.987644),
    },
    "E": {
        "pose": (-0.078208, 0.404312, 0.228208, 61.896049, 75.948029, 74.051988),
        "qd": (-3.110488, 2.938889, -5.947681, -13.445910, 6.882291, -5.888477),
        "qdd": (14.411899, -14.480001, 25.391228, 67.818873, -37.586040, 27.781784),
    },
    "F": {
        "pose": (-0.078000, 0.404000, 0.228000, 62.000000, 76.000000, 74.000000),
        "qd": (0.0,) * 6,
        "qdd": (0.0,) * 6,
    },
}

#: A reading of Table 6.5's garbled end rows on which C and D lie on the line
#: from A to F with one parameter for all six coordinates (armduet's own
#: reading, checked in :mod:`armduet.thesis`): A at p_z = 0.290 (printed
#: 0.200) with Euler angles (30, 60, 90) (printed (30, 00, 00): two lost
#: leading digits), F at p_x = -0.076 and p_z = 0.226 (printed -0.078 and
#: 0.228, 6 read as 8). p in m, Euler angles in deg.
TABLE_6_5_READING = {
    "A": (-0.140, 0.500, 0.290, 30.0, 60.0, 90.0),
    "F": (-0.076, 0.404, 0.226, 62.0, 76.0, 74.0),
}

#: Section 6.4's numbers (s, cm): the original trajectory without relaxation
#: (1.66 s), k_1 (the last instant short of l_s) and the required delay, the
#: arrivals by pure delay and by speed reduction (Procedure TS, 1.97 s; 2.02 s
#: with the relaxation, Table 6.7), and conclusion (2)'s regions C and D of
#: Fig. 6.38.
SECTION_6_4 = {
    "box_length_cm": (4.9, 10.8),
    "box_time_s": (0.42, 0.74),
    "original_s": 1.66,
    "k1_s": 0.60,
    "delay_s": 0.14,
    "delay_arrival_s": 1.80,
    "ts_arrival_s": 1.97,
    "ts_arrival_relaxed_s": 2.02,
    "C": {"k1_s": 0.70, "k2_s": 0.97, "length_cm": (6.69, 9.11), "delay_s": 0.27, "arrival_s": 1.93},
    "D": {"k1_s": 0.99, "k2_s": 1.36, "length_cm": (13.29, 15.32), "delay_s": 0.37, "arrival_s": 2.03},
}

#: Table 5.1 (n = 6): multiplications and additions per stage of one cycle.
TABLE_5_1 = [
    ("feedforward: tau by Newton-Euler", 678, 597),
    ("stage 1: (p, Phi) and (v, Omega)", 48 + 177, 22 + 129),
    ("stage 2: hand errors and identification", 1244, 12 + 1233),
    ("stage 3: adaptive controller", 1879, 1722),
    ("total feedback (= total, run in parallel with the feedforward)", 3348, 3118),
]

#: Table 5.2: per machine, the times of an integer multiplication, an
#: addition and a memory fetch (us), and the required computing time (ms)
#: of one cycle (two fetches per operation).
TABLE_5_2 = [
    ("INTEL 8087 (5 MHz)", 19.0, 17.0, 9.0, 233.01),
    ("MC68000 (12.5 MHz)", 5.6, 0.96, 0.32, 25.88),
    ("PDP-11/45", 3.3, 0.30, 0.45, 17.80),
]
