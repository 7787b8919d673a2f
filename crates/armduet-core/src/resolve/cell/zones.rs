//! Interference zones from swept volumes: the parts of each robot's task
//! where its sphere comes within reach of anything another robot's sphere
//! sweeps, grouped into zones (the connected overlap regions).
//!
//! A robot's step k (the chord between samples k and k+1 of its track) is in
//! a zone when it comes within r_a + r_b, plus both chord deviations and the
//! clearance, of some step of another robot; two steps that come that close
//! are in one zone, and so are, through them, the steps of a third robot
//! that come close to either (a table centre three robots reach is one zone
//! for all three, as a cell engineer would draw it). Two robots that never
//! occupy one zone at the same time cannot collide: a contact needs two steps
//! that close at one instant.

use nalgebra::Vector3;

use crate::collide::Track;
use crate::resolve::segment_closest;

/// Zones of each sample of each robot: `of[r][k]` lists the zone ids robot
/// r occupies at its sample k (the zones of the steps on either side).
#[derive(Debug, Clone)]
pub(crate) struct Zones {
    pub(crate) of: Vec<Vec<Vec<u32>>>,
    /// How many zones.
    pub(crate) count: usize,
}

/// Steps per box of the broad phase.
const CHUNK: usize = 16;

fn bounds(points: &[Vector3<f64>]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    // Boxes over steps [i CHUNK, (i + 1) CHUNK], sharing their end samples.
    let steps = points.len().saturating_sub(1).max(1);
    (0..steps.div_ceil(CHUNK))
        .map(|c| {
            let lo = c * CHUNK;
            let hi = ((c + 1) * CHUNK).min(points.len() - 1);
            points[lo..=hi].iter().fold((points[lo], points[lo]), |(a, b), p| (a.inf(p), b.sup(p)))
        })
        .collect()
}

fn box_gap(a: &(Vector3<f64>, Vector3<f64>), b: &(Vector3<f64>, Vector3<f64>)) -> f64 {
    let d = (b.0 - a.1).sup(&(a.0 - b.1)).sup(&Vector3::zeros());
    d.norm()
}

fn step(points: &[Vector3<f64>], k: usize) -> (Vector3<f64>, Vector3<f64>) {
    (points[k], points[(k + 1).min(points.len() - 1)])
}

fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// The zones of robots with tracks `tracks` (on one grid), sphere radii
/// `radii`, chord deviations `deviations` and `clearance` (m).
pub(crate) fn zones(tracks: &[&Track], radii: &[f64], deviations: &[f64], clearance: f64) -> Zones {
    let n = tracks.len();
    let steps: Vec<usize> = tracks.iter().map(|t| t.len().saturating_sub(1).max(1)).collect();
    // Union-find over every robot's steps: robot r's step k is node first[r] + k.
    let first: Vec<usize> = steps.iter().scan(0, |acc, s| Some(std::mem::replace(acc, *acc + s))).collect();
    let total: usize = steps.iter().sum();
    let mut parent: Vec<usize> = (0..total).collect();
    let mut close = vec![false; total];
    let boxes: Vec<_> = tracks.iter().map(|t| bounds(t.positions())).collect();
    for a in 0..n {
        for b in a + 1..n {
            let reach = radii[a] + radii[b] + deviations[a] + deviations[b] + clearance;
            let (pa, pb) = (tracks[a].positions(), tracks[b].positions());
            for (ca, ba) in boxes[a].iter().enumerate() {
                for (cb, bb) in boxes[b].iter().enumerate() {
                    if box_gap(ba, bb) >= reach {
                        continue;
                    }
                    for i in ca * CHUNK..((ca + 1) * CHUNK).min(steps[a]) {
                        let (a0, a1) = step(pa, i);
                        for j in cb * CHUNK..((cb + 1) * CHUNK).min(steps[b]) {
                            let (b0, b1) = step(pb, j);
                            if segment_closest(&a0, &a1, &b0, &b1).2 < reach {
                                let (u, v) = (first[a] + i, first[b] + j);
                                close[u] = true;
                                close[v] = true;
                                let (x, y) = (find(&mut parent, u), find(&mut parent, v));
                                parent[x] = y;
                            }
                        }
                    }
                }
            }
        }
    }
    // One zone id per component of close steps; a step's zone holds at both of its samples.
    let mut of: Vec<Vec<Vec<u32>>> = tracks.iter().map(|t| vec![Vec::new(); t.len()]).collect();
    let mut id_of = std::collections::HashMap::new();
    for r in 0..n {
        for k in 0..steps[r] {
            if !close[first[r] + k] {
                continue;
            }
            let root = find(&mut parent, first[r] + k);
            let next = id_of.len() as u32;
            let id = *id_of.entry(root).or_insert(next);
            for s in [k, (k + 1).min(tracks[r].len() - 1)] {
                if !of[r][s].contains(&id) {
                    of[r][s].push(id);
                }
            }
        }
    }
    Zones { of, count: id_of.len() }
}
