//! Double-double arithmetic (about 106 significant bits) for the one quantity
//! whose sign and size near zero decide tangency: the discriminant of eq. (4.29).
//!
//! Near tangency the roots of eq. (4.29) move by sqrt(error of the
//! discriminant); in plain f64 that is ~1e-8 of the segment, far more than
//! the inputs' own rounding justifies. Evaluated here from the exact
//! differences of the input coordinates, the discriminant is correct to
//! ~1e-30 of its terms, so the roots are as accurate as the inputs.
//! Products use `mul_add` (a correctly rounded fma), so results are the
//! same on every IEEE-754 platform.

use nalgebra::Vector3;

#[derive(Debug, Clone, Copy)]
pub(crate) struct Dd {
    hi: f64,
    lo: f64,
}

#[inline]
fn two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    let bb = s - a;
    Dd { hi: s, lo: (a - (s - bb)) + (b - bb) }
}

#[inline]
fn quick_two_sum(a: f64, b: f64) -> Dd {
    let s = a + b;
    Dd { hi: s, lo: b - (s - a) }
}

#[inline]
fn two_prod(a: f64, b: f64) -> Dd {
    let p = a * b;
    Dd { hi: p, lo: a.mul_add(b, -p) }
}

impl Dd {
    /// The exact difference a - b of two doubles.
    #[inline]
    pub(crate) fn diff(a: f64, b: f64) -> Dd {
        two_sum(a, -b)
    }

    #[inline]
    pub(crate) fn from_f64(a: f64) -> Dd {
        Dd { hi: a, lo: 0.0 }
    }

    #[inline]
    pub(crate) fn add(self, o: Dd) -> Dd {
        let s = two_sum(self.hi, o.hi);
        let t = two_sum(self.lo, o.lo);
        let r = quick_two_sum(s.hi, s.lo + t.hi);
        quick_two_sum(r.hi, r.lo + t.lo)
    }

    #[inline]
    pub(crate) fn neg(self) -> Dd {
        Dd { hi: -self.hi, lo: -self.lo }
    }

    #[inline]
    pub(crate) fn sub(self, o: Dd) -> Dd {
        self.add(o.neg())
    }

    #[inline]
    pub(crate) fn mul(self, o: Dd) -> Dd {
        let p = two_prod(self.hi, o.hi);
        quick_two_sum(p.hi, p.lo + (self.hi * o.lo + self.lo * o.hi))
    }

    #[inline]
    pub(crate) fn to_f64(self) -> f64 {
        self.hi + self.lo
    }
}

fn dd_vec_diff(a: &Vector3<f64>, b: &Vector3<f64>) -> [Dd; 3] {
    [Dd::diff(a.x, b.x), Dd::diff(a.y, b.y), Dd::diff(a.z, b.z)]
}

fn dd_dot(u: &[Dd; 3], v: &[Dd; 3]) -> Dd {
    u[0].mul(v[0]).add(u[1].mul(v[1])).add(u[2].mul(v[2]))
}

/// For the line p0 + lambda (p1 - p0) and the sphere (centre, radius):
/// (a, b, disc) with a = |d|^2, b = (centre - p0) . d and
/// disc = a radius^2 - |(centre - p0) x d|^2 = b^2 - a (|centre - p0|^2 - radius^2),
/// each to double-double accuracy, rounded to f64 at the end.
pub(crate) fn line_sphere_terms(
    p0: &Vector3<f64>,
    p1: &Vector3<f64>,
    centre: &Vector3<f64>,
    radius: f64,
) -> (f64, f64, f64) {
    let d = dd_vec_diff(p1, p0);
    let w = dd_vec_diff(centre, p0);
    let a = dd_dot(&d, &d);
    let b = dd_dot(&w, &d);
    let cx = w[1].mul(d[2]).sub(w[2].mul(d[1]));
    let cy = w[2].mul(d[0]).sub(w[0].mul(d[2]));
    let cz = w[0].mul(d[1]).sub(w[1].mul(d[0]));
    let cross2 = cx.mul(cx).add(cy.mul(cy)).add(cz.mul(cz));
    let r = Dd::from_f64(radius);
    let disc = a.mul(r.mul(r)).sub(cross2);
    (a.to_f64(), b.to_f64(), disc.to_f64())
}
