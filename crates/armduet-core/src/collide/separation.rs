//! Exact signed distances between a capsule and a capsule, sphere, box or
//! half-space, with the closest points. A sphere is a capsule of
//! zero length throughout.
//!
//! # Sign convention
//!
//! `distance` > 0: the solids are apart, and it is the Euclidean distance
//! between them; `point_a`, `point_b` are the closest points, on the two
//! surfaces. `distance` <= 0: they touch or overlap, and -distance is the
//! *penetration depth*, the length of the shortest translation of one solid
//! that separates them. Every case here is exact in that sense, because each
//! solid is a core (segment, point, box, half-space) swept by a ball, and for
//! convex sets the signed distance of the core offset by r is the core's
//! signed distance less r:
//!
//! - capsule-capsule and capsule-sphere: the distance between the core
//!   segments (or segment and point) less both radii. Two segments have no
//!   volume, so their own penetration depth is 0 and the formula holds when
//!   the cores cross as well.
//! - capsule-half-space: the signed height of the lower end of the segment
//!   above the plane, less the radius.
//! - capsule-box: the segment's distance from the box, found as the minimum
//!   of a convex piecewise-quadratic function of the segment parameter (see
//!   `segment_box`); when the segment reaches into the box, minus the
//!   segment's penetration depth, the smallest overlap over the separating
//!   axes of a segment and a box (the box's three face normals and the
//!   cross products of the segment with the box's edges), less the radius.
//!
//! `normal` is a unit vector from b towards a: moving a by
//! max(-distance, 0) along it makes the solids touch, and
//! point_a - point_b = distance * normal in every case. When they overlap,
//! point_a is the point of a deepest along -normal and point_b lies on b's
//! supporting plane normal to `normal`.
//!
//! # Accuracy
//!
//! Segment-segment parameters use the cross-product forms of the
//! denominators (|d1 x d2|^2 rather than |d1|^2 |d2|^2 - (d1 . d2)^2), which
//! keep their relative accuracy for nearly parallel segments; the distance
//! itself is the norm of a difference of points, never a difference of
//! squares. Errors are a few units of 1e-16 of the coordinates (checked
//! against coal to 1e-9 m in `tests/test_collide_bindings.py`).

use nalgebra::Vector3;

use super::shape::{Capsule, HalfSpace, Shape, Sphere};

type V3 = Vector3<f64>;

mod boxes;
pub use boxes::{capsule_box, sphere_box};

/// A segment shorter than this (m) is treated as its first end point: the
/// closed forms divide by the squared length, and 1e-12 m is far below any
/// geometry of a workcell while far above f64's resolution of a metre-scale
/// coordinate (2e-16 m).
pub const POINT_LENGTH: f64 = 1e-12;

/// The result of an exact distance query (see the module documentation for
/// the sign convention).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    /// Signed distance (m): positive apart, negative overlapping (minus the
    /// penetration depth).
    pub distance: f64,
    /// Point of shape a (m, world).
    pub point_a: V3,
    /// Point of shape b (m, world).
    pub point_b: V3,
    /// Unit vector from b towards a.
    pub normal: V3,
}

/// Below this ratio |d1 x d2|^2 / (|d1|^2 |d2|^2) = sin^2 of the angle
/// between two segments, the closest-point parameter is computed from cross
/// products. Above it, the plain denominator |d1|^2 |d2|^2 - (d1 . d2)^2
/// (whose rounding is ~4 f64 epsilons of |d1|^2 |d2|^2) is accurate to
/// ~1e-9 relative, which moves the parameter by ~1e-9 and the distance, a
/// stationary function of it, by less than 1e-12 m for metre-scale segments.
const PARALLEL_SIN2: f64 = 1e-6;

/// A capsule prepared for the segment kernel: first end `p`, axis `d`
/// (zero for an axis shorter than [`POINT_LENGTH`]), |d|^2 and its inverse
/// (0 for a point), radius.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Seg {
    pub(crate) p: V3,
    pub(crate) d: V3,
    pub(crate) dd: f64,
    pub(crate) inv_dd: f64,
    pub(crate) r: f64,
}

