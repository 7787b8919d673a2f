//! Seeds of the optimal planner: the phase-plane time-optimal profile
//! without jerk, the quintic rest-to-rest shape, the resampling of a
//! profile to another K by its jerk, and the per-joint S-curve time.

// Index loops over set points read as the thesis's k; iterators would hide the stencils.
#![allow(clippy::needless_range_loop)]

use super::*;

impl<'p, 'a, A: Arm + ?Sized> Planner<'p, 'a, A> {
    /// A time-optimal parametrisation of the path under the velocity and
    /// acceleration bounds alone (and the hand speed limits), in continuous
    /// time: the phase-plane method of Bobrow, Dubowsky and Gibson (IJRR 4(3),
    /// 1985) and Shin and McKay (IEEE TAC 30(6), 1985) on a grid of lambda,
    /// with u = dlambda/dt squared: the largest u the bounds allow at each
    /// lambda, a forward pass at the largest acceleration and a backward pass
    /// at the largest deceleration. Jerk is left out, so the motion is a
    /// little faster than any feasible one; its shape (slow where the joints
    /// move fast per unit lambda) and duration seed the search. Returns the
    /// grid's lambda values and arrival times.
    pub(super) fn phase_plane_seed(&self) -> (Vec<f64>, Vec<f64>) {
        const GRID: usize = 256;
        let o = self.o;
        let b = &o.limits.smoothness;
        let h = 1.0 / GRID as f64;
        let lambdas: Vec<f64> = (0..=GRID).map(|g| g as f64 * h).collect();
        let slopes: Vec<Joints> = lambdas.iter().map(|&l| self.slope(l)).collect();
        // Curvature d2q/dlambda2 by differences of the slopes.
        let curv: Vec<Joints> = (0..=GRID)
            .map(|g| {
                let (a, c) = (g.saturating_sub(1), (g + 1).min(GRID));
                (slopes[c] - slopes[a]) / ((c - a) as f64 * h)
            })
            .collect();
        // At (g, u), joint i allows s'' in [-w_i - beta_i u, w_i - beta_i u] with
        // w_i = AB_i / |q'_i| and beta_i = q''_i / q'_i (from |q' s'' + q'' u| <= AB).
        let weights: Vec<([f64; 6], [f64; 6], [bool; 6])> = (0..=GRID)
            .map(|g| {
                let (mut w, mut beta, mut moving) = ([0.0; 6], [0.0; 6], [false; 6]);
                for i in 0..6 {
                    let d1 = slopes[g][i];
                    if d1.abs() > 1e-12 {
                        w[i] = b.acceleration[i] / d1.abs();
                        beta[i] = curv[g][i] / d1;
                        moving[i] = true;
                    }
                }
                (w, beta, moving)
            })
            .collect();
        let interval = |g: usize, u: f64| -> (f64, f64) {
            let (w, beta, moving) = &weights[g];
            let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
            for i in 0..6 {
                if moving[i] {
                    lo = lo.max(-w[i] - beta[i] * u);
                    hi = hi.min(w[i] - beta[i] * u);
                }
            }
            (lo, hi)
        };
        let len = o.line.length();
        let mut u_max = vec![0.0; GRID + 1];
        for g in 0..=GRID {
            let (w, beta, moving) = &weights[g];
            let mut u = 1e12f64;
            for i in 0..6 {
                if moving[i] {
                    u = u.min((b.velocity[i] / slopes[g][i]).powi(2));
                } else if curv[g][i].abs() > 1e-12 {
                    // No first-order motion: |q'' u| <= AB.
                    u = u.min(b.acceleration[i] / curv[g][i].abs());
                }
                // The interval is empty beyond -w_i - beta_i u = w_j - beta_j u.
                for j in 0..6 {
                    if moving[i] && moving[j] && beta[i] < beta[j] {
                        u = u.min((w[i] + w[j]) / (beta[j] - beta[i]));
                    }
                }
            }
            if let Some(v) = o.limits.hand_speed {
                if len > 0.0 {
                    u = u.min((v / len).powi(2));
                }
            }
            if let Some(wl) = o.limits.hand_angular_speed {
                let t = o.line.tangent(lambdas[g]);
                let rate = nalgebra::Vector3::new(t[3], t[4], t[5]).norm();
                if rate > 0.0 {
                    u = u.min((wl / rate).powi(2));
                }
            }
            u_max[g] = u;
        }
        let mut u = vec![0.0; GRID + 1];
        for g in 0..GRID {
            let (_, hi) = interval(g, u[g]);
            u[g + 1] = (u[g] + 2.0 * h * hi.max(0.0)).min(u_max[g + 1]);
        }
        u[GRID] = 0.0;
        for g in (0..GRID).rev() {
            let (lo, _) = interval(g + 1, u[g + 1]);
            u[g] = u[g].min(u[g + 1] - 2.0 * h * lo.min(0.0));
        }
        let mut times = vec![0.0; GRID + 1];
        for g in 0..GRID {
            let speed = u[g].max(0.0).sqrt() + u[g + 1].max(0.0).sqrt();
            let dt = if speed > 0.0 { 2.0 * h / speed } else { f64::INFINITY };
            times[g + 1] = times[g] + dt;
        }
        (lambdas, times)
    }
}

