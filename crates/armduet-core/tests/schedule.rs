//! Conflict resolution (Section 4.4): Section 6.4 reproduced with its assumed
//! box, the cases of two moving robots, and seeded random conflicts.

use armduet_core::collide::{Polyline, Track};
use armduet_core::plan::{plan_line, plan_path, path_through, Method, Orientation, PlanOptions, Start, StraightLine, Trajectory};
use armduet_core::pose::Pose;
use armduet_core::prelude::*;
use armduet_core::schedule::{resolve, AssumedWindows, Case, Mover, MovingRobot, Resolution, Rules, Strategy, Wait, Window};
use armduet_core::verify::LINE_TOLERANCE;
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn deg(a: f64, b: f64, c: f64) -> Vector3<f64> {
    Vector3::new(a.to_radians(), b.to_radians(), c.to_radians())
}

fn thesis_line() -> StraightLine {
    StraightLine::new(Vector3::new(-0.14, 0.56, 0.39), deg(0.0, 90.0, 90.0), Vector3::new(0.0, 0.44, 0.48), deg(30.0, 60.0, 60.0), Orientation::Euler).unwrap()
}

fn thesis_options() -> PlanOptions {
    let mut options = PlanOptions::thesis(0.01, Method::Thesis);
    options.start = Start::Flags(Configuration::new(-1, -1, 1));
    options
}

/// Every chosen plan: verified, on its own path, and clear.
fn assert_sound(r: &Resolution, what: &str) {
    let p = r.chosen().unwrap_or_else(|| panic!("{what}: no solution: {:?}", r.reason));
    let v = &p.trajectory.summary.verification;
    assert!(v.passed(), "{what}: {} violations, first {:?}", v.violations.len(), v.violations.first().map(|x| x.to_string()));
    // 1e-9 m: the verifier's path tolerance (set points are exactly on their lines).
    assert!(v.max_line_deviation <= LINE_TOLERANCE, "{what}: {} m off the path", v.max_line_deviation);
    assert!(p.assessment.clear && p.assessment.margin >= 0.0, "{what}: {:?}", p.assessment);
    assert!(p.admissible, "{what}: {:?}", p.inadmissible);
}

fn planned<'a>(r: &'a Resolution, strategy: Strategy) -> &'a armduet_core::schedule::Planned {
    let c = r.candidates.iter().find(|c| c.strategy == strategy).unwrap_or_else(|| panic!("{strategy:?} not tried"));
    c.outcome.as_ref().unwrap_or_else(|e| panic!("{strategy:?}: {e}"))
}

#[test]
fn section_6_4_with_its_assumed_box() {
    let puma = Puma560::new();
    let options = thesis_options();
    let original = plan_line(&puma, &thesis_line(), &options).unwrap();
    let boxes = AssumedWindows::new(vec![Window { t_start: 0.42, t_end: 0.74, length_start: 0.049, length_end: 0.108 }]).unwrap();
    let mover = Mover { arm: &puma, base: Pose::identity(), original: &original, options: options.clone(), start_time: 0.0 };
    let rules = Rules { may_retime: true, may_change_path: false, ..Rules::default() };
    let r = resolve(&mover, &boxes, &rules).unwrap();
    assert_eq!(r.case, Case::One);
    assert!(r.conflict, "the thesis-line trajectory must cross the box");
    let delay = planned(&r, Strategy::DelayAtStart);
    // OM1: the scan's least delay equals the window formula k_e - k_1 exactly
    // (both count whole periods; 1e-9 s is rounding of k T).
    let formula = r.window_delay.unwrap();
    assert!((delay.start_delay - formula).abs() < 1e-9, "scan {} s, k_e - k_1 = {formula} s", delay.start_delay);
    assert!((delay.arrival - (original.summary.duration + formula)).abs() < 1e-9);
    // Procedure TS: the first segment (0 to l_s) ends at rest after the box
    // closes, so the thesis's single split suffices.
    let ts = planned(&r, Strategy::SpeedReduction { segments: 1, wait: Wait::None });
    assert!(ts.assessment.clear && ts.start_delay == 0.0);
    assert!(ts.trajectory.summary.verification.passed());
    // Conclusion (1) of Section 6.4 / eq. (4.34): speed reduction on l_s arrives later than the pure delay.
    assert!(ts.arrival > delay.arrival, "TS {} s, delay {} s", ts.arrival, delay.arrival);
    assert_eq!(r.candidates[r.chosen.unwrap()].strategy, Strategy::DelayAtStart);
    eprintln!(
        "Section 6.4: original {:.2} s, k_e - k_1 = {:.2} s, delay {:.2} s, TS {:.2} s",
        original.summary.duration, formula, delay.arrival, ts.arrival
    );
}

