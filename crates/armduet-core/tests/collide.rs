//! Collision geometry of Chapters 2.4-2.5 and 4.2-4.3 against independent
//! brute force: dense sampling in time and along the path, with the sphere
//! test evaluated in double-double arithmetic so that the reference is exact
//! for the given floating-point inputs even at tangency.
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1; 2 doubles
//! every count).

use std::f64::consts::PI;

use armduet_core::collide::map::CollisionMap;
use armduet_core::collide::stationary::{
    corner_angle, via_count_curve_deviation, via_count_path_deviation, Measure, StationaryProblem,
};
use armduet_core::collide::{
    chord_deviation, chord_deviation_from_samples, common_grid, detect, detect_swept, line_sphere,
    point_segment_distance, resample_lengths, Polyline, Track,
};
use armduet_core::error::Error;
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V3 = Vector3<f64>;

/// Progress of a long property loop: a stderr line every tenth of the cases
/// (seen with `cargo test -- --nocapture`; ARMDUET_QUIET=1 silences it).
fn progress(test: &str, case: usize, total: usize) {
    let every = (total / 10).max(1);
    if case > 0 && case % every == 0 && std::env::var("ARMDUET_QUIET").map_or(true, |v| v.is_empty() || v == "0") {
        eprintln!("{test}: {case}/{total} cases");
    }
}

