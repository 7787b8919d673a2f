//! The baselines' gain at a servo period: the bandwidth omega whose
//! closed loop on the nominal model decays fastest, found by a search.
//!
//! A joint PD or computed-torque loop sampled at period T with the torque
//! held over the period (zero-order hold) is a discrete system; raising
//! omega speeds it up only until the sampling bites. For computed torque
//! on an exact model the error obeys e'' = -omega^2 e - 2 zeta omega e'
//! between samples with the acceleration held, so for x = omega T and
//! zeta = 1 the loop matrix in (e, T e') is [[1 - x^2/2, 1 - x], [-x^2, 1 - 2x]]:
//! trace 2 - 2x - x^2/2, determinant 1 - 2x + x^2/2. It is stable for
//! x < 1 (Jury: 1 + trace + det = 4 - 4x > 0) and its spectral radius, the
//! factor by which an error shrinks per period, is least (0.565) near
//! x = 0.82: beyond it an oscillating eigenvalue grows towards -1.
//!
//! [`tune_baseline`] finds that gain for any arm, baseline and period
//! without the closed form: it linearises the nominal model (the arm with
//! the payload the controller believes) at rest at q0 holding the
//! controller's own torques, discretises it exactly (matrix exponential),
//! closes it with the controller's feedback matrix du/dz (central
//! differences of [`Controller::step`]), and minimises the spectral radius
//! over omega: a geometric grid from 0.02 / T to 2 / T, then a golden
//! section between the best grid point's neighbours. For computed torque it
//! returns x = 0.82 to the search's precision whatever the arm; for joint
//! PD, whose gains D_ii(q0) omega^2 ignore the coupling of D, the optimum
//! and the stability limit come lower. The tuned gain is the baselines'
//! default, so that the adaptive controller is compared with each baseline
//! at its best stable setting, tuned without the test's payloads.

use nalgebra::SMatrix;

use crate::dynamics::Payload;
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::robot::Arm;

use super::{positive, ComputedTorque, Controller, JointPd, SetPoint};

/// A baseline controller whose bandwidth is tuned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Baseline {
    /// Feedforward plus joint PD ([`JointPd::tuned`]).
    JointPd,
    /// Computed torque with PD ([`ComputedTorque`]).
    ComputedTorque,
}

impl Baseline {
    /// The controller's name ("pd", "computed_torque").
    pub fn name(self) -> &'static str {
        match self {
            Self::JointPd => "pd",
            Self::ComputedTorque => "computed_torque",
        }
    }
}

/// What [`tune_baseline`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct BaselineTuning {
    /// The baseline tuned.
    pub baseline: Baseline,
    /// Servo period T (s).
    pub period: f64,
    /// Damping ratio zeta, held fixed.
    pub zeta: f64,
    /// The tuned bandwidth omega (rad/s): the least spectral radius.
    pub omega: f64,
    /// The spectral radius of the nominal closed loop at `omega` (per period).
    pub spectral_radius: f64,
    /// The bandwidth above `omega` at which the spectral radius reaches 1
    /// (rad/s), or None if it stays below 1 up to the search's top, 2 / T.
    pub stability_limit: Option<f64>,
    /// Every (omega, spectral radius) evaluated, in increasing omega.
    pub scan: Vec<(f64, f64)>,
}

/// Central-difference step for the linearisations (rad, rad/s): the same
/// balance of truncation and rounding as in [`super::linearize`].
const STEP: f64 = 1e-6;
/// Points of the geometric grid over omega T in [0.02, 2].
const GRID: usize = 64;
/// Relative precision of the golden section and the limit's bisection.
const PRECISION: f64 = 1e-4;

type Square12 = SMatrix<f64, 12, 12>;

