//! Capsule-box and sphere-box: the segment's distance from the box as the
//! minimum of a convex piecewise-quadratic function, and, when the segment
//! reaches into the box, its penetration depth over the separating axes
//! (the sign convention and accuracy of the parent module hold).

use super::{Separation, POINT_LENGTH, V3};
use crate::collide::shape::{Capsule, Cuboid, Sphere};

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
