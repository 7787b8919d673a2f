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

use super::shape::{Capsule, Cuboid, HalfSpace, Shape, Sphere};

type V3 = Vector3<f64>;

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

/// The segment's closest approach to a box, in the box's frame: the
/// parameter t in [0, 1], the segment point, the box point (its clamp to the
/// box), and the distance (0 when the segment reaches the box).
///
/// The squared distance f(t) = sum_i excess_i(t)^2, excess_i the amount by
/// which coordinate i of p0 + t d lies outside [-h_i, h_i], is convex and
/// quadratic between the parameters where the segment crosses one of the six
/// face planes; on each of the (at most seven) pieces its minimum is a
/// closed form, and the least of those is the global minimum.
#[inline]
fn segment_box_local(p0: &V3, p1: &V3, h: &V3) -> (f64, V3, V3, f64) {
    let d = p1 - p0;
    let mut cuts = [0.0f64; 8];
    let mut n = 0;
    cuts[n] = 0.0;
    n += 1;
    for i in 0..3 {
        if d[i] != 0.0 {
            for face in [-h[i], h[i]] {
                let t = (face - p0[i]) / d[i];
                if t > 0.0 && t < 1.0 {
                    cuts[n] = t;
                    n += 1;
                }
            }
        }
    }
    cuts[n] = 1.0;
    n += 1;
    cuts[1..n - 1].sort_unstable_by(f64::total_cmp);
    let eval = |t: f64| {
        let p = p0 + d * t;
        let q = V3::new(p.x.clamp(-h.x, h.x), p.y.clamp(-h.y, h.y), p.z.clamp(-h.z, h.z));
        (t, p, q, (p - q).norm())
    };
    let mut best = eval(0.0);
    for w in cuts[..n].windows(2) {
        let (t0, t1) = (w[0], w[1]);
        if t1 <= t0 {
            continue;
        }
        let tm = 0.5 * (t0 + t1);
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..3 {
            let x = p0[i] + tm * d[i];
            let face = if x > h[i] {
                h[i]
            } else if x < -h[i] {
                -h[i]
            } else {
                continue;
            };
            num += (p0[i] - face) * d[i];
            den += d[i] * d[i];
        }
        // den = 0: f is constant on the piece (0 when no coordinate is
        // outside); its midpoint, strictly inside, avoids the rounding of a
        // face crossing at the piece's ends.
        let t = if den > 0.0 { (-num / den).clamp(t0, t1) } else { tm };
        let cand = eval(t);
        if cand.3 < best.3 {
            best = cand;
        }
        if best.3 == 0.0 {
            break;
        }
    }
    if d == V3::zeros() {
        return best;
    }
    let end = eval(1.0);
    if end.3 < best.3 {
        best = end;
    }
    best
}

/// The penetration depth of a segment that reaches into a box, in the box's
/// frame: the least overlap over the candidate separating axes, and the
/// axis (unit, pointing the way the segment must move).
fn segment_box_depth(p0: &V3, p1: &V3, h: &V3) -> (f64, V3) {
    let d = p1 - p0;
    let dn = d.norm();
    let mut best = (f64::INFINITY, V3::z());
    let mut test = |axis: V3| {
        let hb = h.x * axis.x.abs() + h.y * axis.y.abs() + h.z * axis.z.abs();
        let (s0, s1) = (axis.dot(p0), axis.dot(p1));
        let (lo, hi) = (s0.min(s1), s0.max(s1));
        // Push along +axis until lo >= hb, or along -axis until hi <= -hb.
        let (plus, minus) = (hb - lo, hi + hb);
        if plus < best.0 {
            best = (plus, axis);
        }
        if minus < best.0 {
            best = (minus, -axis);
        }
    };
    for i in 0..3 {
        let mut e = V3::zeros();
        e[i] = 1.0;
        test(e);
    }
    if dn > POINT_LENGTH {
        for i in 0..3 {
            let mut e = V3::zeros();
            e[i] = 1.0;
            let c = d.cross(&e);
            let cn = c.norm();
            // A nearly parallel pair gives an axis with a rounding error;
            // the overlap along any unit axis bounds the depth from above,
            // so an imprecise candidate can never make the result too small.
            if cn > 1e-9 * dn {
                test(c / cn);
            }
        }
    }
    (best.0.max(0.0), best.1)
}

/// Exact signed distance between a capsule and a box.
pub fn capsule_box(a: &Capsule, b: &Cuboid) -> Separation {
    let r = &b.pose.rotation;
    let c = &b.pose.position;
    let p0 = r.tr_mul(&(a.a - c));
    let p1 = r.tr_mul(&(a.b - c));
    let h = &b.half_extents;
    let (t, p, q, dist) = segment_box_local(&p0, &p1, h);
    if dist > 0.0 {
        let normal_local = (p - q) / dist;
        let normal = r * normal_local;
        let core = a.a + (a.b - a.a) * t;
        let box_point = r * q + c;
        return Separation { distance: dist - a.radius, point_a: core - normal * a.radius, point_b: box_point, normal };
    }
    let (depth, axis_local) = segment_box_depth(&p0, &p1, h);
    let normal = r * axis_local;
    // The segment point deepest along -normal (the midpoint on a tie).
    let (s0, s1) = (axis_local.dot(&p0), axis_local.dot(&p1));
    let deep = if s0 < s1 {
        a.a
    } else if s1 < s0 {
        a.b
    } else {
        (a.a + a.b) * 0.5
    };
    Separation {
        distance: -depth - a.radius,
        point_a: deep - normal * a.radius,
        point_b: deep + normal * depth,
        normal,
    }
}

/// Exact signed distance between a sphere and a box.
pub fn sphere_box(a: &Sphere, b: &Cuboid) -> Separation {
    capsule_box(&a.as_capsule(), b)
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
