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
use armduet_core::collide::{
    arm_arm_distance, arm_collision_map, capsule_capsule, detect, detect_swept, detect_swept_arms, ArmGeometry,
    ArmPair, ArmPath, ArmPoser, ArmSamples, ArmTrack, CollisionMap, MapTime, Polyline, PosedArm, Track,
};
use armduet_core::pose::Pose;
use armduet_core::puma560::thesis_chain;
use nalgebra::{Rotation3, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V3 = Vector3<f64>;
type V6 = Vector6<f64>;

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
fn time<T>(passes: usize, mut f: impl FnMut() -> T) -> (f64, f64, f64, f64) {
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

fn report(name: &str, unit: &str, per: f64, (mean, best, worst, cpu): (f64, f64, f64, f64)) {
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

    whole_arms(passes);
}

/// Two PUMA 560s with their bases 1.3 m apart, facing each other.
fn bases() -> [Pose; 2] {
    let b = Pose {
        position: V3::new(1.3, 0.0, 0.0),
        rotation: Rotation3::from_axis_angle(&V3::z_axis(), std::f64::consts::PI).into_inner(),
    };
    [Pose::identity(), b]
}

/// Joint vectors from `a` to `b` over `n` set points with a smooth
/// accelerate/decelerate law.
fn joint_line(a: V6, b: V6, n: usize) -> Vec<V6> {
    (0..n)
        .map(|k| {
            let u = k as f64 / (n - 1) as f64;
            a + (b - a) * (u * u * (3.0 - 2.0 * u))
        })
        .collect()
}

fn whole_arms(passes: usize) {
    let chain = thesis_chain();
    let geometry = ArmGeometry::puma560();
    let [base_a, base_b] = bases();
    println!();
    println!("whole arms: two PUMA 560s (6 capsules each), bases 1.3 m apart, facing");

    // State pairs: arm A swings through the region in front of arm B.
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let states: Vec<(V6, V6)> = (0..1000)
        .map(|_| {
            let mut q = || {
                V6::new(
                    rng.random_range(-1.3..0.3),
                    rng.random_range(-1.0..0.0),
                    rng.random_range(0.5..2.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
            };
            (q(), q())
        })
        .collect();
    let (mut pa, mut pb) = (PosedArm::default(), PosedArm::default());
    let mut colliding = 0;
    for (qa, qb) in &states {
        geometry.pose_into(&base_a, &chain.frames(qa), &mut pa).unwrap();
        geometry.pose_into(&base_b, &chain.frames(qb), &mut pb).unwrap();
        if arm_arm_distance(&pa, &pb).separation.distance < 0.0 {
            colliding += 1;
        }
    }
    println!("  {} random state pairs, {colliding} of them colliding", states.len());
    let n = states.len() as f64;
    report(
        "FK of both arms + pose + whole-arm distance (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (qa, qb) in black_box(&states) {
                geometry.pose_into(&base_a, &chain.frames(qa), &mut pa).unwrap();
                geometry.pose_into(&base_b, &chain.frames(qb), &mut pb).unwrap();
                acc += arm_arm_distance(&pa, &pb).separation.distance;
            }
            acc
        }),
    );
    // The fused path: both arms posed from q into reusable storage.
    let mut pair = ArmPair::new(
        ArmPoser::dh(&geometry, &chain, &base_a).unwrap(),
        ArmPoser::dh(&geometry, &chain, &base_b).unwrap(),
    );
    assert!(pair.arms()[0].is_fused() && pair.arms()[1].is_fused());
    report(
        "ArmPair::distance: fused FK + pose + distance (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (qa, qb) in black_box(&states) {
                acc += pair.distance(qa, qb).unwrap().separation.distance;
            }
            acc
        }),
    );
    report(
        "fused FK + pose of both arms, no distance (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let [poser_a, poser_b] = pair.arms();
            for (qa, qb) in black_box(&states) {
                poser_a.pose_into(qa, &mut pa).unwrap();
                poser_b.pose_into(qb, &mut pb).unwrap();
            }
            pa.capsules()[0].a().x + pb.capsules()[0].a().x
        }),
    );
    report(
        "FK of both arms + pose + all 36 pairs, no pruning (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = f64::INFINITY;
            for (qa, qb) in black_box(&states) {
                geometry.pose_into(&base_a, &chain.frames(qa), &mut pa).unwrap();
                geometry.pose_into(&base_b, &chain.frames(qb), &mut pb).unwrap();
                for x in pa.capsules() {
                    for y in pb.capsules() {
                        acc = acc.min(capsule_capsule(x, y).distance);
                    }
                }
            }
            acc
        }),
    );
    let frames: Vec<_> = states.iter().map(|(qa, qb)| (chain.frames(qa), chain.frames(qb))).collect();
    let posed: Vec<_> = frames
        .iter()
        .map(|(fa, fb)| (geometry.pose(&base_a, fa).unwrap(), geometry.pose(&base_b, fb).unwrap()))
        .collect();
    report(
        "pose both arms from their frames (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            for (fa, fb) in black_box(&frames) {
                geometry.pose_into(&base_a, fa, &mut pa).unwrap();
                geometry.pose_into(&base_b, fb, &mut pb).unwrap();
            }
            pa.capsules()[0].a().x + pb.capsules()[0].a().x
        }),
    );
    report(
        "whole-arm distance of posed arms (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (a, b) in black_box(&posed) {
                acc += arm_arm_distance(a, b).separation.distance;
            }
            acc
        }),
    );
    report(
        "one capsule-capsule distance (per pair, 36 per state pair)",
        "ns",
        36.0 * n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (a, b) in black_box(&posed) {
                for x in a.capsules() {
                    for y in b.capsules() {
                        acc += armduet_core::collide::separation::capsule_capsule(x, y).distance;
                    }
                }
            }
            acc
        }),
    );
    report(
        "FK of both arms only (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (qa, qb) in black_box(&states) {
                acc += chain.frames(qa)[6].position.x + chain.frames(qb)[6].position.x;
            }
            acc
        }),
    );

    // The swept check and the map on 200-set-point motions whose forearms
    // cross: arm A swings about its waist in front of arm B, which reaches
    // towards A.
    let k = 200;
    let qa = joint_line(V6::new(-1.3, -0.5, 1.2, 0.0, 0.3, 0.0), V6::new(0.3, -0.3, 1.0, 0.5, 0.6, 0.3), k);
    let qb = joint_line(V6::new(0.4, -0.8, 1.6, 0.0, 0.2, 0.0), V6::new(-0.4, -0.4, 1.1, -0.4, 0.5, 0.2), k);
    let frames_a: Vec<_> = qa.iter().map(|q| chain.frames(q)).collect();
    let frames_b: Vec<_> = qb.iter().map(|q| chain.frames(q)).collect();
    let build = |fa: &[[Pose; 7]], fb: &[[Pose; 7]]| {
        let ta = ArmTrack::new(ArmSamples::linear(&geometry, &base_a, fa, &qa).unwrap(), 0.01, 0.0).unwrap();
        let tb = ArmTrack::new(ArmSamples::linear(&geometry, &base_b, fb, &qb).unwrap(), 0.01, 0.0).unwrap();
        (ta, tb)
    };
    let (ta, tb) = build(&frames_a, &frames_b);
    let sw = detect_swept_arms(&ta, &tb, 0.01).unwrap();
    println!(
        "  swept, {k} x {k} set points at 10 ms: {} contact interval(s) {:?}, min distance {:.4} m",
        sw.contacts.len(),
        sw.contacts.iter().map(|c| (c.interval.start, c.interval.end)).collect::<Vec<_>>(),
        sw.min_distance
    );
    let per = (k - 1) as f64;
    report(
        "swept check, two arms, clearance 1 cm (per servo interval)",
        "ns",
        per,
        time(passes / 10, || detect_swept_arms(black_box(&ta), black_box(&tb), 0.01).unwrap()),
    );
    report(
        "FK + posing + deviation bounds + swept check (per servo interval)",
        "ns",
        per,
        time(passes / 10, || {
            let fa: Vec<_> = qa.iter().map(|q| chain.frames(q)).collect();
            let fb: Vec<_> = qb.iter().map(|q| chain.frames(q)).collect();
            let (ta, tb) = build(&fa, &fb);
            detect_swept_arms(&ta, &tb, 0.01).unwrap()
        }),
    );

    // Map: arm A's 200 instants against arm B's path, sampled at its 200 set points.
    let lengths: Vec<f64> = {
        let mut acc = 0.0;
        let mut v = vec![0.0];
        for w in qb.windows(2) {
            acc += (chain.fk(&w[1]).position - chain.fk(&w[0]).position).norm();
            v.push(acc);
        }
        v
    };
    let path = ArmPath::new(ArmSamples::linear(&geometry, &base_b, &frames_b, &qb).unwrap(), lengths.clone()).unwrap();
    let map = arm_collision_map(&ta, &path, 0.01, MapTime::Cells).unwrap();
    println!(
        "  map of {k} x {k}: {} intervals, {} region(s) {:?}",
        map.intervals().len(),
        map.regions().len(),
        map.regions().iter().map(|r| (r.k_start, r.k_end, r.length_start, r.length_end)).collect::<Vec<_>>()
    );
    report(
        "whole-arm collision map, 200 x 200, time cells",
        "us",
        1.0,
        time(passes / 10, || arm_collision_map(black_box(&ta), black_box(&path), 0.01, MapTime::Cells).unwrap()),
    );
    report(
        "whole-arm collision map, 200 x 200, instants",
        "us",
        1.0,
        time(passes / 10, || arm_collision_map(black_box(&ta), black_box(&path), 0.01, MapTime::Instants).unwrap()),
    );
    report(
        "FK + posing + bounds of both + map, 200 x 200, time cells",
        "us",
        1.0,
        time(passes / 10, || {
            let fa: Vec<_> = qa.iter().map(|q| chain.frames(q)).collect();
            let fb: Vec<_> = qb.iter().map(|q| chain.frames(q)).collect();
            let ta = ArmTrack::new(ArmSamples::linear(&geometry, &base_a, &fa, &qa).unwrap(), 0.01, 0.0).unwrap();
            let path =
                ArmPath::new(ArmSamples::linear(&geometry, &base_b, &fb, &qb).unwrap(), lengths.clone()).unwrap();
            arm_collision_map(&ta, &path, 0.01, MapTime::Cells).unwrap()
        }),
    );
}
