//! Conflict resolution between two moving robots (Section 4.4), as
//! `examples/05_conflict_resolution.py` does for the built-in cell
//! `two_pumas_table`: robot 1 on the thesis line, robot 2 reaching across
//! the table and yielding; every alternative tried, with its arrival or why
//! it was refused, and the choice.
//!
//! `cargo run --release -p armduet-core --example 05_conflict_resolution`

use armduet_core::collide::{chord_deviation_from_samples, Polyline, Track};
use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine};
use armduet_core::prelude::*;
use armduet_core::resolve::{resolve, Mover, MovingRobot, Outcome, Rules};
use nalgebra::{Matrix3, Vector3};

/// Wrist-sphere radius of both robots (m), and the swept margin required (m).
const RADIUS: f64 = 0.1;
const CLEARANCE: f64 = 1e-3;

pub(crate) fn main() {
    let deg = |a: f64, b: f64, c: f64| Vector3::new(a.to_radians(), b.to_radians(), c.to_radians());
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let plan1 = plan_line(&puma, &armduet_core::reference::thesis_line(), &options).expect("robot 1 planned");
    let line2 = StraightLine::new(
        Vector3::new(-0.25, 0.60, 0.36),
        deg(0.0, 90.0, 90.0),
        Vector3::new(0.20, 0.55, 0.46),
        deg(0.0, 90.0, 90.0),
        Orientation::Euler,
    )
    .expect("finite poses");
    let plan2 = plan_line(&puma, &line2, &options).expect("robot 2 planned");
    // Robot 1 at the origin is the moving obstacle: its sphere track and path.
    let mut corners = vec![plan1.segments[0].p0];
    corners.extend(plan1.segments.iter().map(|l| l.p1));
    let jerk = plan1.acceleration.windows(2).map(|w| (w[1] - w[0]).norm() / plan1.period).fold(0.0, f64::max);
    let deviation = chord_deviation_from_samples(plan1.period, &plan1.acceleration, jerk).expect("finite");
    let track = Track::new(plan1.position.clone(), plan1.period, 0.0).expect("finite track");
    let robot1 = MovingRobot::new(track, Polyline::new(corners).expect("a path"), RADIUS, deviation, RADIUS, CLEARANCE)
        .expect("valid radii");
    // Robot 2 stands 1.1 m away along y, facing robot 1.
    let base2 = Pose {
        position: Vector3::new(0.0, 1.1, 0.0),
        rotation: Matrix3::new(-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0),
    };
    let mover = Mover { arm: &puma, base: base2, original: &plan2, options, start_time: 0.0 };
    let rules = Rules { may_retime: true, may_change_path: true, ..Rules::default() };
    let resolution = resolve(&mover, &robot1, &rules).expect("resolved");
    println!("two_pumas_table: conflict {}, case {}", resolution.conflict, resolution.case.number());
    for (i, c) in resolution.candidates.iter().enumerate() {
        let what = match &c.outcome {
            Outcome::Planned(p) if !p.assessment.clear => format!("arrives {:.2} s, but collides", p.arrival),
            Outcome::Planned(p) => match p.inadmissible() {
                None => format!("arrives {:.2} s", p.arrival),
                Some(why) => format!("arrives {:.2} s, but {why}", p.arrival),
            },
            Outcome::Rejected(r) => format!("refused: {r}"),
        };
        let mark = if resolution.chosen == Some(i) { "->" } else { "  " };
        println!("  {mark} {:28} {what}", c.strategy.name());
    }
    let chosen = resolution.chosen().expect("a collision-free alternative");
    println!("chosen: arrival {:.2} s against {:.2} s alone", chosen.arrival, plan2.summary.duration);
}