fn scale() -> usize {
    std::env::var("ARMDUET_COLLIDE_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1).max(1)
}

fn unit(rng: &mut ChaCha8Rng) -> V3 {
    loop {
        let v = V3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn perpendicular(rng: &mut ChaCha8Rng, to: &V3) -> V3 {
    loop {
        let v = unit(rng);
        let p = v - to * v.dot(to);
        if p.norm() > 0.1 {
            return p.normalize();
        }
    }
}

fn cube(rng: &mut ChaCha8Rng, half: f64) -> V3 {
    V3::new(rng.random_range(-half..half), rng.random_range(-half..half), rng.random_range(-half..half))
}

/// Distance from p to segment a-b, written independently of the crate.
fn seg_dist(p: &V3, a: &V3, b: &V3) -> f64 {
    let d = b - a;
    let t = if d.norm_squared() == 0.0 { 0.0 } else { ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) };
    (a + d * t - p).norm()
}

// ---------------------------------------------------------------- double-double

#[derive(Clone, Copy, Debug)]
struct Dd(f64, f64);

fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

fn dd_add(x: Dd, y: Dd) -> Dd {
    let s = two_sum(x.0, y.0);
    let t = two_sum(x.1, y.1);
    let lo = s.1 + t.0;
    let u = two_sum(s.0, lo);
    two_sum(u.0, u.1 + t.1)
}

fn dd_mul(x: Dd, y: Dd) -> Dd {
    let p = x.0 * y.0;
    let e = x.0.mul_add(y.0, -p);
    two_sum(p, e + (x.0 * y.1 + x.1 * y.0))
}

/// f(lambda) = |p0 + lambda (p1 - p0) - c|^2 - r^2, to ~1e-30 of its terms.
struct SphereTest {
    w: [Dd; 3],
    d: [Dd; 3],
    r2: Dd,
}

impl SphereTest {
    fn new(p0: &V3, p1: &V3, c: &V3, r: f64) -> Self {
        let w = [0, 1, 2].map(|i| two_sum(p0[i], -c[i]));
        let d = [0, 1, 2].map(|i| two_sum(p1[i], -p0[i]));
        let r2 = dd_mul(Dd(r, 0.0), Dd(r, 0.0));
        Self { w, d, r2 }
    }

    fn f(&self, lambda: f64) -> f64 {
        let mut acc = Dd(-self.r2.0, -self.r2.1);
        for i in 0..3 {
            let e = dd_add(self.w[i], dd_mul(self.d[i], Dd(lambda, 0.0)));
            acc = dd_add(acc, dd_mul(e, e));
        }
        acc.0 + acc.1
    }
}

/// Boundary between an outside parameter `out` and an inside one `ins`.
fn bisect(t: &SphereTest, mut out: f64, mut ins: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (out + ins);
        if m == out || m == ins {
            break;
        }
        if t.f(m) <= 0.0 {
            ins = m;
        } else {
            out = m;
        }
    }
    ins
}

/// The parameter interval of segment p0-p1 within r of c, by dense sampling
/// (2000 samples) refined by bisection; a set narrower than the sample step is
/// found by a golden-section search of the (convex) f.
fn brute_segment(p0: &V3, p1: &V3, c: &V3, r: f64) -> Option<(f64, f64)> {
    let t = SphereTest::new(p0, p1, c, r);
    const N: usize = 2000;
    let inside: Vec<bool> = (0..=N).map(|i| t.f(i as f64 / N as f64) <= 0.0).collect();
    let first = inside.iter().position(|&b| b);
    let (lo_in, hi_in) = match first {
        Some(i) => (i as f64 / N as f64, inside.iter().rposition(|&b| b).unwrap() as f64 / N as f64),
        None => {
            let g = (5f64.sqrt() - 1.0) / 2.0;
            let (mut a, mut b) = (0.0f64, 1.0f64);
            for _ in 0..200 {
                let x1 = b - g * (b - a);
                let x2 = a + g * (b - a);
                if t.f(x1) <= t.f(x2) {
                    b = x2;
                } else {
                    a = x1;
                }
            }
            let m = 0.5 * (a + b);
            if t.f(m) > 0.0 {
                return None;
            }
            (m, m)
        }
    };
    let lo = if lo_in == 0.0 { 0.0 } else { bisect(&t, (lo_in - 1.0 / N as f64).max(0.0), lo_in) };
    let hi = if hi_in == 1.0 { 1.0 } else { bisect(&t, (hi_in + 1.0 / N as f64).min(1.0), hi_in) };
    Some((lo, hi))
}

// ---------------------------------------------------------------- tracks and detection

#[test]
fn common_grid_is_the_union_of_sample_times_with_rest_outside() {
    let a = Track::new((0..5).map(|i| V3::new(i as f64, 0.0, 0.0)).collect(), 0.01, 0.0).unwrap();
    let b = Track::new((0..4).map(|i| V3::new(0.0, i as f64, 0.0)).collect(), 0.015, 0.005).unwrap();
    let g = common_grid(&a, &b);
    let times: Vec<f64> = g.iter().map(|g| g.time).collect();
    let expect = [0.0, 0.005, 0.01, 0.02, 0.03, 0.035, 0.04, 0.05];
    assert_eq!(times.len(), expect.len(), "{times:?}");
    for (t, e) in times.iter().zip(expect) {
        assert!((t - e).abs() < 1e-15, "{times:?}");
    }
    // 0.02 s is sample 2 of a and sample 1 of b: one instant, both indices.
    assert_eq!((g[3].index_a, g[3].index_b), (Some(2), Some(1)));
    assert_eq!((g[1].index_a, g[1].index_b), (None, Some(0)));
    // Before its start b rests at its first position, after its end a at its last.
    assert_eq!(b.position_at(0.0), V3::new(0.0, 0.0, 0.0));
    assert_eq!(a.position_at(0.05), V3::new(4.0, 0.0, 0.0));
    assert!((a.position_at(0.005) - V3::new(0.5, 0.0, 0.0)).norm() < 1e-12);
    // Equal periods and offsets: the tracks' own instants.
    let c = Track::new(vec![V3::zeros(); 7], 0.01, 0.0).unwrap();
    let d = Track::new(vec![V3::zeros(); 7], 0.01, 0.0).unwrap();
    let g = common_grid(&c, &d);
    assert_eq!(g.len(), 7);
    assert!(g.iter().enumerate().all(|(i, x)| x.index_a == Some(i) && x.index_b == Some(i)));
}

#[test]
fn detection_reports_first_last_colliding_instants_and_min_margin() {
    // Dyadic positions so that the distances are exact: x = (i - 10) / 8.
    let a = Track::new((0..21).map(|i| V3::new((i as f64 - 10.0) * 0.125, 0.0, 0.0)).collect(), 0.01, 0.0).unwrap();
    let b = Track::new(vec![V3::zeros()], 0.01, 0.0).unwrap();
    let det = detect(&a, &b, 0.125, 0.25).unwrap();
    // |x| < 0.375 at i = 8..=12; i = 7 and 13 touch (margin 0), not a collision.
    assert_eq!((det.first_collision, det.last_collision), (Some(8), Some(12)));
    assert_eq!(det.distances[7] - det.radius_sum, 0.0);
    assert_eq!(det.min_margin, -0.375);
    assert_eq!(det.min_margin_index, 10);
    assert!((det.min_margin_time() - 0.1).abs() < 1e-15);
    assert!((det.first_collision_time().unwrap() - 0.08).abs() < 1e-15);
}

#[test]
fn swept_check_finds_a_collision_only_between_servo_instants() {
    // a crosses 2 m in one period; b sits 5 cm off its path.
    let a = Track::new(vec![V3::new(-1.0, 0.0, 0.0), V3::new(1.0, 0.0, 0.0)], 0.01, 0.0).unwrap();
    let b = Track::new(vec![V3::new(0.0, 0.05, 0.0)], 0.01, 0.0).unwrap();
    assert!(!detect(&a, &b, 0.05, 0.05).unwrap().collides());
    let sw = detect_swept(&a, &b, 0.05, 0.05, 0.0, 0.0).unwrap();
    assert!(sw.collides());
    assert!((sw.min_distance - 0.05).abs() < 1e-15);
    assert!((sw.min_distance_time - 0.005).abs() < 1e-15);
    // |x| < sqrt(0.1^2 - 0.05^2) while x = -1 + 200 t.
    let half = (0.01f64 - 0.0025).sqrt() / 200.0;
    assert_eq!(sw.contacts.len(), 1);
    assert!((sw.contacts[0].start - (0.005 - half)).abs() < 1e-15);
    assert!((sw.contacts[0].end - (0.005 + half)).abs() < 1e-15);

    // Two moving spheres, different periods and offsets, passing each other
    // head on between every pair of samples of either track.
    let a = Track::new((0..3).map(|i| V3::new(-1.0 + i as f64, 0.0, 0.0)).collect(), 0.010, 0.0).unwrap();
    let b = Track::new((0..4).map(|i| V3::new(1.2 - 0.8 * i as f64, 0.02, 0.0)).collect(), 0.008, 0.001).unwrap();
    let det = detect(&a, &b, 0.03, 0.03).unwrap();
    assert!(!det.collides(), "{:?}", det.distances);
    let sw = detect_swept(&a, &b, 0.03, 0.03, 0.0, 0.0).unwrap();
    assert!(sw.collides());
    // Closed form: a at -1 + 100 t, b at 1.2 - 100 (t - 0.001) = 1.3 - 100 t on
    // the overlap of their spans; x_a = x_b at t = 0.0115.
    assert!((sw.min_distance_time - 0.0115).abs() < 1e-12, "{sw:?}");
    assert!((sw.min_distance - 0.02).abs() < 1e-12);
}

/// Chord-model position, written independently of the crate.
fn lerp_at(points: &[V3], period: f64, start: f64, t: f64) -> V3 {
    let s = (t - start) / period;
    if s <= 0.0 {
        return points[0];
    }
    let n = points.len();
    if s >= (n - 1) as f64 {
        return points[n - 1];
    }
    let i = s.floor() as usize;
    let f = s - i as f64;
    points[i] + (points[i + 1] - points[i]) * f
}

fn random_walk(rng: &mut ChaCha8Rng, n: usize, step: f64) -> Vec<V3> {
    let mut p = cube(rng, 0.3);
    let v = unit(rng) * step;
    (0..n)
        .map(|_| {
            let q = p;
            p += v + cube(rng, 0.5 * step);
            q
        })
        .collect()
}

#[test]
fn swept_check_agrees_with_sampling_1000_times_finer() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut found, mut clear, mut short_misses) = (0, 0, 0);
    for case in 0..400 * scale() {
        progress("swept vs sampling", case, 400 * scale());
        let (ta, tb) = (rng.random_range(0.005..0.02), rng.random_range(0.005..0.02));
        let (oa, ob) = (rng.random_range(0.0..0.03), rng.random_range(0.0..0.03));
        let (na, nb) = (rng.random_range(3..25), rng.random_range(3..25));
        let pa = random_walk(&mut rng, na, 0.08);
        let pb = random_walk(&mut rng, nb, 0.08);
        let (ra, rb) = (rng.random_range(0.05..0.25), rng.random_range(0.05..0.25));
        let a = Track::new(pa.clone(), ta, oa).unwrap();
        let b = Track::new(pb.clone(), tb, ob).unwrap();
        let sw = detect_swept(&a, &b, ra, rb, 0.0, 0.0).unwrap();
        let t0 = oa.min(ob);
        let t1 = a.end().max(b.end());
        let dt = ta.min(tb) / 1000.0;
        let steps = ((t1 - t0) / dt).ceil() as usize;
        let mut brute_min = f64::INFINITY;
        let mut hits = Vec::new();
        for m in 0..=steps {
            let t = (t0 + m as f64 * dt).min(t1);
            let d = (lerp_at(&pa, ta, oa, t) - lerp_at(&pb, tb, ob, t)).norm();
            brute_min = brute_min.min(d);
            if d < ra + rb {
                hits.push(t);
            }
        }
        // The closed form is exact for the chord model: never above a sample.
        assert!(sw.min_distance <= brute_min + 1e-12, "case {case}: {} > {brute_min}", sw.min_distance);
        // Every colliding sample lies in a reported contact.
        for &t in &hits {
            assert!(
                sw.contacts.iter().any(|c| c.start - 1e-12 <= t && t <= c.end + 1e-12),
                "case {case}: sample at {t} s collides but no contact covers it: {:?}",
                sw.contacts
            );
        }
        // Every reported contact holds a colliding sample, unless it is too
        // short for the sampling to see.
        for c in &sw.contacts {
            if !hits.iter().any(|&t| c.start - 1e-12 <= t && t <= c.end + 1e-12) {
                assert!(c.end - c.start < 2.0 * dt, "case {case}: contact {c:?} has no colliding sample");
                short_misses += 1;
            }
        }
        if hits.is_empty() {
            clear += 1;
        } else {
            found += 1;
        }
    }
    eprintln!(
        "swept vs 1000x sampling: {found} colliding, {clear} clear, {short_misses} contacts shorter than the sampling"
    );
    assert!(found >= 80 && clear >= 80, "found {found}, clear {clear}: the draw does not cover both outcomes");
    assert!(short_misses <= 2, "{short_misses} contacts shorter than the sampling");
}

