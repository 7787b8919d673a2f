//! An arm's geometry posed at a sequence of samples (servo instants, or
//! points along its path), with a bound on how far every part strays from
//! its chord between two samples.
//!
//! # The chord model and its deviation bound
//!
//! Between samples l and l + 1 the *chord model* moves each end point of
//! each capsule on the straight chord between its two sampled positions,
//! linearly in the interval's parameter u in [0, 1] (time, or traveled
//! length). The true motion follows the joints: q(u) is C^2 with
//! |dq_i/du| <= V_i and |d^2q_i/du^2| <= A_i on the interval
//! ([`JointBounds`]). For a point x fixed in link m's frame, with
//! rho_k = |x - o_{k-1}| its distance from the origin of frame k - 1 (which
//! lies on joint k's axis z_{k-1}; standard DH, revolute joints):
//!
//! 1. The chord error e(u) = x(u) - ((1 - u) x(0) + u x(1)) vanishes at both
//!    ends and e'' = x'', so e(u) = -int G(u, w) x''(w) dw with the Peano
//!    kernel G >= 0 of integral u (1 - u) / 2 <= 1/8 (as for the wrist
//!    sphere, [`super::swept::chord_deviation`]): |e| <= sup |x''| / 8.
//! 2. x' = sum_i J_i q_i' with J_i = z_{i-1} x (x - o_{i-1}), so |J_i| <= rho_i;
//!    x'' = sum_i J_i q_i'' + sum_{i,j} H_ij q_i' q_j' with H_ij = dJ_i/dq_j.
//!    For j >= i, z_{i-1} and o_{i-1} do not depend on q_j, so
//!    H_ij = z_{i-1} x (z_{j-1} x (x - o_{j-1})) and |H_ij| <= rho_j; H is
//!    symmetric, so |H_ij| <= rho_max(i,j). Hence
//!    sup |x''| <= sum_k rhô_k (A_k + V_k (V_k + 2 sum_{i<k} V_i)),
//!    rhô_k the supremum of rho_k over the interval; joints beyond m do not
//!    move x.
//! 3. rho_k changes only through joints j > k (joints up to k move x and
//!    o_{k-1} rigidly, or turn x about an axis through o_{k-1}), at a rate
//!    of at most |J_j| |q_j'| <= rhô_j V_j. So rho_k is Lipschitz with
//!    L_k = sum_{k<j<=m} rhô_j V_j, and
//!    rhô_k <= (rho_k(0) + rho_k(1) + L_k) / 2, computed from k = m down.
//!
//! A capsule's axis at u is the segment between its true end points, and a
//! point (1 - w) a(u) + w b(u) of it lies within (1 - w) e_a + w e_b of the
//! chord model's; so the true capsule lies inside the chord-model capsule
//! grown by the larger of its two end points' bounds, the part's
//! *deviation*. Its *chord* is the larger of its end points' chord lengths:
//! in the chord model no point of the part moves farther than that over the
//! interval, and a sub-interval of relative length w moves it w times that.

use nalgebra::{Vector3, Vector6};

use super::arm::{ArmGeometry, PartKind, PosedArm, FRAME_COUNT};
pub use super::arm_track::*;
use super::check_length;
use super::separation::Seg;
use super::shape::Capsule;
use crate::error::{Error, Result};
use crate::pose::Pose;

pub(super) type V3 = Vector3<f64>;
pub(super) type V6 = Vector6<f64>;

/// Bounds on the joints' motion over one interval of its parameter u in
/// [0, 1] (a servo interval, or a cell between two path samples):
/// |dq_i/du| <= `rate`_i and |d^2q_i/du^2| <= `curvature`_i (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JointBounds {
    /// sup |dq_i/du| (rad).
    pub rate: V6,
    /// sup |d^2q_i/du^2| (rad).
    pub curvature: V6,
}

impl JointBounds {
    /// Joints moving linearly from `q0` to `q1` (rad): rate |q1 - q0|, no
    /// curvature. The convention of a reference that interpolates the set
    /// points linearly in joint space.
    pub fn linear(q0: &V6, q1: &V6) -> Self {
        Self { rate: (q1 - q0).abs(), curvature: V6::zeros() }
    }

