//! The arrival a later alternative must beat to be chosen, when the
//! resolver may leave out what cannot be chosen (cells of three robots or
//! more): `choose` keeps the earliest admissible clear arrival, ties within
//! 1e-9 s going to the smaller deviation.

use super::outcome::Alternative;

/// The arrival (s) of the alternative `choose` holds after `so_far` (the
/// alternatives after the original, in order), when it has no path
/// deviation and arrives on the servo grid `start + k period`; None
/// otherwise. An alternative after these, without path deviation and on
/// the same grid, is chosen over them only if it arrives more than 1e-9 s
/// earlier than this, so a period earlier or more: arriving at this instant
/// or later it is not chosen, and leaving it out changes no choice (`choose`
/// goes on from the same state).
pub(crate) fn to_beat(so_far: &[Alternative], start: f64, period: f64) -> Option<f64> {
    let mut chosen: Option<(f64, f64)> = None;
    for p in so_far.iter().filter_map(Alternative::planned) {
        if p.admissible() && p.assessment.clear {
            let dev = p.deviation();
            let better = match chosen {
                None => true,
                Some((a, d)) => p.arrival < a - 1e-9 || ((p.arrival - a).abs() <= 1e-9 && dev < d),
            };
            if better {
                chosen = Some((p.arrival, dev));
            }
        }
    }
    let (arrival, deviation) = chosen?;
    let step = (arrival - start) / period;
    (deviation == 0.0 && step.is_finite() && (step - step.round()).abs() <= 1e-6).then_some(arrival)
}