#[test]
fn swept_check_with_deviation_bound_is_sound_for_curved_motion() {
    // True motion p(t) = p0 + v t + amp sin(w t); its acceleration is at most
    // |amp| w^2. Tracks hold its samples; the deviation bound comes from
    // chord_deviation, brute force samples the true motion 1000 times finer.
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut found, mut clear, mut conservative) = (0, 0, 0);
    for case in 0..300 * scale() {
        progress("swept with deviation", case, 300 * scale());
        let period = rng.random_range(0.005..0.02);
        let n = rng.random_range(5..30);
        let mk = |rng: &mut ChaCha8Rng| {
            let p0 = cube(rng, 0.15);
            let v = unit(rng) * rng.random_range(0.0..1.5);
            let amp = unit(rng) * rng.random_range(0.0..0.1);
            let w = rng.random_range(5.0..60.0);
            (p0, v, amp, w)
        };
        let (ma, mb) = (mk(&mut rng), mk(&mut rng));
        let at = |m: &(V3, V3, V3, f64), t: f64| m.0 + m.1 * t + m.2 * (m.3 * t).sin();
        let samples = |m: &(V3, V3, V3, f64)| (0..n).map(|i| at(m, i as f64 * period)).collect::<Vec<_>>();
        let a = Track::new(samples(&ma), period, 0.0).unwrap();
        let b = Track::new(samples(&mb), period, 0.0).unwrap();
        let dev_a = chord_deviation(period, ma.2.norm() * ma.3 * ma.3).unwrap();
        let dev_b = chord_deviation(period, mb.2.norm() * mb.3 * mb.3).unwrap();
        let (ra, rb) = (0.1, 0.1);
        let sw = detect_swept(&a, &b, ra, rb, dev_a, dev_b).unwrap();
        let end = (n - 1) as f64 * period;
        let dt = period / 1000.0;
        let mut true_min = f64::INFINITY;
        for m in 0..=((n - 1) * 1000) {
            let t = (m as f64 * dt).min(end);
            true_min = true_min.min((at(&ma, t) - at(&mb, t)).norm());
        }
        let collides = true_min < ra + rb;
        if collides {
            assert!(sw.collides(), "case {case}: true paths collide (min {true_min}) but none reported");
            found += 1;
        } else {
            clear += 1;
            if sw.collides() {
                conservative += 1;
            }
        }
        // The bound itself: the true distance never falls below the chord
        // model's by more than both deviations.
        assert!(true_min >= sw.min_distance - dev_a - dev_b - 1e-12, "case {case}");
        if sw.min_margin >= 0.0 {
            assert!(!collides, "case {case}");
        }
    }
    eprintln!("swept with deviation: {found} colliding (all reported), {clear} clear, {conservative} of them reported");
    assert!(found >= 50 && clear >= 50, "found {found}, clear {clear}");
    // Conservative reports are near misses within the deviation band.
    assert!(conservative < clear / 2, "{conservative} of {clear} clear cases reported");
}

