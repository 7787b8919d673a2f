//! A plan's summary and the verifier's report as Python sees them: the
//! Table 6.3/6.4 quantities, the final search points, bound use per joint.
//! Angles in degrees where the keys say so (`_deg`), the rest SI.

use armduet_core::limits::Joints;
use armduet_core::plan::{self, trajectory::FinalSearchPoint};
use armduet_core::verify::Report;
use pyo3::prelude::*;

/// One violation the verifier found; `joint` counts from 1.
#[derive(IntoPyObject)]
pub(crate) struct ViolationOut {
    k: usize,
    joint: Option<usize>,
    bound: String,
    value: f64,
    limit: f64,
    message: String,
}

/// How much of one bound a joint uses: the peak ratio, where, and the
/// instants within the binding tolerance as [first, last] ranges.
#[derive(IntoPyObject)]
pub(crate) struct BoundUseOut {
    peak_ratio: f64,
    peak_k: usize,
    binding_k: Vec<(usize, usize)>,
}

/// One joint's bound use; torque only when the torques were checked.
#[derive(IntoPyObject)]
pub(crate) enum JointUsageOut {
    Kinematic {
        joint: usize,
        velocity: BoundUseOut,
        acceleration: BoundUseOut,
        jerk: BoundUseOut,
    },
    WithTorque {
        joint: usize,
        velocity: BoundUseOut,
        acceleration: BoundUseOut,
        jerk: BoundUseOut,
        torque: BoundUseOut,
    },
}

/// What `verify_trajectory` returns, and a summary's `verification`.
#[derive(IntoPyObject)]
pub(crate) struct ReportOut {
    passed: bool,
    violations: Vec<ViolationOut>,
    max_line_deviation_m: f64,
    max_orientation_error_rad: f64,
    usage: Vec<JointUsageOut>,
}

impl ReportOut {
    pub(crate) fn new(r: &Report, torque_checked: bool) -> Self {
        let usage = r
            .usage
            .iter()
            .enumerate()
            .map(|(i, u)| {
                let b = |slot: usize| BoundUseOut {
                    peak_ratio: u[slot].peak_ratio,
                    peak_k: u[slot].peak_k,
                    binding_k: compress(&u[slot].binding),
                };
                let joint = i + 1;
                if torque_checked {
                    JointUsageOut::WithTorque { joint, velocity: b(0), acceleration: b(1), jerk: b(2), torque: b(3) }
                } else {
                    JointUsageOut::Kinematic { joint, velocity: b(0), acceleration: b(1), jerk: b(2) }
                }
            })
            .collect();
        Self {
            passed: r.passed(),
            violations: r
                .violations
                .iter()
                .map(|x| ViolationOut {
                    k: x.k,
                    joint: x.joint.map(|j| j + 1),
                    bound: format!("{:?}", x.bound).to_lowercase(),
                    value: x.value,
                    limit: x.limit,
                    message: x.to_string(),
                })
                .collect(),
            max_line_deviation_m: r.max_line_deviation,
            max_orientation_error_rad: r.max_orientation_error,
            usage,
        }
    }
}

/// Consecutive indices as [first, last] ranges.
fn compress(ks: &[usize]) -> Vec<(usize, usize)> {
    let mut out: Vec<(usize, usize)> = Vec::new();
    for &k in ks {
        match out.last_mut() {
            Some(last) if last.1 + 1 == k => last.1 = k,
            _ => out.push((k, k)),
        }
    }
    out
}

/// A final search point of the Thesis method (Tables 6.3/6.4), in the units its keys name.
#[derive(IntoPyObject)]
pub(crate) struct FinalPointOut {
    break_point: usize,
    reachable: bool,
    k: usize,
    lambda: f64,
    position_error_mm: f64,
    orientation_error_deg: f64,
    velocity_error_mm_s: f64,
    acceleration_error_mm_s2: f64,
    position_m: Vec<f64>,
    euler_deg: Vec<f64>,
    qd_deg_s: Vec<f64>,
    qdd_deg_s2: Vec<f64>,
    m_eq_3_76: usize,
    set_points: usize,
    relaxation_points: usize,
    total_set_points: usize,
    after_printed_relaxation_mm: f64,
    after_printed_relaxation_deg: f64,
}

