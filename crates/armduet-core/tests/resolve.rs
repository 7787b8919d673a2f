//! Conflict resolution (Section 4.4): Section 6.4 reproduced with its assumed
//! box, the cases of two moving robots, and seeded random conflicts.

mod resolve_support;

use armduet_core::plan::{plan_line, Method, Orientation, Phase, PlanOptions, Start, StraightLine, Trajectory};
use armduet_core::pose::Pose;
use armduet_core::prelude::*;
use armduet_core::resolve::{
    resolve, AssumedWindows, Case, Mover, MovingRobot, Rejection, Resolution, Rules, Strategy, Wait, Window,
};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resolve_support::{assert_sound, deg, Cell};

fn thesis_line() -> StraightLine {
    armduet_core::reference::thesis_line()
}

fn thesis_options() -> PlanOptions {
    let mut options = PlanOptions::thesis(0.01, Method::Thesis);
    options.start = Start::Flags(Configuration::new(-1, -1, 1));
    options
}

fn planned(r: &Resolution, strategy: Strategy) -> &armduet_core::resolve::Planned {
    let c = r.candidates.iter().find(|c| c.strategy == strategy).unwrap_or_else(|| panic!("{strategy:?} not tried"));
    c.planned().unwrap_or_else(|| panic!("{strategy:?}: {:?}", c.rejection().map(|r| r.to_string())))
}

#[test]
fn section_6_4_with_its_assumed_box() {
    let puma = Puma560::new();
    let options = thesis_options();
    let original = plan_line(&puma, &thesis_line(), &options).unwrap();
    let boxes =
        AssumedWindows::new(vec![Window { t_start: 0.42, t_end: 0.74, length_start: 0.049, length_end: 0.108 }])
            .unwrap();
    let mover =
        Mover { arm: &puma, base: Pose::identity(), original: &original, options: options.clone(), start_time: 0.0 };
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
    // Procedure TS as printed: the first segment (0 to l_s) hands over to
    // the second without a stop, and the curve clears the box with one split.
    let ts = planned(&r, Strategy::SpeedReduction { segments: 1, wait: Wait::None });
    assert!(ts.assessment.clear && ts.start_delay == 0.0);
    let v = &ts.trajectory.summary.verification;
    assert!(v.passed(), "{:?}", v.violations.first().map(|x| x.to_string()));
    let tr = &ts.trajectory;
    // One line, no rest set point before the final relaxation (no stop at l_s).
    assert_eq!(tr.segments.len(), 1);
    let first_move = tr.q.iter().position(|q| (q - tr.q[0]).norm() > 0.0).unwrap();
    let relax_from = tr.phase.iter().position(|p| *p == Phase::Relaxation).unwrap_or(tr.len());
    for k in first_move..relax_from {
        // 1e-12 rad: any servo step of the moving arm is orders of magnitude larger.
        assert!((tr.q[k] - tr.q[k - 1]).norm() > 1e-12, "the TS trajectory stands still at set point {k}");
    }
    // Table 6.7's phases: ACC-DEC (B), DEC-ACC (C, the hand-over short of l_s), ACC-DEC (D).
    let changes: Vec<(usize, Phase, Phase)> = (1..relax_from)
        .filter(|&k| tr.phase[k] != tr.phase[k - 1] && tr.phase[k - 1] != Phase::Dwell)
        .map(|k| (k - 1, tr.phase[k - 1], tr.phase[k]))
        .collect();
    let kinds: Vec<(Phase, Phase)> = changes.iter().map(|c| (c.1, c.2)).collect();
    assert_eq!(
        kinds,
        vec![
            (Phase::Acceleration, Phase::Deceleration),
            (Phase::Deceleration, Phase::Acceleration),
            (Phase::Acceleration, Phase::Deceleration)
        ]
    );
    let c = changes[1].0;
    let l_c = tr.length[c];
    // C stands short of l_s (the cut is 1 mm short of the box, 0.049 m) and
    // after the box has closed (0.74 s); the box is closed, so k T <= 0.74 with
    // a length in [l_s, l_e] would touch it.
    assert!(l_c < 0.049 && l_c > 0.045, "C at {l_c} m");
    for k in 0..tr.len() {
        let t = k as f64 * tr.period;
        assert!(
            !((0.42 - 1e-9..=0.74 + 1e-9).contains(&t) && (0.049..=0.108).contains(&tr.length[k])),
            "inside the box at {t} s"
        );
    }
    // The hand-over is moving: 26 mm/s at C when measured (1 mm/s would
    // already be a third of one servo step per period at 10 ms).
    let speed_c = tr.velocity[c].norm();
    assert!(speed_c > 1e-2, "speed {speed_c} m/s at C");
    // And it pays: TS arrives 0.24 s after the pure delay when measured,
    // where the segments from rest to rest arrived 0.61 s after it (2.34 s
    // against 1.73 s without relaxation); 0.35 s separates the two readings.
    assert!(ts.arrival - delay.arrival < 0.35, "TS {} s, delay {} s", ts.arrival, delay.arrival);
    // Conclusion (1) of Section 6.4 / eq. (4.34): speed reduction on l_s arrives later than the pure delay.
    assert!(ts.arrival > delay.arrival, "TS {} s, delay {} s", ts.arrival, delay.arrival);
    assert_eq!(r.candidates[r.chosen.unwrap()].strategy, Strategy::DelayAtStart);
    eprintln!(
        "Section 6.4: original {:.2} s, k_e - k_1 = {:.2} s, delay {:.2} s, TS {:.2} s (C at {:.2} s, {:.2} cm, {:.3} m/s)",
        original.summary.duration,
        formula,
        delay.arrival,
        ts.arrival,
        c as f64 * tr.period,
        l_c * 100.0,
        speed_c
    );
}

