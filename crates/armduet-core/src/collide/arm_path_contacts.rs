//! Where a path's whole-arm samples meet fixed obstacles: the contact intervals along its traveled length.

use super::arm::may_beat;
use super::motion::ArmPath;
use super::separation::capsule_shape_distance;
use super::shape::{Capsule, Shape};
use super::{check_length, LENGTH_MERGE};
use crate::error::Result;

use super::arm_map::*;

/// The stretches of `path` where a moving part (frames 1..6) of the arm may
/// come closer than `clearance` (m, >= 0) to one of the fixed `obstacles`,
/// conservatively as the map's intervals; per (part, obstacle) pair the
/// stretches are merged (within [`LENGTH_MERGE`]) and listed by start.
///
/// # Errors
/// As [`arm_collision_map`].
pub fn path_obstacle_contacts(path: &ArmPath, obstacles: &[Shape], clearance: f64) -> Result<Vec<PathContact>> {
    check_length("clearance", clearance, false, "m")?;
    let sp = path.samples();
    let sweeps = part_sweeps(sp);
    let lengths = path.lengths();
    let mut out = Vec::new();
    let mut leaves: Leaves = Vec::new();
    for (p, sweep) in sweeps.iter().enumerate() {
        if sp.part_frames()[p] == 0 {
            continue;
        }
        for (o, obstacle) in obstacles.iter().enumerate() {
            if let Some((m, r)) = obstacle.bounding_ball() {
                if !may_beat(&m, r, &sweep.ball.0, sweep.ball.1, clearance) {
                    continue;
                }
            }
            leaves.clear();
            let dist = |c: &Capsule| capsule_shape_distance(c, obstacle);
            sweep_part(sp, lengths, p, sweep, obstacle.bounding_ball(), 0.0, clearance, &dist, &mut leaves);
            leaves.sort_by(|x, y| x.0.total_cmp(&y.0));
            let mut merged: Vec<PathContact> = Vec::new();
            for &(lo, hi, lb) in &leaves {
                match merged.last_mut() {
                    Some(last) if lo - last.hi <= LENGTH_MERGE => {
                        last.hi = last.hi.max(hi);
                        last.lower_bound = last.lower_bound.min(lb);
                    }
                    _ => merged.push(PathContact {
                        lo,
                        hi,
                        part: p,
                        obstacle: o,
                        lower_bound: lb,
                        min_distance: f64::INFINITY,
                    }),
                }
            }
            for c in &mut merged {
                // The samples bracketing the stretch.
                let first = lengths.partition_point(|&s| s < c.lo).saturating_sub(1);
                let last = lengths.partition_point(|&s| s <= c.hi).min(lengths.len() - 1);
                c.min_distance = (first..=last).map(|j| dist(&sp.at(j)[p])).fold(f64::INFINITY, f64::min);
            }
            out.extend(merged);
        }
    }
    out.sort_by(|x, y| x.lo.total_cmp(&y.lo).then(x.part.cmp(&y.part)).then(x.obstacle.cmp(&y.obstacle)));
    Ok(out)
}
