//! Certified bisection decisions (FW4-FW8, MFW7) without most of the exact
//! IK calls.
//!
//! Each bisection step needs only the sign of the oracle at q(lambda + s).
//! Without torque and hand-speed limits the oracle is a box per joint: the
//! differences of eqs. (3.5)-(3.7) against VB/AB/JB (eqs. 3.13-3.19) and the
//! joint range. The differences are formed in floating point by subtractions
//! and divisions by T > 0 only, so each is a non-decreasing function of q_i
//! (IEEE rounding is monotone), and "|x| <= bound" is an interval of x: every
//! float q_i between two values that both pass passes, and a value beyond
//! one that fails on the same side fails. So an enclosure [q - e, q + e] of
//! q(lambda + s) decides the step whenever both its ends agree; otherwise
//! the exact IK runs (and becomes one more sample of the curve).
//!
//! The enclosure. Along the line J(q) q' = t(lambda) (t = `StraightLine::tangent`),
//! and J q'' = t' - Jdot(q, q') q'. On a joint box B = {|q_k - q_ck| <= r_k}
//! around an exact sample q_c (at lambda, or at one of the bracket's first
//! exact points):
//! - |dJ_i/dq_k| <= c_ki from the geometry: column i is [z_i x (p - A_i); z_i]
//!   (A_i on axis i); for k < i joint k turns column i rigidly, so
//!   dJ_i/dq_k = z_k x J_i, of norm at most sqrt(R_i^2 + 1); for k >= i,
//!   dJ_i/dq_k = [z_i x (z_k x (p - A_k)); 0], at most R_k. R_i >= |p - A_i|
//!   is the length of the chain of axis points from A_i to the hand (each
//!   link's segment is rigid, so the sum is a bound for every q). Hence
//!   |(J(q) - J_c) v| <= sum_i col_i |v_i| with col_i = sum_l r_l c_li.
//! - J_c q' = t(lambda) - (J(q) - J_c) q' gives, per joint, |q'_k| <=
//!   |(J_c^-1 t_c)_k| + |row_k J_c^-1| (|t(lambda) - t_c| + col . |q'|): a
//!   system |q'| <= a + G |q'| with G = row col^T of rank one, whose least
//!   bound V is explicit when col . row < 1 (`rank_one_bound`; that also
//!   proves J(q) invertible on B).
//! - |t'| <= (|d beta| + |d gamma|) |d Phi| for the Euler line of eq. (3.2)
//!   (dE/dbeta and dE/dgamma of eq. (2.12) have 2-norm at most 1), 0 for slerp.
//! - If W V_k <= r_k (W the farthest s from the sample), the branch cannot
//!   leave B over the bracket (at the first exit some |q_k - q_ck| = r_k >
//!   V_k |s - s_c|), so the bounds hold along it, and the same rank-one
//!   system with t' - Jdot q' q' (|Jdot q' q'| <= sum_ik c_ki V_i V_k) bounds
//!   each |q_k''| by M_k.
//! - Between or beyond two samples a, b of the curve, linear interpolation is
//!   off by at most M_k/2 |s - a| |s - b| (the remainder of Lagrange
//!   interpolation, which holds outside [a, b] too); from the centre sample
//!   alone with its slope it is M_k/2 (s - s_c)^2.
//!
//! Norms are 2-norms; the position rows are divided by LENGTH_SCALE. The
//! one figure that is not derived is the accuracy of the floating-point IK
//! itself: the enclosures are widened by IK_ACCURACY per sample used (see
//! it). The continuation also assumes the arm's configuration flags change
//! only where J is singular (true of the closed-form 6R solutions).

use nalgebra::{Matrix6, Vector6};

use crate::limits::Joints;
use crate::path::line::Orientation;
use crate::plan::search::{History, Oracle};
use crate::robot::Arm;

/// The distance (rad) within which the closed-form IK's float result is taken
/// to be of the true branch solution, for a sample and for the value a
/// bisection step would see. A closed-form 6R solution is a few dozen
/// operations on values of order 1 (errors of order 1e-15 rad) away from the
/// singularities the bound excludes (gain below 0.9); 1e-9 rad leaves six
/// orders of magnitude. `certified_tests::certified_decisions_match_exact` checks the
/// enclosures against the exact IK on seeded random lines.
const IK_ACCURACY: f64 = 1e-9;

/// Row scale of the position rows (m): J's rows in m and in rad, brought to
/// comparable size so that |J^-1| is not inflated by the units.
const LENGTH_SCALE: f64 = 0.5;

