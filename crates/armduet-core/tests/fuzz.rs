//! Seeded hostile-input properties of the core's checked public
//! functions outside the planner (the planner's bounded work is another
//! workstream's): poses from matrices, the Euler rate map, inverse
//! kinematics and forward dynamics at finite but extreme values, and every
//! entry of the collision geometry. For every case: no panic, and an `Ok`
//! result holds only finite numbers (no NaN leaves the core).
//!
//! Inputs mix NaN, infinities, 1e300, subnormals, zero, random bit patterns
//! and ordinary values. `ARMDUET_FUZZ_CASES` sets the cases per target
//! (default 2000; seeded ChaCha8, so a run is reproducible).

use std::panic::{catch_unwind, AssertUnwindSafe};

use armduet_core::collide::stationary::{corner_angle, via_count_curve_deviation, via_count_path_deviation};
use armduet_core::collide::{
    chord_deviation, chord_deviation_from_samples, detect, detect_swept, line_sphere, point_segment_distance,
    CollisionMap, Polyline, Track,
};
use armduet_core::pose::euler_rate_map;
use armduet_core::prelude::*;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cases() -> usize {
    std::env::var("ARMDUET_FUZZ_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(2000)
}

/// A hostile float: NaN, +-inf, huge, tiny, zero, a random bit pattern, or an ordinary value.
fn hostile(rng: &mut ChaCha8Rng) -> f64 {
    let sign = if rng.random::<bool>() { 1.0 } else { -1.0 };
    match rng.random_range(0..12) {
        0 => f64::NAN,
        1 => f64::INFINITY * sign,
        2 => 1e300 * sign,
        3 => 1e-300 * sign,
        4 => 0.0,
        5 => f64::MAX * sign,
        6 => f64::from_bits(rng.random::<u64>()),
        7 => 5e-324,
        8 => rng.random_range(-1e6..1e6),
        _ => rng.random_range(-2.0..2.0),
    }
}

/// A finite value, extreme or ordinary (the Arm methods' contract: finite inputs).
fn finite(rng: &mut ChaCha8Rng) -> f64 {
    loop {
        let x = hostile(rng);
        if x.is_finite() {
            return x;
        }
    }
}

fn point(rng: &mut ChaCha8Rng) -> Vector3<f64> {
    if rng.random_range(0..4) == 0 {
        Vector3::new(hostile(rng), hostile(rng), hostile(rng))
    } else {
        Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), hostile(rng))
    }
}

fn points(rng: &mut ChaCha8Rng) -> Vec<Vector3<f64>> {
    let n = rng.random_range(0..6);
    (0..n).map(|_| point(rng)).collect()
}

fn all_finite(xs: impl IntoIterator<Item = f64>) -> bool {
    xs.into_iter().all(f64::is_finite)
}

/// Runs `cases()` cases of one target; a case returns Err(description) when an
/// Ok result is not finite. Panics are caught and reported with the seed and case.
fn run(target: &str, seed: u64, mut case: impl FnMut(&mut ChaCha8Rng) -> Result<(), String>) -> Vec<String> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut failures = Vec::new();
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    for i in 0..cases() {
        match catch_unwind(AssertUnwindSafe(|| case(&mut rng))) {
            Ok(Ok(())) => {}
            Ok(Err(msg)) => failures.push(format!("{target} case {i}: {msg}")),
            Err(p) => {
                let msg =
                    p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
                failures.push(format!("{target} case {i}: panic: {}", msg.unwrap_or_default()));
            }
        }
    }
    std::panic::set_hook(hook);
    failures
}

fn check(failures: Vec<String>) {
    for f in failures.iter().take(8) {
        println!("{f}");
    }
    assert!(failures.is_empty(), "{} failures; first: {:#?}", failures.len(), &failures[..failures.len().min(8)]);
}

#[test]
fn poses_and_euler_maps() {
    check(run("Pose::from_homogeneous", 1101, |rng| {
        let mut m = Pose::from_euler(Vector3::zeros(), Vector3::new(0.3, -0.2, 1.0)).to_homogeneous();
        for _ in 0..rng.random_range(0..4) {
            m[rng.random_range(0..4)][rng.random_range(0..4)] = hostile(rng);
        }
        match Pose::from_homogeneous("pose", &m) {
            Ok(p) if !all_finite(p.to_homogeneous().iter().flatten().copied()) => {
                Err(format!("{m:?}: non-finite pose"))
            }
            _ => Ok(()),
        }
    }));
    check(run("euler_rate_map", 1102, |rng| {
        let e = Vector3::new(hostile(rng), hostile(rng), hostile(rng));
        match euler_rate_map(e) {
            Ok(m) if !all_finite(m.iter().copied()) => Err(format!("{e:?}: non-finite map")),
            _ => Ok(()),
        }
    }));
}