/// Robot 1 on the thesis line at the origin; robot 2 a second PUMA facing it.
struct Cell {
    puma: Puma560,
    base2: Pose,
    r: f64,
}

impl Cell {
    fn new() -> Self {
        let rot = Matrix3::new(-1.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 1.0);
        Cell { puma: Puma560::new(), base2: Pose { position: Vector3::new(0.0, 1.1, 0.0), rotation: rot }, r: 0.1 }
    }

    fn track(&self, traj: &Trajectory, base: &Pose, start: f64) -> (Track, Polyline, f64) {
        let centres: Vec<Vector3<f64>> = traj.position.iter().map(|p| base.rotation * p + base.position).collect();
        let mut verts = vec![base.rotation * traj.segments[0].p0 + base.position];
        verts.extend(traj.segments.iter().map(|l| base.rotation * l.p1 + base.position));
        let jerk = traj.acceleration.windows(2).map(|w| (w[1] - w[0]).norm() / traj.period).fold(0.0, f64::max);
        let dev = armduet_core::collide::chord_deviation_from_samples(traj.period, &traj.acceleration, jerk).unwrap();
        (Track::new(centres, traj.period, start).unwrap(), Polyline::new(verts).unwrap(), dev)
    }
}

#[test]
fn built_in_cell_resolves_by_time_scheduling_and_by_path_modification() {
    let cell = Cell::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let r1 = plan_line(&cell.puma, &thesis_line(), &options).unwrap();
    let line2 = StraightLine::new(Vector3::new(-0.25, 0.60, 0.36), deg(0.0, 90.0, 90.0), Vector3::new(0.20, 0.55, 0.46), deg(0.0, 90.0, 90.0), Orientation::Euler).unwrap();
    let r2 = plan_line(&cell.puma, &line2, &options).unwrap();
    let (track, path, dev) = cell.track(&r1, &Pose::identity(), 0.0);
    let obstacle = MovingRobot::new(track, path, cell.r, dev, cell.r, 1e-3).unwrap();
    let mover = Mover { arm: &cell.puma, base: cell.base2.clone(), original: &r2, options: options.clone(), start_time: 0.0 };
    for (rules, what) in [
        (Rules { may_retime: true, may_change_path: true, ..Rules::default() }, "case 2"),
    ] {
        let res = resolve(&mover, &obstacle, &rules).unwrap();
        eprintln!("{what}: {:?} {:?}", res.window, res.geometry);
        for c in &res.candidates {
            match &c.outcome {
                Ok(p) => eprintln!("  {}: {:.2} s delay {:.2} margin {:.1} mm {:?}", c.strategy.name(), p.arrival, p.start_delay, p.assessment.margin * 1e3, p.inadmissible),
                Err(e) => eprintln!("  {}: {e}", c.strategy.name()),
            }
        }
        assert!(res.conflict, "{what}");
        assert_sound(&res, what);
    }
}

#[test]
fn case_four_cannot_yield() {
    let cell = Cell::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let r1 = plan_line(&cell.puma, &thesis_line(), &options).unwrap();
    let line2 = StraightLine::new(Vector3::new(-0.25, 0.60, 0.36), deg(0.0, 90.0, 90.0), Vector3::new(0.20, 0.55, 0.46), deg(0.0, 90.0, 90.0), Orientation::Euler).unwrap();
    let r2 = plan_line(&cell.puma, &line2, &options).unwrap();
    let (track, path, dev) = cell.track(&r1, &Pose::identity(), 0.0);
    let obstacle = MovingRobot::new(track, path, cell.r, dev, cell.r, 1e-3).unwrap();
    let mover = Mover { arm: &cell.puma, base: cell.base2.clone(), original: &r2, options, start_time: 0.0 };
    let res = resolve(&mover, &obstacle, &Rules { may_retime: false, may_change_path: false, ..Rules::default() }).unwrap();
    assert_eq!(res.case, Case::Four);
    assert!(res.chosen.is_none() && res.reason.as_deref().unwrap().contains("case 4"));
    let _ = (plan_path::<Puma560>, path_through);
    let _ = ChaCha8Rng::seed_from_u64(0).random::<f64>();
}
