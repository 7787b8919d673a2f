//! Cells of three to eight robots with tasks of several moves: the built-in
//! layout of three PUMAs around a table, two robots through the cell path
//! against the two-robot resolver, the baselines, typed failures, and
//! seeded random cells of three and four robots.
//!
//! Every solved cell is checked here independently of the coordinator: each
//! final trajectory by the verifier, the moves in order on the servo grid
//! (no move before the previous one and its dwell are over), the start and
//! end poses kept, and every pair by the swept check on sphere tracks
//! rebuilt from the joint vectors by forward kinematics.

use armduet_core::collide::{chord_deviation_from_samples, detect_swept, Polyline, Track};
use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine, Trajectory};
use armduet_core::pose::Pose;
use armduet_core::prelude::*;
use armduet_core::resolve::cell::{
    coordinate, interlocks, sequential, CellResolution, CellRobot, CellSettings, FailureKind, OrderSearch,
    ScheduleKind, TaskMove,
};
use armduet_core::resolve::{resolve, Mover, MovingRobot, Rules, Strategy};
use nalgebra::{Matrix3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Swept margin required beyond touching (m), as the scenarios' default.
const CLEARANCE: f64 = 1e-3;

fn deg(a: f64, b: f64, c: f64) -> Vector3<f64> {
    Vector3::new(a.to_radians(), b.to_radians(), c.to_radians())
}

fn yaw(angle_deg: f64) -> Matrix3<f64> {
    let (s, c) = angle_deg.to_radians().sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// A robot of a test cell: base pose, planned moves, dwells, rules.
struct Placed {
    name: String,
    base: Pose,
    moves: Vec<Trajectory>,
    dwells: Vec<f64>,
    rules: Rules,
}

fn line(a: [f64; 3], b: [f64; 3]) -> StraightLine {
    let e = deg(0.0, 90.0, 90.0);
    StraightLine::new(Vector3::from(a), e, Vector3::from(b), e, Orientation::Euler).unwrap()
}

fn cell_robots<'a>(puma: &'a Puma560, placed: &'a [Placed], options: &PlanOptions) -> Vec<CellRobot<'a>> {
    placed
        .iter()
        .map(|p| CellRobot {
            name: p.name.clone(),
            arm: puma,
            base: p.base,
            radius: 0.1,
            start_time: 0.0,
            moves: p
                .moves
                .iter()
                .enumerate()
                .map(|(i, t)| TaskMove {
                    trajectory: t,
                    options: options.clone(),
                    dwell: p.dwells[i],
                    earliest_start: None,
                    plan: i,
                })
                .collect(),
            stands_at: None,
            rules: p.rules.clone(),
        })
        .collect()
}

/// The built-in layout (`three_pumas_table`): three PUMAs at 120 degrees
/// around a table, each picking on its side and placing near the centre, a
/// cycle of four moves (approach and pick, retreat to above the place, place,
/// return) with 0.3 s dwells at the pick and at the place.
fn table_cell(puma: &Puma560, options: &PlanOptions, cycles: usize) -> Vec<Placed> {
    let (a, p, c, q) = ([-0.30, 0.40, 0.40], [-0.30, 0.40, 0.25], [0.0, 0.52, 0.40], [0.0, 0.52, 0.25]);
    let cycle = [line(a, p), line(p, c), line(c, q), line(q, a)];
    let planned: Vec<Trajectory> = cycle.iter().map(|l| plan_line(puma, l, options).unwrap()).collect();
    (0..3)
        .map(|k| {
            let phi = (-90.0 + 120.0 * k as f64).to_radians();
            Placed {
                name: ["west", "north", "east"][k].into(),
                base: Pose {
                    position: Vector3::new(0.6 * phi.cos(), 0.6 * phi.sin(), 0.0),
                    rotation: yaw(-90.0 + 120.0 * k as f64 + 90.0),
                },
                moves: (0..cycles).flat_map(|_| planned.iter().cloned()).collect(),
                // North releases its part more slowly, as in the scenario.
                dwells: (0..cycles).flat_map(|_| [0.3, 0.0, if k == 1 { 0.5 } else { 0.3 }, 0.0]).collect(),
                rules: Rules::default(),
            }
        })
        .collect()
}

/// Sphere centres (world) of a timed task rebuilt from the joint vectors by
/// forward kinematics, at rest between moves, from the first start.
fn fk_track(puma: &Puma560, base: &Pose, moves: &[(&Trajectory, f64)], period: f64) -> Track {
    let mut centres: Vec<Vector3<f64>> = Vec::new();
    let mut t = moves[0].1;
    for (traj, start) in moves {
        let gap = ((start - t) / period).round();
        assert!(gap >= 0.0, "a move starts {} s before the previous one ends", t - start);
        let world: Vec<Vector3<f64>> =
            traj.q.iter().map(|q| base.rotation * puma.fk(q).position + base.position).collect();
        if let Some(&last) = centres.last() {
            // 1e-9 m: FK of the same joint vector, the previous move's last and this one's first.
            assert!((last - world[0]).norm() < 1e-9, "the move does not start where the previous one ended");
            centres.extend(std::iter::repeat_n(last, gap as usize));
            centres.extend_from_slice(&world[1..]);
        } else {
            centres.extend_from_slice(&world);
        }
        t = start + traj.summary.duration;
    }
    Track::new(centres, period, moves[0].1).unwrap()
}

fn deviation_of(moves: &[&Trajectory], period: f64) -> f64 {
    let acc: Vec<Vector3<f64>> = moves.iter().flat_map(|m| m.acceleration.iter().copied()).collect();
    let jerk = acc.windows(2).map(|w| (w[1] - w[0]).norm() / period).fold(0.0, f64::max);
    chord_deviation_from_samples(period, &acc, jerk).unwrap()
}

/// The kept order of a solved cell, checked independently (see the module doc).
fn assert_sound(puma: &Puma560, robots: &[CellRobot<'_>], res: &CellResolution, what: &str) {
    let order = res
        .best()
        .unwrap_or_else(|| panic!("{what}: unsolved: {:?}", res.orders.iter().map(|o| &o.failure).collect::<Vec<_>>()));
    let period = robots[0].moves[0].trajectory.period;
    let lines = order.timelines(robots.len());
    let mut tracks = Vec::new();
    for (i, r) in robots.iter().enumerate() {
        let line = lines[i].unwrap_or_else(|| panic!("{what}: {} has no timeline", r.name));
        assert_eq!(line.moves.len(), r.moves.len(), "{what}: {} runs every move", r.name);
        let mut free = r.start_time;
        for (k, (m, planned)) in line.moves.iter().zip(&r.moves).enumerate() {
            let v = &m.trajectory.summary.verification;
            assert!(v.passed(), "{what}: {} move {k}: {} violations", r.name, v.violations.len());
            // 1e-9 s: starts are whole periods from the cell's start.
            assert!(m.start >= free - 1e-9, "{what}: {} move {k} starts at {} s, before {free} s", r.name, m.start);
            assert!(((m.start - r.start_time) / period - ((m.start - r.start_time) / period).round()).abs() < 1e-6);
            // The same start and end poses (1e-9 m: the planner's own tolerance on the path).
            let (q0, q1) = (m.trajectory.q[0], *m.trajectory.q.last().unwrap());
            assert!((puma.fk(&q0).position - puma.fk(&planned.trajectory.q[0]).position).norm() < 1e-9);
            assert!((puma.fk(&q1).position - planned.trajectory.segments.last().unwrap().p1).norm() < 1e-9);
            free = m.arrival + planned.dwell;
        }
        let timed: Vec<(&Trajectory, f64)> = line.moves.iter().map(|m| (&m.trajectory, m.start)).collect();
        let devs: Vec<&Trajectory> = line.moves.iter().map(|m| &m.trajectory).collect();
        tracks.push((fk_track(puma, &r.base, &timed, period), deviation_of(&devs, period)));
    }
    for a in 0..robots.len() {
        for b in a + 1..robots.len() {
            let s = detect_swept(&tracks[a].0, &tracks[b].0, 0.1, 0.1, tracks[a].1, tracks[b].1).unwrap();
            // The coordinator keeps CLEARANCE beyond touching, with each move's own chord bound; the bound
            // over all moves used here is larger by at most the spread of those bounds (< 0.1 mm at 10 ms).
            assert!(
                !s.collides() && s.min_margin >= CLEARANCE - 1e-4,
                "{what}: {}-{}: margin {} m",
                robots[a].name,
                robots[b].name,
                s.min_margin
            );
        }
    }
}

#[test]
fn three_pumas_around_a_table_are_coordinated() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let placed = table_cell(&puma, &options, 2);
    let robots = cell_robots(&puma, &placed, &options);
    let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::Best(vec![0, 1, 2]), max_orders: 32 };
    let res = coordinate(&robots, &settings).unwrap();
    assert_sound(&puma, &robots, &res, "table");
    let best = res.best().unwrap().makespan.unwrap();
    // The nominal plans collide at the table's centre: someone waits.
    assert!(best > res.lower_bound + 0.05, "makespan {best} s, lower bound {} s", res.lower_bound);
    // Every order was tried (3! = 6) and the kept one is the shortest.
    assert_eq!(res.orders.iter().filter(|o| o.kind == ScheduleKind::Order).count(), 6);
    assert!(res.orders.iter().filter_map(|o| o.makespan).all(|t| t >= best - 1e-9));
    let seq = sequential(&robots, &[res.best().unwrap().order.clone()], CLEARANCE).unwrap();
    // One robot at a time: the sum of the tasks (1e-9 s: rounding of whole periods).
    let tasks: f64 = robots.iter().map(CellRobot::nominal_end).sum();
    assert!((seq.makespan.unwrap() - tasks).abs() < 1e-9);
    assert!(best < seq.makespan.unwrap());
    let lock = interlocks(&robots, &[0, 1, 2], CLEARANCE).unwrap();
    let kinds: Vec<(ScheduleKind, Option<f64>)> = res.orders.iter().map(|o| (o.kind, o.makespan)).collect();
    if std::env::var("ARMDUET_DEBUG").is_ok() {
        for o in res.orders.iter().filter(|o| o.kind == ScheduleKind::Interleaved) {
            eprintln!(
                "failure: {:?}",
                o.failure.as_ref().map(|f| (f.robot, f.move_index, f.blocking, f.kind.to_string()))
            );
            for r in &o.robots {
                let seq: Vec<(usize, bool, f64)> =
                    r.resolutions.iter().map(|m| (m.move_index, m.resolution.chosen.is_some(), m.span.from)).collect();
                eprintln!("robot {}: {seq:?}", r.robot);
            }
        }
    }
    eprintln!(
        "table: makespan {best:.2} s, lower bound {:.2} s, sequential {:.2} s, interlocks {:?} s; {kinds:?}",
        res.lower_bound,
        seq.makespan.unwrap(),
        lock.makespan
    );
}

/// Two robots with one move each: the cell path gives what the two-robot
/// resolver gives (the same choice, arrival and set points).
#[test]
fn two_robots_through_the_cell_match_the_resolver() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let r1 = plan_line(&puma, &line([-0.35, 0.50, 0.25], [0.35, 0.50, 0.25]), &options).unwrap();
    let r2 = plan_line(&puma, &line([0.0, 0.48, 0.55], [0.0, 0.55, 0.25]), &options).unwrap();
    let base2 = Pose { position: Vector3::new(0.0, 1.1, 0.0), rotation: yaw(180.0) };
    let placed = vec![
        Placed {
            name: "robot1".into(),
            base: Pose::identity(),
            moves: vec![r1.clone()],
            dwells: vec![0.0],
            rules: Rules::default(),
        },
        Placed {
            name: "robot2".into(),
            base: base2,
            moves: vec![r2.clone()],
            dwells: vec![0.0],
            rules: Rules::default(),
        },
    ];
    let robots = cell_robots(&puma, &placed, &options);
    let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::FirstSolved(vec![0, 1]), max_orders: 32 };
    let res = coordinate(&robots, &settings).unwrap();
    assert_sound(&puma, &robots, &res, "two robots");
    let order = res.best().unwrap();
    assert_eq!(order.order, vec![0, 1]);
    // The resolver alone, with robot 1's track as the obstacle.
    let centres: Vec<Vector3<f64>> = r1.position.clone();
    let path = Polyline::new(vec![r1.segments[0].p0, r1.segments[0].p1]).unwrap();
    let obstacle = MovingRobot::new(
        Track::new(centres, 0.01, 0.0).unwrap(),
        path,
        0.1,
        deviation_of(&[&r1], 0.01),
        0.1,
        CLEARANCE,
    )
    .unwrap();
    let mover = Mover { arm: &puma, base: base2, original: &r2, options: options.clone(), start_time: 0.0 };
    let alone = resolve(&mover, &obstacle, &Rules::default()).unwrap();
    let chosen = alone.chosen().expect("case 1 resolves");
    let timed = &order.timelines(2)[1].unwrap().moves[0];
    assert_eq!(timed.strategy, alone.candidates[alone.chosen.unwrap()].strategy);
    assert_eq!(timed.start, chosen.start_time);
    assert_eq!(timed.arrival, chosen.arrival);
    assert_eq!(timed.trajectory.q, chosen.trajectory.q);
    assert!(timed.strategy != Strategy::Original, "the lines cross: robot 2 must yield");
}

