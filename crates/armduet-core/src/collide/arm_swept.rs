//! The whole-arm check between servo instants: two arms, or an
//! arm and the cell's fixed obstacles.
//!
//! # The bound
//!
//! The check runs on the union grid of both arms' sample times (the rule of
//! [`super::track`]): between two consecutive grid instants each arm is
//! inside one of its own servo intervals, so in the chord model
//! ([`super::motion`]) every end point of every capsule moves linearly in
//! the sub-interval's parameter tau in [0, 1]. For a pair of parts i, j let
//! D(tau) be the exact distance of their chord-model capsules, S the sum of
//! their chord lengths over the sub-interval and E the sum of their
//! deviation bounds. Then:
//!
//! 1. D is S-Lipschitz: moving each capsule's points by at most dx and dy
//!    changes the distance of the two sets by at most dx + dy, and over
//!    [tau0, tau1] no point moves farther than (tau1 - tau0) times its
//!    chord.
//! 2. The true capsules lie inside the chord-model capsules grown by their
//!    deviations, so the true distance is at least D(tau) - E.
//!
//! Hence on the sub-interval the true distance is at least
//! max(D0 - tau S, D1 - (1 - tau) S) - E >= (D0 + D1 - S) / 2 - E, with
//! D0, D1 the exact distances at the two instants. So *clear at both
//! instants with a margin of S/2 + E over the clearance means clear in
//! between*. Where that fails, the sub-interval is halved, D evaluated
//! exactly at the chord model's midpoint, and the halves tested again, to
//! [`REFINE_DEPTH`] levels or until the chords over a piece sum to at most
//! the larger of [`REFINE_CHORD`] and E (halving further buys little, the
//! bound being E below the chord model anyway); at the last level, or as
//! soon as contact cannot
//! be excluded at both ends of a piece (then the bounds exclude nothing in
//! it), the times where the linear bounds fall below the clearance,
//! tau in ((D0 - E - c) / S, 1 - (D1 - E - c) / S), are reported as
//! contact. Only pieces that hold a boundary of the contact set are halved
//! further, so the cost per interval grows with the number of boundaries
//! times the depth, not with 2^depth.
//!
//! Reported contacts therefore contain every time at which the true parts
//! come closer than the clearance: none is missed. How much more they hold:
//! on a piece of chord sum S', the chord model's distance is within S' of
//! the linear bounds (D is S'-Lipschitz from above as well), so a reported
//! time has a chord-model distance below c + E + S', where S' is at most
//! max([`REFINE_CHORD`], E, S / 2^[`REFINE_DEPTH`]); except on a piece whose
//! two ends are both within E of contact, which is reported whole (a gap
//! shorter than the piece between two contacts is not looked for).
//! Pairs are screened by bounding balls first: a part stays within its
//! chord plus deviation of its ball at the sub-interval's start.

use nalgebra::Vector3;

use super::arm::may_beat;
pub use super::arm_swept_obstacles::*;
pub(super) use grid::{chords, interval_between, place, union_grid, whole_interval};

mod grid;
use super::motion::{lerp_seg, ArmTrack};
use super::separation::seg_seg_distance;
use super::swept::TimeInterval;
use super::{check_length, TIME_COINCIDENT};
use crate::error::Result;

pub(super) type V3 = Vector3<f64>;

/// Most halvings of a sub-interval whose two-instant bound fails: contacts
/// are located to 1/256 of the sub-interval at least.
pub const REFINE_DEPTH: u32 = 8;

/// A piece is not halved further once the parts' chords over it sum to at
/// most this (m) (or to the deviation allowance, if larger): the linear
/// bounds are then within 0.1 mm of the chord model's distance, far below
/// any clearance a cell would ask for.
pub const REFINE_CHORD: f64 = 1e-4;

