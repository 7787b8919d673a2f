//! Numerical inverse kinematics for six-revolute chains without a closed
//! form: damped least squares (Levenberg-Marquardt on the pose error, with
//! the geometric Jacobian), seeded from every branch of the closed-form
//! solution of a *nearby* chain (the same chain with its small structural
//! defects, a wrist offset of a few millimetres or a tilted axis, snapped
//! away), or from a fixed set of configurations when no family is near.
//! Each solution found is labelled with the nearby chain's branch flags, so
//! the caller sees which branches were found.

use nalgebra::{Matrix6, Vector6};

use crate::chain::SerialChain;
use crate::dh::DhForm;
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::opw::{branch_index, SphericalWristIk};
use crate::pose::{rotation_error, wrap_angle, Pose};
use crate::robot::{Configuration, IkSolution};
use crate::ur::UrIk;

/// Position (m) and rotation (rad) residual at which an iteration stops: a
/// few roundings of FK at metre scale; well inside the 1e-10 that the
/// callers promise.
pub const NUMERIC_TOLERANCE: f64 = 1e-12;
/// Iterations per seed.
pub const MAX_ITERATIONS: usize = 60;

/// A closed-form solver of some chain.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Analytic {
    /// OPW / PUMA structure.
    SphericalWrist(SphericalWristIk),
    /// UR structure.
    Ur(UrIk),
}

impl Analytic {
    /// The closed form that fits `dh` exactly, if any.
    pub fn fitting(dh: &DhForm) -> Option<Self> {
        SphericalWristIk::new(dh).map(Self::SphericalWrist).or_else(|| UrIk::new(dh).map(Self::Ur))
    }

    /// Every branch.
    ///
    /// # Errors
    /// As the solvers.
    pub fn solve(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>> {
        match self {
            Self::SphericalWrist(s) => s.solve(target, reference),
            Self::Ur(s) => s.solve(target, reference),
        }
    }

    /// Branch flags of q.
    pub fn configuration(&self, q: &Joints) -> Configuration {
        match self {
            Self::SphericalWrist(s) => s.configuration(q),
            Self::Ur(s) => s.configuration(q),
        }
    }

    /// The family's name.
    pub fn family(&self) -> &'static str {
        match self {
            Self::SphericalWrist(_) => "opw",
            Self::Ur(_) => "ur",
        }
    }
}

/// The nearby chain: `dh` with lengths below `length` (m) set to zero and
/// twists within `angle` (rad) of a multiple of 90 deg snapped to it.
fn snapped(dh: &DhForm, length: f64, angle: f64) -> DhForm {
    use std::f64::consts::FRAC_PI_2;
    let mut out = *dh;
    for l in out.links.iter_mut() {
        if l.a.abs() < length {
            l.a = 0.0;
        }
        if l.d.abs() < length {
            l.d = 0.0;
        }
        let k = (l.alpha / FRAC_PI_2).round();
        if (l.alpha - k * FRAC_PI_2).abs() < angle {
            l.alpha = wrap_angle(k * FRAC_PI_2);
        }
    }
    out
}

/// The numerical solver of one chain.
#[derive(Debug, Clone, PartialEq)]
pub struct NumericIk {
    chain: SerialChain,
    nearby: Option<Analytic>,
    seeds: Vec<Joints>,
}

impl NumericIk {
    /// A solver for `chain`, with the nearby closed form found from its DH
    /// form (defects up to 20 mm and 5 deg are snapped away for seeding).
    pub fn new(chain: SerialChain, dh: Option<&DhForm>) -> Self {
        let nearby = dh.and_then(|d| Analytic::fitting(&snapped(d, 0.02, 5f64.to_radians())));
        // Fallback seeds: the corners of a coarse grid (joints 1-3 and 5).
        let mut seeds = Vec::new();
        for a in [0.0, std::f64::consts::PI] {
            for b in [-1.0, 1.0] {
                for c in [-1.5, 1.5] {
                    for e in [-1.0, 1.0] {
                        seeds.push(Joints::from([a, b, c, 0.0, e, 0.0]));
                    }
                }
            }
        }
        Self { chain, nearby, seeds }
    }

