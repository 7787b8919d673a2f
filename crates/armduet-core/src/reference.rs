//! The thesis's reference inputs, one home each: the line of Table 6.1
//! (Section 6.1.1) and the corner Section 6.3 appends to it. Tests, benches,
//! examples and the bindings take them from here.

use nalgebra::Vector3;

use crate::plan::{Orientation, StraightLine};

/// Table 6.1's initial point (m) and orientation (alpha, beta, gamma) in rad:
/// (-0.14, 0.56, 0.39) m, (0, 90, 90) deg.
pub fn thesis_start() -> (Vector3<f64>, Vector3<f64>) {
    (Vector3::new(-0.14, 0.56, 0.39), degrees(0.0, 90.0, 90.0))
}

/// Table 6.1's final point (m) and orientation (rad): (0, 0.44, 0.48) m,
/// (30, 60, 60) deg.
pub fn thesis_end() -> (Vector3<f64>, Vector3<f64>) {
    (Vector3::new(0.0, 0.44, 0.48), degrees(30.0, 60.0, 60.0))
}

/// The corner Section 6.3 goes on to after the thesis line (m, rad):
/// (0, 0.34, 0.48) m, (45, 40, 50) deg.
pub fn section_6_3_end() -> (Vector3<f64>, Vector3<f64>) {
    (Vector3::new(0.0, 0.34, 0.48), degrees(45.0, 40.0, 50.0))
}

/// The thesis line of Table 6.1 with the thesis's Euler interpolation (eq. 3.2).
pub fn thesis_line() -> StraightLine {
    let ((p0, e0), (p1, e1)) = (thesis_start(), thesis_end());
    StraightLine::new(p0, e0, p1, e1, Orientation::Euler).expect("Table 6.1's poses are finite")
}

fn degrees(a: f64, b: f64, c: f64) -> Vector3<f64> {
    Vector3::new(a.to_radians(), b.to_radians(), c.to_radians())
}
