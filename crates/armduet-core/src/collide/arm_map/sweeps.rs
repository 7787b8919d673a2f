//! What the map's sweeps know of each part of the yielding arm before
//! they start: its chords' prefix sums, its largest deviation, and balls
//! holding it along the whole path and per block of cells.

use crate::collide::motion::ArmSamples;

type V3 = nalgebra::Vector3<f64>;

/// Per path part: prefix sums of its chords, its largest deviation, and a
/// ball holding it along the whole path (chord model and deviation).
pub(in crate::collide) struct PartSweep {
    pub(in crate::collide) prefix: Vec<f64>,
    pub(in crate::collide) max_deviation: f64,
    pub(in crate::collide) ball: (V3, f64),
    /// Balls holding the part over each block of [`BLOCK`] cells.
    pub(in crate::collide) blocks: Vec<(V3, f64)>,
}

/// Cells per block of the path, screened together by one ball.
pub(in crate::collide) const BLOCK: usize = 16;

/// A ball about the midpoint of the bounding box of the part's ball centres
/// at samples `range` that holds its capsules there, and therefore the
/// chord model between them (a ball is convex), grown by `deviation`.
fn ball_over(s: &ArmSamples, p: usize, range: std::ops::RangeInclusive<usize>, deviation: f64) -> (V3, f64) {
    let (mut lo, mut hi) = (V3::repeat(f64::INFINITY), V3::repeat(f64::NEG_INFINITY));
    for l in range.clone() {
        let m = s.at(l)[p].centre();
        lo = lo.inf(&m);
        hi = hi.sup(&m);
    }
    let centre = (lo + hi) * 0.5;
    let radius =
        range.map(|l| (s.at(l)[p].centre() - centre).norm() + s.at(l)[p].bounding_radius()).fold(0.0, f64::max);
    (centre, radius + deviation)
}

/// Every part's sweep along the path `s`.
pub(in crate::collide) fn part_sweeps(s: &ArmSamples) -> Vec<PartSweep> {
    let n = s.len();
    (0..s.part_count())
        .map(|p| {
            let mut prefix = Vec::with_capacity(n);
            let mut acc = 0.0;
            prefix.push(0.0);
            for l in 0..n - 1 {
                acc += s.chord(l, p);
                prefix.push(acc);
            }
            let max_deviation = s.max_deviation(p);
            let ball = ball_over(s, p, 0..=n - 1, max_deviation);
            let blocks = (0..(n - 1).div_ceil(BLOCK).max(1))
                .map(|b| {
                    let (first, last) = (b * BLOCK, ((b + 1) * BLOCK).min(n - 1));
                    let dev = (first..last).map(|l| s.deviation(l, p)).fold(0.0, f64::max);
                    ball_over(s, p, first..=last, dev)
                })
                .collect();
            PartSweep { prefix, max_deviation, ball, blocks }
        })
        .collect()
}