    /// The nearby closed form used for seeds and labels, if any.
    pub fn nearby(&self) -> Option<&Analytic> {
        self.nearby.as_ref()
    }

    /// Branch flags of q (the nearby chain's; all +1 without one).
    pub fn configuration(&self, q: &Joints) -> Configuration {
        self.nearby.map_or(Configuration::new(1, 1, 1), |n| n.configuration(q))
    }

    /// Damped least squares from `seed`; the solution (angles wrapped) if the
    /// residual falls below [`NUMERIC_TOLERANCE`].
    pub fn refine(&self, target: &Pose, seed: &Joints) -> Option<Joints> {
        let mut q = *seed;
        let mut lambda2 = 1e-4;
        let mut err = self.residual(target, &q);
        for _ in 0..MAX_ITERATIONS {
            let n = err.norm();
            if err.fixed_rows::<3>(0).norm() < NUMERIC_TOLERANCE && err.fixed_rows::<3>(3).norm() < NUMERIC_TOLERANCE {
                return Some(q.map(wrap_angle));
            }
            let j = self.chain.jacobian(&q);
            let a = j * j.transpose() + Matrix6::identity() * (lambda2 * n * n);
            let Some(chol) = a.cholesky() else {
                lambda2 *= 10.0;
                continue;
            };
            let mut dq = j.transpose() * chol.solve(&err);
            let step = dq.norm();
            if step > 0.5 {
                dq *= 0.5 / step;
            }
            let trial = q + dq;
            let trial_err = self.residual(target, &trial);
            if trial_err.norm() < n {
                q = trial;
                err = trial_err;
                lambda2 = (lambda2 * 0.1).max(1e-12);
            } else {
                lambda2 = (lambda2 * 10.0).min(1e6);
            }
        }
        None
    }

    fn residual(&self, target: &Pose, q: &Joints) -> Vector6<f64> {
        let p = self.chain.fk(q);
        let dp = target.position - p.position;
        let dr = rotation_error(&p.rotation, &target.rotation);
        Vector6::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }

    /// Every distinct solution found from the seeds, in [`Configuration::all`]
    /// order of their labels (one per label: the first found).
    ///
    /// # Errors
    /// [`Error::NoSolution`] when no seed converges (the message says how many were tried).
    pub fn solve(&self, target: &Pose, reference: Option<&Joints>) -> Result<Vec<IkSolution>> {
        let mut seeds: Vec<Joints> = Vec::with_capacity(9 + self.seeds.len());
        if let Some(r) = reference {
            seeds.push(*r);
        }
        if let Some(n) = &self.nearby {
            if let Ok(b) = n.solve(target, reference) {
                seeds.extend(b.iter().map(|s| s.q));
            }
        }
        let analytic_seeds = seeds.len();
        let mut slots: [Option<IkSolution>; 8] = [None; 8];
        let mut tried = 0;
        let try_seed = |seed: &Joints, slots: &mut [Option<IkSolution>; 8]| {
            if let Some(q) = self.refine(target, seed) {
                let config = self.configuration(&q);
                let k = branch_index(config);
                if slots[k].is_none() {
                    let singular = self.chain.jacobian(&q).determinant().abs() < 1e-9;
                    slots[k] = Some(IkSolution { q, config, wrist_singular: singular });
                }
            }
        };
        for s in &seeds {
            tried += 1;
            try_seed(s, &mut slots);
        }
        // Without a nearby closed form (or if it failed everywhere), the grid.
        if analytic_seeds <= usize::from(reference.is_some()) || slots.iter().all(Option::is_none) {
            for s in &self.seeds {
                tried += 1;
                try_seed(s, &mut slots);
            }
        }
        let out: Vec<IkSolution> = slots.into_iter().flatten().collect();
        if out.is_empty() {
            return Err(Error::NoSolution {
                detail: format!(
                    "damped least squares converged from none of {tried} seeds (residual tolerance {NUMERIC_TOLERANCE:e})"
                ),
            });
        }
        Ok(out)
    }
}
