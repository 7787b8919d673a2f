//! The thesis method's report of one segment: the Tables 6.3 and 6.4
//! quantities of every final search point Procedure BR tried, and of the
//! chosen one.

use nalgebra::Vector3;

use crate::limits::{Joints, SmoothnessBounds};
use crate::plan::line::StraightLine;
use crate::plan::relax;
use crate::plan::search::History;
use crate::plan::thesis::ThesisPlan;
use crate::plan::PlanOptions;
use crate::pose::euler_from_rotation_near;
use crate::robot::Arm;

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
