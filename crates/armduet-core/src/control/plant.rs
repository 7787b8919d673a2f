//! A plant in the core: the model's forward dynamics integrated by the
//! classical fourth-order Runge-Kutta method, torques held over each servo
//! period (zero-order hold), payload changes the controller is not told of,
//! and a closed-loop runner.

use nalgebra::Vector3;

use crate::dynamics::Payload;
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::robot::Arm;

use super::tracking::tracking_error;
use super::{positive, Controller, SetPoint};

/// The arm's rigid-body dynamics as a simulated plant.
#[derive(Debug, Clone)]
pub struct Rk4Plant<A: Arm + Clone> {
    /// The true arm (may differ from the controller's model).
    pub arm: A,
    /// The payload the hand actually holds.
    pub payload: Payload,
    /// Joint positions (rad).
    pub q: Joints,
    /// Joint velocities (rad/s).
    pub qd: Joints,
    /// Simulated time (s).
    pub t: f64,
}

impl<A: Arm + Clone> Rk4Plant<A> {
    /// A plant at rest at `q`.
    pub fn new(arm: A, payload: Payload, q: Joints) -> Self {
        Self { arm, payload, q, qd: Joints::zeros(), t: 0.0 }
    }

    /// Integrates over `duration` (s) with torques `tau` held, in `substeps` RK4 steps.
    ///
    /// # Errors
    /// [`Error::Singular`] from the forward dynamics; [`Error::InvalidParameter`] for a bad step.
    pub fn advance(&mut self, tau: &Joints, duration: f64, substeps: usize) -> Result<()> {
        positive("duration", duration)?;
        if substeps == 0 {
            return Err(Error::InvalidParameter { name: "substeps".into(), detail: "must be >= 1".into() });
        }
        let h = duration / substeps as f64;
        for _ in 0..substeps {
            let f = |q: &Joints, qd: &Joints| self.arm.forward_dynamics(q, qd, tau, &self.payload);
            let (q, v) = (self.q, self.qd);
            let a1 = f(&q, &v)?;
            let (q2, v2) = (q + v * (h / 2.0), v + a1 * (h / 2.0));
            let a2 = f(&q2, &v2)?;
            let (q3, v3) = (q + v2 * (h / 2.0), v + a2 * (h / 2.0));
            let a3 = f(&q3, &v3)?;
            let (q4, v4) = (q + v3 * h, v + a3 * h);
            let a4 = f(&q4, &v4)?;
            self.q = q + (v + v2 * 2.0 + v3 * 2.0 + v4) * (h / 6.0);
            self.qd = v + (a1 + a2 * 2.0 + a3 * 2.0 + a4) * (h / 6.0);
            self.t += h;
        }
        Ok(())
    }

    /// Kinetic energy qdot^T D(q) qdot / 2 (J), rotor inertia included.
    pub fn kinetic_energy(&self) -> f64 {
        0.5 * self.qd.dot(&(self.arm.mass_matrix(&self.q, &self.payload) * self.qd))
    }
}

/// From time `time` (s) on, the plant holds `payload` (the controller is not told).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PayloadChange {
    /// Time of the change (s); applied at the first servo instant at or after it.
    pub time: f64,
    /// The payload from then on.
    pub payload: Payload,
}

/// Nominal set points from the planner's joint positions at period T:
/// velocity and acceleration by central differences,
/// qdot_n(k) = (q(k+1) - q(k-1)) / 2T and qddot_n(k) = (q(k+1) - 2 q(k) + q(k-1)) / T^2,
/// with the arm at rest before the first and after the last set point.
///
/// Why not the planner's own qdot, qddot: eqs. (3.5)-(3.6) are backward
/// differences, the mean velocity over the period that ends at kT and the
/// acceleration of the period before; as the torque held over
/// [kT, (k+1)T) they lag the motion by one to one and a half periods. The
/// central values describe the smooth motion through the same positions at
/// instant kT; positions, which the errors are measured against, are unchanged.
pub fn reference_from_positions(q: &[Joints], period: f64) -> Vec<SetPoint> {
    let n = q.len();
    (0..n)
        .map(|k| {
            let prev = q[k.saturating_sub(1)];
            let next = q[(k + 1).min(n - 1)];
            SetPoint {
                q: q[k],
                qd: (next - prev) / (2.0 * period),
                qdd: (next - q[k] * 2.0 + prev) / (period * period),
            }
        })
        .collect()
}

