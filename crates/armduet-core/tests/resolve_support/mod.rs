//! Shared by the conflict-resolution tests (`resolve.rs`, `resolve_random.rs`):
//! the two-PUMA cell, angles in degrees and the soundness of a chosen plan.

use armduet_core::collide::{Polyline, Track};
use armduet_core::plan::Trajectory;
use armduet_core::pose::Pose;
use armduet_core::prelude::*;
use armduet_core::resolve::Resolution;
use armduet_core::verify::LINE_TOLERANCE;
use nalgebra::{Matrix3, Vector3};

pub(crate) fn deg(a: f64, b: f64, c: f64) -> Vector3<f64> {
    Vector3::new(a.to_radians(), b.to_radians(), c.to_radians())
}

/// Every chosen plan: verified, on its own path, and clear.
pub(crate) fn assert_sound(r: &Resolution, what: &str) {
    let p = r.chosen().unwrap_or_else(|| panic!("{what}: no solution: {:?}", r.reason()));
    let v = &p.trajectory.summary.verification;
    assert!(
        v.passed(),
        "{what}: {} violations, first {:?}",
        v.violations.len(),
        v.violations.first().map(|x| x.to_string())
    );
    // 1e-9 m: the verifier's path tolerance (set points are exactly on their lines).
    assert!(v.max_line_deviation <= LINE_TOLERANCE, "{what}: {} m off the path", v.max_line_deviation);
    assert!(p.assessment.clear && p.assessment.margin >= 0.0, "{what}: {:?}", p.assessment);
    assert!(p.admissible(), "{what}: {:?}", p.inadmissible());
}

/// Robot 1 on the thesis line at the origin; robot 2 a second PUMA facing it.
pub(crate) struct Cell {
    pub(crate) puma: Puma560,
    pub(crate) base2: Pose,
    pub(crate) r: f64,
}

impl Cell {
    pub(crate) fn new() -> Self {
        let rot = Matrix3::new(-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0);
        Cell { puma: Puma560::new(), base2: Pose { position: Vector3::new(0.0, 1.1, 0.0), rotation: rot }, r: 0.1 }
    }

    pub(crate) fn track(&self, traj: &Trajectory, base: &Pose, start: f64) -> (Track, Polyline, f64) {
        let centres: Vec<Vector3<f64>> = traj.position.iter().map(|p| base.rotation * p + base.position).collect();
        let mut verts = vec![base.rotation * traj.segments[0].p0 + base.position];
        verts.extend(traj.segments.iter().map(|l| base.rotation * l.p1 + base.position));
        let jerk = traj.acceleration.windows(2).map(|w| (w[1] - w[0]).norm() / traj.period).fold(0.0, f64::max);
        let dev = armduet_core::collide::chord_deviation_from_samples(traj.period, &traj.acceleration, jerk).unwrap();
        (Track::new(centres, traj.period, start).unwrap(), Polyline::new(verts).unwrap(), dev)
    }
}