impl Seg {
    #[inline(always)]
    pub(crate) fn new(a: &V3, b: &V3, r: f64) -> Self {
        let d = b - a;
        let dd = d.norm_squared();
        if dd <= POINT_LENGTH * POINT_LENGTH {
            Seg { p: *a, d: V3::zeros(), dd: 0.0, inv_dd: 0.0, r }
        } else {
            Seg { p: *a, d, dd, inv_dd: 1.0 / dd, r }
        }
    }

    #[inline(always)]
    pub(crate) fn of(c: &Capsule) -> Self {
        Self::new(&c.a, &c.b, c.radius)
    }
}

/// Parameters (s, t) in [0, 1] of the closest points p1 + s d1 and
/// p2 + t d2 of two segments, robust for parallel and zero-length
/// segments (for parallel segments one of the closest pairs is returned),
/// and the vector between those points (first minus second).
#[inline(always)]
pub(crate) fn seg_seg(x: &Seg, y: &Seg) -> (f64, f64, V3) {
    let r = x.p - y.p;
    let (a, e) = (x.dd, y.dd);
    let f = y.d.dot(&r);
    let c = x.d.dot(&r);
    let b = x.d.dot(&y.d);
    let ae = a * e;
    let denom = ae - b * b;
    // Closest points of the infinite lines: s = (b f - c e) / (a e - b^2);
    // for nearly parallel lines as n . (d2 x r) / |n|^2 with n = d1 x d2
    // (Lagrange's identity), which keeps its relative accuracy. A point
    // (d1 = 0 or d2 = 0) takes the second branch with n = 0: s = 0.
    let s = if denom > PARALLEL_SIN2 * ae {
        ((b * f - c * e) / denom).clamp(0.0, 1.0)
    } else {
        let n = x.d.cross(&y.d);
        let nn = n.norm_squared();
        if nn > 0.0 {
            (n.dot(&y.d.cross(&r)) / nn).clamp(0.0, 1.0)
        } else {
            0.0
        }
    };
    // The best t for that s, then the best s for that t: the minimum of the
    // convex quadratic over the unit square (Ericson, Real-Time Collision
    // Detection, 2005, Section 5.1.9, which recomputes s only when t was
    // clamped; when it was not, s is already the best for t, to rounding,
    // by the optimality conditions on the square's edge). Without branches:
    // random geometry makes them unpredictable. A point has inverse length
    // 0, so its parameter stays 0.
    let t = ((b * s + f) * y.inv_dd).clamp(0.0, 1.0);
    let s = ((b * t - c) * x.inv_dd).clamp(0.0, 1.0);
    (s, t, r + x.d * s - y.d * t)
}

/// Signed distance (m) of two prepared capsules: the inner loop of the
/// whole-arm checks.
#[inline(always)]
pub(crate) fn seg_seg_distance(x: &Seg, y: &Seg) -> f64 {
    seg_seg(x, y).2.norm() - x.r - y.r
}

/// Signed distance (m) between two capsules (the closest points not
/// computed); the same value as [`capsule_capsule`]'s.
#[inline(always)]
pub(crate) fn capsule_capsule_distance(a: &Capsule, b: &Capsule) -> f64 {
    seg_seg_distance(&Seg::of(a), &Seg::of(b))
}

/// Some unit vector perpendicular to `d` (any unit vector if d = 0).
fn perpendicular(d: &V3) -> V3 {
    let n = d.norm();
    if n == 0.0 {
        return V3::z();
    }
    let u = d / n;
    // Cross with the axis least aligned with u.
    let axis = if u.x.abs() <= u.y.abs() && u.x.abs() <= u.z.abs() {
        V3::x()
    } else if u.y.abs() <= u.z.abs() {
        V3::y()
    } else {
        V3::z()
    };
    u.cross(&axis).normalize()
}

/// From closest core points c1 (of a) and c2 (of b) and a fallback normal
/// for coincident points: the separation of the cores offset by ra and rb.
#[inline]
fn offset_cores(c1: V3, c2: V3, ra: f64, rb: f64, fallback: impl FnOnce() -> V3) -> Separation {
    offset_cores_diff(c1, c1 - c2, ra, rb, fallback)
}

