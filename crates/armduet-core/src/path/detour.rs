//! The one construction of a detour's poses: the via points of Section 4.2
//! (found by [`crate::collide::StationaryProblem`] or pushed off a fixed
//! obstacle) given the orientation they are passed with.
//!
//! Two rules, because the two uses want different things of the same
//! construction:
//! - [`ViaOrientation::ByLength`]: the orientation of the line at the
//!   fraction of the detour's length travelled to the point. The orientation
//!   still arrives with the position, and a detour that bulges far off the
//!   line turns the hand evenly along it (the workcell's detours around a
//!   stationary robot and around fixed obstacles).
//! - [`ViaOrientation::ByProjection`]: the orientation of the line at the
//!   point's projection onto it, so that the hand is oriented at every via
//!   point as it would have been when passing there on the original line
//!   (the resolver's detour around a settled robot, which replaces one
//!   segment of a longer path).

use nalgebra::Vector3;

use super::line::{projection_fraction, StraightLine};

/// How a via point of a detour takes its orientation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViaOrientation {
    /// The line's orientation at the fraction of the detour's length
    /// travelled from its first point to this one.
    ByLength,
    /// The line's orientation at the point's projection onto the line.
    ByProjection,
}

/// The Euler angles (rad) of each point of a detour of `line`.
///
/// `points` is the detour's polyline in the frame in which `from` and `to`
/// are the line's start and end positions (the projection and the lengths
/// are taken there, so a caller working in the world frame keeps its own
/// rounding). With [`ViaOrientation::ByLength`] the polyline runs from the
/// line's start to its end and the first and last points take the end
/// orientations exactly; with [`ViaOrientation::ByProjection`] any subset of
/// inner points may be given.
pub fn via_orientations(
    line: &StraightLine,
    from: &Vector3<f64>,
    to: &Vector3<f64>,
    points: &[Vector3<f64>],
    rule: ViaOrientation,
) -> Vec<Vector3<f64>> {
    match rule {
        ViaOrientation::ByProjection => {
            points.iter().map(|p| line.euler_at(projection_fraction(from, to, p))).collect()
        }
        ViaOrientation::ByLength => {
            let mut travelled = Vec::with_capacity(points.len());
            let mut sum = 0.0;
            travelled.push(0.0);
            for w in points.windows(2) {
                sum += (w[1] - w[0]).norm();
                travelled.push(sum);
            }
            // A detour of zero length (all points equal) turns at once: every
            // point but the last takes the start orientation.
            let total = sum.max(1e-300);
            let last = points.len().saturating_sub(1);
            travelled
                .iter()
                .enumerate()
                .map(|(i, s)| match i {
                    0 => line.euler0,
                    i if i == last => line.euler1,
                    _ => line.euler_at(s / total),
                })
                .collect()
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Orientation;

    fn line() -> StraightLine {
        StraightLine::new(
            Vector3::new(0.0, 0.5, 0.3),
            Vector3::new(0.0, 1.5, 1.5),
            Vector3::new(0.4, 0.5, 0.3),
            Vector3::new(0.5, 1.0, 1.0),
            Orientation::Euler,
        )
        .unwrap()
    }

    #[test]
    fn by_length_runs_from_the_start_to_the_end_orientation_in_proportion() {
        let l = line();
        // An L-shaped detour: 0.1 m up, 0.4 m along, 0.1 m down; the corners
        // are at 1/6 and 5/6 of its 0.6 m.
        let pts = [l.p0, l.p0 + Vector3::new(0.0, 0.0, 0.1), l.p1 + Vector3::new(0.0, 0.0, 0.1), l.p1];
        let e = via_orientations(&l, &l.p0, &l.p1, &pts, ViaOrientation::ByLength);
        assert_eq!(e[0], l.euler0);
        assert_eq!(e[3], l.euler1);
        // Linear Euler interpolation: exact up to a few ulps of the fraction.
        assert!((e[1] - (l.euler0 + (l.euler1 - l.euler0) / 6.0)).norm() < 1e-15);
        assert!((e[2] - (l.euler0 + (l.euler1 - l.euler0) * (5.0 / 6.0))).norm() < 1e-15);
    }

    #[test]
    fn by_projection_takes_the_line_orientation_where_the_point_projects() {
        let l = line();
        let above_middle = (l.p0 + l.p1) / 2.0 + Vector3::new(0.0, 0.0, 0.2);
        let e = via_orientations(&l, &l.p0, &l.p1, &[above_middle], ViaOrientation::ByProjection);
        assert!((e[0] - l.euler_at(0.5)).norm() < 1e-15);
    }
}
