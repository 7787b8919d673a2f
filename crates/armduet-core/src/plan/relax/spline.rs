//! The cubic-spline relaxation (Section 3.4.3, after Lin, Chang and Luh 1983).

use super::{passes, periods_eq_3_76, state};
use crate::limits::{Joints, SmoothnessBounds};
use crate::plan::search::History;

/// The Spline relaxation: three cubic pieces of equal length h on [0, 3h]
/// matching q, qdot, qddot at both ends (qdot = qddot = 0 at the end);
/// positions at the two interior knots are free (the extra knots of Lin,
/// Chang and Luh). The duration grows by whole periods until the sampled
/// set points pass `feasible`.
///
/// The spline starts with the velocity and acceleration at the final
/// search point of the parabola through the last three set points,
/// qdot = v + a T / 2 and qddot = a, with v and a the backward differences
/// of eqs. (3.5)-(3.6). Starting it with v itself (the mean velocity of the
/// period before, half a period late) leaves a third difference of
/// -a T^2 / 2 at the first relaxation point, a jerk of -a / (2T) that no
/// duration removes: on the thesis line at 10 ms joint 1 brakes at
/// a = 27.8 deg/s^2 at the final search point, 1388 deg/s^3 against its
/// bound of 700, so no spline was feasible within 20000 periods. With the
/// parabola's slope the first two third differences are j T^3 / 6 and
/// 5 j T^3 / 6, j the spline's own jerk, which shrinks as the duration grows.
pub fn spline(
    history: &History,
    target: &Joints,
    period: f64,
    bounds: &SmoothnessBounds,
    feasible: &dyn Fn(&Joints, &History) -> bool,
    max_periods: usize,
) -> Option<Vec<Joints>> {
    let t = period;
    let (v_mean, a0) = state(history, t);
    let v0 = v_mean + a0 * (t / 2.0);
    let lower = periods_eq_3_76(history, t, bounds).max(3);
    for n in lower..=max_periods {
        let h = n as f64 * t / 3.0;
        let mut ok = true;
        let mut samples: Vec<Joints> = vec![Joints::zeros(); n];
        for i in 0..6 {
            let Some(coef) = spline_joint(history[0][i], v0[i], a0[i], target[i], h) else {
                ok = false;
                break;
            };
            for (j, s) in samples.iter_mut().enumerate() {
                s[i] = coef.eval((j + 1) as f64 * t);
            }
        }
        if !ok {
            continue;
        }
        samples[n - 1] = *target;
        if passes(history, &samples, target, feasible) {
            return Some(samples);
        }
    }
    None
}

/// A three-piece cubic spline in moment form.
#[derive(Debug, Clone, Copy)]
struct Spline3 {
    y: [f64; 4],
    m: [f64; 4],
    h: f64,
}

impl Spline3 {
    fn eval(&self, time: f64) -> f64 {
        let j = ((time / self.h).floor() as usize).min(2);
        let s = time - j as f64 * self.h;
        let h = self.h;
        let (y0, y1, m0, m1) = (self.y[j], self.y[j + 1], self.m[j], self.m[j + 1]);
        let u = h - s;
        m0 * u * u * u / (6.0 * h)
            + m1 * s * s * s / (6.0 * h)
            + (y0 / h - m0 * h / 6.0) * u
            + (y1 / h - m1 * h / 6.0) * s
    }
}

fn spline_joint(y0: f64, v0: f64, a0: f64, y3: f64, h: f64) -> Option<Spline3> {
    // Unknowns (y1, y2, M1, M2); M0 = a0, M3 = 0, end slope 0.
    let (m0, m3, v3) = (a0, 0.0, 0.0);
    let mut a = nalgebra::Matrix4::zeros();
    let mut b = nalgebra::Vector4::zeros();
    // Slope at the start: (y1 - y0)/h - h (2 M0 + M1)/6 = v0.
    a[(0, 0)] = 1.0 / h;
    a[(0, 2)] = -h / 6.0;
    b[0] = v0 + y0 / h + h * 2.0 * m0 / 6.0;
    // Knot 1: (y1 - y0)/h + h (M0 + 2 M1)/6 = (y2 - y1)/h - h (2 M1 + M2)/6.
    a[(1, 0)] = 2.0 / h;
    a[(1, 1)] = -1.0 / h;
    a[(1, 2)] = 4.0 * h / 6.0;
    a[(1, 3)] = h / 6.0;
    b[1] = y0 / h - h * m0 / 6.0;
    // Knot 2: (y2 - y1)/h + h (M1 + 2 M2)/6 = (y3 - y2)/h - h (2 M2 + M3)/6.
    a[(2, 0)] = -1.0 / h;
    a[(2, 1)] = 2.0 / h;
    a[(2, 2)] = h / 6.0;
    a[(2, 3)] = 4.0 * h / 6.0;
    b[2] = y3 / h - h * m3 / 6.0;
    // Slope at the end: (y3 - y2)/h + h (M2 + 2 M3)/6 = v3.
    a[(3, 1)] = -1.0 / h;
    a[(3, 3)] = h / 6.0;
    b[3] = v3 - y3 / h - h * 2.0 * m3 / 6.0;
    let x = a.lu().solve(&b)?;
    Some(Spline3 { y: [y0, x[0], x[1], y3], m: [m0, x[2], x[3], m3], h })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spline_meets_its_boundary_conditions() {
        let (y0, v0, a0, y3, h) = (0.3, -0.2, 1.5, 0.1, 0.05);
        let s = spline_joint(y0, v0, a0, y3, h).unwrap();
        let e = 1e-7;
        assert!((s.eval(0.0) - y0).abs() < 1e-12);
        assert!((s.eval(3.0 * h) - y3).abs() < 1e-12);
        assert!(((s.eval(e) - s.eval(0.0)) / e - v0).abs() < 1e-5);
        assert!(((s.eval(3.0 * h) - s.eval(3.0 * h - e)) / e).abs() < 1e-5);
        // C1 at the knots.
        for knot in [h, 2.0 * h] {
            let left = (s.eval(knot) - s.eval(knot - e)) / e;
            let right = (s.eval(knot + e) - s.eval(knot)) / e;
            assert!((left - right).abs() < 1e-4, "{left} {right}");
        }
    }
}