/// The interlock baseline, when it completes, never lets two robots into one
/// zone: its executed tracks keep the clearance.
#[test]
fn interlocks_keep_robots_apart() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    // Two of the table's robots: one zone at the centre, two robots.
    let placed: Vec<Placed> = table_cell(&puma, &options, 1).into_iter().take(2).collect();
    let robots = cell_robots(&puma, &placed, &options);
    let b = interlocks(&robots, &[0, 1], CLEARANCE).unwrap();
    let makespan = b.makespan.unwrap_or_else(|| panic!("{:?}", b.failure));
    assert!(b.failure.is_none());
    // Both want the centre; one waits for the other to leave it.
    assert!(b.waits.iter().sum::<f64>() > 0.0, "nobody waits: {:?}", b.waits);
    let devs: Vec<f64> = placed.iter().map(|p| deviation_of(&p.moves.iter().collect::<Vec<_>>(), 0.01)).collect();
    let s = detect_swept(&b.tracks[0], &b.tracks[1], 0.1, 0.1, devs[0], devs[1]).unwrap();
    assert!(s.min_margin >= CLEARANCE - 1e-12, "margin {} m", s.min_margin);
    assert!(makespan > robots[0].nominal_end());
}

/// A robot that stands in another's path, with nothing it may do: a typed
/// failure naming the pair, in every order.
#[test]
fn a_robot_standing_in_the_way_is_a_typed_failure() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let r1 = plan_line(&puma, &line([-0.35, 0.50, 0.25], [0.35, 0.50, 0.25]), &options).unwrap();
    let placed = vec![Placed {
        name: "mover".into(),
        base: Pose::identity(),
        moves: vec![r1],
        dwells: vec![0.0],
        rules: Rules { may_change_path: false, ..Rules::default() },
    }];
    let mut robots = cell_robots(&puma, &placed, &options);
    robots.push(CellRobot {
        name: "column".into(),
        arm: &puma,
        base: Pose { position: Vector3::new(0.0, 1.1, 0.0), rotation: yaw(180.0) },
        radius: 0.1,
        start_time: 0.0,
        moves: Vec::new(),
        stands_at: Some(Vector3::new(0.0, 0.5, 0.25)),
        rules: Rules::default(),
    });
    let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::Best(vec![0, 1]), max_orders: 32 };
    let res = coordinate(&robots, &settings).unwrap();
    assert!(res.kept.is_none());
    // The column stands still: it comes first in every order, so there is one robot order, and the
    // interleaved schedule fails the same way.
    assert_eq!(res.orders.iter().filter(|o| o.kind == ScheduleKind::Order).count(), 1);
    for o in &res.orders {
        let f = o.failure.as_ref().unwrap();
        assert_eq!((f.robot, f.blocking, f.move_index), (0, Some(1), Some(0)));
        assert!(f.settled, "{f:?}");
        assert!(
            matches!(&f.kind, FailureKind::Unresolved(why) if why.starts_with("no solution under these constraints"))
        );
    }
    assert!(res.deadlock());
}

