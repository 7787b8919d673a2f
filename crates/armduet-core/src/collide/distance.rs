//! Closed forms shared by the collision code: the distance from a point to a
//! segment, and the parameters where a line meets a sphere (eq. 4.29).

use nalgebra::Vector3;

use super::exact;
use super::{check_length, check_point};
use crate::error::Result;

/// Distance (m) from `p` to the segment `a`-`b`, and the parameter
/// lambda in [0, 1] of the closest point a + lambda (b - a).
///
/// This is the closed-form minimum of the quadratic |a + lambda (b - a) - p|^2
/// over [0, 1]. A zero-length segment gives lambda = 0.
///
/// # Errors
/// [`crate::error::Error::NonFinite`] or `InvalidParameter` for a coordinate
/// that is not finite or exceeds [`super::MAX_COORDINATE`].
pub fn point_segment_distance(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> Result<(f64, f64)> {
    check_point("p", p)?;
    check_point("a", a)?;
    check_point("b", b)?;
    Ok(point_segment(p, a, b))
}

#[inline]
pub(crate) fn point_segment(p: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>) -> (f64, f64) {
    let d = b - a;
    let dd = d.norm_squared();
    if dd == 0.0 {
        return ((p - a).norm(), 0.0);
    }
    let lambda = ((p - a).dot(&d) / dd).clamp(0.0, 1.0);
    ((a + d * lambda - p).norm(), lambda)
}

/// Parameters lambda_lo <= lambda_hi of the points p0 + lambda (p1 - p0) of
/// the infinite line within `radius` of `centre` (closed: a tangent line gives
/// the double root lambda_lo = lambda_hi), or `None` when the line misses the
/// sphere or p0 = p1.
///
/// Eq. (4.29) is the quadratic a lambda^2 - 2 b lambda + |w|^2 - radius^2 = 0
/// with d = p1 - p0, w = centre - p0, a = |d|^2, b = w . d. Its reduced
/// discriminant b^2 - a (|w|^2 - radius^2) is evaluated as
/// a radius^2 - |w x d|^2 (Lagrange's identity), which cancels only near
/// tangency; there (within 1.6e9 f64 epsilons of the terms) it is
/// re-evaluated in double-double from the exact coordinate differences, so
/// the roots are accurate to ~1e-15 of the segment even at a double root.
///
/// # Errors
/// As [`point_segment_distance`]; `radius` must be positive.
pub fn line_sphere(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    centre: &Vector3<f64>,
    radius: f64,
) -> Result<Option<(f64, f64)>> {
    check_point("p0", p0)?;
    check_point("p1", p1)?;
    check_point("centre", centre)?;
    check_length("radius", radius, true, "m")?;
    let d = p1 - p0;
    Ok(line_sphere_raw(p0, p1, &d, d.norm_squared(), centre, radius))
}

/// [`line_sphere`] without validation, with d = p1 - p0 and a = |d|^2 given.
#[inline]
pub(crate) fn line_sphere_raw(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    d: &Vector3<f64>,
    a: f64,
    centre: &Vector3<f64>,
    radius: f64,
) -> Option<(f64, f64)> {
    if a == 0.0 {
        return None;
    }
    let w = centre - p0;
    let r2 = radius * radius;
    let mut b = w.dot(d);
    let mut a = a;
    // eq. (4.29), reduced discriminant by Lagrange's identity.
    let mut disc = a * r2 - w.cross(d).norm_squared();
    // Rounding of w, d, the products and the sum is below ~16 eps a (r^2 + |w|^2).
    // Above 1e8 times that, the roots' error E / (2 sqrt(disc) a) is below
    // ~3e-12 m; below it, evaluate exactly.
    let guard = 1.6e9 * f64::EPSILON * a * (r2 + w.norm_squared());
    if disc.abs() <= guard {
        (a, b, disc) = exact::line_sphere_terms(p0, p1, centre, radius);
    }
    if disc < 0.0 {
        return None;
    }
    let root = disc.sqrt();
    Some(((b - root) / a, (b + root) / a))
}