impl From<&FinalSearchPoint> for FinalPointOut {
    fn from(f: &FinalSearchPoint) -> Self {
        Self {
            break_point: f.break_point,
            reachable: f.reachable,
            k: f.k,
            lambda: f.lambda,
            position_error_mm: f.position_error_mm,
            orientation_error_deg: f.orientation_error_deg,
            velocity_error_mm_s: f.velocity_error_mm_s,
            acceleration_error_mm_s2: f.acceleration_error_mm_s2,
            position_m: f.position.as_slice().to_vec(),
            euler_deg: f.euler_deg.as_slice().to_vec(),
            qd_deg_s: f.qd_deg.as_slice().to_vec(),
            qdd_deg_s2: f.qdd_deg.as_slice().to_vec(),
            m_eq_3_76: f.m_eq_3_76,
            set_points: f.set_points,
            relaxation_points: f.relaxation_points,
            total_set_points: f.set_points + f.relaxation_points,
            after_printed_relaxation_mm: f.after_printed_mm,
            after_printed_relaxation_deg: f.after_printed_deg,
        }
    }
}

/// One segment planned by the Thesis method (FW, BW, ESLT, the break-point search).
#[derive(IntoPyObject)]
pub(crate) struct ThesisSegmentOut {
    forward_points: usize,
    backward_points: Option<usize>,
    break_points: Vec<usize>,
    eslt: bool,
    passes: Vec<String>,
    relaxation_used: usize,
    final_search_point: Option<FinalPointOut>,
    break_point_candidates: Vec<FinalPointOut>,
}

/// One segment planned by the optimal method.
#[derive(IntoPyObject)]
pub(crate) struct OptimalSegmentOut {
    periods_tried: Vec<(usize, bool)>,
    lp_solves: usize,
}

/// What `Trajectory.summary` returns.
#[derive(IntoPyObject)]
pub(crate) struct SummaryOut {
    method: String,
    period_s: f64,
    duration_s: f64,
    set_points: usize,
    periods: usize,
    configuration: (i8, i8, i8),
    q_start_deg: Vec<f64>,
    break_points: Vec<usize>,
    relaxation_points: usize,
    verification: ReportOut,
    segment_end_errors_m_deg: Vec<(f64, f64)>,
    compute_time_s: f64,
    thesis: Vec<ThesisSegmentOut>,
    optimal: Vec<OptimalSegmentOut>,
}

fn deg6(v: &Joints) -> Vec<f64> {
    v.iter().map(|x| x.to_degrees()).collect()
}

impl SummaryOut {
    pub(crate) fn new(s: &plan::Summary) -> Self {
        Self {
            method: format!("{:?}", s.method).to_lowercase(),
            period_s: s.period,
            duration_s: s.duration,
            set_points: s.set_points,
            periods: s.set_points.saturating_sub(1),
            configuration: (s.config.arm, s.config.elbow, s.config.wrist),
            q_start_deg: deg6(&s.q_start),
            break_points: s.break_points.clone(),
            relaxation_points: s.relaxation_points,
            verification: ReportOut::new(&s.verification, s.verification.usage.iter().any(|u| u[3].peak_ratio > 0.0)),
            segment_end_errors_m_deg: s.corner_errors.iter().map(|&(p, r)| (p, r.to_degrees())).collect(),
            compute_time_s: s.compute_time,
            thesis: s
                .thesis
                .iter()
                .map(|r| ThesisSegmentOut {
                    forward_points: r.forward_points,
                    backward_points: r.backward_points,
                    break_points: r.break_points.clone(),
                    eslt: r.eslt,
                    passes: r.passes.clone(),
                    relaxation_used: r.relaxation_used,
                    final_search_point: r.chosen.as_ref().map(FinalPointOut::from),
                    break_point_candidates: r.candidates.iter().map(FinalPointOut::from).collect(),
                })
                .collect(),
            optimal: s
                .optimal
                .iter()
                .map(|o| OptimalSegmentOut { periods_tried: o.tried.clone(), lp_solves: o.lp_solves })
                .collect(),
        }
    }
}
