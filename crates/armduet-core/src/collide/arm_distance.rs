//! Distances of posed arms: arm against arm and arm against fixed obstacles, the closest pair found after bounding-ball pruning.

use super::separation::{capsule_shape, capsule_shape_distance, seg_seg_distance, seg_separation, Seg, Separation};
use super::shape::Shape;

use super::arm::*;

/// The closest pair of parts of two arms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmSeparation {
    /// Signed distance and closest points (a = the first arm).
    pub separation: Separation,
    /// Index of the first arm's part.
    pub part_a: usize,
    /// Index of the second arm's part.
    pub part_b: usize,
}

/// The closest pair of an arm's part and a fixed obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ObstacleSeparation {
    /// Signed distance and closest points (a = the arm's part, b = the obstacle).
    pub separation: Separation,
    /// Index of the part.
    pub part: usize,
    /// Index of the obstacle.
    pub obstacle: usize,
}

/// Whether two solids inside the balls (ca, ra) and (cb, rb) can have a
/// signed distance below `best` (m). Their signed distance is at least
/// |ca - cb| - ra - rb: apart, by the triangle inequality; overlapping,
/// because separating the balls separates the solids, so the penetration
/// depth is at most ra + rb - |ca - cb|. Tested without a square root.
#[inline]
pub(crate) fn may_beat(ca: &V3, ra: f64, cb: &V3, rb: f64, best: f64) -> bool {
    let reach = best + ra + rb;
    reach > 0.0 && (ca - cb).norm_squared() < reach * reach
}

/// Exact whole-arm distance: the closest pair over all parts of `a` and all
/// parts of `b` (the earliest pair in order on a tie), signed as in
/// [`super::separation`]. Pairs are pruned by bounding balls, which
/// changes no result.
pub fn arm_arm_distance(a: &PosedArm, b: &PosedArm) -> ArmSeparation {
    let (i, j, _) = closest_pair(&a.segs, &a.balls, &b.segs, &b.balls);
    ArmSeparation { separation: seg_separation(&a.segs[i], &b.segs[j]), part_a: i, part_b: j }
}

/// The closest pair (indices) of two sets of prepared capsules with their
/// bounding balls, and its signed distance.
///
/// The balls' bounds |ca - cb| - ra - rb (see [`may_beat`]) are computed
/// for all pairs first; the pair of least bound is evaluated first, and
/// every other pair only if its bound does not exceed the best distance so
/// far (an equal bound is evaluated, so ties keep the earliest pair in
/// order, as a plain double loop would).
#[inline]
pub(crate) fn closest_pair(a: &[Seg], balls_a: &[(V3, f64)], b: &[Seg], balls_b: &[(V3, f64)]) -> (usize, usize, f64) {
    const STACK: usize = 64;
    let (na, nb) = (a.len(), b.len());
    let mut stack = [0.0f64; STACK];
    let mut heap = Vec::new();
    let bounds: &mut [f64] = if na * nb <= STACK {
        &mut stack[..na * nb]
    } else {
        heap.resize(na * nb, 0.0);
        &mut heap
    };
    let mut seed = (0, 0, f64::INFINITY);
    for ((i, (ma, ra)), row) in balls_a.iter().enumerate().zip(bounds.chunks_exact_mut(nb)) {
        for ((j, (mb, rb)), lb) in balls_b.iter().enumerate().zip(row.iter_mut()) {
            *lb = (ma - mb).norm() - ra - rb;
            if *lb < seed.2 {
                seed = (i, j, *lb);
            }
        }
    }
    let (si, sj) = (seed.0, seed.1);
    let mut best = (si, sj, seg_seg_distance(&a[si], &b[sj]));
    // Rows and columns by iteration, not k / nb and k % nb: an integer
    // division costs more than the bound test it would index.
    for ((i, x), row) in a.iter().enumerate().zip(bounds.chunks_exact(nb)) {
        for ((j, y), &lb) in b.iter().enumerate().zip(row) {
            if lb > best.2 || (i, j) == (si, sj) {
                continue;
            }
            let d = seg_seg_distance(x, y);
            if d < best.2 || d == best.2 && (i, j) < (best.0, best.1) {
                best = (i, j, d);
            }
        }
    }
    best
}

/// Exact distance from an arm to a set of fixed obstacles: the closest
/// (part, obstacle) pair over the moving parts (frames 1..6; a part fixed
/// to the base does not move, and where a cell puts it is the cell's
/// business), or None without obstacles or moving parts.
pub fn arm_obstacle_distance(arm: &PosedArm, obstacles: &[Shape]) -> Option<ObstacleSeparation> {
    let mut best: Option<(usize, usize, f64)> = None;
    for (i, c) in arm.capsules.iter().enumerate() {
        if arm.frames[i] == 0 {
            continue;
        }
        for (j, o) in obstacles.iter().enumerate() {
            let bound = best.map_or(f64::INFINITY, |b| b.2);
            if let Some((m, r)) = o.bounding_ball() {
                let (mc, rc) = arm.balls[i];
                if !may_beat(&mc, rc, &m, r, bound) {
                    continue;
                }
            }
            let d = capsule_shape_distance(c, o);
            if d < bound {
                best = Some((i, j, d));
            }
        }
    }
    best.map(|(i, j, _)| ObstacleSeparation {
        separation: capsule_shape(&arm.capsules[i], &obstacles[j]),
        part: i,
        obstacle: j,
    })
}