/// The per-arm and per-line constants of the bound.
#[derive(Debug, Clone)]
pub(crate) struct CurveBound {
    /// c[k][i]: the bound of |d J_i / d q_k| (scaled rows).
    c: [[f64; 6]; 6],
    /// Bound of |t'(lambda)| (scaled).
    tangent_rate: f64,
}

impl CurveBound {
    /// The constants for `o`'s arm and line, or None when the oracle is not a
    /// box (torque or hand-speed limits on).
    pub(crate) fn new<A: Arm + ?Sized>(o: &Oracle<'_, A>, q: &Joints) -> Option<Self> {
        if o.limits.torque || o.limits.hand_speed.is_some() || o.limits.hand_angular_speed.is_some() {
            return None;
        }
        let sk = o.arm.skeleton(q);
        let axis = |i: usize| if i < 6 { sk[1 + 2 * i] } else { sk[13] };
        // R_i: the chain of segments A_i -> A_i+1 -> ... -> hand.
        let mut reach = [0.0; 6];
        let mut acc = 0.0;
        for i in (0..6).rev() {
            acc += (axis(i + 1) - axis(i)).norm();
            reach[i] = acc * (1.0 + 1e-12) / LENGTH_SCALE;
        }
        let mut c = [[0.0; 6]; 6];
        for (k, row) in c.iter_mut().enumerate() {
            for (i, c_ki) in row.iter_mut().enumerate() {
                *c_ki = if k < i { (reach[i] * reach[i] + 1.0).sqrt() } else { reach[k] };
            }
        }
        let tangent_rate = match o.line.orientation {
            Orientation::Euler => {
                let d = o.line.euler1 - o.line.euler0;
                (d.y.abs() + d.z.abs()) * d.norm()
            }
            Orientation::Slerp => 0.0,
        };
        Some(Self { c, tangent_rate: tangent_rate * (1.0 + 1e-12) })
    }
}

fn scaled(mut v: Vector6<f64>) -> Vector6<f64> {
    for r in 0..3 {
        v[r] /= LENGTH_SCALE;
    }
    v
}

/// One search point's enclosure of q(lambda + s) for s in [start, end], and
/// its exact samples.
#[derive(Debug)]
pub(crate) struct Bracket {
    start: f64,
    end: f64,
    /// Bound of |q_k''| over the bracket, per joint.
    curvature: Joints,
    /// The centre sample (s_c, q_c), q'(lambda + s_c) from J_c^-1 t, and the bound of its error.
    centre: (f64, Joints),
    slope: Joints,
    slope_error: f64,
    /// (s, q) of the exact samples, the centre first.
    samples: Vec<(f64, Joints)>,
    /// Per joint: the velocity and acceleration of the history's newest
    /// instant, as `Differences::from_history` forms them, and the bounds.
    joints: [JointBox; 6],
}

/// One joint's part of the oracle after a fixed history.
#[derive(Debug, Clone, Copy)]
struct JointBox {
    t: f64,
    q1: f64,
    v1: f64,
    a1: f64,
    vb: f64,
    ab: f64,
    jb: f64,
    min: f64,
    max: f64,
}

/// The least x with x >= a + row (col . x) component-wise (a, row, col >= 0):
/// the system |y| <= a + G |y| for the rank-one G = row col^T has every
/// solution below x = a + row (col . a) / (1 - col . row) when col . row < 1
/// (then G's spectral radius, col . row, is below 1 and (I - G)^-1 >= 0).
/// Rounded upward by a relative 1e-9.
fn rank_one_bound(row: &[f64; 6], col: &[f64; 6], a: &[f64; 6]) -> Option<[f64; 6]> {
    let gain: f64 = (0..6).map(|k| col[k] * row[k]).sum::<f64>() * (1.0 + 1e-12);
    if !(gain < 0.9) {
        return None;
    }
    let sigma = (0..6).map(|k| col[k] * a[k]).sum::<f64>() / (1.0 - gain);
    Some(std::array::from_fn(|k| (a[k] + row[k] * sigma) * (1.0 + 1e-9)))
}

