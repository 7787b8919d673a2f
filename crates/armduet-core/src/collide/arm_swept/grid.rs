//! The swept check's grid: the union of both arms' sample times, where
//! each arm is at a sample or inside one of its own servo intervals, and
//! the chord-model parts and chords between two grid instants.

use super::V3;
use crate::collide::motion::{lerp_seg, ArmSamples, ArmTrack, Located};
use crate::collide::separation::Seg;
use crate::collide::track::merge_sample_times;

/// A grid instant: time, and for each arm its sample or (interval, fraction).
#[derive(Debug, Clone, Copy)]
pub(in crate::collide) struct Instant {
    pub(super) time: f64,
    pub(super) a: Located,
    pub(super) b: Located,
}

/// The union of both tracks' sample times (coincident within
/// [`crate::collide::TIME_COINCIDENT`] of the shorter period merged, the first track's time
/// kept), as [`crate::collide::track::common_grid`].
pub(in crate::collide) fn union_grid(a: &ArmTrack, b: &ArmTrack) -> Vec<Instant> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    merge_sample_times(
        (a.len(), a.period()),
        (b.len(), b.period()),
        |i| a.sample_time(i),
        |j| b.sample_time(j),
        |time, _, _| out.push(Instant { time, a: a.locate(time), b: b.locate(time) }),
    );
    out
}

/// The chord-model parts of `s` at `at` into `out`, with their balls' centres.
pub(in crate::collide) fn place(s: &ArmSamples, at: Located, out: &mut Vec<Seg>, centres: &mut Vec<V3>) {
    out.clear();
    match at {
        Located::Sample(l) => out.extend_from_slice(s.segs_at(l)),
        Located::Between(l, u) => {
            out.extend(s.segs_at(l).iter().zip(s.segs_at(l + 1)).map(|(c0, c1)| lerp_seg(c0, c1, u)));
        }
    }
    centres.clear();
    centres.extend(out.iter().map(|c| c.p + c.d * 0.5));
}

/// The own interval an arm is in between grid instants at `from` and `to`
/// (None while it rests).
pub(in crate::collide) fn interval_between(from: Located, to: Located) -> Option<usize> {
    match (from, to) {
        (Located::Between(l, _), _) => Some(l),
        (Located::Sample(l0), Located::Sample(l1)) if l1 == l0 + 1 => Some(l0),
        (Located::Sample(l0), Located::Between(l1, _)) if l1 == l0 => Some(l0),
        _ => None,
    }
}

/// Largest chord of each part between two placements: the sampled chords
/// when the sub-interval is a whole servo interval, else measured.
pub(in crate::collide) fn chords(s: &ArmSamples, whole: Option<usize>, c0: &[Seg], c1: &[Seg], out: &mut Vec<f64>) {
    out.clear();
    match whole {
        Some(l) => out.extend_from_slice(s.chords(l)),
        None => out.extend(c0.iter().zip(c1).map(|(x, y)| (y.p - x.p).norm().max(((y.p + y.d) - (x.p + x.d)).norm()))),
    }
}

/// Whether the sub-interval between grid instants `from` and `to` is the
/// whole servo interval l of the arm (both instants its own samples).
pub(in crate::collide) fn whole_interval(from: Located, to: Located) -> Option<usize> {
    match (from, to) {
        (Located::Sample(l0), Located::Sample(l1)) if l1 == l0 + 1 => Some(l0),
        _ => None,
    }
}
