//! The whole-arm collision map: the thesis's map of Section
//! 4.3.3 (eq. 4.29) with both robots' whole geometry, and the stretches of
//! a path where an arm meets the cell's fixed obstacles.
//!
//! The other robot (the thesis's robot 1) is an [`ArmTrack`] sampled at its
//! servo instants k; the yielding robot is an [`ArmPath`], its arm posed at
//! samples along its path at traveled lengths s_j. Column k of the map
//! holds the traveled lengths s at which the yielding arm may come closer
//! than the clearance c to the other arm, found per pair of parts and
//! united. The result is the same [`CollisionMap`] (intervals, regions
//! with their windows, and the curve test) as the wrist-sphere map's.
//!
//! # Conservative intervals
//!
//! Between two path samples (a *cell*) the yielding arm's parts follow the
//! chord model in the cell's parameter u, within their deviation bounds
//! ([`super::motion`]); so for a pair of parts, with D_j the exact distance
//! at sample j, S the path part's chord over the cell and E its deviation
//! plus the other part's pad, the true distance on the cell is at least
//! max(D_j - u S, D_{j+1} - (1 - u) S) - E, and the cell is refined as the
//! swept check refines a servo interval ([`super::arm_swept`], to
//! [`super::arm_swept::REFINE_DEPTH`] halvings, or to a chord of
//! [`super::arm_swept::REFINE_CHORD`]). What is reported contains every s
//! of true distance below c: no colliding (t, s) is missed. It exceeds them
//! as the swept check's contacts do: where the chord model comes within
//! E + max(REFINE_CHORD, E, S / 2^REFINE_DEPTH) of c, or on a run of cells
//! whose samples are all within E of contact (reported whole). Measured on
//! a crossing of two PUMAs at the thesis's speeds: 1.8 % more traveled
//! length than the sampled collision set, about 3 mm per boundary
//! (`tests/arm_map.rs`).
//!
//! With [`MapTime::Cells`], column k covers robot 1's whole *time cell*
//! [t_k - T/2, t_k + T/2] (clipped to its span; it rests outside): each of
//! its parts is padded by the larger, over the two servo intervals next to
//! k, of half its chord plus its deviation, which bounds how far the true
//! part strays from its position at t_k within the cell. Then every
//! colliding (t, s) lies in the column of the instant nearest t, and the
//! regions are unions of the collision set's connected components (see
//! [`CollisionMap`]'s construction from columns). A window (k_s, k_e, l_s,
//! l_e) then covers times [t_{k_s} - T/2, t_{k_e} + T/2]. With
//! [`MapTime::Instants`] column k is robot 1 exactly at t_k, as the
//! wrist-sphere map is.
//!
//! # Cost
//!
//! Pairs are screened per column by bounding balls (the path part's ball
//! holds it along the whole path), then per block of 16 path cells. A pair
//! that passes is swept along the reachable blocks: from a sample at
//! distance D with slack D - pad - E_max - c > 0, every following cell
//! whose cumulative chord stays within the slack is clear without
//! evaluation (a galloping search on the chords' prefix sums),
//! and likewise every cell that stays nearer than the clearance by the
//! cumulative chord is reported whole at once; so only cells near the
//! boundary of contact are evaluated one by one.

use nalgebra::Vector3;

use super::arm::may_beat;
pub use super::arm_path_contacts::*;
pub(super) use sweeps::{part_sweeps, PartSweep, BLOCK};

mod sweeps;
use super::map::CollisionMap;
use super::motion::{lerp_capsule, lerp_seg, ArmPath, ArmSamples, ArmTrack};
use super::separation::{seg_seg_distance, Seg};
use super::shape::Capsule;
use super::{check_length, LENGTH_MERGE};
use crate::error::Result;

pub(super) type V3 = Vector3<f64>;

/// Which times a column of the whole-arm map stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MapTime {
    /// Robot 1 at its servo instant t_k only.
    Instants,
    /// Robot 1 anywhere in [t_k - T/2, t_k + T/2]: no colliding (t, s) missed.
    Cells,
}

/// A stretch of the path where a part of the arm may come closer than the
/// clearance to a fixed obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathContact {
    /// Start (m of traveled length).
    pub lo: f64,
    /// End (m).
    pub hi: f64,
    /// The arm's part (index into its geometry).
    pub part: usize,
    /// The obstacle (index).
    pub obstacle: usize,
    /// The least lower bound of the true distance on the stretch (m).
    pub lower_bound: f64,
    /// The least exact distance at the path samples in or next to the stretch
    /// (m): minus the penetration depth when negative.
    pub min_distance: f64,
}

/// Leaves of possible contact along the path: (s_lo, s_hi, bound).
pub(super) type Leaves = Vec<(f64, f64, f64)>;

/// Appends a leaf, extending the last one when they meet (a sweep visits
/// the path in order, so most leaves continue the one before).
#[inline]
pub(super) fn push_leaf(leaves: &mut Leaves, leaf: (f64, f64, f64)) {
    if let Some(last) = leaves.last_mut() {
        if leaf.0 >= last.0 && leaf.0 - last.1 <= LENGTH_MERGE {
            last.1 = last.1.max(leaf.1);
            last.2 = last.2.min(leaf.2);
            return;
        }
    }
    leaves.push(leaf);
}

