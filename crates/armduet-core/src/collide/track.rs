//! Timed sequences of wrist-sphere centres, and the common time grid of two.
//!
//! # Alignment of two periods and offsets
//!
//! Sample i of a track lies at time start + i T. The common grid of two
//! tracks is the *union* of both sets of sample times, sorted, from the
//! earlier start to the later end; two times closer than
//! [`TIME_COINCIDENT`] of the shorter period are one instant (the first
//! track's time is kept). At each grid instant a track's position is its own
//! sample when the instant is one of its sample times, otherwise the linear
//! interpolation between its two neighbouring samples; before its start a
//! robot rests at its first position, after its end at its last.
//!
//! Why the union: between two consecutive union instants *both* centres move
//! linearly (every corner of either piecewise-linear path is a grid
//! instant), so the relative position is linear on each sub-interval and the
//! closest approach of the chord model is found exactly, in closed form
//! ([`super::swept`]). No coarser grid has this property, and a finer one
//! adds nothing. With equal periods and offsets the grid is the tracks' own
//! servo instants.

use nalgebra::Vector3;

use super::{check_points, TIME_COINCIDENT};
use crate::error::{Error, Result};

/// Sphere-centre positions (m, world frame) at the servo instants
/// start + i period, i = 0..n-1 (s).
#[derive(Debug, Clone, PartialEq)]
pub struct Track {
    positions: Vec<Vector3<f64>>,
    period: f64,
    start: f64,
}

impl Track {
    /// A track from its positions (m), servo period T (s, > 0) and start
    /// time (s, the time of the first position).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for no positions, a non-positive period, or
    /// magnitudes beyond [`super::MAX_COORDINATE`]; [`Error::NonFinite`] for
    /// NaN or infinity (positions are indexed x, y, z flattened: 3 i + axis).
    pub fn new(positions: Vec<Vector3<f64>>, period: f64, start: f64) -> Result<Self> {
        if positions.is_empty() {
            return Err(Error::InvalidParameter {
                name: "positions".into(),
                detail: "is empty; a track needs at least one position".into(),
            });
        }
        check_points("positions", &positions)?;
        super::check_length("period", period, true, "s")?;
        if !start.is_finite() {
            return Err(Error::NonFinite { name: "start", index: 0, value: start });
        }
        if start.abs() > super::MAX_COORDINATE {
            return Err(Error::InvalidParameter {
                name: "start".into(),
                detail: format!("{start:e} s exceeds the supported magnitude {:e} s", super::MAX_COORDINATE),
            });
        }
        let end = start + (positions.len() - 1) as f64 * period;
        if !end.is_finite() || end.abs() > 1e3 * super::MAX_COORDINATE {
            return Err(Error::InvalidParameter {
                name: "positions".into(),
                detail: format!(
                    "{} samples of {period:e} s end at {end:e} s, beyond the supported 1e9 s",
                    positions.len()
                ),
            });
        }
        Ok(Self { positions, period, start })
    }

    /// The positions (m).
    pub fn positions(&self) -> &[Vector3<f64>] {
        &self.positions
    }

    /// Servo period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Time of the first position (s).
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Time of the last position (s).
    pub fn end(&self) -> f64 {
        self.sample_time(self.positions.len() - 1)
    }

    /// Number of positions.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Always false: a track has at least one position.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time of sample `i` (s): start + i T.
    pub fn sample_time(&self, i: usize) -> f64 {
        self.start + i as f64 * self.period
    }

    /// Position (m) at time `t` (s): the sample itself within
    /// [`TIME_COINCIDENT`] of a sample time, linear between samples, at rest
    /// outside [start, end]. A non-finite `t` gives the nearer end's position
    /// (NaN gives the first).
    pub fn position_at(&self, t: f64) -> Vector3<f64> {
        let n = self.positions.len();
        let s = (t - self.start) / self.period;
        if s.is_nan() || s <= 0.0 || n == 1 {
            return self.positions[0];
        }
        if s >= (n - 1) as f64 {
            return self.positions[n - 1];
        }
        let i = s.floor();
        let f = s - i;
        let i = i as usize;
        if f <= TIME_COINCIDENT {
            self.positions[i]
        } else if f >= 1.0 - TIME_COINCIDENT {
            self.positions[i + 1]
        } else {
            self.positions[i] + (self.positions[i + 1] - self.positions[i]) * f
        }
    }