impl Bracket {
    /// The enclosure over [lambda + start, lambda + end] from the exact
    /// sample q_c = q(lambda + s_c) (an IK result at that lambda, s_c inside
    /// the range), or where the bound does not close (near a singularity,
    /// or a bracket too wide for it) the half-width at which it might.
    ///
    /// On the box B of radii r: J_c q' = t(lambda) - (J(q) - J_c) q', so each
    /// |q'_k| is at most |(J_c^-1 t_c)_k| plus |row_k J_c^-1| times
    /// (|t(lambda) - t_c| + sum over l, i of r_l c_li |q'_i|): a system
    /// |q'| <= a + G |q'| with the rank-one G of `rank_one_bound`; likewise
    /// J_c q'' = t' - Jdot q' q' - (J(q) - J_c) q''.
    /// The continuation argument runs both ways from s_c over the larger
    /// distance, `width`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new<A: Arm + ?Sized>(
        o: &Oracle<'_, A>,
        bound: &CurveBound,
        lambda: f64,
        history: &History,
        centre: (f64, Joints),
        (start, end): (f64, f64),
    ) -> Result<Self, f64> {
        let (sc, qc) = centre;
        let width = (sc - start).max(end - sc);
        let mut j: Matrix6<f64> = o.arm.jacobian(&qc);
        for r in 0..3 {
            for col in 0..6 {
                j[(r, col)] /= LENGTH_SCALE;
            }
        }
        let jinv = j.try_inverse().ok_or(0.0)?;
        // Row norms of J_c^-1, padded for the rounding of the inverse
        // (relative 1e-13 at the condition numbers accepted here; 1e-6 is generous).
        let row: [f64; 6] = std::array::from_fn(|k| jinv.row(k).norm() * (1.0 + 1e-6));
        let tc = scaled(o.line.tangent(lambda + sc));
        let slope: Joints = jinv * tc;
        if !(row.iter().all(|x| x.is_finite()) && slope.iter().all(|x| x.is_finite())) {
            return Err(0.0);
        }
        // On failure: the half-width at which a retry may close, from the
        // first gain (it grows about linearly with the width).
        let mut retry = 0.0;
        let rounding = 1e-12 * (1.0 + slope.amax());
        let mut radius: [f64; 6] = std::array::from_fn(|k| 1.5 * width * slope[k].abs() + 4.0 * IK_ACCURACY);
        for _ in 0..8 {
            // The unwrapping of `BranchIk::q_at` (within pi of q(lambda))
            // must see the continuation itself: keep the box well inside.
            if radius.iter().any(|r| !(*r < 0.5)) || (qc - history[0]).amax() > 0.5 {
                return Err(retry);
            }
            // G_ki = |row_k| col_i, col_i = sum_l r_l c_li.
            let col: [f64; 6] = std::array::from_fn(|i| (0..6).map(|l| radius[l] * bound.c[l][i]).sum::<f64>());
            let a: [f64; 6] = std::array::from_fn(|k| {
                slope[k].abs() + rounding + row[k] * bound.tangent_rate * width * (1.0 + 1e-12)
            });
            if retry == 0.0 {
                let gain: f64 = (0..6).map(|k| row[k] * col[k]).sum();
                retry = width * 0.3 / gain.max(1e-300);
            }
            let Some(speed) = rank_one_bound(&row, &col, &a) else { return Err(retry) };
            // The box is centred on the float sample; the true curve starts
            // within IK_ACCURACY of it, and moves at most W V_k.
            if (0..6).all(|k| width * speed[k] * (1.0 + 1e-12) + IK_ACCURACY <= radius[k]) {
                let quad: f64 = (0..6).map(|i| (0..6).map(|k| bound.c[k][i] * speed[i] * speed[k]).sum::<f64>()).sum();
                let b: [f64; 6] = std::array::from_fn(|k| row[k] * (bound.tangent_rate + quad) * (1.0 + 1e-12));
                let Some(curvature) = rank_one_bound(&row, &col, &b) else { return Err(retry) };
                // q' at the true q(lambda + s_c) differs from the float
                // slope by J_c^-1 (J(q) - J_c) q' with |q - q_c| <= IK_ACCURACY.
                let drift: f64 = (0..6).map(|i| (0..6).map(|l| bound.c[l][i]).sum::<f64>() * speed[i]).sum();
                let slope_error =
                    row.iter().fold(0.0, |m: f64, r| m.max(*r)) * IK_ACCURACY * drift * (1.0 + 1e-9) + rounding;
                let mut samples = Vec::with_capacity(8);
                samples.push(centre);
                let (t, b, ranges) = (o.period, &o.limits.smoothness, o.arm.joint_ranges());
                let joints = std::array::from_fn(|i| {
                    let h = history;
                    let v1 = (h[0][i] - h[1][i]) / t;
                    let v2 = (h[1][i] - h[2][i]) / t;
                    JointBox {
                        t,
                        q1: h[0][i],
                        v1,
                        a1: (v1 - v2) / t,
                        vb: b.velocity[i],
                        ab: b.acceleration[i],
                        jb: b.jerk[i],
                        min: ranges.min[i],
                        max: ranges.max[i],
                    }
                });
                return Ok(Self {
                    start,
                    end,
                    curvature: Joints::from_fn(|k, _| curvature[k]),
                    centre,
                    slope,
                    slope_error,
                    samples,
                    joints,
                });
            }
            radius = std::array::from_fn(|k| (width * speed[k] + IK_ACCURACY) * 1.25);
        }
        Err(retry)
    }

    /// The oracle's answer at lambda + s when the enclosure decides it: per
    /// joint, the float IK lies in centre -+ err, from the two samples
    /// nearest s (linear interpolation, error M/2 |s - a| |s - b|) or from
    /// the centre sample alone with the slope (error M/2 (s - s_c)^2).
    pub(crate) fn decide(&self, s: f64) -> Option<bool> {
        if !(s > 0.0 && s >= self.start && s <= self.end) {
            return None;
        }
        let (mut ia, mut ib): (usize, Option<usize>) = (0, None);
        for (n, &(x, _)) in self.samples.iter().enumerate().skip(1) {
            let d = (x - s).abs();
            if d < (self.samples[ia].0 - s).abs() {
                ib = Some(ia);
                ia = n;
            } else if ib.is_none_or(|m| d < (self.samples[m].0 - s).abs()) {
                ib = Some(n);
            }
        }
        let (a, qa) = &self.samples[ia];
        // Per joint (centre, err) as a function of the joint index.
        let (wa, wb, qb, spread, pad) = match ib.map(|m| &self.samples[m]) {
            Some((b, qb)) if a != b => {
                let wa = (b - s) / (b - a);
                let wb = (s - a) / (b - a);
                (wa, wb, qb, (s - a).abs() * (s - b).abs(), IK_ACCURACY * (1.0 + wa.abs() + wb.abs()))
            }
            _ => {
                let ds = s - self.centre.0;
                (1.0, ds, &self.slope, ds * ds, self.slope_error * ds.abs() + 2.0 * IK_ACCURACY)
            }
        };
        // With the slope, "qb" is q' and wb the offset: the same expression.
        let qa = if ib.is_some_and(|m| self.samples[m].0 != *a) { qa } else { &self.centre.1 };
        let mut all_pass = true;
        for (i, joint) in self.joints.iter().enumerate() {
            let centre = qa[i] * wa + qb[i] * wb;
            let err = (0.5 * self.curvature[i] * spread + pad + 1e-15 * (1.0 + centre.abs())) * (1.0 + 1e-9);
            match joint.verdict(centre - err, centre + err) {
                Verdict::Fails => return Some(false),
                Verdict::Undecided => all_pass = false,
                Verdict::Passes => {}
            }
        }
        all_pass.then_some(true)
    }

    /// Adds an exact sample at s.
    pub(crate) fn record(&mut self, s: f64, q: Joints) {
        if s >= self.start && s <= self.end {
            self.samples.push((s, q));
        }
    }
}