/// The largest index L >= j with prefix[L] <= target (< target when
/// `strict`), prefix non-decreasing and prefix[j] within the target; by
/// galloping from j, so a short jump costs a few comparisons.
#[inline]
pub(super) fn gallop(prefix: &[f64], j: usize, target: f64, strict: bool) -> usize {
    let within = |x: f64| if strict { x < target } else { x <= target };
    let n = prefix.len();
    let mut step = 1;
    let mut lo = j; // within
    let mut hi = j + 1; // first candidate
    while hi < n && within(prefix[hi]) {
        lo = hi;
        step *= 2;
        hi = lo + step;
    }
    // prefix[lo] within; prefix[hi] beyond (or hi >= n).
    let hi = hi.min(n);
    lo + prefix[lo + 1..hi].partition_point(|&x| within(x))
}

/// How a sweep reads a path part: as a capsule (for obstacles) or prepared
/// for the segment kernel (for another arm).
pub(super) trait PathPart: Copy {
    fn at(s: &ArmSamples, l: usize, p: usize) -> Self;
    fn lerp(c0: &Self, c1: &Self, u: f64) -> Self;
}

impl PathPart for Capsule {
    #[inline]
    fn at(s: &ArmSamples, l: usize, p: usize) -> Self {
        s.at(l)[p]
    }
    #[inline]
    fn lerp(c0: &Self, c1: &Self, u: f64) -> Self {
        lerp_capsule(c0, c1, u)
    }
}

impl PathPart for Seg {
    #[inline]
    fn at(s: &ArmSamples, l: usize, p: usize) -> Self {
        s.segs_at(l)[p]
    }
    #[inline]
    fn lerp(c0: &Self, c1: &Self, u: f64) -> Self {
        lerp_seg(c0, c1, u)
    }
}

/// Sweeps path part `p` against a fixed object at distance `dist(part)`
/// from the part, the object padded by `pad` (m) and held by the ball
/// `screen` (None: unbounded, a half-space). Pushes the stretches where the
/// true distance may fall below `clearance`, with their bound. Blocks of
/// cells whose ball the object's cannot reach are skipped unevaluated.
#[allow(clippy::too_many_arguments)]
pub(super) fn sweep_part<T: PathPart>(
    samples: &ArmSamples,
    lengths: &[f64],
    p: usize,
    sweep: &PartSweep,
    screen: Option<(V3, f64)>,
    pad: f64,
    clearance: f64,
    dist: &impl Fn(&T) -> f64,
    leaves: &mut Leaves,
) {
    let n = samples.len();
    if n == 1 {
        let d = dist(&T::at(samples, 0, p));
        if d - pad < clearance {
            push_leaf(leaves, (lengths[0], lengths[0], d - pad));
        }
        return;
    }
    let reachable =
        |b: usize| screen.is_none_or(|(m, r)| may_beat(&m, r, &sweep.blocks[b].0, sweep.blocks[b].1, clearance));
    let count = sweep.blocks.len();
    let mut b = 0;
    while b < count {
        if !reachable(b) {
            b += 1;
            continue;
        }
        let mut e = b + 1;
        while e < count && reachable(e) {
            e += 1;
        }
        sweep_cells(samples, lengths, p, sweep, (b * BLOCK, (e * BLOCK).min(n - 1)), pad, clearance, dist, leaves);
        b = e;
    }
}

/// [`sweep_part`] over the cells between samples `j0` and `j1`.
#[allow(clippy::too_many_arguments)]
pub(super) fn sweep_cells<T: PathPart>(
    samples: &ArmSamples,
    lengths: &[f64],
    p: usize,
    sweep: &PartSweep,
    (j0, j1): (usize, usize),
    pad: f64,
    clearance: f64,
    dist: &impl Fn(&T) -> f64,
    leaves: &mut Leaves,
) {
    let mut j = j0;
    let mut dj = dist(&T::at(samples, j, p));
    while j < j1 {
        let slack = dj - pad - sweep.max_deviation - clearance;
        if slack > 0.0 {
            // Cells j..L-1 hold points within prefix[L] - prefix[j] <= slack of
            // sample j: all clear. L is the last sample within the slack.
            let last = gallop(&sweep.prefix, j, sweep.prefix[j] + slack, false).min(j1);
            if last > j {
                j = last;
                if j < j1 {
                    dj = dist(&T::at(samples, j, p));
                }
                continue;
            }
        }
        let depth = clearance - (dj - pad);
        if depth > 0.0 {
            // Deep in contact: at every sample within prefix[L] - prefix[j] <
            // depth of sample j the chord model is nearer than c + pad, so the
            // refinement would report cells j..L-1 whole; report them at once.
            let last = gallop(&sweep.prefix, j, sweep.prefix[j] + depth, true).min(j1);
            if last > j + 1 {
                let moved = sweep.prefix[last] - sweep.prefix[j];
                push_leaf(leaves, (lengths[j], lengths[last], dj - moved - pad - sweep.max_deviation));
                j = last;
                if j < j1 {
                    dj = dist(&T::at(samples, j, p));
                }
                continue;
            }
        }
        let (c0, c1) = (T::at(samples, j, p), T::at(samples, j + 1, p));
        let d1 = dist(&c1);
        let (chord, e) = (samples.chord(j, p), samples.deviation(j, p) + pad);
        if 0.5 * (dj + d1 - chord) - e < clearance {
            refine_cell(
                (lengths[j], lengths[j + 1]),
                (0.0, 1.0),
                (dj, d1),
                chord,
                e,
                clearance,
                0,
                &|u| dist(&T::lerp(&c0, &c1, u)),
                leaves,
            );
        }
        j += 1;
        dj = d1;
    }
}