/// The spectral radius of `controller` closing the loop around the nominal
/// model (`arm` holding `payload`) at rest at `q0`, sampled at `period` with
/// the torques held: rho(Phi + Gamma du/dz) of the linearisation.
///
/// # Errors
/// What the controller or the forward dynamics report; [`Error::Singular`]
/// if the eigenvalue iteration does not converge.
pub fn closed_loop_spectral_radius<A: Arm + ?Sized>(
    arm: &A,
    controller: &mut dyn Controller,
    q0: &Joints,
    period: f64,
    payload: &Payload,
) -> Result<f64> {
    positive("period", period)?;
    let zero = Joints::zeros();
    let sp = SetPoint { q: *q0, qd: zero, qdd: zero };
    controller.reset();
    let u0 = controller.step(&sp, q0, &zero)?.torque;
    // du/dz of the controller and the plant's A = df/dz at the held u0.
    let mut feedback = SMatrix::<f64, 6, 12>::zeros();
    let mut a = Square12::zeros();
    for c in 0..12 {
        let (mut qp, mut qm, mut vp, mut vm) = (*q0, *q0, zero, zero);
        if c < 6 {
            qp[c] += STEP;
            qm[c] -= STEP;
        } else {
            vp[c - 6] += STEP;
            vm[c - 6] -= STEP;
        }
        controller.reset();
        let up = controller.step(&sp, &qp, &vp)?.torque;
        controller.reset();
        let um = controller.step(&sp, &qm, &vm)?.torque;
        feedback.set_column(c, &((up - um) / (2.0 * STEP)));
        let col = (arm.forward_dynamics(&qp, &vp, &u0, payload)? - arm.forward_dynamics(&qm, &vm, &u0, payload)?)
            / (2.0 * STEP);
        a.fixed_view_mut::<6, 1>(6, c).copy_from(&col);
        if c >= 6 {
            a[(c - 6, c)] = 1.0;
        }
    }
    controller.reset();
    let d = arm.mass_matrix(q0, payload);
    let dinv = d.cholesky().ok_or_else(|| Error::Singular {
        what: "the mass matrix D(q)",
        detail: format!("not positive definite at q = {:?} rad", q0.as_slice()),
    })?;
    // Exact zero-order-hold discretisation: exp([[A, B], [0, 0]] T) = [[Phi, Gamma], [0, I]].
    let mut augmented = SMatrix::<f64, 18, 18>::zeros();
    augmented.fixed_view_mut::<12, 12>(0, 0).copy_from(&(a * period));
    augmented.fixed_view_mut::<6, 6>(6, 12).copy_from(&(dinv.inverse() * period));
    let e = augmented.exp();
    let phi: Square12 = e.fixed_view::<12, 12>(0, 0).into_owned();
    let gamma: SMatrix<f64, 12, 6> = e.fixed_view::<12, 6>(0, 12).into_owned();
    let closed = phi + gamma * feedback;
    if closed.iter().any(|v| !v.is_finite()) {
        return Err(Error::Singular { what: "the closed-loop linearisation", detail: "non-finite entries".into() });
    }
    // A bounded Schur iteration: an unbounded one (`complex_eigenvalues`)
    // can cycle on the six identical 2 x 2 blocks computed torque makes.
    let schur = nalgebra::linalg::Schur::try_new(closed, 1e-14, 10_000).ok_or_else(|| Error::Singular {
        what: "the closed-loop eigenvalues",
        detail: "the Schur iteration did not converge in 10000 steps".into(),
    })?;
    Ok(schur.complex_eigenvalues().iter().map(|l| l.norm()).fold(0.0, f64::max))
}

/// The bandwidth omega of `baseline` at `period` whose nominal closed loop
/// at rest at `q0` decays fastest (see the module documentation), with
/// damping ratio `zeta` and the believed `payload`.
///
/// # Errors
/// [`Error::InvalidParameter`] for a bad period or zeta; what the
/// linearisation reports.
pub fn tune_baseline<A: Arm + Clone>(
    arm: &A,
    baseline: Baseline,
    period: f64,
    q0: &Joints,
    payload: &Payload,
    zeta: f64,
) -> Result<BaselineTuning> {
    positive("period", period)?;
    positive("zeta", zeta)?;
    let radius = |omega: f64| -> Result<f64> {
        let mut c: Box<dyn Controller> = match baseline {
            Baseline::JointPd => Box::new(JointPd::tuned(arm.clone(), *payload, q0, omega, zeta)?),
            Baseline::ComputedTorque => Box::new(ComputedTorque::new(arm.clone(), *payload, omega, zeta)?),
        };
        closed_loop_spectral_radius(arm, c.as_mut(), q0, period, payload)
    };
    let (lo, hi) = (0.02 / period, 2.0 / period);
    let mut scan = Vec::with_capacity(GRID + 40);
    for i in 0..GRID {
        let omega = lo * (hi / lo).powf(i as f64 / (GRID - 1) as f64);
        scan.push((omega, radius(omega)?));
    }
    let best = (0..GRID).min_by(|&i, &j| scan[i].1.total_cmp(&scan[j].1)).unwrap_or(0);
    // Golden section between the neighbours of the best grid point.
    let (mut a, mut b) = (scan[best.saturating_sub(1)].0, scan[(best + 1).min(GRID - 1)].0);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut x1, mut x2) = (b - g * (b - a), a + g * (b - a));
    let (mut f1, mut f2) = (radius(x1)?, radius(x2)?);
    scan.push((x1, f1));
    scan.push((x2, f2));
    while b - a > PRECISION * b {
        if f1 <= f2 {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - g * (b - a);
            f1 = radius(x1)?;
            scan.push((x1, f1));
        } else {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + g * (b - a);
            f2 = radius(x2)?;
            scan.push((x2, f2));
        }
    }
    let (omega, spectral_radius) = if f1 <= f2 { (x1, f1) } else { (x2, f2) };
    let (omega, spectral_radius) = if scan[best].1 < spectral_radius { scan[best] } else { (omega, spectral_radius) };
    // The stability limit: the first grid point beyond the optimum at
    // radius >= 1, then bisection down to it.
    let stability_limit = match scan[..GRID].iter().position(|&(w, r)| w > omega && r >= 1.0) {
        Some(i) => {
            let (mut stable, mut unstable) = (scan[i - 1].0.max(omega), scan[i].0);
            while unstable - stable > PRECISION * unstable {
                let mid = 0.5 * (stable + unstable);
                let r = radius(mid)?;
                scan.push((mid, r));
                if r < 1.0 {
                    stable = mid;
                } else {
                    unstable = mid;
                }
            }
            Some(unstable)
        }
        None => None,
    };
    scan.sort_by(|x, y| x.0.total_cmp(&y.0));
    Ok(BaselineTuning { baseline, period, zeta, omega, spectral_radius, stability_limit, scan })
}
