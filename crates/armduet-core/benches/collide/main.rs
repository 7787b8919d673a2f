//! Collision-geometry timings in the core: the collision map of two
//! ~200-set-point trajectories (target <= 50 us), detection and the swept
//! check per sphere pair, and a stationary-robot detour; then whole arms
//!: all capsule pairs of two six-link PUMA 560s including both
//! arms' forward kinematics (target <= 1 us per state pair), the swept check
//! (<= 2 us per servo interval) and the whole-arm collision map of
//! 200 x 200 set points (<= 2 ms).
//!
//! `cargo bench -p armduet-core --bench collide` (add
//! `CARGO_TARGET_DIR=/tmp/target-bench` to keep clear of other builds).
//! Each case runs once to warm up and then `PASSES` timed passes (default
//! 2000, `ARMDUET_BENCH_PASSES` changes it); it prints the mean time per
//! call, the best pass (the least disturbed by other processes on a shared
//! machine) and the worst pass, since a planner loop cares about the slow
//! case, and the mean CPU time per call (the thread's own run time, which
//! leaves out waiting for a CPU on a loaded machine). Inputs and outputs go
//! through `std::hint::black_box`.

use std::hint::black_box;
use std::time::Instant;

use armduet_core::collide::stationary::{Measure, StationaryProblem};
use armduet_core::collide::{detect, detect_swept, CollisionMap, Polyline, Track};
use nalgebra::Vector3;

mod whole_arms;

type V3 = Vector3<f64>;

const DEFAULT_PASSES: usize = 2000;

fn passes() -> usize {
    std::env::var("ARMDUET_BENCH_PASSES").ok().and_then(|s| s.parse().ok()).unwrap_or(DEFAULT_PASSES).max(1)
}

/// CPU time this thread has run (s), from Linux's /proc/thread-self/schedstat
/// (None elsewhere). On a shared machine it excludes the time the thread
/// waited for a CPU, so its mean is the least load-dependent figure.
fn thread_cpu() -> Option<f64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse::<f64>().ok().map(|ns| ns * 1e-9)
}

/// Mean, best and worst wall seconds per pass of `f`, and the mean CPU
/// seconds per pass (NaN when unavailable).
pub(crate) fn time<T>(passes: usize, mut f: impl FnMut() -> T) -> (f64, f64, f64, f64) {
    black_box(f());
    let (mut total, mut best, mut worst) = (0.0, f64::INFINITY, 0.0f64);
    let cpu0 = thread_cpu();
    for _ in 0..passes {
        let start = Instant::now();
        black_box(f());
        let t = start.elapsed().as_secs_f64();
        total += t;
        best = best.min(t);
        worst = worst.max(t);
    }
    let cpu = match (cpu0, thread_cpu()) {
        (Some(a), Some(b)) => (b - a) / passes as f64,
        _ => f64::NAN,
    };
    (total / passes as f64, best, worst, cpu)
}

pub(crate) fn report(name: &str, unit: &str, per: f64, (mean, best, worst, cpu): (f64, f64, f64, f64)) {
    let s = |x: f64| x / per * if unit == "us" { 1e6 } else { 1e9 };
    println!(
        "{name:<62} mean {:>9.3} {unit}  best {:>9.3} {unit}  worst {:>10.3} {unit}  cpu {:>9.3} {unit}",
        s(mean),
        s(best),
        s(worst),
        s(cpu)
    );
}

/// A straight line sampled at n set points with a smooth accelerate/decelerate law.
fn straight(a: V3, b: V3, n: usize) -> (Vec<V3>, Vec<f64>) {
    let len = (b - a).norm();
    let lam: Vec<f64> = (0..n)
        .map(|k| {
            let u = k as f64 / (n - 1) as f64;
            u * u * (3.0 - 2.0 * u)
        })
        .collect();
    (lam.iter().map(|&l| a + (b - a) * l).collect(), lam.iter().map(|&l| l * len).collect())
}