/// One interval of possible contact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweptContact {
    /// When (s); a closed interval, a point for a contact at one instant.
    pub interval: TimeInterval,
    /// The first arm's part (index into its geometry).
    pub first: usize,
    /// The second arm's part, or the obstacle's index.
    pub second: usize,
    /// The least lower bound of the true distance over the interval (m),
    /// for that pair: below the clearance.
    pub lower_bound: f64,
}

/// Result of the whole-arm check between instants.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmSweptDetection {
    /// The clearance c (m): contact is a true distance below it.
    pub clearance: f64,
    /// Smallest exact distance at the grid instants (m); infinite when
    /// nothing was checked (no moving part against no obstacle).
    pub min_distance: f64,
    /// When it occurs (s), the earliest on a tie.
    pub min_distance_time: f64,
    /// The pair there: (first arm's part, second arm's part or obstacle).
    pub closest: (usize, usize),
    /// A lower bound of the true distance over the whole span (m): >= c if
    /// and only if there is no contact. Where no refinement was needed it is
    /// the coarse bound (D0 + D1 - S) / 2 - E of the module documentation,
    /// or for pairs screened out the bound of their balls; infinite when
    /// nothing was checked.
    pub lower_bound: f64,
    /// Maximal intervals of possible contact, in order; each names the pair
    /// with the least bound in it.
    pub contacts: Vec<SweptContact>,
}

impl ArmSweptDetection {
    /// True if contact cannot be excluded.
    pub fn collides(&self) -> bool {
        !self.contacts.is_empty()
    }

    /// min_distance - clearance (m).
    pub fn min_margin(&self) -> f64 {
        self.min_distance - self.clearance
    }
}

pub(super) struct Refiner {
    pub(super) clearance: f64,
    pub(super) lower_bound: f64,
    /// (t_lo, t_hi, first, second, bound)
    pub(super) leaves: Vec<(f64, f64, usize, usize, f64)>,
}

impl Refiner {
    /// A pair screened out by its balls: their bound |ma - mb| - ra - rb
    /// (>= the clearance) enters the lower bound when it is the least yet.
    #[inline]
    pub(super) fn screened(&mut self, ma: &V3, ra: f64, mb: &V3, rb: f64) {
        if may_beat(ma, ra, mb, rb, self.lower_bound) {
            self.lower_bound = self.lower_bound.min((ma - mb).norm() - ra - rb);
        }
    }

    /// Tests [tau0, tau1] of a sub-interval [t0, t1] for a pair with
    /// distances d0, d1 at its ends, chord sum `s` over the whole
    /// sub-interval and deviation sum `e`; `dist(tau)` is the exact
    /// chord-model distance.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn refine(
        &mut self,
        pair: (usize, usize),
        (t0, t1): (f64, f64),
        (tau0, tau1): (f64, f64),
        (d0, d1): (f64, f64),
        s: f64,
        e: f64,
        depth: u32,
        dist: &mut impl FnMut(f64) -> f64,
    ) {
        let c = self.clearance;
        let w = tau1 - tau0;
        let s_sub = w * s;
        let lb = 0.5 * (d0 + d1 - s_sub) - e;
        if lb >= c {
            self.lower_bound = self.lower_bound.min(lb);
            return;
        }
        // Contact cannot be excluded at either end: the linear bounds exclude
        // nothing in between, so the whole piece is reported without halving.
        let both_ends = d0 - e < c && d1 - e < c;
        // Halving below the deviation allowance e buys little: the bound is
        // e below the chord model anyway.
        if both_ends || depth >= REFINE_DEPTH || s_sub <= REFINE_CHORD.max(e) {
            // Below the clearance somewhere here: by the linear bounds,
            // exactly on ((d0 - e - c) / s_sub, 1 - (d1 - e - c) / s_sub).
            let (x0, x1) = if s_sub > 0.0 {
                (((d0 - e - c) / s_sub).clamp(0.0, 1.0), ((d1 - e - c) / s_sub).clamp(0.0, 1.0))
            } else {
                (0.0, 0.0)
            };
            let (lo, hi) = (tau0 + w * x0, tau1 - w * x1);
            let (lo, hi) = (lo.min(hi), hi.max(lo));
            let at = |tau: f64| if tau >= 1.0 { t1 } else { t0 + tau * (t1 - t0) };
            self.lower_bound = self.lower_bound.min(lb);
            self.leaves.push((at(lo), at(hi), pair.0, pair.1, lb));
            return;
        }
        let mid = 0.5 * (tau0 + tau1);
        let dm = dist(mid);
        self.refine(pair, (t0, t1), (tau0, mid), (d0, dm), s, e, depth + 1, dist);
        self.refine(pair, (t0, t1), (mid, tau1), (dm, d1), s, e, depth + 1, dist);
    }

    /// The leaves merged into maximal intervals (within `merge` s), each
    /// named by its pair of least bound.
    pub(super) fn contacts(mut self, merge: f64) -> (f64, Vec<SweptContact>) {
        self.leaves.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        let mut out: Vec<SweptContact> = Vec::new();
        for (lo, hi, i, j, lb) in self.leaves {
            match out.last_mut() {
                Some(last) if lo - last.interval.end <= merge => {
                    last.interval.end = last.interval.end.max(hi);
                    if lb < last.lower_bound {
                        (last.first, last.second, last.lower_bound) = (i, j, lb);
                    }
                }
                _ => out.push(SweptContact {
                    interval: TimeInterval { start: lo, end: hi },
                    first: i,
                    second: j,
                    lower_bound: lb,
                }),
            }
        }
        (self.lower_bound, out)
    }
}

