//! Wrist-sphere collision detection at servo instants (Sections 2.4, 2.5).
//!
//! The wrist of each robot is a sphere about the hand-frame origin (Section
//! 2.4); being rotationally invariant, two spheres collide exactly when the
//! distance between their centres is below r1 + r2. This module evaluates
//! that distance at every instant of the common grid of two tracks
//! ([`super::track`]); [`super::swept`] covers the time between instants.

use super::track::{common_grid, GridInstant, Track};
use crate::error::Result;

/// Centre distances of two wrist spheres on the common grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// r1 + r2 (m).
    pub radius_sum: f64,
    /// The common grid (see [`super::track`] for the alignment rule).
    pub grid: Vec<GridInstant>,
    /// Centre distance (m) at each grid instant.
    pub distances: Vec<f64>,
    /// First grid index with distance < r1 + r2.
    pub first_collision: Option<usize>,
    /// Last grid index with distance < r1 + r2.
    pub last_collision: Option<usize>,
    /// Smallest distance - (r1 + r2) on the grid (m); negative when colliding.
    pub min_margin: f64,
    /// Grid index of the smallest margin (the first, if several tie).
    pub min_margin_index: usize,
}

impl Detection {
    /// True if the spheres overlap at some grid instant.
    pub fn collides(&self) -> bool {
        self.first_collision.is_some()
    }

    /// Time (s) of the first colliding instant.
    pub fn first_collision_time(&self) -> Option<f64> {
        self.first_collision.map(|i| self.grid[i].time)
    }

    /// Time (s) of the last colliding instant.
    pub fn last_collision_time(&self) -> Option<f64> {
        self.last_collision.map(|i| self.grid[i].time)
    }

    /// Time (s) of the smallest margin.
    pub fn min_margin_time(&self) -> f64 {
        self.grid[self.min_margin_index].time
    }
}

/// Distance between the sphere centres of tracks `a` and `b` (radii `r_a`,
/// `r_b`, m, > 0) at every instant of their common grid, with the first and
/// last colliding instants and the smallest margin.
///
/// At an instant that is not one of a track's own samples its position is
/// interpolated on the chord; use [`super::swept::detect_swept`] with a
/// deviation bound for a guarantee between samples.
///
/// # Errors
/// [`crate::error::Error::InvalidParameter`] or `NonFinite` for a radius that
/// is not positive and finite.
pub fn detect(a: &Track, b: &Track, r_a: f64, r_b: f64) -> Result<Detection> {
    super::check_length("r_a", r_a, true, "m")?;
    super::check_length("r_b", r_b, true, "m")?;
    let radius_sum = r_a + r_b;
    let grid = common_grid(a, b);
    let mut distances = Vec::with_capacity(grid.len());
    let mut first = None;
    let mut last = None;
    let mut min_distance = f64::INFINITY;
    let mut min_index = 0;
    for (i, g) in grid.iter().enumerate() {
        let pa = a.position_at_instant(g.time, g.index_a);
        let pb = b.position_at_instant(g.time, g.index_b);
        let d = (pa - pb).norm();
        if d < radius_sum {
            first.get_or_insert(i);
            last = Some(i);
        }
        if d < min_distance {
            min_distance = d;
            min_index = i;
        }
        distances.push(d);
    }
    Ok(Detection {
        radius_sum,
        grid,
        distances,
        first_collision: first,
        last_collision: last,
        min_margin: min_distance - radius_sum,
        min_margin_index: min_index,
    })
}