fn main() {
    let passes = passes();
    println!("armduet-core collide benchmarks, {passes} passes each");

    // Two crossing straight-line trajectories of 200 set points, wrist spheres 0.1 m each.
    let (c1, _) = straight(V3::new(-0.1, 0.3, 0.4), V3::new(0.5, 0.7, 0.35), 200);
    let (_, s2) = straight(V3::new(0.4, 0.2, 0.3), V3::new(0.0, 0.8, 0.45), 200);
    let line2 = Polyline::line(V3::new(0.4, 0.2, 0.3), V3::new(0.0, 0.8, 0.45)).unwrap();
    let map = CollisionMap::new(&c1, &line2, 0.2).unwrap();
    println!(
        "  map of 200 x 200: {} intervals, {} region(s), curve contacts {}",
        map.intervals().len(),
        map.regions().len(),
        map.check_curve(&s2).unwrap().contacts.len()
    );
    report(
        "collision map, 200 set points vs a line",
        "us",
        1.0,
        time(passes, || CollisionMap::new(black_box(&c1), black_box(&line2), 0.2).unwrap()),
    );
    report(
        "collision map + curve check, 200 vs 200",
        "us",
        1.0,
        time(passes, || {
            let m = CollisionMap::new(black_box(&c1), black_box(&line2), 0.2).unwrap();
            m.check_curve(black_box(&s2)).unwrap()
        }),
    );
    let zig = Polyline::new(vec![
        V3::new(0.4, 0.2, 0.3),
        V3::new(0.3, 0.4, 0.35),
        V3::new(0.25, 0.5, 0.4),
        V3::new(0.15, 0.6, 0.38),
        V3::new(0.05, 0.7, 0.42),
        V3::new(0.0, 0.8, 0.45),
    ])
    .unwrap();
    report(
        "collision map, 200 set points vs 5 segments",
        "us",
        1.0,
        time(passes, || CollisionMap::new(black_box(&c1), black_box(&zig), 0.2).unwrap()),
    );

    // Detection throughput: per sphere pair (per grid instant).
    let n = 10_000;
    let (pa, _) = straight(V3::new(-0.5, 0.3, 0.4), V3::new(0.5, 0.7, 0.35), n);
    let (pb, _) = straight(V3::new(0.4, -0.2, 0.3), V3::new(0.0, 0.8, 0.45), n);
    let a = Track::new(pa, 0.01, 0.0).unwrap();
    let b = Track::new(pb.clone(), 0.01, 0.0).unwrap();
    let b_other = Track::new(pb, 0.013, 0.004).unwrap();
    let per = |x: &Track, y: &Track| armduet_core::collide::common_grid(x, y).len() as f64;
    let (grid_same, grid_other) = (per(&a, &b), per(&a, &b_other));
    report(
        "detect at instants, same period (per pair)",
        "ns",
        grid_same,
        time(passes / 10, || detect(black_box(&a), black_box(&b), 0.1, 0.1).unwrap()),
    );
    report(
        "detect at instants, 10 ms vs 13 ms + 4 ms offset (per pair)",
        "ns",
        grid_other,
        time(passes / 10, || detect(black_box(&a), black_box(&b_other), 0.1, 0.1).unwrap()),
    );
    report(
        "swept check, same period (per sub-interval)",
        "ns",
        grid_same - 1.0,
        time(passes / 10, || detect_swept(black_box(&a), black_box(&b), 0.1, 0.1, 1e-4, 1e-4).unwrap()),
    );
    report(
        "swept check, 10 ms vs 13 ms + 4 ms offset (per sub-interval)",
        "ns",
        grid_other - 1.0,
        time(passes / 10, || detect_swept(black_box(&a), black_box(&b_other), 0.1, 0.1, 1e-4, 1e-4).unwrap()),
    );

    // Stationary robot, Section 4.2.
    let problem = StationaryProblem {
        start: V3::new(-0.5, 0.5, 0.4),
        end: V3::new(0.5, 0.5, 0.4),
        centre: V3::new(0.0, 0.55, 0.42),
        radius_sum: 0.2,
        side: None,
    };
    for (measure, name) in [(Measure::CurveDeviation, "(1)"), (Measure::PathDeviation, "(2)")] {
        let det = problem.detour(measure, 0.005).unwrap();
        report(
            &format!("stationary detour, Measure {name}, d = 5 mm, c = {}", det.via_count),
            "us",
            1.0,
            time(passes, || problem.detour(measure, black_box(0.005)).unwrap()),
        );
    }

    whole_arms::whole_arms(passes);
}
