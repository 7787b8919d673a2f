//! The planned trajectory: set points with every derived quantity, and the summary.

use nalgebra::Vector3;

use crate::limits::{Joints, SmoothnessBounds};
use crate::plan::differences::Differences;
use crate::plan::line::StraightLine;
use crate::plan::optimal::OptimalStats;
use crate::plan::relax;
use crate::plan::search::History;
use crate::plan::thesis::ThesisPlan;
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

/// Tables 6.3 and 6.4 quantities for one final search point.
#[derive(Debug, Clone, PartialEq)]
pub struct FinalSearchPoint {
    /// Break point k (the last acceleration set point).
    pub break_point: usize,
    /// Whether the deceleration pass reached the end.
    pub reachable: bool,
    /// Final search point index k_g.
    pub k: usize,
    /// Its path ratio.
    pub lambda: f64,
    /// Distance from the final position (mm), before relaxation.
    pub position_error_mm: f64,
    /// Largest Euler-angle error from the final orientation (deg), before relaxation.
    pub orientation_error_deg: f64,
    /// Hand speed there (mm/s): the velocity error against the final rest.
    pub velocity_error_mm_s: f64,
    /// Hand acceleration there (mm/s^2).
    pub acceleration_error_mm_s2: f64,
    /// Position (m) and Euler angles (deg).
    pub position: Vector3<f64>,
    /// Euler angles (deg).
    pub euler_deg: Vector3<f64>,
    /// Joint velocity (deg/s) and acceleration (deg/s^2).
    pub qd_deg: Joints,
    /// Joint acceleration (deg/s^2).
    pub qdd_deg: Joints,
    /// m of eq. (3.76).
    pub m_eq_3_76: usize,
    /// Set points through k_g, counting k = 0 (Table 6.3's "No. of Set Points").
    pub set_points: usize,
    /// Table 6.3's relaxation points, m - 1.
    pub relaxation_points: usize,
    /// Errors after the printed relaxation (mm, deg).
    pub after_printed_mm: f64,
    /// Largest Euler-angle error after the printed relaxation (deg).
    pub after_printed_deg: f64,
}

/// What the thesis method did on one segment.
#[derive(Debug, Clone, PartialEq)]
pub struct ThesisReport {
    /// Forward search points of the first FW pass (Table 6.1), counting k = 0.
    pub forward_points: usize,
    /// Backward search points of BW, counting its k = 0.
    pub backward_points: Option<usize>,
    /// Break points (set-point indices in the whole trajectory).
    pub break_points: Vec<usize>,
    /// Whether Procedure ESLT was needed.
    pub eslt: bool,
    /// A line per pass.
    pub passes: Vec<String>,
    /// The chosen final search point.
    pub chosen: Option<FinalSearchPoint>,
    /// Every break point tried by Procedure BR (Table 6.3), in order.
    pub candidates: Vec<FinalSearchPoint>,
    /// Relaxation points in the output (the chosen relaxation).
    pub relaxation_used: usize,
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

/// Tables 6.3 / 6.4 quantities of a final search point with joint history `h`.
#[allow(clippy::too_many_arguments)]
fn final_point<A: Arm + ?Sized>(
    arm: &A,
    line: &StraightLine,
    h: &History,
    period: f64,
    bounds: &SmoothnessBounds,
    break_point: usize,
    reachable: bool,
    k: usize,
    lambda: f64,
) -> FinalSearchPoint {
    let t = period;
    let qd = (h[0] - h[1]) / t;
    let qdd = (h[0] - h[1] * 2.0 + h[2]) / (t * t);
    let end = line.pose_at(1.0);
    let euler_err = |q: &Joints| {
        let pose = arm.fk(q);
        let e = euler_from_rotation_near(&pose.rotation, Some(line.euler1));
        ((pose.position - end.position).norm() * 1e3, (e - line.euler1).abs().max().to_degrees(), pose, e)
    };
    let (pos_mm, orient_deg, pose, e) = euler_err(&h[0]);
    let j = arm.jacobian(&h[0]);
    let v = (j * qd).fixed_rows::<3>(0).norm() * 1e3;
    let a = (j * qdd + arm.jdot_qdot(&h[0], &qd)).fixed_rows::<3>(0).norm() * 1e3;
    let m = relax::periods_eq_3_76(h, t, bounds);
    let printed = relax::printed(h, t, bounds);
    let (after_mm, after_deg, _, _) = euler_err(printed.last().unwrap_or(&h[0]));
    FinalSearchPoint {
        break_point,
        reachable,
        k,
        lambda,
        position_error_mm: pos_mm,
        orientation_error_deg: orient_deg,
        velocity_error_mm_s: v,
        acceleration_error_mm_s2: a,
        position: pose.position,
        euler_deg: e.map(f64::to_degrees),
        qd_deg: qd.map(f64::to_degrees),
        qdd_deg: qdd.map(f64::to_degrees),
        m_eq_3_76: m,
        set_points: k + 1,
        relaxation_points: m.saturating_sub(1),
        after_printed_mm: after_mm,
        after_printed_deg: after_deg,
    }
}

/// The thesis method's report for one segment whose first set point has
/// index `base` in the whole trajectory.
pub(crate) fn thesis_report<A: Arm + ?Sized>(
    arm: &A,
    line: &StraightLine,
    plan: &ThesisPlan,
    history: &History,
    relaxation: &[Joints],
    options: &PlanOptions,
    base: usize,
) -> ThesisReport {
    let bounds = &options.limits.smoothness;
    let k_g = plan.points.len();
    let lambda_g = plan.points.last().map_or(0.0, |p| p.0.lambda);
    let chosen = plan
        .break_points
        .last()
        .map(|&b| final_point(arm, line, history, options.period, bounds, base + b, true, base + k_g, lambda_g));
    let candidates = plan
        .candidates
        .iter()
        .map(|c| {
            final_point(
                arm,
                line,
                &c.history,
                options.period,
                bounds,
                base + c.break_point,
                c.reachable,
                base + c.final_k,
                c.final_lambda,
            )
        })
        .collect();
    ThesisReport {
        forward_points: plan.forward_points,
        backward_points: plan.backward_points,
        break_points: plan.break_points.iter().map(|b| base + b).collect(),
        eslt: plan.eslt,
        passes: plan.passes.clone(),
        chosen,
        candidates,
        relaxation_used: relaxation.len(),
    }
}