/// The built-in cell (`two_pumas_table`): robot 1 on the thesis line, robot 2
/// reaching across the table; both optimal at 10 ms. Robot 2 yields.
fn built_in_cell(cell: &Cell) -> (Trajectory, MovingRobot, PlanOptions) {
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let r1 = plan_line(&cell.puma, &thesis_line(), &options).unwrap();
    let line2 = StraightLine::new(
        Vector3::new(-0.25, 0.60, 0.36),
        deg(0.0, 90.0, 90.0),
        Vector3::new(0.20, 0.55, 0.46),
        deg(0.0, 90.0, 90.0),
        Orientation::Euler,
    )
    .unwrap();
    let r2 = plan_line(&cell.puma, &line2, &options).unwrap();
    let (track, path, dev) = cell.track(&r1, &Pose::identity(), 0.0);
    (r2, MovingRobot::new(track, path, cell.r, dev, cell.r, 1e-3).unwrap(), options)
}

#[test]
fn built_in_cell_resolves_by_passing_the_settled_robot() {
    let cell = Cell::new();
    let (r2, obstacle, options) = built_in_cell(&cell);
    let mover = Mover { arm: &cell.puma, base: cell.base2, original: &r2, options, start_time: 0.0 };
    let res =
        resolve(&mover, &obstacle, &Rules { may_retime: true, may_change_path: true, ..Rules::default() }).unwrap();
    assert!(res.conflict);
    assert_sound(&res, "case 2");
    // Robot 1 ends beside robot 2's path: no wait clears it; only the via
    // points around robot 1's settled sphere do.
    let chosen = &res.candidates[res.chosen.unwrap()];
    assert_eq!(chosen.strategy, Strategy::AroundSettled);
    let delay = res.candidates.iter().find(|c| c.strategy == Strategy::DelayAtStart).unwrap();
    // Typed: no wait up to robot 1's settling clears robot 2's path.
    assert!(matches!(delay.rejection(), Some(Rejection::NoWait { .. })), "{:?}", delay.outcome);
}

#[test]
fn case_four_cannot_yield() {
    let cell = Cell::new();
    let (r2, obstacle, options) = built_in_cell(&cell);
    let mover = Mover { arm: &cell.puma, base: cell.base2, original: &r2, options, start_time: 0.0 };
    let res =
        resolve(&mover, &obstacle, &Rules { may_retime: false, may_change_path: false, ..Rules::default() }).unwrap();
    assert_eq!(res.case, Case::Four);
    assert!(res.chosen.is_none() && res.reason().unwrap().contains("case 4"));
}