/// A quintic rest-to-rest shape, 10 x^3 - 15 x^4 + 6 x^5: smooth at both
/// ends, so that the first linearisation starts near feasibility.
pub(super) fn quintic(k_total: usize) -> Vec<f64> {
    (0..=k_total)
        .map(|k| {
            let x = k as f64 / k_total as f64;
            x * x * x * (10.0 - 15.0 * x + 6.0 * x * x)
        })
        .collect()
}

/// Set point `k` of the lambda sequence `from`, held at rest outside it: 0
/// before the start, 1 from its last set point on (both resamples read the
/// source this way).
fn held_at_rest(from: &[f64], k: isize) -> f64 {
    let src = from.len() - 1;
    if k <= 0 {
        0.0
    } else if k as usize >= src {
        1.0
    } else {
        from[k as usize]
    }
}

/// A profile (lambda at equal time steps, 0 to 1, at rest before and
/// after) carried over to `k_total` steps by its jerk.
///
/// With the arm at rest before k = 0 and after k = K, a sequence of K steps
/// behaves like a motion over (K + 2) periods: from rest under constant jerk
/// the finite differences give lambda_k = J k (k+1) (k+2) / 6 (J the third
/// difference), the cubic J ((t+T)^3 - T^2 (t+T)) / 6 at t = k T, which
/// starts at t = -T, and symmetrically at the end. So the third difference
/// at k, centred at (k - 1.5) T, sits at u = (k - 0.5) / (K + 2) of the
/// motion. The profile's third differences, as a function of u, are
/// interpolated at the new steps and summed three times; a smooth
/// correction (1, u, u^2 terms) then makes the new sequence end exactly at
/// lambda = 1 with zero velocity and acceleration. The jerk profile, and so
/// the motion's shape in time, is kept: the same motion at a finer period
/// (K + 2 twice as many steps at half the period) meets the same bounds,
/// and a shorter K plays it faster. Interpolating lambda itself instead
/// breaks the first and last steps, whose size the period sets.
pub(super) fn resample(from: &[f64], k_total: usize) -> Vec<f64> {
    let src = from.len() - 1;
    if src == k_total {
        return from.to_vec();
    }
    let lam = |k: isize| held_at_rest(from, k);
    // Source jerk per unit normalised time^3 at u = (k - 0.5) / (K + 2), k = 1 ..= K + 2.
    let scale_src = ((src + 2) as f64).powi(3);
    let jerk_src: Vec<f64> = (1..=(src + 2) as isize)
        .map(|k| (lam(k) - 3.0 * lam(k - 1) + 3.0 * lam(k - 2) - lam(k - 3)) * scale_src)
        .collect();
    let m = k_total + 2;
    let scale_dst = 1.0 / (m as f64).powi(3);
    let mut jerk: Vec<f64> = (1..=m)
        .map(|k| {
            // Fractional source index (0-based into jerk_src) of u = (k - 0.5) / m.
            let x = ((k as f64 - 0.5) / m as f64 * (src + 2) as f64 - 0.5).clamp(0.0, (src + 1) as f64);
            let i = (x.floor() as usize).min(src);
            let f = x - i as f64;
            (jerk_src[i] * (1.0 - f) + jerk_src[i + 1] * f) * scale_dst
        })
        .collect();
    // End state (acceleration, velocity, position at k = K + 2) of a jerk sequence.
    let end = |j: &dyn Fn(usize) -> f64| -> [f64; 3] {
        let (mut a, mut v, mut l) = (0.0, 0.0, 0.0);
        for k in 0..m {
            a += j(k);
            v += a;
            l += v;
        }
        [a, v, l]
    };
    let basis = |b: usize, k: usize| -> f64 {
        let u = (k as f64 + 0.5) / m as f64;
        match b {
            0 => 1.0,
            1 => 2.0 * u - 1.0,
            _ => 6.0 * u * u - 6.0 * u + 1.0,
        }
    };
    let have = end(&|k| jerk[k]);
    let columns = [end(&|k| basis(0, k)), end(&|k| basis(1, k)), end(&|k| basis(2, k))];
    let a = nalgebra::Matrix3::from_fn(|r, c| columns[c][r]);
    let want = nalgebra::Vector3::new(-have[0], -have[1], 1.0 - have[2]);
    if let Some(c) = a.lu().solve(&want) {
        for (k, j) in jerk.iter_mut().enumerate() {
            *j += c[0] * basis(0, k) + c[1] * basis(1, k) + c[2] * basis(2, k);
        }
    }
    let mut out = Vec::with_capacity(k_total + 1);
    let (mut acc, mut vel, mut pos) = (0.0, 0.0, 0.0);
    out.push(0.0);
    for j in jerk.iter().take(k_total) {
        acc += j;
        vel += acc;
        pos += vel;
        out.push(pos);
    }
    out[k_total] = 1.0;
    for k in 1..=k_total {
        out[k] = out[k].clamp(out[k - 1], 1.0);
    }
    out
}

