//! The planned trajectory: set points with every derived quantity, and the summary.

use nalgebra::Vector3;

mod thesis_report;

pub(crate) use thesis_report::thesis_report;
pub use thesis_report::{FinalSearchPoint, ThesisReport};

use crate::limits::Joints;
use crate::plan::differences::Differences;
use crate::plan::line::StraightLine;
use crate::plan::optimal::OptimalStats;
use crate::plan::{Method, PlanOptions};
use crate::pose::euler_from_rotation_near;
use crate::robot::{Arm, Configuration};
use crate::verify::Report;

/// What a set point belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Acceleration portion (Algorithm FW; for "optimal", lambda's second difference >= 0).
    Acceleration,
    /// Deceleration portion (Algorithm MFW; second difference < 0).
    Deceleration,
    /// Relaxation points (Section 3.4.3): off the line.
    Relaxation,
    /// At rest: the start, and the stop at each corner of a path.
    Dwell,
}

impl Phase {
    /// Lower-case name used in files.
    pub fn name(&self) -> &'static str {
        match self {
            Phase::Acceleration => "acceleration",
            Phase::Deceleration => "deceleration",
            Phase::Relaxation => "relaxation",
            Phase::Dwell => "dwell",
        }
    }
}

/// The plan's summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Method used.
    pub method: Method,
    /// Servo period T (s).
    pub period: f64,
    /// Duration (s): index of the last set point times T.
    pub duration: f64,
    /// Set points, counting k = 0.
    pub set_points: usize,
    /// Configuration branch.
    pub config: Configuration,
    /// Joint vector at the start (rad).
    pub q_start: Joints,
    /// Break points (set-point indices).
    pub break_points: Vec<usize>,
    /// Relaxation points in the output.
    pub relaxation_points: usize,
    /// The verifier's report on the output.
    pub verification: Report,
    /// Thesis method, per segment.
    pub thesis: Vec<ThesisReport>,
    /// Optimal method, per segment.
    pub optimal: Vec<OptimalStats>,
    /// Position (m) and orientation (rad) error at the end of each segment.
    pub corner_errors: Vec<(f64, f64)>,
    /// Wall-clock planning time (s), verification excluded.
    pub compute_time: f64,
}

/// Every set point, as arrays (one entry per servo instant k).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    /// Servo period T (s).
    pub period: f64,
    /// The path's segments.
    pub segments: Vec<StraightLine>,
    /// Joint vectors (rad).
    pub q: Vec<Joints>,
    /// Velocities of eq. (3.5) (rad/s).
    pub qd: Vec<Joints>,
    /// Accelerations of eq. (3.6) (rad/s^2).
    pub qdd: Vec<Joints>,
    /// Jerks of eq. (3.7) (rad/s^3).
    pub jerk: Vec<Joints>,
    /// Torques of eq. (3.21) (N m) with the plan's payload.
    pub tau: Vec<Joints>,
    /// Path ratio on the set point's segment (projection for relaxation points).
    pub lambda: Vec<f64>,
    /// Segment of each set point.
    pub segment: Vec<usize>,
    /// Traveled length along the whole path (m).
    pub length: Vec<f64>,
    /// Hand position (m), from forward kinematics.
    pub position: Vec<Vector3<f64>>,
    /// Hand Euler angles (rad), continuous along the path.
    pub euler: Vec<Vector3<f64>>,
    /// Hand linear velocity J_v qd (m/s).
    pub velocity: Vec<Vector3<f64>>,
    /// Hand angular velocity J_w qd (rad/s).
    pub omega: Vec<Vector3<f64>>,
    /// Hand linear acceleration J_v qdd + (Jdot qd)_v (m/s^2), eq. (2.7).
    pub acceleration: Vec<Vector3<f64>>,
    /// Hand angular acceleration (rad/s^2).
    pub omega_dot: Vec<Vector3<f64>>,
    /// Phase of each set point.
    pub phase: Vec<Phase>,
    /// Summary.
    pub summary: Summary,
}

impl Trajectory {
    /// Number of set points.
    pub fn len(&self) -> usize {
        self.q.len()
    }

    /// Whether there are no set points.
    pub fn is_empty(&self) -> bool {
        self.q.is_empty()
    }
}

/// Collects set points while planning.
#[derive(Debug)]
pub(crate) struct Builder {
    period: f64,
    config: Configuration,
    segments: Vec<StraightLine>,
    q: Vec<Joints>,
    segment: Vec<usize>,
    lambda: Vec<f64>,
    phase: Vec<Phase>,
}

