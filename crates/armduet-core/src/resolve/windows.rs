//! Collision windows given directly: the thesis's assumed box of Section 6.4.

use nalgebra::Vector3;

use super::occupancy::{Assessment, Motion, Occupancy, Window};
use crate::collide::Polyline;
use crate::error::{Error, Result};

/// The largest window time accepted (s): one hour of the workcell clock.
pub const MAX_WINDOW_TIME: f64 = 3600.0;

/// Collision windows given directly (the thesis's assumed box of Section 6.4).
/// A motion is clear when no servo instant's (t, traveled length) lies in a
/// closed window: the test of step TS4.
#[derive(Debug, Clone, PartialEq)]
pub struct AssumedWindows {
    windows: Vec<Window>,
}

impl AssumedWindows {
    /// # Errors
    /// [`Error::InvalidParameter`] for no window, a non-finite bound or an
    /// empty box (start after end).
    pub fn new(windows: Vec<Window>) -> Result<Self> {
        if windows.is_empty() {
            return Err(Error::InvalidParameter {
                name: "windows".into(),
                detail: "is empty; give at least one collision window".into(),
            });
        }
        for (i, w) in windows.iter().enumerate() {
            let finite = [w.t_start, w.t_end, w.length_start, w.length_end].iter().all(|v| v.is_finite());
            if finite && (w.t_start.abs() > MAX_WINDOW_TIME || w.t_end.abs() > MAX_WINDOW_TIME) {
                return Err(Error::InvalidParameter {
                    name: format!("windows[{i}]"),
                    detail: format!(
                        "times {}..{} s reach beyond the supported +-{MAX_WINDOW_TIME} s (one hour) of the workcell clock",
                        w.t_start, w.t_end
                    ),
                });
            }
            if !finite || w.t_start > w.t_end || w.length_start > w.length_end || w.length_start < 0.0 {
                return Err(Error::InvalidParameter {
                    name: format!("windows[{i}]"),
                    detail: format!(
                        "must be finite with t_start <= t_end and 0 <= length_start <= length_end, got t {}..{} s, length {}..{} m",
                        w.t_start, w.t_end, w.length_start, w.length_end
                    ),
                });
            }
        }
        Ok(Self { windows })
    }
}

impl Occupancy for AssumedWindows {
    fn windows(&self, _path: &Polyline, _period: f64, _pad: f64) -> Result<Vec<Window>> {
        Ok(self.windows.clone())
    }

    fn assess(&self, motion: &Motion<'_>) -> Result<Assessment> {
        // Step TS4 at every servo instant start + k T of the motion's grid,
        // before its start too: the robot rests at its first length before
        // it starts and at its last after it ends (closed forms for both),
        // within the span the motion is judged on.
        let (n, t) = (motion.lengths.len(), motion.period);
        let (first, last) = (motion.lengths[0], motion.lengths[n - 1]);
        let t_last = motion.start + (n - 1) as f64 * t;
        let mut margin = f64::INFINITY;
        let mut first_contact: Option<f64> = None;
        let mut note = |tc: f64, room: f64| {
            margin = margin.min(room);
            if room <= 0.0 {
                first_contact = Some(first_contact.map_or(tc, |f: f64| f.min(tc)));
            }
        };
        let room = |w: &Window, s: f64| {
            if s < w.length_start {
                w.length_start - s
            } else if s > w.length_end {
                s - w.length_end
            } else {
                -(s - w.length_start).min(w.length_end - s)
            }
        };
        // The most periods of rest judged before the start and after the end.
        let before = ((motion.start - motion.from) / t + 1e-9).floor();
        let after = (motion.hold / t + 1e-9).floor();
        for w in &self.windows {
            // Resting at the first length: instants start - j T, j >= 1, inside [t_start, t_end].
            let j_max = ((motion.start - w.t_start) / t + 1e-9).floor().min(before);
            let j_min = ((motion.start - w.t_end) / t - 1e-9).ceil().max(1.0);
            if j_max >= j_min {
                note(motion.start - j_max * t, room(w, first));
            }
            // Resting at the last length: instants t_last + j T, j >= 1.
            let j_min = ((w.t_start - t_last) / t - 1e-9).ceil().max(1.0);
            let j_max = ((w.t_end - t_last) / t + 1e-9).floor().min(after);
            if j_max >= j_min {
                note(t_last + j_min * t, room(w, last));
            }
        }
        for (k, &s) in motion.lengths.iter().enumerate() {
            let tk = motion.start + k as f64 * t;
            for w in &self.windows {
                if w.t_start <= tk && tk <= w.t_end {
                    note(tk, room(w, s));
                }
            }
        }
        // A contact is a point in a closed window (room <= 0).
        Ok(Assessment { clear: first_contact.is_none(), margin, first_contact, swept: None })
    }

    fn path(&self) -> Option<&Polyline> {
        None
    }

    fn settles_at(&self) -> f64 {
        self.windows.iter().map(|w| w.t_end).fold(f64::NEG_INFINITY, f64::max)
    }

    fn detour_radius(&self) -> f64 {
        0.0
    }

    fn settled_centre(&self) -> Option<Vector3<f64>> {
        None
    }
}
