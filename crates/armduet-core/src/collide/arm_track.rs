//! An arm's samples on the clock (ArmTrack) and along a path's traveled length (ArmPath), and the interpolation of a link's capsule between two samples.

use super::separation::Seg;
use super::shape::Capsule;
use super::{check_length, TIME_COINCIDENT};
use crate::error::{Error, Result};

use super::motion::*;

/// An arm's samples at the servo instants start + l period (s): the
/// whole-arm counterpart of [`super::track::Track`]. Before its start the
/// arm rests at its first sample, after its end at its last.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmTrack {
    samples: ArmSamples,
    period: f64,
    start: f64,
}

impl ArmTrack {
    /// # Errors
    /// [`Error::InvalidParameter`] or [`Error::NonFinite`] for a period that
    /// is not positive or a start time that is not finite or beyond
    /// [`super::MAX_COORDINATE`] s.
    pub fn new(samples: ArmSamples, period: f64, start: f64) -> Result<Self> {
        check_length("period", period, true, "s")?;
        if !start.is_finite() {
            return Err(Error::NonFinite { name: "start", index: 0, value: start });
        }
        if start.abs() > super::MAX_COORDINATE {
            return Err(Error::InvalidParameter {
                name: "start".into(),
                detail: format!("{start:e} s exceeds the supported magnitude {:e} s", super::MAX_COORDINATE),
            });
        }
        Ok(Self { samples, period, start })
    }

    /// The samples.
    pub fn samples(&self) -> &ArmSamples {
        &self.samples
    }

    /// Servo period (s).
    pub fn period(&self) -> f64 {
        self.period
    }

    /// Time of the first sample (s).
    pub fn start(&self) -> f64 {
        self.start
    }

    /// Time of sample `l` (s).
    pub fn sample_time(&self, l: usize) -> f64 {
        self.start + l as f64 * self.period
    }

    /// Time of the last sample (s).
    pub fn end(&self) -> f64 {
        self.sample_time(self.samples.len() - 1)
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Always false.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Where time `t` (s) falls: (interval l, fraction u in [0, 1]), or
    /// None before the start or after the end (the arm rests), or for a
    /// single sample. A time within [`TIME_COINCIDENT`] of a sample is that
    /// sample (fraction 0, or 1 of the last interval).
    pub(crate) fn locate(&self, t: f64) -> Located {
        let n = self.samples.len();
        let s = (t - self.start) / self.period;
        if n == 1 || s.is_nan() || s <= TIME_COINCIDENT {
            return Located::Sample(0);
        }
        if s >= (n - 1) as f64 - TIME_COINCIDENT {
            return Located::Sample(n - 1);
        }
        let i = s.floor();
        let f = s - i;
        let i = i as usize;
        if f <= TIME_COINCIDENT {
            Located::Sample(i)
        } else if f >= 1.0 - TIME_COINCIDENT {
            Located::Sample(i + 1)
        } else {
            Located::Between(i, f)
        }
    }
}

/// A position on a track's samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Located {
    Sample(usize),
    Between(usize, f64),
}

/// An arm's samples along its path: the yielding robot of the collision
/// map, sample j at traveled length `lengths[j]` (m, non-decreasing) of its
/// hand along its path, the parts' deviation bounds taken over each cell
/// between two samples.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmPath {
    samples: ArmSamples,
    lengths: Vec<f64>,
}

impl ArmPath {
    /// # Errors
    /// [`Error::InvalidParameter`] when the lengths are not one per sample,
    /// decrease, or are negative or too large; [`Error::NonFinite`] for NaN.
    pub fn new(samples: ArmSamples, lengths: Vec<f64>) -> Result<Self> {
        if lengths.len() != samples.len() {
            return Err(Error::InvalidParameter {
                name: "lengths".into(),
                detail: format!("has {} entries for {} samples", lengths.len(), samples.len()),
            });
        }
        crate::error::ensure_finite("lengths", &lengths)?;
        for (j, w) in lengths.windows(2).enumerate() {
            if w[1] < w[0] {
                return Err(Error::InvalidParameter {
                    name: format!("lengths[{}]", j + 1),
                    detail: format!("is {} m, less than the {} m before it; lengths must not decrease", w[1], w[0]),
                });
            }
        }
        if lengths[0] < 0.0 || lengths[lengths.len() - 1] > super::MAX_COORDINATE {
            return Err(Error::InvalidParameter {
                name: "lengths".into(),
                detail: format!(
                    "run from {} to {} m; they must lie in [0, {:e}] m",
                    lengths[0],
                    lengths[lengths.len() - 1],
                    super::MAX_COORDINATE
                ),
            });
        }
        Ok(Self { samples, lengths })
    }

    /// The samples.
    pub fn samples(&self) -> &ArmSamples {
        &self.samples
    }

    /// Traveled length of each sample (m).
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// Length of the path (m): the last sample's traveled length.
    pub fn total_length(&self) -> f64 {
        self.lengths[self.lengths.len() - 1]
    }
}

/// The prepared capsule between samples `c0` and `c1` at fraction `u` of the chord model.
#[inline]
pub(crate) fn lerp_seg(c0: &Seg, c1: &Seg, u: f64) -> Seg {
    let a = c0.p + (c1.p - c0.p) * u;
    let b = (c0.p + c0.d) + ((c1.p + c1.d) - (c0.p + c0.d)) * u;
    Seg::new(&a, &b, c0.r)
}

/// The capsules between samples `c0` and `c1` at fraction `u` of the chord model.
#[inline]
pub(crate) fn lerp_capsule(c0: &Capsule, c1: &Capsule, u: f64) -> Capsule {
    Capsule { a: c0.a + (c1.a - c0.a) * u, b: c0.b + (c1.b - c0.b) * u, radius: c0.radius }
}