/// `from` played at another number of periods by interpolating lambda
/// itself in time: the new set point k, at (k + 1) / (K + 2) of the motion,
/// takes the source's lambda at the same share of its motion (cubic
/// Catmull-Rom interpolation between the source's set points, at rest 0
/// before and 1 after), kept monotone.
pub(super) fn resample_in_time(from: &[f64], k_total: usize) -> Vec<f64> {
    let src = from.len() - 1;
    let lam = |k: isize| held_at_rest(from, k);
    let mut out = Vec::with_capacity(k_total + 1);
    out.push(0.0);
    for k in 1..k_total {
        let x = (k + 1) as f64 * (src + 2) as f64 / (k_total + 2) as f64 - 1.0;
        let i = x.floor() as isize;
        let f = x - i as f64;
        let (p0, p1, p2, p3) = (lam(i - 1), lam(i), lam(i + 1), lam(i + 2));
        let v = p1 + 0.5 * f * (p2 - p0 + f * (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3 + f * (3.0 * (p1 - p2) + p3 - p0)));
        out.push(v.clamp(out[k - 1], 1.0));
    }
    out.push(1.0);
    out
}

/// Per-joint rest-to-rest minimum time (s) for a move of `distance` under
/// velocity, acceleration and jerk bounds (continuous time, the usual
/// seven-phase profile). A lower estimate for the discrete problem.
pub fn scurve_time(distance: f64, vb: f64, ab: f64, jb: f64) -> f64 {
    let d = distance.abs();
    if d == 0.0 {
        return 0.0;
    }
    // Time to reach peak velocity v with jerk-limited acceleration.
    let accel_phase = |v: f64| -> (f64, f64) {
        if v * jb >= ab * ab {
            let t = v / ab + ab / jb;
            (t, v * t / 2.0)
        } else {
            let tj = (v / jb).sqrt();
            (2.0 * tj, v * tj)
        }
    };
    let (ta, da) = accel_phase(vb);
    if 2.0 * da <= d {
        return 2.0 * ta + (d - 2.0 * da) / vb;
    }
    // Velocity limit not reached: bisect the peak velocity.
    let (mut lo, mut hi) = (0.0, vb);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if 2.0 * accel_phase(mid).1 <= d {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    2.0 * accel_phase(lo).0
}