#[test]
fn inverse_kinematics_and_forward_dynamics_at_extreme_finite_values() {
    let robot = Puma560::new();
    check(run("ik", 1201, |rng| {
        let p = Vector3::new(finite(rng), rng.random_range(-1.0..1.0), finite(rng));
        let e = Vector3::new(finite(rng), finite(rng), finite(rng));
        let query = IkQuery { ignore_ranges: rng.random::<bool>(), ..IkQuery::default() };
        match robot.ik(&Pose::from_euler(p, e), &query) {
            Ok(sols) if !sols.iter().all(|s| all_finite(s.q.iter().copied())) => {
                Err(format!("{p:?} {e:?}: non-finite q"))
            }
            _ => Ok(()),
        }
    }));
    check(run("forward_dynamics", 1202, |rng| {
        let q = Joints::from_fn(|_, _| rng.random_range(-3.0..3.0));
        let qd = Joints::from_fn(|_, _| if rng.random_range(0..3) == 0 { finite(rng) } else { 0.5 });
        let tau = Joints::from_fn(|_, _| if rng.random_range(0..3) == 0 { finite(rng) } else { 1.0 });
        match robot.forward_dynamics(&q, &qd, &tau, &Payload::none()) {
            Ok(qdd) if !all_finite(qdd.iter().copied()) => {
                Err(format!("qd {qd:?} tau {tau:?}: Ok with non-finite qdd"))
            }
            _ => Ok(()),
        }
    }));
}

#[test]
fn collision_geometry_entries() {
    check(run("point_segment_distance / line_sphere", 1301, |rng| {
        let (p, a, b) = (point(rng), point(rng), point(rng));
        if let Ok((d, t)) = point_segment_distance(&p, &a, &b) {
            if !all_finite([d, t]) {
                return Err(format!("{p:?} {a:?} {b:?}: non-finite distance"));
            }
        }
        if let Ok(Some((t0, t1))) = line_sphere(&a, &b, &p, hostile(rng)) {
            if !all_finite([t0, t1]) {
                return Err(format!("{a:?} {b:?} {p:?}: non-finite roots"));
            }
        }
        Ok(())
    }));
    check(run("Polyline / CollisionMap / check_curve", 1302, |rng| {
        let Ok(path) = Polyline::new(points(rng)) else { return Ok(()) };
        if !all_finite([path.length()]) {
            return Err("non-finite path length".into());
        }
        let lengths: Vec<f64> = (0..rng.random_range(0..5)).map(|_| hostile(rng)).collect();
        if let Ok(map) = CollisionMap::new(&points(rng), &path, hostile(rng)) {
            let _ = map.check_curve(&lengths);
            if !all_finite(map.intervals().iter().flat_map(|iv| [iv.lo, iv.hi])) {
                return Err("non-finite map interval".into());
            }
        }
        Ok(())
    }));
    check(run("Track / detect / detect_swept", 1303, |rng| {
        let a = Track::new(points(rng), hostile(rng), hostile(rng));
        let b = Track::new(points(rng), hostile(rng), hostile(rng));
        let (Ok(a), Ok(b)) = (a, b) else { return Ok(()) };
        let (ra, rb) = (hostile(rng), hostile(rng));
        if let Ok(d) = detect(&a, &b, ra, rb) {
            if !all_finite(d.distances.iter().copied().chain([d.min_margin])) {
                return Err("detect: non-finite distance".into());
            }
        }
        if let Ok(s) = detect_swept(&a, &b, ra, rb, hostile(rng), hostile(rng)) {
            if !all_finite([s.clearance, s.min_distance, s.min_margin, s.min_distance_time]) {
                return Err("detect_swept: non-finite result".into());
            }
        }
        Ok(())
    }));
    check(run("chord deviation, via counts, corner angle", 1304, |rng| {
        let (x, y, z) = (hostile(rng), hostile(rng), hostile(rng));
        let outs = [
            chord_deviation(x, y).ok(),
            chord_deviation_from_samples(x, &points(rng), y).ok(),
            corner_angle(x, y).ok(),
            via_count_curve_deviation(x, y, z).ok().map(|c| c as f64),
            via_count_path_deviation(x, y, z).ok().map(|c| c as f64),
        ];
        if outs.iter().flatten().any(|v| !v.is_finite()) {
            return Err(format!("({x}, {y}, {z}): Ok with a non-finite value: {outs:?}"));
        }
        Ok(())
    }));
}