#[test]
fn chord_deviation_helpers() {
    assert_eq!(chord_deviation(0.01, 8.0).unwrap(), 1e-4);
    let acc = [V3::new(3.0, 4.0, 0.0), V3::new(0.0, 0.0, 1.0), V3::new(0.0, 0.0, 2.0)];
    // max over intervals of (|a_i| + |a_i+1| + J T) / 2 = (5 + 1 + 100 * 0.01) / 2 = 3.5
    let d = chord_deviation_from_samples(0.01, &acc, 100.0).unwrap();
    assert!((d - 1e-4 / 8.0 * 3.5).abs() < 1e-18);
    assert_eq!(chord_deviation_from_samples(0.01, &acc[..1], 0.0).unwrap(), 1e-4 / 8.0 * 5.0);
    assert!(matches!(chord_deviation(0.0, 1.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(chord_deviation(0.01, -1.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(chord_deviation_from_samples(0.01, &[], 0.0), Err(Error::InvalidParameter { .. })));
}

// ---------------------------------------------------------------- collision map

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Crossing,
    Skew,
    Parallel,
    Tangent,
    MultiRegion,
}

struct MapCase {
    centres: Vec<V3>,
    p0: V3,
    p1: V3,
    r: f64,
}

fn sample_leg(from: &V3, to: &V3, n: usize, smooth: bool, out: &mut Vec<V3>) {
    for i in 0..n {
        let u = i as f64 / n as f64;
        let s = if smooth { u * u * (3.0 - 2.0 * u) } else { u };
        out.push(from + (to - from) * s);
    }
}

fn map_case(rng: &mut ChaCha8Rng, kind: Kind, variant: usize) -> MapCase {
    let p0 = cube(rng, 1.0);
    let dir = unit(rng);
    let p1 = p0 + dir * rng.random_range(0.3..1.5);
    let r = rng.random_range(0.05..0.3);
    let k = rng.random_range(20..80);
    let x = p0 + (p1 - p0) * rng.random_range(-0.3..1.3);
    let n = perpendicular(rng, &dir);
    let len1 = rng.random_range(0.4..2.0);
    let split = rng.random_range(0.2..0.8);
    let smooth = variant % 2 == 1;
    let mut centres = Vec::new();
    let line = |through: V3, u: V3, centres: &mut Vec<V3>| {
        let (a, b) = (through - u * (len1 * split), through + u * (len1 * (1.0 - split)));
        sample_leg(&a, &b, k, smooth, centres);
        centres.push(b);
    };
    match kind {
        Kind::Crossing => line(x, unit(rng), &mut centres),
        Kind::Skew => {
            let u = unit(rng);
            let m = dir.cross(&u).normalize();
            line(x + m * (r * rng.random_range(0.05..1.5)), u, &mut centres);
        }
        Kind::Parallel => {
            let offset = if variant % 5 == 0 { 0.0 } else { r * rng.random_range(0.0..1.3) };
            let sign = if variant % 3 == 0 { -1.0 } else { 1.0 };
            line(x + n * offset, dir * sign, &mut centres);
        }
        Kind::Tangent => {
            if variant % 2 == 0 {
                // Passes at exactly r from robot 2's line at the middle instant.
                let u = perpendicular(rng, &n);
                let (a, b) = (x + n * r - u * len1, x + n * r + u * len1);
                let kk = 2 * (k / 2);
                for i in 0..=kk {
                    centres.push(a + (b - a) * (i as f64 / kk as f64));
                }
            } else {
                // Parallel at exactly r: touching, or not, at every instant.
                line(x + n * r, dir, &mut centres);
            }
        }
        Kind::MultiRegion => {
            // Two passes near robot 2's path, with an excursion between.
            let x1 = p0 + (p1 - p0) * rng.random_range(0.0..0.4);
            let x2 = p0 + (p1 - p0) * rng.random_range(0.6..1.0);
            let (u1, u2) = (perpendicular(rng, &dir), perpendicular(rng, &dir));
            let o1 = x1 + perpendicular(rng, &dir) * (r * rng.random_range(0.0..0.8));
            let o2 = x2 + perpendicular(rng, &dir) * (r * rng.random_range(0.0..0.8));
            let far = 4.0 * r + 0.5;
            let (s, m, e2, e) = (o1 + u1 * far, o1 - u1 * far, o2 - u2 * far, o2 + u2 * far);
            sample_leg(&s, &m, k / 2, smooth, &mut centres);
            sample_leg(&m, &e2, k / 4, smooth, &mut centres);
            sample_leg(&e2, &e, k / 2, smooth, &mut centres);
            centres.push(e);
        }
    }
    MapCase { centres, p0, p1, r }
}

#[test]
fn collision_map_matches_brute_force_on_random_line_pairs() {
    const TOL: f64 = 1e-9; // in lambda = traveled length / l_f
    let kinds = [Kind::Crossing, Kind::Skew, Kind::Parallel, Kind::Tangent, Kind::MultiRegion];
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let per_kind = 110 * scale();
    let mut ties = 0usize;
    let mut touching = 0usize;
    let mut multi = 0usize;
    let mut worst = 0.0f64;
    let mut colliding_cases = [0usize; 5];
    for (ki, &kind) in kinds.iter().enumerate() {
        for variant in 0..per_kind {
            progress("map vs brute force", ki * per_kind + variant, kinds.len() * per_kind);
            let c = map_case(&mut rng, kind, variant);
            let path = Polyline::line(c.p0, c.p1).unwrap();
            let l = path.length();
            let map = CollisionMap::new(&c.centres, &path, c.r).unwrap();
            let brute: Vec<Option<(f64, f64)>> =
                c.centres.iter().map(|centre| brute_segment(&c.p0, &c.p1, centre, c.r)).collect();
            let mut tie_here = false;
            for (k, &b) in brute.iter().enumerate() {
                let m = map.intervals_at(k);
                assert!(m.len() <= 1, "{kind:?} {variant} k {k}: a line gives one interval, got {m:?}");
                let m = m.first().map(|iv| (iv.lo / l, iv.hi / l));
                match (m, b) {
                    (Some(m), Some(b)) => {
                        let err = (m.0 - b.0).abs().max((m.1 - b.1).abs());
                        worst = worst.max(err);
                        assert!(err <= TOL, "{kind:?} {variant} k {k}: map {m:?} brute {b:?} differ by {err:e}");
                        // Near tangency: plain f64 roots would be off by more than TOL here.
                        if m.1 - m.0 < 1e-6 {
                            touching += 1;
                        }
                    }
                    (None, None) => {}
                    (Some(x), None) | (None, Some(x)) => {
                        // Only a set narrower than the tolerance may be seen by
                        // one and not the other (a double root at rounding level).
                        assert!(x.1 - x.0 <= 2.0 * TOL, "{kind:?} {variant} k {k}: map {m:?} brute {b:?}");
                        ties += 1;
                        tie_here = true;
                    }
                }
            }
            // Regions of a single segment are runs of non-empty instants.
            let mut runs: Vec<(usize, usize, f64, f64)> = Vec::new();
            for (k, b) in brute.iter().enumerate() {
                if let Some((lo, hi)) = *b {
                    match runs.last_mut() {
                        Some(run) if run.1 + 1 == k => {
                            run.1 = k;
                            run.2 = run.2.min(lo);
                            run.3 = run.3.max(hi);
                        }
                        _ => runs.push((k, k, lo, hi)),
                    }
                }
            }
            if !tie_here {
                let regions = map.regions();
                assert_eq!(regions.len(), runs.len(), "{kind:?} {variant}: regions {regions:?} runs {runs:?}");
                for (g, run) in regions.iter().zip(&runs) {
                    assert_eq!((g.k_start, g.k_end), (run.0, run.1), "{kind:?} {variant}");
                    assert!((g.length_start / l - run.2).abs() <= TOL && (g.length_end / l - run.3).abs() <= TOL);
                }
            }
            if !runs.is_empty() {
                colliding_cases[ki] += 1;
            }
            if runs.len() >= 2 {
                multi += 1;
            }
        }
    }
    eprintln!(
        "map vs brute force: {} cases, worst {worst:.2e} in lambda, {touching} near-tangent instants (width < 1e-6), {ties} ties, {multi} multi-region maps, colliding per kind {colliding_cases:?}",
        kinds.len() * per_kind
    );
    assert!(colliding_cases.iter().all(|&n| n >= per_kind / 3), "{colliding_cases:?}");
    assert!(multi >= per_kind / 2, "only {multi} multi-region maps");
    assert!(
        touching >= 10,
        "only {touching} near-tangent instants (width < 1e-6): the tangent cases do not reach tangency"
    );
    assert!(ties <= per_kind / 10, "{ties} ties");
}

/// Brute-force intervals of a polyline in traveled length: per segment, then
/// merged where adjacent segments meet at a vertex.
fn brute_polyline(verts: &[V3], c: &V3, r: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut s0 = 0.0;
    for w in verts.windows(2) {
        let len = (w[1] - w[0]).norm();
        let piece = if len < 1e-12 {
            ((c - w[0]).norm() <= r).then_some((s0, s0 + len))
        } else {
            brute_segment(&w[0], &w[1], c, r).map(|(a, b)| (s0 + a * len, s0 + b * len))
        };
        if let Some((lo, hi)) = piece {
            match out.last_mut() {
                Some(last) if lo - last.1 <= 1e-12 => last.1 = last.1.max(hi),
                _ => out.push((lo, hi)),
            }
        }
        s0 += len;
    }
    out
}

#[test]
fn collision_map_of_polylines_matches_brute_force_and_merges_at_vertices() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let mut merged_across_vertex = 0;
    for case in 0..150 * scale() {
        progress("polyline maps", case, 150 * scale());
        let mut verts = vec![cube(&mut rng, 0.5)];
        for _ in 0..rng.random_range(1..6) {
            let last = *verts.last().unwrap();
            verts.push(last + unit(&mut rng) * rng.random_range(0.1..0.5));
            if rng.random_range(0..4) == 0 {
                verts.push(*verts.last().unwrap()); // zero-length segment
            }
        }
        let path = Polyline::new(verts.clone()).unwrap();
        let l = path.length();
        let r = rng.random_range(0.05..0.3);
        let mut centres = Vec::new();
        let (a, b) = (cube(&mut rng, 0.7), cube(&mut rng, 0.7));
        sample_leg(&a, &b, 40, case % 2 == 0, &mut centres);
        centres.push(b);
        let map = CollisionMap::new(&centres, &path, r).unwrap();
        for (k, c) in centres.iter().enumerate() {
            let want = brute_polyline(&verts, c, r);
            let got = map.intervals_at(k);
            assert_eq!(got.len(), want.len(), "case {case} k {k}: map {got:?} brute {want:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!((g.lo - w.0).abs() <= 1e-9 * l && (g.hi - w.1).abs() <= 1e-9 * l, "case {case} k {k}");
                let inner = path.cumulative_lengths()[1..path.cumulative_lengths().len() - 1]
                    .iter()
                    .any(|&s| g.lo < s - 1e-9 && s + 1e-9 < g.hi);
                if inner {
                    merged_across_vertex += 1;
                }
            }
        }
    }
    assert!(merged_across_vertex > 20, "only {merged_across_vertex} intervals span a vertex");
}

#[test]
fn collision_map_regions_follow_continuous_connectivity() {
    let r = 0.1;
    // Single segment; robot 1 jumps across it between two instants so that the
    // intervals at k = 1 and 2 are disjoint in length: still one region (the
    // sublevel set within a step is convex).
    let path = Polyline::line(V3::new(0.0, 0.0, 0.0), V3::new(2.0, 0.0, 0.0)).unwrap();
    let centres =
        vec![V3::new(0.0, 0.5, 0.0), V3::new(0.5, 0.05, 0.0), V3::new(1.0, -0.05, 0.0), V3::new(1.5, -0.5, 0.0)];
    let map = CollisionMap::new(&centres, &path, r).unwrap();
    let (i1, i2) = (map.intervals_at(1)[0], map.intervals_at(2)[0]);
    assert!(i1.hi < i2.lo, "{i1:?} {i2:?}");
    assert_eq!(map.regions().len(), 1);
    assert_eq!((map.regions()[0].k_start, map.regions()[0].k_end), (1, 2));

    // A V: two arms meeting at (1, 1, 0). Robot 1 jumps from the first arm to
    // the second far below the vertex: two regions. Passing through the vertex: one.
    let v = Polyline::new(vec![V3::new(0.0, 0.0, 0.0), V3::new(1.0, 1.0, 0.0), V3::new(2.0, 0.0, 0.0)]).unwrap();
    let low = vec![V3::new(0.3, 0.3, 0.05), V3::new(1.7, 0.3, 0.05)];
    let map = CollisionMap::new(&low, &v, r).unwrap();
    assert_eq!(map.regions().len(), 2, "{:?}", map.regions());
    // Near the vertex: at each instant only one arm is within reach (the
    // vertex is 0.115 m away), but the chord passes 0.0825 m from the vertex.
    let high = vec![V3::new(0.92, 0.92, 0.02), V3::new(1.08, 0.92, 0.02)];
    let map = CollisionMap::new(&high, &v, r).unwrap();
    let s_v = v.cumulative_lengths()[1];
    assert!(map.intervals_at(0)[0].hi < s_v && map.intervals_at(1)[0].lo > s_v);
    assert_eq!(map.regions().len(), 1, "{:?}", map.regions());
    // At the vertex itself the two arms' intervals merge into one.
    let at_vertex = vec![V3::new(1.0, 0.95, 0.0)];
    let map = CollisionMap::new(&at_vertex, &v, r).unwrap();
    assert_eq!(map.intervals_at(0).len(), 1);
    assert!(map.intervals_at(0)[0].lo < s_v && s_v < map.intervals_at(0)[0].hi);
    // An empty instant separates regions.
    let gap = vec![V3::new(1.0, 0.0, 0.0), V3::new(1.0, 0.5, 0.0), V3::new(1.0, 0.0, 0.0)];
    let map = CollisionMap::new(&gap, &path, r).unwrap();
    assert_eq!(map.regions().len(), 2);
}

#[test]
fn collision_map_handles_points_and_zero_length_paths() {
    let r = 0.25;
    // A path of one vertex, and one of repeated vertices: zero total length.
    for verts in [vec![V3::zeros()], vec![V3::zeros(), V3::zeros(), V3::zeros()]] {
        let path = Polyline::new(verts).unwrap();
        let map = CollisionMap::new(&[V3::new(0.25, 0.0, 0.0), V3::new(0.5, 0.0, 0.0)], &path, r).unwrap();
        assert_eq!(map.intervals_at(0).len(), 1);
        assert_eq!((map.intervals_at(0)[0].lo, map.intervals_at(0)[0].hi), (0.0, 0.0));
        assert!(map.intervals_at(1).is_empty());
    }
    // Exact tangency in dyadic coordinates: a double root, a zero-width interval.
    let path = Polyline::line(V3::new(-1.0, 0.25, 0.0), V3::new(1.0, 0.25, 0.0)).unwrap();
    let map = CollisionMap::new(&[V3::new(0.5, 0.0, 0.0)], &path, r).unwrap();
    let iv = map.intervals_at(0);
    assert_eq!(iv.len(), 1);
    assert_eq!((iv[0].lo, iv[0].hi), (1.5, 1.5));
    // One ulp farther: nothing.
    let map = CollisionMap::new(&[V3::new(0.5, -f64::EPSILON / 8.0, 0.0)], &path, r).unwrap();
    assert!(map.intervals_at(0).is_empty());
}

#[test]
fn curve_check_reports_first_contact_touching_and_entering() {
    let path = Polyline::line(V3::new(0.0, 0.0, 0.0), V3::new(1.0, 0.0, 0.0)).unwrap();
    // Robot 1 descends onto the middle of the path and leaves again: its
    // centre is 0.05 + 0.03 |k - 10| m above it, within 0.1 m at k = 9..=11.
    let centres: Vec<V3> = (0..=20).map(|k| V3::new(0.5, 0.05 + 0.03 * (k as f64 - 10.0).abs(), 0.0)).collect();
    let map = CollisionMap::new(&centres, &path, 0.1).unwrap();
    assert_eq!(map.regions().len(), 1);
    let region = map.regions()[0];
    // A curve that stays ahead of the region.
    let ahead: Vec<f64> = (0..=20).map(|k| 0.05 * k as f64).collect();
    let check = map.check_curve(&ahead).unwrap();
    assert_eq!((region.k_start, region.k_end), (9, 11));
    // At k = 9 robot 2 is at 0.45, inside [0.5 - 0.06, 0.5 + 0.06].
    let first = check.first().copied().unwrap();
    assert_eq!(first.k, 9);
    assert!((first.length - 0.45).abs() < 1e-15 && first.depth > 0.0);
    assert!(check.enters());
    assert_eq!(check.regions(), vec![0]);
    // A curve waiting before l_s stays clear.
    let wait: Vec<f64> = (0..=20).map(|_| region.length_start - 0.01).collect();
    assert!(map.check_curve(&wait).unwrap().is_clear());
    // Touching the boundary exactly: a contact of depth 0.
    let k = (region.k_start + region.k_end) / 2;
    let mut touch = wait.clone();
    touch[k] = map.intervals_at(k)[0].lo;
    let check = map.check_curve(&touch).unwrap();
    assert_eq!(check.contacts.len(), 1);
    assert_eq!((check.contacts[0].k, check.contacts[0].depth), (k, 0.0));
    assert!(!check.enters());
    // A longer curve than the map: robot 1 rests at its last instant.
    let long: Vec<f64> = (0..40).map(|_| 0.5).collect();
    let check = map.check_curve(&long).unwrap();
    assert_eq!(check.contacts.last().unwrap().k, region.k_end);
    // Resampling a curve of another period onto the map's grid.
    let other = resample_lengths(&[0.0, 0.3, 0.6], 0.02, 0.0, 0.01, 0.0, 6).unwrap();
    let expect = [0.0, 0.15, 0.3, 0.45, 0.6, 0.6];
    assert!(other.iter().zip(expect).all(|(a, b)| (a - b).abs() < 1e-12), "{other:?}");
}

// ---------------------------------------------------------------- stationary robot

/// Distance from x to the arc of radius r about q from a toward b (angle phi)
/// in the plane with unit normal n.
fn arc_dist(x: &V3, q: &V3, r: f64, a: &V3, n: &V3, phi: f64) -> f64 {
    let ua = (a - q).normalize();
    let ub = n.cross(&ua);
    let rel = x - q;
    let off = rel.dot(n);
    let (u, v) = (rel.dot(&ua), rel.dot(&ub));
    let ang = v.atan2(u);
    if (0.0..=phi).contains(&ang) {
        (off * off + (u.hypot(v) - r).powi(2)).sqrt()
    } else {
        let end = q + (ua * phi.cos() + ub * phi.sin()) * r;
        (x - a).norm().min((x - end).norm())
    }
}

fn polyline_dist(x: &V3, pts: &[V3]) -> f64 {
    pts.windows(2).map(|w| seg_dist(x, &w[0], &w[1])).fold(f64::INFINITY, f64::min)
}

fn expected_count(arc: f64, r: f64, d: f64) -> (usize, f64) {
    let ratio = (arc / 2.0) / (r / (r + d)).acos();
    (((ratio.ceil()) as usize).max(1), ratio)
}

#[test]
fn stationary_detours_stay_outside_and_match_eqs_4_20_and_4_25() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let mut clamped = 0;
    let mut cases = 0;
    for case in 0..300 * scale() {
        let q = cube(&mut rng, 1.0);
        let r = rng.random_range(0.05..0.3);
        let dir = unit(&mut rng);
        let n = perpendicular(&mut rng, &dir);
        let h = if case % 10 == 0 { 0.0 } else { r * rng.random_range(0.0..0.99) };
        let foot = q + n * h;
        let w = foot - dir * rng.random_range(r + 0.001..2.0);
        let z = foot + dir * rng.random_range(r + 0.001..2.0);
        let allowable = r * rng.random_range(1e-4..0.3);
        let problem = StationaryProblem { start: w, end: z, centre: q, radius_sum: r, side: None };
        let cr = problem.crossing().unwrap().expect("the line crosses the sphere");
        // A and B on the sphere and on the line.
        assert!(((cr.a - q).norm() - r).abs() < 1e-12 && ((cr.b - q).norm() - r).abs() < 1e-12, "case {case}");
        assert!(seg_dist(&cr.a, &w, &z) < 1e-12 && seg_dist(&cr.b, &w, &z) < 1e-12);
        let phi = (cr.a - q).cross(&(cr.b - q)).norm().atan2((cr.a - q).dot(&(cr.b - q)));
        assert!((phi - cr.phi).abs() < 1e-9 || h == 0.0, "case {case}: phi {} vs {phi}", cr.phi);
        // Tangential planes (eqs. 4.7, 4.8) touch at A and B; C lies on both and on TP_Q.
        assert!(cr.plane_a.signed_distance(&cr.a).abs() < 1e-12 && cr.plane_b.signed_distance(&cr.b).abs() < 1e-12);
        assert!(cr.plane_a.signed_distance(&q) < 0.0);
        if let Some(c) = cr.tangent_meet {
            let scale = (c - q).norm();
            assert!(
                cr.plane_a.signed_distance(&c).abs() < 1e-9 * scale
                    && cr.plane_b.signed_distance(&c).abs() < 1e-9 * scale
            );
            assert!(cr.plane_q.signed_distance(&c).abs() < 1e-9 * scale);
        }
        for measure in [Measure::CurveDeviation, Measure::PathDeviation] {
            let det = problem.detour(measure, allowable).unwrap();
            // Every segment stays outside (touching allowed); 1e-12 R covers
            // the rounding of tangent points and via points.
            for s in det.points.windows(2) {
                let dist = seg_dist(&q, &s[0], &s[1]);
                assert!(dist >= r * (1.0 - 1e-12), "case {case} {measure:?}: segment {s:?} at {dist} < {r}");
                assert!((s[1] - s[0]).norm() > 1e-12);
            }
            assert_eq!(det.points[0], w);
            assert_eq!(*det.points.last().unwrap(), z);
            // Counts of eqs. (4.20) and (4.25).
            let arc = match measure {
                Measure::CurveDeviation => {
                    assert!((det.arc - cr.phi).abs() < 1e-15);
                    phi
                }
                Measure::PathDeviation => {
                    let delta = ((r - allowable) / r).acos(); // eq. (4.22)
                    let free = det.departure != Some(w) && det.rejoin != Some(z);
                    if free {
                        assert!((det.arc - (cr.phi - 2.0 * delta)).abs() < 1e-9, "case {case}: eq. (4.23)");
                    } else {
                        clamped += 1;
                        assert!(det.arc >= cr.phi - 2.0 * delta - 1e-9);
                    }
                    det.arc
                }
            };
            let (c, ratio) = expected_count(arc, r, allowable);
            if (ratio - ratio.round()).abs() > 1e-9 {
                assert_eq!(det.via_count, c, "case {case} {measure:?}: ratio {ratio}");
            }
            assert_eq!(det.via_points.len(), det.via_count);
            // Via points deviate R (sec(arc / 2c) - 1) from the curve (eq. 4.18), within the allowance.
            let sec = 1.0 / (arc / (2.0 * det.via_count as f64)).cos();
            for v in &det.via_points {
                assert!(((v - q).norm() - r * sec).abs() < 1e-9, "case {case}");
            }
            assert!(det.deviation <= allowable * (1.0 + 1e-9));
            if det.via_count >= 2 {
                let fewer = 1.0 / (arc / (2.0 * (det.via_count - 1) as f64)).cos();
                assert!(r * (fewer - 1.0) > allowable * (1.0 - 1e-9), "case {case}: c - 1 would do");
            }
            // Deviation from the reference path W-A, arc A-B, B-Z, both ways, sampled.
            let reference_dist = |x: &V3| {
                seg_dist(x, &w, &cr.a).min(seg_dist(x, &cr.b, &z)).min(arc_dist(x, &q, r, &cr.a, &cr.normal, cr.phi))
            };
            let bound = match measure {
                Measure::CurveDeviation => r * (sec - 1.0),
                Measure::PathDeviation => allowable,
            };
            for s in det.points.windows(2) {
                for i in 0..=200 {
                    let x = s[0] + (s[1] - s[0]) * (i as f64 / 200.0);
                    assert!(reference_dist(&x) <= bound * (1.0 + 1e-9) + 1e-12, "case {case} {measure:?}");
                }
            }
            for i in 0..=400 {
                let t = i as f64 / 400.0;
                let ua = (cr.a - q).normalize();
                let x = q + (ua * (t * cr.phi).cos() + cr.normal.cross(&ua) * (t * cr.phi).sin()) * r;
                assert!(polyline_dist(&x, &det.points) <= bound * (1.0 + 1e-9) + 1e-12, "case {case} {measure:?}: arc");
            }
        }
        // Measure (2) never needs more via points (Section 4.2.4).
        let c1 = problem.detour(Measure::CurveDeviation, allowable).unwrap().via_count;
        let c2 = problem.detour(Measure::PathDeviation, allowable).unwrap().via_count;
        assert!(c2 <= c1, "case {case}: {c2} > {c1}");
        cases += 1;
    }
    assert!(clamped > 0 && clamped < cases, "clamped corners {clamped} of {cases}");
}

#[test]
fn stationary_line_through_the_centre() {
    let q = V3::new(0.25, 0.5, 0.125);
    let r = 0.25;
    let problem = StationaryProblem {
        start: q - V3::new(1.0, 0.0, 0.0),
        end: q + V3::new(1.0, 0.0, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    let cr = problem.crossing().unwrap().unwrap();
    assert!(cr.through_centre && cr.tangent_meet.is_none());
    assert!((cr.phi - PI).abs() < 1e-15);
    let d = 0.01;
    for measure in [Measure::CurveDeviation, Measure::PathDeviation] {
        let det = problem.detour(measure, d).unwrap();
        assert!(det.via_count >= 2);
        for s in det.points.windows(2) {
            assert!(seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12), "{measure:?} {s:?}");
        }
        // Default side: world +z.
        assert!(det.via_points.iter().all(|v| v.z > q.z && (v.y - q.y).abs() < 1e-12));
    }
    let m1 = problem.detour(Measure::CurveDeviation, d).unwrap();
    assert_eq!(m1.via_count, via_count_curve_deviation(PI, r, d).unwrap());
    assert_eq!(m1.via_count, expected_count(PI, r, d).0);
    let m2 = problem.detour(Measure::PathDeviation, d).unwrap();
    let phi_prime = PI - 2.0 * corner_angle(r, d).unwrap();
    assert_eq!(m2.via_count, via_count_path_deviation(phi_prime, r, d).unwrap());
    assert!(m2.via_count < m1.via_count, "{} vs {}", m2.via_count, m1.via_count);
    // A side hint turns the detour; one via point cannot turn through 180 deg.
    let side = StationaryProblem { side: Some(V3::new(0.0, -1.0, 0.0)), ..problem };
    let det = side.detour(Measure::CurveDeviation, d).unwrap();
    assert!(det.via_points.iter().all(|v| v.y < q.y));
    assert!(matches!(problem.detour_with_count(Measure::CurveDeviation, d, 1), Err(Error::InvalidParameter { .. })));
    let two = problem.detour_with_count(Measure::CurveDeviation, d, 2).unwrap();
    assert!((two.via_points[0] - q).norm() > r);
    // A line along z through the centre: the default hint is parallel; another axis is used.
    let vertical = StationaryProblem { start: q - V3::new(0.0, 0.0, 1.0), end: q + V3::new(0.0, 0.0, 1.0), ..problem };
    let det = vertical.detour(Measure::PathDeviation, d).unwrap();
    for s in det.points.windows(2) {
        assert!(seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12));
    }
}

#[test]
fn stationary_edge_cases() {
    let q = V3::zeros();
    let r = 0.25;
    // A line that misses, and one exactly tangent (touching is allowed): unchanged.
    for y in [0.5, 0.25] {
        let p = StationaryProblem {
            start: V3::new(-1.0, y, 0.0),
            end: V3::new(1.0, y, 0.0),
            centre: q,
            radius_sum: r,
            side: None,
        };
        assert!(p.crossing().unwrap().is_none());
        let det = p.detour(Measure::CurveDeviation, 0.01).unwrap();
        assert_eq!(det.points, vec![p.start, p.end]);
        assert_eq!(det.via_count, 0);
    }
    // Start inside: no path avoids the sphere.
    let inside = StationaryProblem {
        start: V3::new(0.1, 0.0, 0.0),
        end: V3::new(1.0, 0.0, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    match inside.detour(Measure::CurveDeviation, 0.01) {
        Err(Error::InvalidParameter { name, detail }) => {
            assert_eq!(name, "start");
            assert!(detail.contains("inside"), "{detail}");
        }
        other => panic!("{other:?}"),
    }
    // Start on the sphere: A = W, no duplicate point.
    let on = StationaryProblem {
        start: V3::new(-0.25, 0.0, 0.0),
        end: V3::new(1.0, 0.125, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    for measure in [Measure::CurveDeviation, Measure::PathDeviation] {
        let det = on.detour(measure, 0.01).unwrap();
        assert!(det.points.windows(2).all(|s| (s[1] - s[0]).norm() > 1e-12));
        assert!(det.points.windows(2).all(|s| seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12)));
    }
    // A large allowance: Measure (2) leaves at W itself (C would lie before W).
    let near = StationaryProblem {
        start: V3::new(-0.3, 0.1, 0.0),
        end: V3::new(2.0, 0.1, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    let det = near.detour(Measure::PathDeviation, 0.1).unwrap();
    assert_eq!(det.departure, Some(near.start));
    assert!(det.points.windows(2).all(|s| seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12)));
    // Count helpers (eqs. 4.20, 4.25, 4.22).
    assert_eq!(via_count_curve_deviation(PI / 2.0, 1.0, 0.1).unwrap(), 2);
    assert!((corner_angle(1.0, 0.5).unwrap() - PI / 3.0).abs() < 1e-15);
    assert!(matches!(via_count_curve_deviation(PI, 1.0, 1e-20), Err(Error::InvalidParameter { .. })));
    assert!(matches!(via_count_curve_deviation(PI, 1.0, 0.0), Err(Error::InvalidParameter { .. })));
}

// ---------------------------------------------------------------- inputs and determinism

#[test]
fn bad_inputs_are_errors_with_numbers() {
    let ok = vec![V3::zeros(), V3::new(1.0, 0.0, 0.0)];
    assert!(matches!(Track::new(vec![], 0.01, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(Track::new(ok.clone(), 0.0, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(Track::new(ok.clone(), f64::NAN, 0.0), Err(Error::NonFinite { .. })));
    match Track::new(vec![V3::zeros(), V3::new(0.0, f64::INFINITY, 0.0)], 0.01, 0.0) {
        Err(Error::NonFinite { index, .. }) => assert_eq!(index, 4),
        other => panic!("{other:?}"),
    }
    assert!(matches!(Track::new(vec![V3::new(1e300, 0.0, 0.0)], 0.01, 0.0), Err(Error::InvalidParameter { .. })));
    let t = Track::new(ok.clone(), 0.01, 0.0).unwrap();
    assert!(matches!(detect(&t, &t, -0.1, 0.1), Err(Error::InvalidParameter { .. })));
    assert!(matches!(detect_swept(&t, &t, 0.1, 0.1, f64::NAN, 0.0), Err(Error::NonFinite { .. })));
    assert!(matches!(Polyline::new(vec![]), Err(Error::InvalidParameter { .. })));
    let path = Polyline::new(ok.clone()).unwrap();
    assert!(matches!(CollisionMap::new(&[], &path, 0.1), Err(Error::InvalidParameter { .. })));
    assert!(matches!(CollisionMap::new(&ok, &path, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(CollisionMap::new(&[V3::new(f64::NAN, 0.0, 0.0)], &path, 0.1), Err(Error::NonFinite { .. })));
    let map = CollisionMap::new(&ok, &path, 0.1).unwrap();
    assert!(matches!(map.check_curve(&[]), Err(Error::InvalidParameter { .. })));
    assert!(matches!(map.check_curve(&[0.0, f64::NAN]), Err(Error::NonFinite { .. })));
    assert!(matches!(line_sphere(&ok[0], &ok[1], &ok[0], 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(
        point_segment_distance(&V3::new(f64::NAN, 0.0, 0.0), &ok[0], &ok[1]),
        Err(Error::NonFinite { .. })
    ));
    let p = StationaryProblem { start: ok[0], end: ok[1], centre: V3::new(0.5, 1.0, 0.0), radius_sum: 0.5, side: None };
    assert!(matches!(p.detour(Measure::CurveDeviation, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(p.detour(Measure::CurveDeviation, f64::NAN), Err(Error::NonFinite { .. })));
    // A message carries the numbers.
    let msg = Track::new(ok, -0.01, 0.0).unwrap_err().to_string();
    assert!(msg.contains("-1e-2"), "{msg}");
}

#[test]
fn outputs_are_deterministic_and_symmetric() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let c = map_case(&mut rng, Kind::MultiRegion, 1);
    let path = Polyline::line(c.p0, c.p1).unwrap();
    let m1 = CollisionMap::new(&c.centres, &path, c.r).unwrap();
    let m2 = CollisionMap::new(&c.centres, &path, c.r).unwrap();
    assert_eq!(m1, m2);
    let a = Track::new(random_walk(&mut rng, 30, 0.05), 0.01, 0.0).unwrap();
    let b = Track::new(random_walk(&mut rng, 20, 0.05), 0.013, 0.004).unwrap();
    let s1 = detect_swept(&a, &b, 0.1, 0.05, 0.001, 0.0).unwrap();
    assert_eq!(s1, detect_swept(&a, &b, 0.1, 0.05, 0.001, 0.0).unwrap());
    // Swapping the robots swaps nothing that matters.
    let s2 = detect_swept(&b, &a, 0.05, 0.1, 0.0, 0.001).unwrap();
    assert!((s1.min_distance - s2.min_distance).abs() < 1e-15);
    assert_eq!(s1.contacts.len(), s2.contacts.len());
    let d1 = detect(&a, &b, 0.1, 0.05).unwrap();
    let d2 = detect(&b, &a, 0.05, 0.1).unwrap();
    assert_eq!(d1.distances, d2.distances);
}