fn cases() -> usize {
    std::env::var("ARMDUET_CELL_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(6)
}

/// A random cell: `n` robots at equal angles on a circle of radius 0.62 to
/// 0.72 m about the table's centre, each facing it, with 2 to 4 connected
/// moves between random points over the table (base frame x in [-0.3, 0.3] m,
/// y in [0.35, 0.62] m, z in [0.15, 0.5] m), dwells of 0 to 0.3 s. Rules:
/// delays only for every third cell, else speed reduction allowed and, for
/// one robot in three, path changes too. None when a move has no plan or
/// two robots' spheres overlap at their start or final poses.
fn random_cell(
    rng: &mut ChaCha8Rng,
    puma: &Puma560,
    options: &PlanOptions,
    n: usize,
    delays_only: bool,
) -> Option<Vec<Placed>> {
    let radius = rng.random_range(0.62..0.72);
    let mut placed = Vec::new();
    for k in 0..n {
        let phi = 360.0 * k as f64 / n as f64 - 90.0;
        let base = Pose {
            position: Vector3::new(radius * phi.to_radians().cos(), radius * phi.to_radians().sin(), 0.0),
            rotation: yaw(phi + 90.0),
        };
        let count = rng.random_range(2..=4);
        let point = |rng: &mut ChaCha8Rng| {
            [rng.random_range(-0.3..0.3), rng.random_range(0.35..0.62), rng.random_range(0.15..0.5)]
        };
        let mut at = point(rng);
        let mut moves = Vec::new();
        for _ in 0..count {
            let next = point(rng);
            moves.push(plan_line(puma, &line(at, next), options).ok()?);
            at = next;
        }
        let dwells = (0..count).map(|_| (rng.random_range(0..=15) as f64) * options.period).collect();
        let rules = if delays_only {
            Rules { may_reduce_speed: false, ..Rules::default() }
        } else {
            Rules { may_change_path: rng.random_range(0..3) == 0, bisections: 3, ..Rules::default() }
        };
        placed.push(Placed { name: format!("r{k}"), base, moves, dwells, rules });
    }
    // Start and final poses apart by the radius sum and the clearance.
    let ends = |p: &Placed, last: bool| {
        let t = if last { p.moves.last().unwrap() } else { &p.moves[0] };
        let x = if last { *t.position.last().unwrap() } else { t.position[0] };
        p.base.rotation * x + p.base.position
    };
    for a in 0..n {
        for b in a + 1..n {
            for last in [false, true] {
                if (ends(&placed[a], last) - ends(&placed[b], last)).norm() < 0.2 + 0.01 {
                    return None;
                }
            }
        }
    }
    Some(placed)
}

/// Seeded random cells of three and four robots (`ARMDUET_CELL_CASES`, 6 by
/// default): each ends in a sound plan (checked as the module doc says) or in
/// a typed failure per order; never an error. Prints the solved fraction and
/// the makespans against the lower bound and the baselines.
#[test]
fn random_cells_end_in_a_sound_plan_or_typed_failures() {
    let puma = Puma560::new();
    // 20 ms: the same procedures as at 10 ms on half the set points.
    let mut options = PlanOptions::thesis(0.02, Method::Optimal);
    options.max_periods = 2_000;
    let total = cases();
    let mut rng = ChaCha8Rng::seed_from_u64(20261215);
    let (mut solved, mut n, mut tries) = (0, 0, 0);
    let (mut ratio_seq, mut ratio_lock, mut locks) = (0.0, 0.0, 0);
    while n < total {
        tries += 1;
        assert!(tries < 20 * total.max(1), "too few plannable cells ({n} in {tries})");
        let robots_n = 3 + n % 2;
        let Some(placed) = random_cell(&mut rng, &puma, &options, robots_n, n % 3 == 0) else { continue };
        n += 1;
        let robots = cell_robots(&puma, &placed, &options);
        let order: Vec<usize> = (0..robots_n).collect();
        let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::Best(order.clone()), max_orders: 32 };
        let res = coordinate(&robots, &settings).unwrap_or_else(|e| panic!("cell {n}: {e}"));
        match res.best() {
            None => {
                for o in &res.orders {
                    let f = o.failure.as_ref().expect("an unsolved order says why");
                    assert!(f.robot < robots_n && f.blocking.is_none_or(|b| b < robots_n && b != f.robot));
                    assert!(!f.kind.to_string().is_empty());
                }
            }
            Some(best) => {
                solved += 1;
                assert_sound(&puma, &robots, &res, &format!("cell {n}"));
                let t = best.makespan.unwrap();
                assert!(t >= res.lower_bound - 1e-9);
                let seq = sequential(&robots, std::slice::from_ref(&best.order), CLEARANCE).unwrap();
                ratio_seq += t / seq.makespan.unwrap();
                let lock = interlocks(&robots, &order, CLEARANCE).unwrap();
                if let Some(m) = lock.makespan {
                    locks += 1;
                    ratio_lock += t / m;
                }
            }
        }
    }
    eprintln!(
        "random cells: {solved} of {total} solved ({tries} drawn); mean makespan / sequential {:.3}, / interlocks {:.3} ({locks} cells where interlocks complete)",
        ratio_seq / solved.max(1) as f64,
        ratio_lock / locks.max(1) as f64
    );
    assert!(solved * 2 >= total, "only {solved} of {total} solved");
}