    /// A motion over a servo `period` T (s) with |qdot_i| <= `speed`_i
    /// (rad/s) and |qddot_i| <= `acceleration`_i (rad/s^2): rate = speed T,
    /// curvature = acceleration T^2.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] or [`Error::NonFinite`] for a period
    /// that is not positive or a bound that is negative or not finite.
    pub fn timed(period: f64, speed: &V6, acceleration: &V6) -> Result<Self> {
        check_length("period", period, true, "s")?;
        check_bound("speed", speed)?;
        check_bound("acceleration", acceleration)?;
        Ok(Self { rate: speed * period, curvature: acceleration * (period * period) })
    }

    /// Bounds from samples of a C^2 motion at both ends of a servo interval
    /// of `period` T (s): velocities `qd0`, `qd1` (rad/s), accelerations
    /// `qdd0`, `qdd1` (rad/s^2) and a bound `max_jerk` (rad/s^3, >= 0) on
    /// |q'''| in between. Then |qddot_i| <= (|qdd0_i| + |qdd1_i| + J_i T) / 2
    /// =: a_i (a function with end values and Lipschitz constant J has that
    /// supremum at most), and likewise |qdot_i| <= (|qd0_i| + |qd1_i| + a_i T) / 2.
    ///
    /// # Errors
    /// As [`JointBounds::timed`].
    pub fn from_samples(period: f64, qd0: &V6, qd1: &V6, qdd0: &V6, qdd1: &V6, max_jerk: &V6) -> Result<Self> {
        check_length("period", period, true, "s")?;
        for (name, v) in [("qd0", qd0), ("qd1", qd1), ("qdd0", qdd0), ("qdd1", qdd1)] {
            crate::error::ensure_finite(name, v.as_slice())?;
        }
        check_bound("max_jerk", max_jerk)?;
        let acc = (qdd0.abs() + qdd1.abs() + max_jerk * period) * 0.5;
        let speed = (qd0.abs() + qd1.abs() + acc * period) * 0.5;
        Self::timed(period, &speed, &acc)
    }

    /// The larger of two bounds, joint by joint.
    pub fn max(&self, other: &Self) -> Self {
        Self { rate: self.rate.sup(&other.rate), curvature: self.curvature.sup(&other.curvature) }
    }
}

pub(super) fn check_bound(name: &'static str, v: &V6) -> Result<()> {
    crate::error::ensure_finite(name, v.as_slice())?;
    if let Some(i) = v.iter().position(|x| *x < 0.0) {
        return Err(Error::InvalidParameter {
            name: format!("{name}[{i}]"),
            detail: format!("is {}; a bound must be non-negative", v[i]),
        });
    }
    Ok(())
}

/// Upper bound (m) on the chord error of a point between two samples: the
/// bound of the module documentation from the point's distances `rho0`,
/// `rho1` (m) from the origins of frames 0..m-1 at both samples (index k - 1
/// for joint k), m = `joints` the number of joints that move it.
#[inline]
pub(super) fn point_deviation(rho0: &[f64; 6], rho1: &[f64; 6], joints: usize, b: &JointBounds) -> f64 {
    let mut rho_hat = [0.0f64; 6];
    let mut lipschitz = 0.0;
    for k in (0..joints).rev() {
        let (r0, r1) = (rho0[k], rho1[k]);
        // max(...) keeps the bound above both samples when rounding makes
        // |r0 - r1| exceed the computed L by an ulp.
        let h = (0.5 * (r0 + r1 + lipschitz)).max(r0).max(r1);
        rho_hat[k] = h;
        lipschitz += h * b.rate[k];
    }
    let mut before = 0.0;
    let mut sup_acc = 0.0;
    for (k, &h) in rho_hat.iter().enumerate().take(joints) {
        let v = b.rate[k];
        sup_acc += h * (b.curvature[k] + v * (v + 2.0 * before));
        before += v;
    }
    sup_acc / 8.0
}

/// An arm's parts at a sequence of samples, with each part's chord length
/// and deviation bound on each interval between samples (see the module
/// documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmSamples {
    parts: usize,
    kinds: Vec<PartKind>,
    part_frames: Vec<usize>,
    capsules: Vec<Capsule>,
    segs: Vec<Seg>,
    ball_radii: Vec<f64>,
    chord: Vec<f64>,
    deviation: Vec<f64>,
}