impl Builder {
    pub(crate) fn new(period: f64, config: Configuration, segments: Vec<StraightLine>) -> Self {
        Self { period, config, segments, q: Vec::new(), segment: Vec::new(), lambda: Vec::new(), phase: Vec::new() }
    }

    pub(crate) fn push(&mut self, q: Joints, segment: usize, lambda: f64, phase: Phase) {
        self.q.push(q);
        self.segment.push(segment);
        self.lambda.push(lambda);
        self.phase.push(phase);
    }

    pub(crate) fn len(&self) -> usize {
        self.q.len()
    }

    pub(crate) fn last_q(&self) -> Joints {
        *self.q.last().expect("the start is pushed first")
    }

    pub(crate) fn qs(&self) -> &[Joints] {
        &self.q
    }

    pub(crate) fn off_path(&self) -> Vec<bool> {
        self.phase.iter().map(|p| *p == Phase::Relaxation).collect()
    }

    #[allow(clippy::too_many_arguments)]
    pub(crate) fn finish<A: Arm + ?Sized>(
        self,
        arm: &A,
        options: &PlanOptions,
        verification: Report,
        thesis: Vec<ThesisReport>,
        optimal: Vec<OptimalStats>,
        corner_errors: Vec<(f64, f64)>,
        compute_time: f64,
    ) -> Trajectory {
        let t = self.period;
        let diffs = Differences::of_sequence(&self.q, t, 0);
        let payload = options.limits.payload;
        let offsets: Vec<f64> = self
            .segments
            .iter()
            .scan(0.0, |acc, l| {
                let start = *acc;
                *acc += l.length();
                Some(start)
            })
            .collect();
        let n = self.q.len();
        let mut out = Trajectory {
            period: t,
            segments: self.segments.clone(),
            q: self.q.clone(),
            qd: Vec::with_capacity(n),
            qdd: Vec::with_capacity(n),
            jerk: Vec::with_capacity(n),
            tau: Vec::with_capacity(n),
            lambda: self.lambda.clone(),
            segment: self.segment.clone(),
            length: Vec::with_capacity(n),
            position: Vec::with_capacity(n),
            euler: Vec::with_capacity(n),
            velocity: Vec::with_capacity(n),
            omega: Vec::with_capacity(n),
            acceleration: Vec::with_capacity(n),
            omega_dot: Vec::with_capacity(n),
            phase: self.phase.clone(),
            summary: Summary {
                method: options.method,
                period: t,
                duration: (n.saturating_sub(1)) as f64 * t,
                set_points: n,
                config: self.config,
                q_start: self.q[0],
                break_points: thesis.iter().flat_map(|r| r.break_points.iter().copied()).collect(),
                relaxation_points: self.phase.iter().filter(|p| **p == Phase::Relaxation).count(),
                verification,
                thesis,
                optimal,
                corner_errors,
                compute_time,
            },
        };
        if options.method == Method::Optimal {
            // Break points of the optimal plan: where the progress stops accelerating.
            out.summary.break_points = (1..n)
                .filter(|&k| self.phase[k - 1] == Phase::Acceleration && self.phase[k] == Phase::Deceleration)
                .map(|k| k - 1)
                .collect();
        }
        for k in 0..n {
            let q = &self.q[k];
            let d = &diffs[k];
            let seg = &self.segments[self.segment[k]];
            let pose = arm.fk(q);
            let j = arm.jacobian(q);
            let twist = j * d.velocity;
            let acc = j * d.acceleration + arm.jdot_qdot(q, &d.velocity);
            out.qd.push(d.velocity);
            out.qdd.push(d.acceleration);
            out.jerk.push(d.jerk);
            out.tau.push(arm.inverse_dynamics(q, &d.velocity, &d.acceleration, &payload));
            out.length.push(offsets[self.segment[k]] + self.lambda[k] * seg.length());
            out.position.push(pose.position);
            out.euler.push(euler_from_rotation_near(&pose.rotation, Some(seg.euler_at(self.lambda[k]))));
            out.velocity.push(twist.fixed_rows::<3>(0).into_owned());
            out.omega.push(twist.fixed_rows::<3>(3).into_owned());
            out.acceleration.push(acc.fixed_rows::<3>(0).into_owned());
            out.omega_dot.push(acc.fixed_rows::<3>(3).into_owned());
        }
        out
    }
}
