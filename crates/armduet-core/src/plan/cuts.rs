//! The cuts of a path planned in pieces joined without a stop
//! ([`super::plan_path_joined`]): checking them, and the parts of a line
//! between them.

use super::{Method, PlanOptions, StraightLine};
use crate::error::{Error, Result};

/// The part of `line` between path ratios `a` and `b` (the same line, so
/// that set points on the part are on the line).
pub(super) fn sub_line(line: &StraightLine, a: f64, b: f64) -> StraightLine {
    if a == 0.0 && b == 1.0 {
        return *line;
    }
    let d = line.p1 - line.p0;
    StraightLine::new(line.p0 + d * a, line.euler_at(a), line.p0 + d * b, line.euler_at(b), line.orientation)
        .expect("finite")
}

/// The path ratios [0, ..., 1] of line `s` (starting `offset` m along the
/// path) at which the cuts fall inside it.
pub(super) fn piece_bounds(line: &StraightLine, offset: f64, cuts: &[f64]) -> Vec<f64> {
    let len = line.length();
    let mut bounds = vec![0.0];
    bounds.extend(cuts.iter().filter(|&&c| c > offset && c < offset + len).map(|&c| (c - offset) / len));
    bounds.push(1.0);
    bounds
}

/// Checks the cuts of [`super::plan_path_joined`].
pub(super) fn validate_cuts(
    lines: &[StraightLine],
    offsets: &[f64],
    options: &PlanOptions,
    cuts: &[f64],
) -> Result<()> {
    if cuts.is_empty() {
        return Ok(());
    }
    if options.method != Method::Thesis {
        return Err(Error::InvalidParameter {
            name: "cuts".into(),
            detail: "pieces joined without a stop need the thesis method (FW/MFW hand-over); the optimal method plans rest to rest".into(),
        });
    }
    let total: f64 = lines.iter().map(StraightLine::length).sum();
    // 0.1 mm: a cut closer than that to a corner or another cut would leave
    // a piece no servo step fits (the thesis line moves ~1 mm per period at speed).
    const MIN_PIECE: f64 = 1e-4;
    let mut previous = 0.0;
    for (i, &c) in cuts.iter().enumerate() {
        let near_corner = offsets.iter().chain(std::iter::once(&total)).any(|&o| (c - o).abs() < MIN_PIECE);
        if !c.is_finite() || c < previous + MIN_PIECE || c > total - MIN_PIECE || near_corner {
            return Err(Error::InvalidParameter {
                name: format!("cuts[{i}]"),
                detail: format!(
                    "{c} m must be finite, increasing by at least {MIN_PIECE} m, and at least {MIN_PIECE} m from the path's corners and ends (0 to {total} m)"
                ),
            });
        }
        previous = c;
    }
    Ok(())
}