/// Checks two arms continuously in time: every interval where their true
/// parts may come closer than `clearance` (m, >= 0), with the bound of the
/// module documentation; also the smallest exact distance at the grid
/// instants and a certified lower bound over the whole span.
///
/// # Errors
/// [`crate::error::Error::InvalidParameter`] or `NonFinite` for a clearance
/// that is negative or not finite.
pub fn detect_swept_arms(a: &ArmTrack, b: &ArmTrack, clearance: f64) -> Result<ArmSweptDetection> {
    check_length("clearance", clearance, false, "m")?;
    let grid = union_grid(a, b);
    let (sa, sb) = (a.samples(), b.samples());
    let (pa, pb) = (sa.part_count(), sb.part_count());
    let (ra, rb) = (sa.ball_radii(), sb.ball_radii());
    let merge = TIME_COINCIDENT * a.period().min(b.period());
    let mut refiner = Refiner { clearance, lower_bound: f64::INFINITY, leaves: Vec::new() };
    let (mut a0, mut a1, mut b0, mut b1) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut ma0, mut ma1, mut mb0, mut mb1) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let (mut chord_a, mut chord_b) = (Vec::new(), Vec::new());
    let zeros = vec![0.0; pa.max(pb)];
    // Per pair, at the previous and the current instant: the centre
    // distance of the balls, and the exact distance once computed (NaN before).
    let np = pa * pb;
    let (mut centre_prev, mut centre_cur) = (vec![0.0; np], vec![0.0; np]);
    let (mut exact_prev, mut exact_cur) = (vec![f64::NAN; np], vec![f64::NAN; np]);
    let mut min = (f64::INFINITY, grid[0].time, (0, 0));

    for (g, cur) in grid.iter().enumerate() {
        std::mem::swap(&mut a0, &mut a1);
        std::mem::swap(&mut b0, &mut b1);
        std::mem::swap(&mut ma0, &mut ma1);
        std::mem::swap(&mut mb0, &mut mb1);
        std::mem::swap(&mut centre_prev, &mut centre_cur);
        std::mem::swap(&mut exact_prev, &mut exact_cur);
        place(sa, cur.a, &mut a1, &mut ma1);
        place(sb, cur.b, &mut b1, &mut mb1);
        // The exact minimum at this instant, where it can beat the least so
        // far (earlier instants win ties): pairs in order of their balls'
        // bound, as `closest_pair` does.
        let mut seed = (0, f64::INFINITY);
        for i in 0..pa {
            for j in 0..pb {
                let k = i * pb + j;
                let cd = (ma1[i] - mb1[j]).norm();
                centre_cur[k] = cd;
                exact_cur[k] = f64::NAN;
                let lb = cd - ra[i] - rb[j];
                if lb < seed.1 {
                    seed = (k, lb);
                }
            }
        }
        if seed.1 < min.0 {
            let visit = |k: usize, exact: &mut [f64], min: &mut (f64, f64, (usize, usize))| {
                let (i, j) = (k / pb, k % pb);
                let d = seg_seg_distance(&a1[i], &b1[j]);
                exact[k] = d;
                if d < min.0 || d == min.0 && cur.time == min.1 && (i, j) < min.2 {
                    *min = (d, cur.time, (i, j));
                }
            };
            visit(seed.0, &mut exact_cur, &mut min);
            for k in 0..np {
                if k != seed.0 && centre_cur[k] - ra[k / pb] - rb[k % pb] < min.0 {
                    visit(k, &mut exact_cur, &mut min);
                }
            }
        }
        if grid.len() == 1 {
            for (k, &known) in exact_cur.iter().enumerate() {
                let (i, j) = (k / pb, k % pb);
                let d = if known.is_nan() { seg_seg_distance(&a1[i], &b1[j]) } else { known };
                refiner.lower_bound = refiner.lower_bound.min(d);
                if d < clearance {
                    refiner.leaves.push((cur.time, cur.time, i, j, d));
                }
            }
        }
        if g == 0 {
            continue;
        }
        let prev = grid[g - 1];
        let la = interval_between(prev.a, cur.a);
        let lb = interval_between(prev.b, cur.b);
        let dev_a = la.map_or(&zeros[..pa], |l| sa.deviations(l));
        let dev_b = lb.map_or(&zeros[..pb], |l| sb.deviations(l));
        chords(sa, whole_interval(prev.a, cur.a), &a0, &a1, &mut chord_a);
        chords(sb, whole_interval(prev.b, cur.b), &b0, &b1, &mut chord_b);
        for i in 0..pa {
            let reach_a = ra[i] + chord_a[i] + dev_a[i];
            for j in 0..pb {
                let k = i * pb + j;
                // Over the sub-interval every point stays within its chord
                // plus deviation of where it was at the start.
                let screen = centre_prev[k] - reach_a - rb[j] - chord_b[j] - dev_b[j];
                if screen >= clearance {
                    refiner.lower_bound = refiner.lower_bound.min(screen);
                    continue;
                }
                let d0 = if exact_prev[k].is_nan() { seg_seg_distance(&a0[i], &b0[j]) } else { exact_prev[k] };
                let d1 = if exact_cur[k].is_nan() {
                    let d = seg_seg_distance(&a1[i], &b1[j]);
                    exact_cur[k] = d;
                    d
                } else {
                    exact_cur[k]
                };
                let (s, e) = (chord_a[i] + chord_b[j], dev_a[i] + dev_b[j]);
                let coarse = 0.5 * (d0 + d1 - s) - e;
                if coarse >= clearance {
                    refiner.lower_bound = refiner.lower_bound.min(coarse);
                    continue;
                }
                let (ca0, ca1, cb0, cb1) = (&a0[i], &a1[i], &b0[j], &b1[j]);
                let mut dist = |tau: f64| seg_seg_distance(&lerp_seg(ca0, ca1, tau), &lerp_seg(cb0, cb1, tau));
                refiner.refine((i, j), (prev.time, cur.time), (0.0, 1.0), (d0, d1), s, e, 0, &mut dist);
            }
        }
    }
    let (lower_bound, contacts) = refiner.contacts(merge);
    // A single instant gives the exact distance; no pair at all gives infinity.
    let lower_bound = lower_bound.min(min.0);
    Ok(ArmSweptDetection {
        clearance,
        min_distance: min.0,
        min_distance_time: min.1,
        closest: min.2,
        lower_bound,
        contacts,
    })
}
