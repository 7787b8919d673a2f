//! Backward finite differences of eqs. (3.5)-(3.7), with the arm at rest
//! before k = 0 (eq. 3.22) and, optionally, after the last set point.

use crate::limits::Joints;

/// Velocity, acceleration and jerk of set point k from q(k), q(k-1), q(k-2), q(k-3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Differences {
    /// (q(k) - q(k-1)) / T, eq. (3.5) (rad/s).
    pub velocity: Joints,
    /// (q(k) - 2 q(k-1) + q(k-2)) / T^2, eq. (3.6) (rad/s^2).
    pub acceleration: Joints,
    /// (q(k) - 3 q(k-1) + 3 q(k-2) - q(k-3)) / T^3, eq. (3.7) (rad/s^3).
    pub jerk: Joints,
}

impl Differences {
    /// Differences at k from the four most recent joint vectors (newest first).
    #[inline]
    pub fn from_history(q: &Joints, q1: &Joints, q2: &Joints, q3: &Joints, period: f64) -> Self {
        // Written as nested first differences so that the rounding is the same
        // wherever a sequence is differenced (planner, verifier, output).
        let v0 = (q - q1) / period;
        let v1 = (q1 - q2) / period;
        let v2 = (q2 - q3) / period;
        let a0 = (v0 - v1) / period;
        let a1 = (v1 - v2) / period;
        Self { velocity: v0, acceleration: a0, jerk: (a0 - a1) / period }
    }

    /// The differences of a whole sequence q(0..N), at rest before k = 0, for
    /// k = 0 .. N-1 + extra: with `extra` > 0 the last joint vector is held
    /// for that many more instants (at rest after the end).
    pub fn of_sequence(qs: &[Joints], period: f64, extra: usize) -> Vec<Differences> {
        if qs.is_empty() {
            return Vec::new();
        }
        let n = qs.len();
        let at = |k: isize| -> &Joints {
            if k < 0 {
                &qs[0]
            } else if (k as usize) >= n {
                &qs[n - 1]
            } else {
                &qs[k as usize]
            }
        };
        (0..(n + extra) as isize).map(|k| Self::from_history(at(k), at(k - 1), at(k - 2), at(k - 3), period)).collect()
    }
}

/// Number of instants after the last set point at which holding it still
/// produces non-zero differences: at k = N the velocity is zero, the
/// acceleration is -qdot(N-1)/T; at N+1 only the jerk remains. From N+2 on
/// all three vanish.
pub const REST_TAIL: usize = 2;