enum Verdict {
    Passes,
    Fails,
    Undecided,
}

impl JointBox {
    /// The box test for every float q_i in [lo, hi], by the oracle's own
    /// expressions (`Differences::from_history`, the range test) at both ends.
    fn verdict(&self, lo: f64, hi: f64) -> Verdict {
        // Each difference is non-decreasing in q (true divisions by T > 0).
        let values = |q: f64| {
            let v0 = (q - self.q1) / self.t;
            let a0 = (v0 - self.v1) / self.t;
            [(v0, self.vb), (a0, self.ab), ((a0 - self.a1) / self.t, self.jb)]
        };
        let (at_lo, at_hi) = (values(lo), values(hi));
        let mut undecided = false;
        for ((x_lo, bound), (x_hi, _)) in at_lo.into_iter().zip(at_hi) {
            if x_lo.is_nan() || x_hi.is_nan() {
                return Verdict::Undecided;
            }
            if x_lo > bound || x_hi < -bound {
                return Verdict::Fails;
            }
            if !(x_lo.abs() <= bound && x_hi.abs() <= bound) {
                undecided = true;
            }
        }
        if lo > self.max || hi < self.min {
            return Verdict::Fails;
        }
        if undecided || lo < self.min || hi > self.max {
            return Verdict::Undecided;
        }
        Verdict::Passes
    }
}