/// The C2 construction keeps both legs r from robot 1's segment, also when
/// half of that segment is a point (robot 1 at rest, or K1 at an end) and
/// for skew lines; each seeded case either does or is refused (typed).
#[test]
fn c2_legs_keep_the_radius_from_robot_1s_path() {
    use armduet_core::resolve::{detour_geometry, segment_closest};
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let r = 0.1;
    let mut built = 0;
    let v = |rng: &mut ChaCha8Rng, s: f64| {
        Vector3::new(rng.random_range(-s..s), rng.random_range(-s..s), rng.random_range(-s..s))
    };
    for case in 0..3000 {
        let a1 = v(&mut rng, 0.3);
        // A third at rest, a third ending near robot 2's line, a third generic.
        let b1 = match case % 3 {
            0 => a1,
            _ => a1 + v(&mut rng, 0.4),
        };
        let mid = if case % 3 == 1 { b1 } else { (a1 + b1) / 2.0 };
        let dir = v(&mut rng, 1.0).normalize();
        let a2 = mid + v(&mut rng, 0.05) - dir * rng.random_range(0.25..0.6);
        let b2 = mid + v(&mut rng, 0.05) + dir * rng.random_range(0.25..0.6);
        for side in [1.0, -1.0] {
            if let Ok(g) = detour_geometry(&a1, &b1, &a2, &b2, r, side) {
                built += 1;
                let d = segment_closest(&a1, &b1, &a2, &g.c2).2.min(segment_closest(&a1, &b1, &g.c2, &b2).2);
                // 1e-12 m: rounding of the closed-form distances.
                assert!(d >= r - 1e-12, "case {case} side {side}: legs {d} m from robot 1's path, r = {r}");
                assert!((g.via(g.d_act) - g.c2).norm() < 1e-12 && g.d_act > 0.0);
            }
        }
    }
    assert!(built > 1000, "only {built} constructions");
}

/// Waiting at the start inside a window is a contact (step TS4 before the start).
#[test]
fn a_wait_inside_an_assumed_window_is_not_clear() {
    let puma = Puma560::new();
    let options = thesis_options();
    let original = plan_line(&puma, &thesis_line(), &options).unwrap();
    // The robot rests at length 0 while it waits: a window over length 0 at 0.2-0.3 s blocks any wait.
    let boxes =
        AssumedWindows::new(vec![Window { t_start: 0.2, t_end: 0.3, length_start: 0.0, length_end: 0.05 }]).unwrap();
    let mover = Mover { arm: &puma, base: Pose::identity(), original: &original, options, start_time: 0.0 };
    let res = resolve(&mover, &boxes, &Rules::default()).unwrap();
    let delay = res.candidates.iter().find(|c| c.strategy == Strategy::DelayAtStart).unwrap();
    assert!(delay.planned().is_none(), "{:?}", delay.planned().map(|p| p.start_delay));
    assert!(res.chosen.is_none());
}

/// Pieces joined without a stop: bad cuts and the optimal method are typed
/// errors naming the cut, and a path without cuts is planned as by plan_path.
#[test]
fn joined_pieces_reject_bad_cuts() {
    use armduet_core::plan::{plan_path, plan_path_joined};
    let puma = Puma560::new();
    let line = [thesis_line()];
    let options = thesis_options();
    let total = line[0].length();
    for (cuts, name) in [
        (vec![-0.01], "cuts[0]"),
        (vec![total + 0.01], "cuts[0]"),
        (vec![0.05, 0.04], "cuts[1]"),
        (vec![f64::NAN], "cuts[0]"),
    ] {
        match plan_path_joined(&puma, &line, &options, &cuts) {
            Err(Error::InvalidParameter { name: n, .. }) => assert_eq!(n, name, "{cuts:?}"),
            other => panic!("{cuts:?}: {:?}", other.map(|t| t.len())),
        }
    }
    let optimal = PlanOptions { method: Method::Optimal, ..options.clone() };
    assert!(matches!(
        plan_path_joined(&puma, &line, &optimal, &[0.05]),
        Err(Error::InvalidParameter { name, .. }) if name == "cuts"
    ));
    // No cuts: the same set points as plan_path, bit for bit.
    let a = plan_path_joined(&puma, &line, &options, &[]).unwrap();
    let b = plan_path(&puma, &line, &options).unwrap();
    assert_eq!(a.q, b.q);
}
