//! The chunk delay of a task (`resolve/cell/task.rs`, `chunk_delay`) when a
//! later move's earliest start binds inside the chunk.
//!
//! A move that cannot leave the previous move's end in time goes with the
//! moves before it, unchanged, after one wait before the first. The wait is
//! searched on the chunk's shape: the moves at their nominal times, each
//! move after an earliest start that binds waiting for it. The answer must
//! be that shape shifted by the wait. Planning the moves again from the new
//! departure instead (the code before stop 20) starts the move whose
//! earliest start bound sooner than in the checked shape: the gap to its
//! earliest start absorbs part of the wait. Here a hand-built obstacle
//! sphere is where that earlier move would run, so that the unchecked shape
//! collides and the checked one does not.

mod cells_support;
use armduet_core::collide::{Polyline, Track};
use armduet_core::resolve::cell::task::resolve_task;
use armduet_core::resolve::cell::{TimedMove, Timeline};
use armduet_core::resolve::PlanCache;
use cells_support::*;

/// Sphere radius of both robots (m), as the cell tests use.
const RADIUS: f64 = 0.1;

/// Centres of a sphere that stands at `rest` and visits each of `visits`
/// (point, arrival, departure in s) on the servo grid, moving straight there
/// and back in `travel` s.
fn visiting_track(rest: Vector3<f64>, visits: &[(Vector3<f64>, f64, f64)], travel: f64, period: f64) -> Track {
    let end = visits.last().map_or(0.0, |v| v.2) + travel + 1.0;
    let steps = (end / period).round() as usize;
    let at = |t: f64| -> Vector3<f64> {
        for &(p, arrive, leave) in visits {
            if t >= arrive - travel && t <= leave + travel {
                let u = if t < arrive {
                    (t - (arrive - travel)) / travel
                } else if t > leave {
                    1.0 - (t - leave) / travel
                } else {
                    1.0
                };
                return rest + (p - rest) * u;
            }
        }
        rest
    };
    Track::new((0..=steps).map(|k| at(k as f64 * period)).collect(), period, 0.0).unwrap()
}

#[test]
fn a_chunk_with_a_binding_earliest_start_runs_as_checked() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let period = options.period;
    // The yielding robot (base at the origin, so base frame = world): from
    // s0 to p, then from p to c, which may start no earlier than 3 s after
    // its arrival at p. Pairwise 0.30 m or more apart.
    let s0 = [0.25, 0.40, 0.35];
    let p = [-0.05, 0.40, 0.35];
    let c = [-0.05, 0.70, 0.35];
    let first = plan_line(&puma, &line(s0, p), &options).unwrap();
    let second = plan_line(&puma, &line(p, c), &options).unwrap();
    let a0 = first.summary.duration;
    let d1 = second.summary.duration;
    let gap = 3.0;
    let e1 = a0 + gap;
    let mover = CellRobot {
        name: "mover".into(),
        arm: &puma,
        base: Pose::identity(),
        radius: RADIUS,
        start_time: 0.0,
        moves: vec![
            TaskMove { trajectory: &first, options: options.clone(), dwell: 0.0, earliest_start: None, plan: 0 },
            TaskMove { trajectory: &second, options: options.clone(), dwell: 0.0, earliest_start: Some(e1), plan: 1 },
        ],
        stands_at: None,
        rules: Rules { may_reduce_speed: false, ..Rules::default() },
    };
    // The obstacle: a sphere that rests 0.4 m off to -x and visits p while
    // the mover would rest there (so the second move cannot start from p
    // whatever it waits: it needs the first with it, later), then c just
    // after the second move would arrive there if it started at its earliest
    // start e1 (which a re-planned chunk does) but before it arrives when it
    // starts at e1 plus the chunk's wait (the checked shape).
    let v = |a: [f64; 3]| Vector3::from(a);
    let rest = v([-0.45, 0.55, 0.35]);
    let travel = 0.3;
    let visits = [(v(p), a0 + 0.2, a0 + 0.6), (v(c), e1 + d1 + 0.02, e1 + d1 + 0.12)];
    let track = visiting_track(rest, &visits, travel, period);
    let mut corners = vec![rest];
    for (q, _, _) in &visits {
        corners.extend([*q, rest]);
    }
    let sphere =
        Timeline { moves: Vec::new(), track: track.clone(), path: Polyline::new(corners).unwrap(), deviation: 0.0 };
    let standing = CellRobot {
        name: "sphere".into(),
        moves: Vec::new(),
        stands_at: Some(rest),
        rules: Rules::default(),
        ..mover.clone()
    };
    let robots = [standing, mover];
    let caches: Vec<PlanCache> = (0..2).map(|_| PlanCache::default()).collect();
    let outcome = resolve_task(&robots, 1, &[(0, &sphere)], CLEARANCE, &caches).unwrap();
    assert!(outcome.failure.is_none(), "{:?}", outcome.failure);
    // The second move found no plan alone; both went together after one wait.
    assert_eq!(outcome.chunks.len(), 1, "chunks {:?}", outcome.chunks);
    let (from, to, wait) = outcome.chunks[0];
    assert_eq!((from, to), (0, 1));
    // The wait is shorter than the gap to the earliest start, so that
    // re-planning from the new departure would start the second move at e1
    // itself, sooner than checked (the case of the fix).
    assert!(wait > 0.5 * period && wait < gap - 0.5, "wait {wait} s, gap {gap} s");
    let timeline = outcome.timeline.as_ref().unwrap();
    let (m0, m1) = (&timeline.moves[0], &timeline.moves[1]);
    // The checked shape shifted by the wait: each move `wait` later than
    // nominal (half a period tells servo instants apart).
    assert!((m0.start - wait).abs() < 0.5 * period, "first move at {} s, wait {wait} s", m0.start);
    assert!(
        (m1.start - (e1 + wait)).abs() < 0.5 * period,
        "second move at {} s, e1 + wait = {} s",
        m1.start,
        e1 + wait
    );
    assert!(m1.start >= e1 - 1e-9 && m1.earliest >= e1 - 1e-9);
    // Independently of the resolver: the robot's final track (from its set
    // points) against the sphere, by the swept check, keeps the clearance.
    // (1e-9 m: the resolver demands the clearance itself; this check is the
    // same swept test on the same samples.)
    let swept = detect_swept(&timeline.track, &track, RADIUS, RADIUS, timeline.deviation, 0.0).unwrap();
    assert!(swept.min_margin >= CLEARANCE - 1e-9, "margin {} m at {} s", swept.min_margin, swept.min_distance_time);
    // And the shape the old code returned (the second move from
    // max(e1, arrival + dwell) after the same wait, i.e. at e1) collides:
    // the obstacle does tell the two apart.
    let moved = Timeline::new(&robots[1], vec![m0.clone(), shifted(m1, e1 - m1.start)], period).unwrap();
    let old = detect_swept(&moved.track, &track, RADIUS, RADIUS, moved.deviation, 0.0).unwrap();
    assert!(old.min_margin < 0.0, "the unchecked shape keeps {} m", old.min_margin);
}

/// `m` started `by` s later (earlier when negative).
fn shifted(m: &TimedMove, by: f64) -> TimedMove {
    TimedMove { start: m.start + by, arrival: m.arrival + by, ..m.clone() }
}
