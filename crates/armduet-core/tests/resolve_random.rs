//! Seeded random two-robot conflicts (Section 4.4): every one ends in a
//! verified, clear plan or a typed "no solution".

mod resolve_support;

use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine};
use armduet_core::pose::Pose;
use armduet_core::prelude::*;
use armduet_core::resolve::{resolve, Mover, MovingRobot, Rules};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use resolve_support::{assert_sound, deg, Cell};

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
