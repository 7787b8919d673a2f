//! Section 4.2.4 on our numbers, as `examples/02_stationary_robot.py` does:
//! robot 1's thesis line planned around the stationary robot 2 of
//! `scenarios/stationary_robot.toml` by Measure (1) and Measure (2), for
//! several allowable deviations; via-point counts and traveling times, each
//! path verified by the planner and swept-checked against the sphere.
//!
//! `cargo run --release -p armduet-core --example 02_stationary_robot`

use armduet_core::collide::{chord_deviation_from_samples, detect_swept, Measure, StationaryProblem, Track};
use armduet_core::plan::{plan_path, Method, Orientation, PlanOptions, StraightLine};
use armduet_core::prelude::*;
use nalgebra::Vector3;

/// Wrist-sphere radii of the scenario (m): robot 1 moves, robot 2 stands.
const MOVER_RADIUS: f64 = 0.04;
const STANDING_RADIUS: f64 = 0.03;
/// Swept margin the detour is built for beyond touching (m), as `avoid_stationary`.
const CLEARANCE: f64 = 1e-3;

pub(crate) fn main() {
    let puma = Puma560::new();
    let line = armduet_core::reference::thesis_line();
    // Robot 2 (base 1.1 m along y, turned 180 deg about z) holds its hand at
    // (0.07, 0.59, 0.44) m of its own frame: (-0.07, 0.51, 0.44) m in robot 1's.
    let centre = Vector3::new(-0.07, 1.1 - 0.59, 0.44);
    let problem = StationaryProblem {
        start: line.p0,
        end: line.p1,
        centre,
        radius_sum: MOVER_RADIUS + STANDING_RADIUS + CLEARANCE,
        side: None,
    };
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    println!(
        "{:>8} {:>15} {:>11} {:>9} {:>9} {:>18}",
        "measure", "allowable (mm)", "via points", "time (s)", "verified", "swept margin (mm)"
    );
    for allowable in [0.005, 0.002, 0.001] {
        for (name, measure) in [("curve", Measure::CurveDeviation), ("path", Measure::PathDeviation)] {
            let detour = problem.detour(measure, allowable).expect("the line starts and ends outside the sphere");
            // Orientation along the detour as on the original line at each
            // corner's projection on it.
            let direction = line.p1 - line.p0;
            let euler = |p: &Vector3<f64>| {
                line.euler_at(((p - line.p0).dot(&direction) / direction.norm_squared()).clamp(0.0, 1.0))
            };
            let lines: Vec<StraightLine> = detour
                .points
                .windows(2)
                .map(|w| {
                    StraightLine::new(w[0], euler(&w[0]), w[1], euler(&w[1]), Orientation::Euler)
                        .expect("finite corners")
                })
                .collect();
            let traj = plan_path(&puma, &lines, &options).expect("the detour is planned");
            let jerk = traj.acceleration.windows(2).map(|w| (w[1] - w[0]).norm() / traj.period).fold(0.0, f64::max);
            let deviation =
                chord_deviation_from_samples(traj.period, &traj.acceleration, jerk).expect("finite samples");
            let mover = Track::new(traj.position.clone(), traj.period, 0.0).expect("finite track");
            let standing = Track::new(vec![centre], traj.period, 0.0).expect("one point");
            let swept =
                detect_swept(&mover, &standing, MOVER_RADIUS, STANDING_RADIUS, deviation, 0.0).expect("valid radii");
            println!(
                "{name:>8} {:15.1} {:11} {:9.2} {:>9} {:18.3}",
                allowable * 1e3,
                detour.via_count,
                traj.summary.duration,
                if traj.summary.verification.passed() { "yes" } else { "NO" },
                swept.min_margin * 1e3
            );
            assert!(traj.summary.verification.passed() && !swept.collides());
        }
    }
}