/// Distances of a part's two end points from the origins of frames 0..5.
pub(super) type EndRho = [[f64; 6]; 2];

pub(super) fn end_rhos(posed: &PosedArm, origins: &[V3; FRAME_COUNT], out: &mut Vec<EndRho>) {
    out.clear();
    for (c, &m) in posed.capsules.iter().zip(&posed.frames) {
        let mut r = [[0.0; 6]; 2];
        for k in 0..m.min(6) {
            r[0][k] = (c.a - origins[k]).norm();
            r[1][k] = (c.b - origins[k]).norm();
        }
        out.push(r);
    }
}

impl ArmSamples {
    /// `geometry` posed at `frames` (each the arm's [`FRAME_COUNT`] frames in
    /// its base frame at one sample; at least one) with the base at `base`
    /// (world), and `bounds` on the joints over each of the
    /// frames.len() - 1 intervals.
    ///
    /// The frames must come from a revolute chain in which joint k turns
    /// links k..6 about an axis through the origin of frame k - 1 (standard
    /// DH; [`crate::dh::DhChain::frames`]); the deviation bound rests on it.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for no samples or a count of bounds
    /// other than frames.len() - 1; [`Error::NonFinite`] or
    /// [`Error::InvalidParameter`] for a frame or bound that is not finite
    /// or too large.
    pub fn new(
        geometry: &ArmGeometry,
        base: &Pose,
        frames: &[[Pose; FRAME_COUNT]],
        bounds: &[JointBounds],
    ) -> Result<Self> {
        if frames.is_empty() {
            return Err(Error::InvalidParameter {
                name: "frames".into(),
                detail: "is empty; at least one sample is required".into(),
            });
        }
        if bounds.len() + 1 != frames.len() {
            return Err(Error::InvalidParameter {
                name: "bounds".into(),
                detail: format!(
                    "has {} entries for {} samples; one per interval ({}) is required",
                    bounds.len(),
                    frames.len(),
                    frames.len() - 1
                ),
            });
        }
        for (l, b) in bounds.iter().enumerate() {
            check_bound("bounds.rate", &b.rate)
                .and_then(|_| check_bound("bounds.curvature", &b.curvature))
                .map_err(|e| at_interval(e, l))?;
        }
        let parts = geometry.len();
        let n = frames.len();
        let mut capsules = Vec::with_capacity(n * parts);
        let mut chord = Vec::with_capacity((n - 1) * parts);
        let mut deviation = Vec::with_capacity((n - 1) * parts);
        let mut posed = PosedArm::default();
        let (mut rho_prev, mut rho_next): (Vec<EndRho>, Vec<EndRho>) = (Vec::new(), Vec::new());
        for (l, f) in frames.iter().enumerate() {
            geometry.pose_into(base, f, &mut posed).map_err(|e| at_sample(e, l))?;
            let mut origins = [V3::zeros(); FRAME_COUNT];
            for (k, o) in origins.iter_mut().enumerate() {
                *o = base.rotation * f[k].position + base.position;
            }
            end_rhos(&posed, &origins, &mut rho_next);
            if l > 0 {
                let b = &bounds[l - 1];
                let prev = &capsules[(l - 1) * parts..l * parts];
                for p in 0..parts {
                    let (c0, c1): (&Capsule, &Capsule) = (&prev[p], &posed.capsules[p]);
                    chord.push((c1.a - c0.a).norm().max((c1.b - c0.b).norm()));
                    let joints = posed.frames[p].min(6);
                    let ea = point_deviation(&rho_prev[p][0], &rho_next[p][0], joints, b);
                    let eb = point_deviation(&rho_prev[p][1], &rho_next[p][1], joints, b);
                    deviation.push(ea.max(eb));
                }
            }
            capsules.extend_from_slice(&posed.capsules);
            std::mem::swap(&mut rho_prev, &mut rho_next);
        }
        for (i, v) in deviation.iter().chain(&chord).enumerate() {
            if !v.is_finite() || *v > super::MAX_COORDINATE {
                return Err(Error::InvalidParameter {
                    name: "bounds".into(),
                    detail: format!("give a deviation or chord of {v:e} m (entry {i}), beyond the supported magnitude"),
                });
            }
        }
        let segs = capsules.iter().map(Seg::of).collect();
        let ball_radii = posed.balls.iter().map(|b| b.1).collect();
        Ok(Self {
            parts,
            kinds: posed.kinds.clone(),
            part_frames: posed.frames.clone(),
            capsules,
            segs,
            ball_radii,
            chord,
            deviation,
        })
    }

