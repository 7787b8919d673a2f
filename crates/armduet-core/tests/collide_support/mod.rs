//! Shared by the single-sphere collision tests (`collide_swept.rs`,
//! `collide_map.rs`, `collide_stationary.rs`): seeded random points, the
//! exact (double-double) sphere test and the brute-force segment sweep.
//! Each test file uses a part of it.
#![allow(dead_code, unused_imports)]

pub(crate) use std::f64::consts::PI;

pub(crate) use armduet_core::collide::map::CollisionMap;
pub(crate) use armduet_core::collide::stationary::{
    corner_angle, via_count_curve_deviation, via_count_path_deviation, Measure, StationaryProblem,
};
pub(crate) use armduet_core::collide::{
    chord_deviation, chord_deviation_from_samples, common_grid, detect, detect_swept, line_sphere,
    point_segment_distance, resample_lengths, Polyline, Track,
};
pub(crate) use armduet_core::error::Error;
pub(crate) use nalgebra::Vector3;
pub(crate) use rand::{Rng, SeedableRng};
pub(crate) use rand_chacha::ChaCha8Rng;

pub(crate) type V3 = Vector3<f64>;

/// Progress of a long property loop: a stderr line every tenth of the cases
/// (seen with `cargo test -- --nocapture`; ARMDUET_QUIET=1 silences it).
pub(crate) fn progress(test: &str, case: usize, total: usize) {
    let every = (total / 10).max(1);
    if case > 0 && case % every == 0 && std::env::var("ARMDUET_QUIET").map_or(true, |v| v.is_empty() || v == "0") {
        eprintln!("{test}: {case}/{total} cases");
    }
}

pub(crate) fn scale() -> usize {
    std::env::var("ARMDUET_COLLIDE_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1).max(1)
}

pub(crate) fn unit(rng: &mut ChaCha8Rng) -> V3 {
    loop {
        let v = V3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

pub(crate) fn perpendicular(rng: &mut ChaCha8Rng, to: &V3) -> V3 {
    loop {
        let v = unit(rng);
        let p = v - to * v.dot(to);
        if p.norm() > 0.1 {
            return p.normalize();
        }
    }
}

pub(crate) fn cube(rng: &mut ChaCha8Rng, half: f64) -> V3 {
    V3::new(rng.random_range(-half..half), rng.random_range(-half..half), rng.random_range(-half..half))
}

/// Distance from p to segment a-b, written independently of the crate.
pub(crate) fn seg_dist(p: &V3, a: &V3, b: &V3) -> f64 {
    let d = b - a;
    let t = if d.norm_squared() == 0.0 { 0.0 } else { ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) };
    (a + d * t - p).norm()
}

// ---------------------------------------------------------------- double-double

#[derive(Clone, Copy, Debug)]
pub(crate) struct Dd(pub f64, pub f64);

pub(crate) fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd(s, (a - (s - bb)) + (b - bb))
}

pub(crate) fn dd_add(x: Dd, y: Dd) -> Dd {
    let s = two_sum(x.0, y.0);
    let t = two_sum(x.1, y.1);
    let lo = s.1 + t.0;
    let u = two_sum(s.0, lo);
    two_sum(u.0, u.1 + t.1)
}

pub(crate) fn dd_mul(x: Dd, y: Dd) -> Dd {
    let p = x.0 * y.0;
    let e = x.0.mul_add(y.0, -p);
    two_sum(p, e + (x.0 * y.1 + x.1 * y.0))
}

/// f(lambda) = |p0 + lambda (p1 - p0) - c|^2 - r^2, to ~1e-30 of its terms.
pub(crate) struct SphereTest {
    w: [Dd; 3],
    d: [Dd; 3],
    r2: Dd,
}

impl SphereTest {
    pub(crate) fn new(p0: &V3, p1: &V3, c: &V3, r: f64) -> Self {
        let w = [0, 1, 2].map(|i| two_sum(p0[i], -c[i]));
        let d = [0, 1, 2].map(|i| two_sum(p1[i], -p0[i]));
        let r2 = dd_mul(Dd(r, 0.0), Dd(r, 0.0));
        Self { w, d, r2 }
    }

    pub(crate) fn f(&self, lambda: f64) -> f64 {
        let mut acc = Dd(-self.r2.0, -self.r2.1);
        for i in 0..3 {
            let e = dd_add(self.w[i], dd_mul(self.d[i], Dd(lambda, 0.0)));
            acc = dd_add(acc, dd_mul(e, e));
        }
        acc.0 + acc.1
    }
}

/// Boundary between an outside parameter `out` and an inside one `ins`.
pub(crate) fn bisect(t: &SphereTest, mut out: f64, mut ins: f64) -> f64 {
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
pub(crate) fn brute_segment(p0: &V3, p1: &V3, c: &V3, r: f64) -> Option<(f64, f64)> {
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

// ---------------------------------------------------------------- motions (swept checks, determinism)

pub(crate) fn lerp_at(points: &[V3], period: f64, start: f64, t: f64) -> V3 {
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

pub(crate) fn random_walk(rng: &mut ChaCha8Rng, n: usize, step: f64) -> Vec<V3> {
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

// ---------------------------------------------------------------- map cases (the map, determinism)

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Kind {
    Crossing,
    Skew,
    Parallel,
    Tangent,
    MultiRegion,
}

pub(crate) struct MapCase {
    pub(crate) centres: Vec<V3>,
    pub(crate) p0: V3,
    pub(crate) p1: V3,
    pub(crate) r: f64,
}

pub(crate) fn sample_leg(from: &V3, to: &V3, n: usize, smooth: bool, out: &mut Vec<V3>) {
    for i in 0..n {
        let u = i as f64 / n as f64;
        let s = if smooth { u * u * (3.0 - 2.0 * u) } else { u };
        out.push(from + (to - from) * s);
    }
}

pub(crate) fn map_case(rng: &mut ChaCha8Rng, kind: Kind, variant: usize) -> MapCase {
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