/// The refinement of [`super::arm_swept`] on a path cell [s0, s1].
#[allow(clippy::too_many_arguments)]
pub(super) fn refine_cell(
    (s0, s1): (f64, f64),
    (u0, u1): (f64, f64),
    (d0, d1): (f64, f64),
    chord: f64,
    e: f64,
    c: f64,
    depth: u32,
    dist: &impl Fn(f64) -> f64,
    leaves: &mut Leaves,
) {
    let w = u1 - u0;
    let s_sub = w * chord;
    let lb = 0.5 * (d0 + d1 - s_sub) - e;
    if lb >= c {
        return;
    }
    let both_ends = d0 - e < c && d1 - e < c;
    // Halving below the deviation allowance e buys little: the bound is
    // e below the chord model anyway.
    if both_ends || depth >= super::arm_swept::REFINE_DEPTH || s_sub <= super::arm_swept::REFINE_CHORD.max(e) {
        let (x0, x1) = if s_sub > 0.0 {
            (((d0 - e - c) / s_sub).clamp(0.0, 1.0), ((d1 - e - c) / s_sub).clamp(0.0, 1.0))
        } else {
            (0.0, 0.0)
        };
        let (lo, hi) = (u0 + w * x0, u1 - w * x1);
        let (lo, hi) = (lo.min(hi), hi.max(lo));
        let at = |u: f64| if u >= 1.0 { s1 } else { (s0 + u * (s1 - s0)).min(s1) };
        push_leaf(leaves, (at(lo), at(hi), lb));
        return;
    }
    let mid = 0.5 * (u0 + u1);
    let dm = dist(mid);
    refine_cell((s0, s1), (u0, mid), (d0, dm), chord, e, c, depth + 1, dist, leaves);
    refine_cell((s0, s1), (mid, u1), (dm, d1), chord, e, c, depth + 1, dist, leaves);
}

/// The whole-arm collision map of robot 1 `other` (its instants are the
/// map's columns) against the yielding robot's `path`, for the clearance
/// `clearance` (m, >= 0): see the module documentation. The map's
/// `radius_sum()` reports the clearance.
///
/// # Errors
/// [`crate::error::Error::InvalidParameter`] or `NonFinite` for a negative
/// or non-finite clearance.
pub fn arm_collision_map(other: &ArmTrack, path: &ArmPath, clearance: f64, time: MapTime) -> Result<CollisionMap> {
    check_length("clearance", clearance, false, "m")?;
    let (so, sp) = (other.samples(), path.samples());
    let (po, pp) = (so.part_count(), sp.part_count());
    let k_count = so.len();
    let sweeps = part_sweeps(sp);
    let lengths = path.lengths();
    let mut columns: Vec<Vec<(f64, f64)>> = Vec::with_capacity(k_count);
    let mut leaves: Leaves = Vec::new();
    let mut pads = vec![0.0; po];
    for k in 0..k_count {
        if time == MapTime::Cells {
            for (i, pad) in pads.iter_mut().enumerate() {
                let side = |l: usize| 0.5 * so.chord(l, i) + so.deviation(l, i);
                let before = if k > 0 { side(k - 1) } else { 0.0 };
                let after = if k + 1 < k_count { side(k) } else { 0.0 };
                *pad = before.max(after);
            }
        }
        leaves.clear();
        for (i, c_other) in so.segs_at(k).iter().enumerate() {
            let (m, r) = (c_other.p + c_other.d * 0.5, so.ball_radii()[i] + pads[i]);
            for (p, sweep) in sweeps.iter().enumerate().take(pp) {
                if !may_beat(&m, r, &sweep.ball.0, sweep.ball.1, clearance) {
                    continue;
                }
                let fixed = *c_other;
                sweep_part(
                    sp,
                    lengths,
                    p,
                    sweep,
                    Some((m, r)),
                    pads[i],
                    clearance,
                    &|c: &Seg| seg_seg_distance(&fixed, c),
                    &mut leaves,
                );
            }
        }
        columns.push(leaves.iter().map(|&(lo, hi, _)| (lo, hi)).collect());
    }
    Ok(CollisionMap::from_columns(columns, path.total_length(), clearance))
}
