//! A path of connected straight segments, parametrised by traveled length.

use nalgebra::Vector3;

use super::check_points;
use crate::error::{Error, Result};

/// Vertices (m, world frame) joined by straight segments; the traveled
/// length s (m) runs from 0 at the first vertex to [`Polyline::length`] at
/// the last. Zero-length segments (repeated vertices) are allowed.
#[derive(Debug, Clone, PartialEq)]
pub struct Polyline {
    vertices: Vec<Vector3<f64>>,
    cumulative: Vec<f64>,
}

impl Polyline {
    /// A polyline through `vertices` (at least one).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for no vertices or a coordinate beyond
    /// [`super::MAX_COORDINATE`]; [`Error::NonFinite`] for NaN or infinity
    /// (indexed x, y, z flattened: 3 i + axis).
    pub fn new(vertices: Vec<Vector3<f64>>) -> Result<Self> {
        if vertices.is_empty() {
            return Err(Error::InvalidParameter {
                name: "vertices".into(),
                detail: "is empty; a path needs at least one vertex".into(),
            });
        }
        check_points("vertices", &vertices)?;
        let mut cumulative = Vec::with_capacity(vertices.len());
        let mut s = 0.0;
        cumulative.push(0.0);
        for w in vertices.windows(2) {
            s += (w[1] - w[0]).norm();
            cumulative.push(s);
        }
        Ok(Self { vertices, cumulative })
    }

    /// The straight line from `start` to `end` (eq. 4.26).
    ///
    /// # Errors
    /// As [`Polyline::new`].
    pub fn line(start: Vector3<f64>, end: Vector3<f64>) -> Result<Self> {
        Self::new(vec![start, end])
    }

    /// The vertices (m).
    pub fn vertices(&self) -> &[Vector3<f64>] {
        &self.vertices
    }

    /// Traveled length at each vertex (m); the first is 0.
    pub fn cumulative_lengths(&self) -> &[f64] {
        &self.cumulative
    }

    /// Total length l_f (m).
    pub fn length(&self) -> f64 {
        self.cumulative[self.cumulative.len() - 1]
    }

    /// Number of segments (vertices - 1).
    pub fn segment_count(&self) -> usize {
        self.vertices.len() - 1
    }

    /// The point (m) at traveled length `s` (m), clamped to [0, length];
    /// NaN gives the first vertex.
    pub fn point_at(&self, s: f64) -> Vector3<f64> {
        let n = self.vertices.len();
        if s.is_nan() || s <= 0.0 || n == 1 {
            return self.vertices[0];
        }
        if s >= self.length() {
            return self.vertices[n - 1];
        }
        // First vertex with cumulative length > s; the segment before it holds s.
        let j = self.cumulative.partition_point(|&c| c <= s).max(1) - 1;
        let len = self.cumulative[j + 1] - self.cumulative[j];
        if len == 0.0 {
            return self.vertices[j];
        }
        let lambda = (s - self.cumulative[j]) / len;
        self.vertices[j] + (self.vertices[j + 1] - self.vertices[j]) * lambda
    }
}
