//! Conflict resolution (Section 4.4): Section 6.4 reproduced with its assumed
//! box, the cases of two moving robots, and seeded random conflicts.

use armduet_core::collide::{Polyline, Track};
use armduet_core::plan::{plan_line, Method, Orientation, Phase, PlanOptions, Start, StraightLine, Trajectory};
use armduet_core::pose::Pose;
use armduet_core::prelude::*;
use armduet_core::resolve::{
    resolve, AssumedWindows, Case, Mover, MovingRobot, Rejection, Resolution, Rules, Strategy, Wait, Window,
};
use armduet_core::verify::LINE_TOLERANCE;
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn deg(a: f64, b: f64, c: f64) -> Vector3<f64> {
    Vector3::new(a.to_radians(), b.to_radians(), c.to_radians())
}

fn thesis_line() -> StraightLine {
    armduet_core::reference::thesis_line()
}

fn thesis_options() -> PlanOptions {
    let mut options = PlanOptions::thesis(0.01, Method::Thesis);
    options.start = Start::Flags(Configuration::new(-1, -1, 1));
    options
}

/// Every chosen plan: verified, on its own path, and clear.
fn assert_sound(r: &Resolution, what: &str) {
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

fn cases() -> usize {
    std::env::var("ARMDUET_CONFLICT_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(300)
}

/// Progress on stderr every tenth of the cases (`ARMDUET_QUIET` silences it).
fn progress(label: &str, n: usize, total: usize) {
    let every = (total / 10).max(1);
    if n > 0 && n % every == 0 && std::env::var("ARMDUET_QUIET").map_or(true, |v| v.is_empty() || v == "0") {
        eprintln!("{label}: {n}/{total} cases");
    }
}

/// A random straight line of `robot` (base pose `base`) through a point near
/// `meet` (world): direction and lengths random, orientation (0, 90, 90) deg
/// turned by up to 20 deg about each axis, in the base frame.
fn line_through(rng: &mut ChaCha8Rng, base: &Pose, meet: &Vector3<f64>) -> StraightLine {
    let dir =
        Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize();
    let offset =
        Vector3::new(rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05), rng.random_range(-0.05..0.05));
    let a = meet + offset - dir * rng.random_range(0.15..0.35);
    let b = meet + offset + dir * rng.random_range(0.15..0.35);
    let inv = base.rotation.transpose();
    let (pa, pb) = (inv * (a - base.position), inv * (b - base.position));
    let e = |rng: &mut ChaCha8Rng| {
        deg(rng.random_range(-20.0..20.0), 90.0 + rng.random_range(-20.0..0.0), 90.0 + rng.random_range(-20.0..20.0))
    };
    let (ea, eb) = (e(rng), e(rng));
    StraightLine::new(pa, ea, pb, eb, Orientation::Euler).unwrap()
}

/// Seeded random two-robot conflicts: both lines pass near one meeting point
/// and their planned trajectories collide (swept check). Each is resolved with
/// random rules (cases 1-3, random start-delay limits and deadlines); the
/// answer is a plan that is verified and clear by a swept check run here
/// again, or a typed "no solution", never an error.
/// What one worker of the property test found.
#[derive(Default)]
struct Tally {
    solved: usize,
    unsolved: usize,
    tries: usize,
    by_strategy: std::collections::BTreeMap<String, usize>,
}

/// `total` seeded random conflicts (seed `seed`), each resolved and checked.
fn random_conflicts(seed: u64, total: usize, label: &str) -> Tally {
    let cell = Cell::new();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    // 20 ms: the same procedures as at 10 ms on half the set points.
    let mut options = PlanOptions::thesis(0.02, Method::Optimal);
    options.max_periods = 2_000;
    let Tally { mut solved, mut unsolved, mut tries, mut by_strategy } = Tally::default();
    let mut n = 0;
    while n < total {
        tries += 1;
        assert!(tries < 40 * total, "too few conflicts among random lines ({n} in {tries})");
        let meet =
            Vector3::new(rng.random_range(-0.25..0.25), rng.random_range(0.45..0.65), rng.random_range(0.15..0.5));
        let l1 = line_through(&mut rng, &Pose::identity(), &meet);
        let l2 = line_through(&mut rng, &cell.base2, &meet);
        let (Ok(r1), Ok(r2)) = (plan_line(&cell.puma, &l1, &options), plan_line(&cell.puma, &l2, &options)) else {
            continue;
        };
        let start2 = rng.random_range(0..10) as f64 * options.period;
        let (track, path, dev) = cell.track(&r1, &Pose::identity(), 0.0);
        let (track2, _, dev2) = cell.track(&r2, &cell.base2, start2);
        let before = armduet_core::collide::detect_swept(&track, &track2, cell.r, cell.r, dev, dev2).unwrap();
        if !before.collides() {
            continue;
        }
        progress(label, n, total);
        n += 1;
        let obstacle = MovingRobot::new(track.clone(), path, cell.r, dev, cell.r, 1e-3).unwrap();
        let mover =
            Mover { arm: &cell.puma, base: cell.base2, original: &r2, options: options.clone(), start_time: start2 };
        let arrival = start2 + r2.summary.duration;
        let rules = match n % 10 {
            0..=4 => Rules { may_retime: true, may_change_path: false, ..Rules::default() },
            5..=7 => Rules {
                may_retime: true,
                may_change_path: true,
                max_start_delay: Some(rng.random_range(0.0..1.0)),
                bisections: 4,
                ..Rules::default()
            },
            _ => Rules {
                may_retime: false,
                may_change_path: true,
                deadline: Some(arrival + rng.random_range(0.0..3.0)),
                bisections: 4,
                ..Rules::default()
            },
        };
        let res = resolve(&mover, &obstacle, &rules).unwrap_or_else(|e| panic!("case {n}: resolve failed: {e}"));
        assert!(res.conflict);
        match res.chosen() {
            None => {
                unsolved += 1;
                if std::env::var("ARMDUET_DEBUG").is_ok() {
                    eprintln!(
                        "case {n} ({:?}): {}",
                        res.case,
                        res.reason().unwrap_or_default().chars().take(900).collect::<String>()
                    );
                }
                assert!(
                    res.reason().is_some_and(|r| r.starts_with("no solution under these constraints")),
                    "case {n}: {:?}",
                    res.reason()
                );
            }
            Some(p) => {
                solved += 1;
                *by_strategy.entry(res.candidates[res.chosen.unwrap()].strategy.name()).or_default() += 1;
                assert_sound(&res, &format!("case {n}"));
                // Independently of the candidate's own assessment: the swept check again,
                // from the chosen trajectory's set points and the deviation bound of its samples.
                let (after, _, dev_after) = cell.track(&p.trajectory, &cell.base2, p.start_time);
                let swept =
                    armduet_core::collide::detect_swept(&track, &after, cell.r, cell.r, dev, dev_after).unwrap();
                assert!(!swept.collides() && swept.min_margin >= 1e-3 - 1e-12, "case {n}: margin {}", swept.min_margin);
                if let Some(allow) = rules.max_start_delay {
                    assert!(p.start_delay <= allow + 1e-9);
                }
                if let Some(deadline) = rules.deadline {
                    assert!(p.arrival <= deadline + 1e-9);
                }
                // The same start and end poses as before.
                let (q0, q1) = (p.trajectory.q[0], *p.trajectory.q.last().unwrap());
                assert!((q0 - r2.q[0]).norm() < 1e-12);
                assert!((cell.puma.fk(&q1).position - l2.p1).norm() < 1e-9, "case {n}: ends elsewhere");
            }
        }
    }
    Tally { solved, unsolved, tries, by_strategy }
}

/// Seeded random two-robot conflicts, split over the machine's cores (each
/// worker has its own seed, so the set of cases depends on the worker count
/// only through which seeds run; with 2 workers it is fixed).
#[test]
fn random_conflicts_end_in_a_verified_clear_plan_or_no_solution() {
    let total = cases();
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get()).clamp(1, 4).min(total.max(1));
    let tallies: Vec<Tally> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let share = total / workers + usize::from(w < total % workers);
                scope.spawn(move || {
                    random_conflicts(20261213 + w as u64, share, &format!("random conflicts, worker {w}"))
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().expect("a worker panicked; its message is above")).collect()
    });
    let solved: usize = tallies.iter().map(|t| t.solved).sum();
    let unsolved: usize = tallies.iter().map(|t| t.unsolved).sum();
    let tries: usize = tallies.iter().map(|t| t.tries).sum();
    let mut by_strategy = std::collections::BTreeMap::<String, usize>::new();
    for t in &tallies {
        for (k, v) in &t.by_strategy {
            *by_strategy.entry(k.clone()).or_default() += v;
        }
    }
    assert_eq!(solved + unsolved, total);
    eprintln!("random conflicts: {solved} solved, {unsolved} without a solution, {tries} line pairs drawn ({workers} workers); chosen: {by_strategy:?}");
    // The positive path must be exercised too (about a third of these conflicts have a solution).
    assert!(solved >= total / 5, "only {solved} of {total} solved");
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