    /// [`ArmSamples::new`] with the joints moving linearly between the
    /// samples' joint vectors `q` (rad; [`JointBounds::linear`]).
    ///
    /// # Errors
    /// As [`ArmSamples::new`]; [`Error::InvalidParameter`] when `q` and
    /// `frames` differ in length.
    pub fn linear(geometry: &ArmGeometry, base: &Pose, frames: &[[Pose; FRAME_COUNT]], q: &[V6]) -> Result<Self> {
        if q.len() != frames.len() {
            return Err(Error::InvalidParameter {
                name: "q".into(),
                detail: format!("has {} joint vectors for {} frame sets", q.len(), frames.len()),
            });
        }
        for (i, v) in q.iter().enumerate() {
            crate::error::ensure_finite("q", v.as_slice()).map_err(|e| at_sample(e, i))?;
        }
        let bounds: Vec<JointBounds> = q.windows(2).map(|w| JointBounds::linear(&w[0], &w[1])).collect();
        Self::new(geometry, base, frames, &bounds)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.capsules.len() / self.parts
    }

    /// Always false: there is a sample at least.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of parts per sample.
    pub fn part_count(&self) -> usize {
        self.parts
    }

    /// What each part stands for.
    pub fn kinds(&self) -> &[PartKind] {
        &self.kinds
    }

    /// The frame each part is fixed in.
    pub fn part_frames(&self) -> &[usize] {
        &self.part_frames
    }

    /// The parts at sample `l` (m, world).
    pub fn at(&self, l: usize) -> &[Capsule] {
        &self.capsules[l * self.parts..(l + 1) * self.parts]
    }

    /// Chord length (m) of part `p` over interval `l` (samples l, l + 1).
    pub fn chord(&self, l: usize, p: usize) -> f64 {
        self.chord[l * self.parts + p]
    }

    /// Deviation bound (m) of part `p` over interval `l`.
    pub fn deviation(&self, l: usize, p: usize) -> f64 {
        self.deviation[l * self.parts + p]
    }

    /// The largest deviation bound of part `p` over all intervals (0 with one sample).
    pub fn max_deviation(&self, p: usize) -> f64 {
        self.deviation.iter().skip(p).step_by(self.parts).fold(0.0, |m, &d| m.max(d))
    }

    /// The parts at sample `l`, prepared for the segment kernel.
    pub(crate) fn segs_at(&self, l: usize) -> &[Seg] {
        &self.segs[l * self.parts..(l + 1) * self.parts]
    }

    /// Each part's bounding-ball radius (the same at every sample).
    pub(crate) fn ball_radii(&self) -> &[f64] {
        &self.ball_radii
    }

    pub(crate) fn chords(&self, l: usize) -> &[f64] {
        &self.chord[l * self.parts..(l + 1) * self.parts]
    }

    pub(crate) fn deviations(&self, l: usize) -> &[f64] {
        &self.deviation[l * self.parts..(l + 1) * self.parts]
    }
}

pub(super) fn at_sample(e: Error, l: usize) -> Error {
    match e {
        Error::NonFinite { name, index, value } => Error::InvalidParameter {
            name: format!("{name} of sample {l}"),
            detail: format!("entry {index} is {value}, which is not a finite number"),
        },
        Error::InvalidParameter { name, detail } => {
            Error::InvalidParameter { name: format!("{name} of sample {l}"), detail }
        }
        other => other,
    }
}

pub(super) fn at_interval(e: Error, l: usize) -> Error {
    match e {
        Error::NonFinite { name, index, value } => Error::InvalidParameter {
            name: format!("{name} of interval {l}"),
            detail: format!("entry {index} is {value}, which is not a finite number"),
        },
        Error::InvalidParameter { name, detail } => {
            Error::InvalidParameter { name: format!("{name} of interval {l}"), detail }
        }
        other => other,
    }
}