    /// Position (m) at a grid instant: the own sample when the instant is one.
    pub(crate) fn position_at_instant(&self, time: f64, own: Option<usize>) -> Vector3<f64> {
        match own {
            Some(i) => self.positions[i],
            None => self.position_at(time),
        }
    }
}

/// One instant of the common grid of two tracks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GridInstant {
    /// Time (s).
    pub time: f64,
    /// Index of the first track's sample at this instant, if it is one.
    pub index_a: Option<usize>,
    /// Index of the second track's sample at this instant, if it is one.
    pub index_b: Option<usize>,
}

/// The union of both tracks' sample times, sorted, coincident times
/// (within [`TIME_COINCIDENT`] of the shorter period) merged; see the module
/// documentation. Its length is at most a.len() + b.len().
pub fn common_grid(a: &Track, b: &Track) -> Vec<GridInstant> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    merge_sample_times(
        (a.len(), a.period),
        (b.len(), b.period),
        |i| a.sample_time(i),
        |j| b.sample_time(j),
        |time, index_a, index_b| out.push(GridInstant { time, index_a, index_b }),
    );
    out
}

/// The merge behind [`common_grid`] and the whole-arm swept check's grid:
/// two tracks of `na` and `nb` samples (counts and periods given) with
/// sample times `time_a(i)`, `time_b(j)` (each increasing), visited in time
/// order; times within [`TIME_COINCIDENT`] of the shorter period are one
/// instant, at the first track's time, with both indices.
pub(crate) fn merge_sample_times(
    (na, period_a): (usize, f64),
    (nb, period_b): (usize, f64),
    time_a: impl Fn(usize) -> f64,
    time_b: impl Fn(usize) -> f64,
    mut visit: impl FnMut(f64, Option<usize>, Option<usize>),
) {
    let tol = TIME_COINCIDENT * period_a.min(period_b);
    let (mut i, mut j) = (0, 0);
    while i < na || j < nb {
        let ta = if i < na { time_a(i) } else { f64::INFINITY };
        let tb = if j < nb { time_b(j) } else { f64::INFINITY };
        if (ta - tb).abs() <= tol {
            visit(ta, Some(i), Some(j));
            i += 1;
            j += 1;
        } else if ta < tb {
            visit(ta, Some(i), None);
            i += 1;
        } else {
            visit(tb, None, Some(j));
            j += 1;
        }
    }
}

/// Resamples a traveled-length curve (m, one value per servo instant
/// start + i period) onto the grid grid_start + k grid_period, k = 0..count-1:
/// linear between samples, at rest before the first and after the last
/// (the same rule as [`Track::position_at`]).
///
/// # Errors
/// [`Error::InvalidParameter`] for no lengths or a non-positive period;
/// [`Error::NonFinite`] for NaN or infinity.
pub fn resample_lengths(
    lengths: &[f64],
    period: f64,
    start: f64,
    grid_period: f64,
    grid_start: f64,
    count: usize,
) -> Result<Vec<f64>> {
    if lengths.is_empty() {
        return Err(Error::InvalidParameter {
            name: "lengths".into(),
            detail: "is empty; at least one traveled length is required".into(),
        });
    }
    crate::error::ensure_finite("lengths", lengths)?;
    if let Some(s) = lengths.iter().find(|s| s.abs() > super::MAX_COORDINATE) {
        return Err(Error::InvalidParameter {
            name: "lengths".into(),
            detail: format!("{s:e} m exceeds the supported magnitude {:e} m", super::MAX_COORDINATE),
        });
    }
    let points: Vec<Vector3<f64>> = lengths.iter().map(|&s| Vector3::new(s, 0.0, 0.0)).collect();
    let track = Track::new(points, period, start)?;
    super::check_length("grid_period", grid_period, true, "s")?;
    if !grid_start.is_finite() {
        return Err(Error::NonFinite { name: "grid_start", index: 0, value: grid_start });
    }
    Ok((0..count).map(|k| track.position_at(grid_start + k as f64 * grid_period).x).collect())
}
