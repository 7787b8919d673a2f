//! Shared by the cell tests (`cells.rs`, `cells_random.rs`): the placed
//! PUMAs, the table layout, and the independent check of a solved cell
//! (verifier, servo grid, poses, and every pair by the swept check on sphere
//! tracks rebuilt by forward kinematics). Each test file uses a part of it.
#![allow(dead_code, unused_imports)]

pub(crate) use armduet_core::collide::{chord_deviation_from_samples, detect_swept, Polyline, Track};
pub(crate) use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine, Trajectory};
pub(crate) use armduet_core::pose::Pose;
pub(crate) use armduet_core::prelude::*;
pub(crate) use armduet_core::resolve::cell::{
    coordinate, interlocks, sequential, CellResolution, CellRobot, CellSettings, FailureKind, OrderSearch,
    ScheduleKind, TaskMove,
};
pub(crate) use armduet_core::resolve::{resolve, Mover, MovingRobot, Rules, Strategy};
pub(crate) use nalgebra::{Matrix3, Vector3};
pub(crate) use rand::{Rng, SeedableRng};
pub(crate) use rand_chacha::ChaCha8Rng;

/// Swept margin required beyond touching (m), as the scenarios' default.
pub(crate) const CLEARANCE: f64 = 1e-3;

pub(crate) fn deg(a: f64, b: f64, c: f64) -> Vector3<f64> {
    Vector3::new(a.to_radians(), b.to_radians(), c.to_radians())
}

pub(crate) fn yaw(angle_deg: f64) -> Matrix3<f64> {
    let (s, c) = angle_deg.to_radians().sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

/// A robot of a test cell: base pose, planned moves, dwells, rules.
pub(crate) struct Placed {
    pub(crate) name: String,
    pub(crate) base: Pose,
    pub(crate) moves: Vec<Trajectory>,
    pub(crate) dwells: Vec<f64>,
    pub(crate) rules: Rules,
}

pub(crate) fn line(a: [f64; 3], b: [f64; 3]) -> StraightLine {
    let e = deg(0.0, 90.0, 90.0);
    StraightLine::new(Vector3::from(a), e, Vector3::from(b), e, Orientation::Euler).unwrap()
}

pub(crate) fn cell_robots<'a>(puma: &'a Puma560, placed: &'a [Placed], options: &PlanOptions) -> Vec<CellRobot<'a>> {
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
pub(crate) fn table_cell(puma: &Puma560, options: &PlanOptions, cycles: usize) -> Vec<Placed> {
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
pub(crate) fn fk_track(puma: &Puma560, base: &Pose, moves: &[(&Trajectory, f64)], period: f64) -> Track {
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

pub(crate) fn deviation_of(moves: &[&Trajectory], period: f64) -> f64 {
    let acc: Vec<Vector3<f64>> = moves.iter().flat_map(|m| m.acceleration.iter().copied()).collect();
    let jerk = acc.windows(2).map(|w| (w[1] - w[0]).norm() / period).fold(0.0, f64::max);
    chord_deviation_from_samples(period, &acc, jerk).unwrap()
}

/// The kept order of a solved cell, checked independently (see the module doc).
pub(crate) fn assert_sound(puma: &Puma560, robots: &[CellRobot<'_>], res: &CellResolution, what: &str) {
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