/// [`offset_cores`] with the difference c1 - c2 given.
#[inline]
fn offset_cores_diff(c1: V3, diff: V3, ra: f64, rb: f64, fallback: impl FnOnce() -> V3) -> Separation {
    let c2 = c1 - diff;
    let dist = diff.norm();
    let normal = if dist > 0.0 { diff / dist } else { fallback() };
    Separation { distance: dist - ra - rb, point_a: c1 - normal * ra, point_b: c2 + normal * rb, normal }
}

/// Exact signed distance between two capsules, with the closest points.
pub fn capsule_capsule(a: &Capsule, b: &Capsule) -> Separation {
    seg_separation(&Seg::of(a), &Seg::of(b))
}

/// [`capsule_capsule`] of two prepared capsules.
#[inline]
pub(crate) fn seg_separation(x: &Seg, y: &Seg) -> Separation {
    let (s, _, diff) = seg_seg(x, y);
    // c2 from the kernel's difference vector, so that the distance is the
    // kernel's to the last bit (the whole-arm search ranks pairs with it).
    let c1 = x.p + x.d * s;
    offset_cores_diff(c1, diff, x.r, y.r, || {
        // The cores meet: any direction normal to both is a separating
        // direction of depth ra + rb.
        let n = x.d.cross(&y.d);
        if n.norm_squared() > 0.0 {
            n.normalize()
        } else if x.dd > 0.0 {
            perpendicular(&x.d)
        } else {
            perpendicular(&y.d)
        }
    })
}

/// Exact signed distance between a capsule and a sphere.
pub fn capsule_sphere(a: &Capsule, b: &Sphere) -> Separation {
    let d = a.b - a.a;
    let dd = d.norm_squared();
    let s = if dd <= POINT_LENGTH * POINT_LENGTH { 0.0 } else { ((b.centre - a.a).dot(&d) / dd).clamp(0.0, 1.0) };
    let c1 = a.a + d * s;
    offset_cores(c1, b.centre, a.radius, b.radius, || perpendicular(&d))
}

/// Exact signed distance between two spheres.
pub fn sphere_sphere(a: &Sphere, b: &Sphere) -> Separation {
    capsule_sphere(&a.as_capsule(), b)
}

/// Exact signed distance between a capsule and a half-space. When the axis
/// is parallel to the plane the closest point is taken at its midpoint.
pub fn capsule_half_space(a: &Capsule, b: &HalfSpace) -> Separation {
    let n = b.normal;
    let ha = n.dot(&a.a) - b.offset;
    let hb = n.dot(&a.b) - b.offset;
    let (low, h) = if ha < hb {
        (a.a, ha)
    } else if hb < ha {
        (a.b, hb)
    } else {
        ((a.a + a.b) * 0.5, 0.5 * (ha + hb))
    };
    Separation { distance: h - a.radius, point_a: low - n * a.radius, point_b: low - n * h, normal: n }
}

/// Exact signed distance between a sphere and a half-space.
pub fn sphere_half_space(a: &Sphere, b: &HalfSpace) -> Separation {
    capsule_half_space(&a.as_capsule(), b)
}

/// Exact signed distance between a capsule and any fixed shape.
pub fn capsule_shape(a: &Capsule, b: &Shape) -> Separation {
    match b {
        Shape::Sphere(s) => capsule_sphere(a, s),
        Shape::Capsule(c) => capsule_capsule(a, c),
        Shape::Box(x) => capsule_box(a, x),
        Shape::HalfSpace(h) => capsule_half_space(a, h),
    }
}

/// Signed distance only (m), for the inner loops (the same value as
/// [`capsule_shape`]'s).
#[inline]
pub(crate) fn capsule_shape_distance(a: &Capsule, b: &Shape) -> f64 {
    match b {
        Shape::Capsule(c) => capsule_capsule_distance(a, c),
        Shape::HalfSpace(h) => (h.normal.dot(&a.a) - h.offset).min(h.normal.dot(&a.b) - h.offset) - a.radius,
        _ => capsule_shape(a, b).distance,
    }
}