/// What a closed-loop run recorded at every servo instant k.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RunRecord {
    /// Measured joint positions (rad).
    pub q: Vec<Joints>,
    /// Measured joint velocities (rad/s).
    pub qd: Vec<Joints>,
    /// Applied torques (N m).
    pub torque: Vec<Joints>,
    /// Nominal torques u_n (N m).
    pub nominal: Vec<Joints>,
    /// Hand position error |p - p_n| (m).
    pub position_error: Vec<f64>,
    /// Hand orientation error, the angle between R and R_n (rad).
    pub orientation_error: Vec<f64>,
    /// Saturated-joint masks.
    pub saturated: Vec<u8>,
}

impl RunRecord {
    /// Maximum position error (m).
    pub fn max_position_error(&self) -> f64 {
        self.position_error.iter().fold(0.0, |a, &b| a.max(b))
    }
    /// Maximum orientation error (rad).
    pub fn max_orientation_error(&self) -> f64 {
        self.orientation_error.iter().fold(0.0, |a, &b| a.max(b))
    }
    /// RMS position error (m).
    pub fn rms_position_error(&self) -> f64 {
        rms(&self.position_error)
    }
    /// RMS orientation error (rad).
    pub fn rms_orientation_error(&self) -> f64 {
        rms(&self.orientation_error)
    }
}

fn rms(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// Runs `controller` on `plant` along `reference` (one set point per servo
/// period `period`, s), `substeps` RK4 steps per period, with `changes` of
/// the plant's payload. The controller sees q, qdot at each instant kT and
/// its torques are held until (k+1)T. The plant starts where it is.
///
/// # Errors
/// What the controller or the plant report, with the servo instant prefixed.
pub fn run_closed_loop<A: Arm + Clone>(
    plant: &mut Rk4Plant<A>,
    controller: &mut dyn Controller,
    reference: &[SetPoint],
    period: f64,
    substeps: usize,
    changes: &[PayloadChange],
) -> Result<RunRecord> {
    positive("period", period)?;
    let mut rec = RunRecord::default();
    for (k, sp) in reference.iter().enumerate() {
        let t = k as f64 * period;
        for c in changes {
            // Half a period of slack: "at or after" without rounding surprises.
            if c.time <= t + 0.5 * period && c.time > t - 0.5 * period {
                plant.payload = c.payload;
            }
        }
        let out = controller.step(sp, &plant.q, &plant.qd).map_err(|e| at_step(k, e))?;
        let (position_error, orientation_error) = tracking_error(&plant.arm, &plant.q, &sp.q);
        rec.position_error.push(position_error);
        rec.orientation_error.push(orientation_error);
        rec.q.push(plant.q);
        rec.qd.push(plant.qd);
        rec.torque.push(out.torque);
        rec.nominal.push(out.nominal);
        rec.saturated.push(out.saturated);
        plant.advance(&out.torque, period, substeps).map_err(|e| at_step(k, e))?;
    }
    Ok(rec)
}

fn at_step(k: usize, e: Error) -> Error {
    match e {
        Error::Singular { what, detail } => Error::Singular { what, detail: format!("servo instant {k}: {detail}") },
        other => other,
    }
}

/// A point payload of `mass` (kg) at `com` (m, hand frame) with the inertia
/// of a uniform sphere of radius `radius` (m) about its centre.
pub fn sphere_payload(mass: f64, com: Vector3<f64>, radius: f64) -> Payload {
    let i = 0.4 * mass * radius * radius;
    Payload { mass, com, inertia: nalgebra::Matrix3::from_diagonal_element(i) }
}
