//! Conflict resolution between two moving robots (thesis Sections 2.5, 4.3.2
//! and 4.4): given the yielding robot's planned move and what it must avoid,
//! change its timing or its path so that it finishes safely and soon.
//!
//! The yielding robot (the thesis's robot 2) has [`Rules`]: whether its
//! arrival time may move and whether its path may change; together they give
//! the case of Section 2.5 ([`Case`]). [`resolve`] builds every alternative
//! the case admits, verifies each, and keeps the earliest arrival:
//!
//! - time scheduling on the same path (case 1; case 2 category (1)), the
//!   curve families of Fig. 4.12: a pure delay at the start (OM1), a stop at
//!   the collision start length l_s with a wait there (OM3), and speed
//!   reduction by Procedure TS: the length l_s split into i segments, each
//!   planned from rest to rest (an odd number 2 i + 1 of break points on the
//!   line), i = 1 .. δ4 (OM4/OM5), alone or with a delay at the start (OM2) or
//!   at l_s (OM3);
//! - path modification (cases 2 and 3): the geometric detour via C2 of
//!   eqs. (4.36)-(4.46) (category (2)), and Procedure PM's bisection on the
//!   deviation Δd subject to an allowed start delay Δk_allow (category (3));
//! - beyond the thesis: when the other robot comes to rest where it blocks
//!   the path, a wait for it and via points around its settled sphere
//!   (Section 4.2's construction, Measure (2)).
//!
//! Every alternative is judged by the same test: the swept check between
//! servo instants ([`crate::collide::detect_swept`], with chord-deviation
//! bounds for both robots) against the other robot's timed track, with a
//! required clearance, or, for windows given directly (Section 6.4's assumed
//! box), the test of step TS4 at every servo instant. Every trajectory
//! returned has passed the planner's independent verifier.
//!
//! Times are absolute seconds on the workcell's clock; delays are whole servo
//! periods, because set points are.

pub mod arm_occupancy;
pub mod detour;
pub mod occupancy;

use nalgebra::Vector3;

pub use arm_occupancy::{arm_samples, joint_bounds, CellArm, JointSamples, WholeArmOccupancy};
pub use detour::{detour_geometry, segment_closest, DetourGeometry};
pub use occupancy::{Assessment, AssumedWindows, JointMotion, Motion, MovingRobot, Occupancy, Window};

use crate::collide::distance::point_segment;
use crate::collide::{chord_deviation_from_samples, Measure, Polyline, StationaryProblem};
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::plan::{self, path_through, Phase, PlanOptions, Start, StraightLine, Trajectory};
use crate::pose::Pose;
use crate::robot::Arm;
use crate::verify;

/// The collision situations of Section 2.5, from the yielding robot's rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Case {
    /// Arrival may move, path fixed.
    One,
    /// Both may change.
    Two,
    /// Arrival fixed (a deadline), path may change.
    Three,
    /// Neither: this robot cannot yield; the other must.
    Four,
}

impl Case {
    /// 1 to 4.
    pub fn number(&self) -> u8 {
        match self {
            Case::One => 1,
            Case::Two => 2,
            Case::Three => 3,
            Case::Four => 4,
        }
    }
}

/// What the yielding robot may do.
#[derive(Debug, Clone, PartialEq)]
pub struct Rules {
    /// Its arrival time may be later than planned (cases 1 and 2).
    pub may_retime: bool,
    /// Its path may change between its start and end poses (cases 2 and 3).
    pub may_change_path: bool,
    /// Δk_allow: the longest wait at the start (s); None for no limit.
    pub max_start_delay: Option<f64>,
    /// The latest arrival (s, absolute). None means: no limit when
    /// `may_retime`, otherwise the original arrival.
    pub deadline: Option<f64>,
    /// δ4: the most segments Procedure TS splits l_s into (>= 1).
    pub max_segments: usize,
    /// δ5: bisection steps of Procedure PM (>= 1).
    pub bisections: usize,
    /// The allowable deviation (m) of the via points around the other
    /// robot's settled sphere (Section 4.2, Measure (2)).
    pub detour_allowance: f64,
}

impl Default for Rules {
    fn default() -> Self {
        Self {
            may_retime: true,
            may_change_path: false,
            max_start_delay: None,
            deadline: None,
            max_segments: 3,
            bisections: 6,
            detour_allowance: 0.02,
        }
    }
}

impl Rules {
    /// The case these rules put the robot in.
    pub fn case(&self) -> Case {
        match (self.may_retime, self.may_change_path) {
            (true, false) => Case::One,
            (true, true) => Case::Two,
            (false, true) => Case::Three,
            (false, false) => Case::Four,
        }
    }

    fn validate(&self) -> Result<()> {
        for (name, v) in [("max_start_delay", self.max_start_delay), ("deadline", self.deadline)] {
            if let Some(v) = v {
                if !v.is_finite() || (name == "max_start_delay" && v < 0.0) {
                    return Err(Error::InvalidParameter {
                        name: name.into(),
                        detail: format!(
                            "must be finite{} (s), got {v}",
                            if name == "deadline" { "" } else { " and >= 0" }
                        ),
                    });
                }
            }
        }
        if self.max_segments == 0 || self.max_segments > 64 {
            return Err(Error::InvalidParameter {
                name: "max_segments".into(),
                detail: format!("δ4 must be 1 to 64, got {}", self.max_segments),
            });
        }
        if !(self.detour_allowance > 0.0 && self.detour_allowance.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "detour_allowance".into(),
                detail: format!("must be a positive length (m), got {}", self.detour_allowance),
            });
        }
        if self.bisections == 0 || self.bisections > 60 {
            return Err(Error::InvalidParameter {
                name: "bisections".into(),
                detail: format!("δ5 must be 1 to 60, got {}", self.bisections),
            });
        }
        Ok(())
    }
}

/// One alternative of Fig. 4.12 or Section 4.4.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Strategy {
    /// The plan as it was.
    Original,
    /// OM1: wait at the start.
    DelayAtStart,
    /// Procedure TS: l_s split into `segments`, each from rest to rest, and
    /// optionally a wait at the start (OM2) or at l_s (OM3).
    SpeedReduction {
        /// i of step TS4.
        segments: usize,
        /// Where the wait (if any) is.
        wait: Wait,
    },
    /// Category (2): the path A2 -> C2 -> B2, optionally with a wait at the start.
    Detour {
        /// Mirror image of the construction (used when the paths meet).
        mirrored: bool,
    },
    /// Category (3), Procedure PM: the path through C2(Δd) with a start delay within Δk_allow.
    PathModification {
        /// On the mirrored construction.
        mirrored: bool,
    },
    /// Beyond the thesis: wait until the other robot has settled where it
    /// blocks the path, and pass its sphere by the via points of Section 4.2
    /// (Measure (2)).
    AroundSettled,
}

/// Where a [`Strategy::SpeedReduction`] waits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wait {
    /// Nowhere: pure speed reduction (OM4, OM5).
    None,
    /// At the start (OM2).
    Start,
    /// At l_s (OM3).
    CollisionStart,
}

impl Strategy {
    /// A stable name for files.
    pub fn name(&self) -> String {
        match self {
            Strategy::Original => "original".into(),
            Strategy::DelayAtStart => "delay_at_start".into(),
            Strategy::SpeedReduction { segments, wait } => format!(
                "speed_reduction_{segments}{}",
                match wait {
                    Wait::None => "",
                    Wait::Start => "_delay_at_start",
                    Wait::CollisionStart => "_wait_at_ls",
                }
            ),
            Strategy::Detour { mirrored } => {
                if *mirrored {
                    "detour_c2_mirrored".into()
                } else {
                    "detour_c2".into()
                }
            }
            Strategy::PathModification { mirrored } => {
                if *mirrored {
                    "path_modification_mirrored".into()
                } else {
                    "path_modification".into()
                }
            }
            Strategy::AroundSettled => "around_settled_robot".into(),
        }
    }
}

/// An alternative, planned and judged.
#[derive(Debug, Clone)]
pub struct Candidate {
    /// Which.
    pub strategy: Strategy,
    /// The new trajectory (base frame of the robot, with any wait at an
    /// intermediate point inserted as rest set points), or why there is none.
    pub outcome: std::result::Result<Planned, String>,
}

/// A planned alternative.
#[derive(Debug, Clone)]
pub struct Planned {
    /// The set points.
    pub trajectory: Trajectory,
    /// When it starts (s): the original start plus any start delay.
    pub start_time: f64,
    /// Start delay (s).
    pub start_delay: f64,
    /// Wait at an intermediate point (s) and the traveled length there (m).
    pub wait: Option<(f64, f64)>,
    /// Arrival (s).
    pub arrival: f64,
    /// The corner of a modified path (m, world), and its deviation from the original path (m).
    pub via: Option<(Vector3<f64>, f64)>,
    /// The collision verdict.
    pub assessment: Assessment,
    /// Whether the constraints of the rules (Δk_allow, deadline) hold.
    pub admissible: bool,
    /// Why not, if not.
    pub inadmissible: Option<String>,
}

/// What [`resolve`] found.
#[derive(Debug, Clone)]
pub struct Resolution {
    /// The case of the rules.
    pub case: Case,
    /// Whether the original plan conflicts.
    pub conflict: bool,
    /// The window the original motion runs into first (k_s T, k_e T, l_s, l_e), if any.
    pub window: Option<Window>,
    /// The thesis's OM1 delay from the window, k_e - k_1 (s): k_1 is the last
    /// instant the original curve is short of l_s.
    pub window_delay: Option<f64>,
    /// Every alternative tried, in order.
    pub candidates: Vec<Candidate>,
    /// Index of the chosen one (the earliest admissible arrival), if any.
    pub chosen: Option<usize>,
    /// Why nothing was chosen.
    pub reason: Option<String>,
    /// The category (2) construction, when path changes were tried.
    pub geometry: Option<DetourGeometry>,
}

impl Resolution {
    /// The chosen alternative.
    pub fn chosen(&self) -> Option<&Planned> {
        self.chosen.and_then(|i| self.candidates[i].outcome.as_ref().ok())
    }
}

/// The yielding robot: its model, base pose in the world, its original plan
/// (whose path, in the base frame, and options are reused for every new
/// plan), when that plan starts (s) and its sphere radius (m).
#[derive(Debug, Clone)]
pub struct Mover<'a, A: Arm + ?Sized> {
    /// The arm.
    pub arm: &'a A,
    /// Base pose (world).
    pub base: Pose,
    /// Its plan.
    pub original: &'a Trajectory,
    /// The options that plan was made with.
    pub options: PlanOptions,
    /// Start time (s).
    pub start_time: f64,
}

/// World-frame centres, traveled lengths and chord deviation of a trajectory.
#[derive(Debug, Clone)]
struct Sampled {
    centres: Vec<Vector3<f64>>,
    lengths: Vec<f64>,
    deviation: f64,
    /// Joint samples (for a whole-arm occupancy, [`Occupancy::assess_joints`]).
    q: Vec<Joints>,
    qd: Vec<Joints>,
    qdd: Vec<Joints>,
    jerk: Vec<Joints>,
}

fn sampled(base: &Pose, traj: &Trajectory) -> Result<Sampled> {
    let centres: Vec<Vector3<f64>> = traj.position.iter().map(|p| base.rotation * p + base.position).collect();
    let t = traj.period;
    // Eq. of the chord bound: the sampled hand accelerations and the largest
    // finite-difference jerk between them (rotation keeps norms).
    let jerk = traj.acceleration.windows(2).map(|w| (w[1] - w[0]).norm() / t).fold(0.0, f64::max);
    let deviation = chord_deviation_from_samples(t, &traj.acceleration, jerk)?;
    Ok(Sampled {
        centres,
        lengths: traj.length.clone(),
        deviation,
        q: traj.q.clone(),
        qd: traj.qd.clone(),
        qdd: traj.qdd.clone(),
        jerk: traj.jerk.clone(),
    })
}

/// `s` with `n` copies of sample `at` inserted after it.
fn with_rest<T: Clone>(v: &[T], at: usize, n: usize) -> Vec<T> {
    let mut out = Vec::with_capacity(v.len() + n);
    out.extend_from_slice(&v[..=at]);
    out.extend(std::iter::repeat_n(v[at].clone(), n));
    out.extend_from_slice(&v[at + 1..]);
    out
}

/// The trajectory with `n` rest set points inserted after set point `at`
/// (which must be at rest), re-verified.
fn insert_rest<A: Arm + ?Sized>(arm: &A, traj: &Trajectory, options: &PlanOptions, at: usize, n: usize) -> Trajectory {
    if n == 0 {
        return traj.clone();
    }
    let mut out = traj.clone();
    out.q = with_rest(&traj.q, at, n);
    out.qd = with_rest(&traj.qd, at, n);
    out.qdd = with_rest(&traj.qdd, at, n);
    out.jerk = with_rest(&traj.jerk, at, n);
    out.tau = with_rest(&traj.tau, at, n);
    out.lambda = with_rest(&traj.lambda, at, n);
    out.segment = with_rest(&traj.segment, at, n);
    out.length = with_rest(&traj.length, at, n);
    out.position = with_rest(&traj.position, at, n);
    out.euler = with_rest(&traj.euler, at, n);
    out.velocity = with_rest(&traj.velocity, at, n);
    out.omega = with_rest(&traj.omega, at, n);
    out.acceleration = with_rest(&traj.acceleration, at, n);
    out.omega_dot = with_rest(&traj.omega_dot, at, n);
    let mut phase = with_rest(&traj.phase, at, n);
    for p in &mut phase[at + 1..=at + n] {
        *p = Phase::Dwell;
    }
    out.phase = phase;
    let s = &mut out.summary;
    s.set_points = out.q.len();
    s.duration = (out.q.len() - 1) as f64 * out.period;
    s.break_points = s.break_points.iter().map(|&k| if k > at { k + n } else { k }).collect();
    let off_path: Vec<bool> = out.phase.iter().map(|p| *p == Phase::Relaxation).collect();
    let checks = plan::checks_for(options, &out.segments, off_path);
    s.verification = verify::verify(arm, &out.q, &checks);
    out
}

/// The last rest set point at the corner that starts segment `segment` (>= 1).
fn corner_rest(traj: &Trajectory, segment: usize) -> Option<usize> {
    (1..traj.len()).rev().find(|&k| traj.segment[k] == segment && traj.phase[k] == Phase::Dwell)
}

/// The waypoints (position, Euler angles; base frame) of `lines` with extra
/// collinear corners at the traveled lengths `at` (m, increasing, inside the
/// path), and the waypoint index of each cut (the segment that starts there);
/// a cut on an existing corner reuses it.
fn split_at(lines: &[StraightLine], at: &[f64]) -> (Vec<(Vector3<f64>, Vector3<f64>)>, Vec<usize>) {
    let mut out = vec![(lines[0].p0, lines[0].euler0)];
    let mut cut_index = Vec::with_capacity(at.len());
    let mut offset = 0.0;
    let mut cuts = at.iter().copied().peekable();
    for line in lines {
        let len = line.length();
        while let Some(&s) = cuts.peek() {
            if s >= offset + len - 1e-9 {
                break;
            }
            cuts.next();
            if s > offset + 1e-9 {
                let lam = (s - offset) / len;
                out.push((line.p0 + (line.p1 - line.p0) * lam, line.euler_at(lam)));
            }
            cut_index.push(out.len() - 1);
        }
        out.push((line.p1, line.euler1));
        offset += len;
        if cuts.peek().is_some_and(|&s| (s - offset).abs() <= 1e-9) {
            cuts.next();
            cut_index.push(out.len() - 1);
        }
    }
    (out, cut_index)
}

fn waypoints_of(lines: &[StraightLine]) -> Vec<(Vector3<f64>, Vector3<f64>)> {
    split_at(lines, &[]).0
}

/// Extra radius (m) of every geometric construction (C2, via points). The
/// constructions touch their enlarged sphere or cylinder exactly, and the
/// new plan's chord deviation, which the swept check adds, differs from the
/// original's that sized them by a fraction of this (about 0.1 mm at 10 ms).
const CONSTRUCTION_PAD: f64 = 1e-3;

/// A collision start length l_s (m) below which speed reduction on l_s and
/// a wait at l_s are not tried: a rest-to-rest segment shorter than 1 cm
/// buys no time, and the window's own padding is a few mm.
pub const L_S_ZERO: f64 = 0.01;

/// The longest wait searched (periods): 20,000, i.e. 200 s at 10 ms. Each
/// candidate wait is a full swept check, so the search is quadratic in it.
pub const MAX_WAIT_PERIODS: usize = 20_000;

/// Everything [`resolve`] reuses while it tries alternatives.
struct Context<'m, 'a, A: Arm + ?Sized> {
    mover: &'m Mover<'a, A>,
    occupancy: &'m dyn Occupancy,
    rules: &'m Rules,
    /// The options of every new plan: the original's, from its start joint
    /// vector, with a relaxation that ends at rest on the path.
    options: PlanOptions,
    period: f64,
    deadline: Option<f64>,
    /// The most periods of delay worth trying: beyond it the obstacle has settled.
    max_delay: usize,
}

impl<A: Arm + ?Sized> Context<'_, '_, A> {
    fn replan(&self, waypoints: &[(Vector3<f64>, Vector3<f64>)]) -> std::result::Result<Trajectory, String> {
        let orientation = self.mover.original.segments[0].orientation;
        let lines = path_through(waypoints, orientation).map_err(|e| e.to_string())?;
        plan::plan_path(self.mover.arm, &lines, &self.options).map_err(|e| e.to_string())
    }

    fn assess(&self, s: &Sampled, start: f64) -> Result<Assessment> {
        self.occupancy.assess_joints(
            &Motion { centres: &s.centres, lengths: &s.lengths, start, period: self.period, deviation: s.deviation },
            &JointMotion { q: &s.q, qd: &s.qd, qdd: &s.qdd, jerk: &s.jerk },
        )
    }

    /// The smallest number of periods of waiting — at the start (`rest_at`
    /// None) or after set point `rest_at` — that makes the motion clear.
    fn smallest_wait(
        &self,
        s: &Sampled,
        rest_at: Option<usize>,
    ) -> Result<std::result::Result<(usize, Assessment), Assessment>> {
        let mut last = None;
        for n in 0..=self.max_delay {
            let a = match rest_at {
                None => self.assess(s, self.mover.start_time + n as f64 * self.period)?,
                Some(at) => {
                    let shifted = Sampled {
                        centres: with_rest(&s.centres, at, n),
                        lengths: with_rest(&s.lengths, at, n),
                        deviation: s.deviation,
                        q: with_rest(&s.q, at, n),
                        qd: with_rest(&s.qd, at, n),
                        qdd: with_rest(&s.qdd, at, n),
                        jerk: with_rest(&s.jerk, at, n),
                    };
                    self.assess(&shifted, self.mover.start_time)?
                }
            };
            if a.clear {
                return Ok(Ok((n, a)));
            }
            last = Some(a);
        }
        Ok(Err(last.expect("at least one wait is tried")))
    }

    /// A planned alternative with its waits, judged against the rules.
    fn finish(
        &self,
        traj: Trajectory,
        start_periods: usize,
        rest: Option<(usize, usize)>,
        via: Option<(Vector3<f64>, f64)>,
        assessment: Assessment,
    ) -> Planned {
        let t = self.period;
        let (trajectory, wait) = match rest {
            Some((at, n)) if n > 0 => {
                let length = traj.length[at];
                (insert_rest(self.mover.arm, &traj, &self.options, at, n), Some((n as f64 * t, length)))
            }
            _ => (traj, None),
        };
        let start_delay = start_periods as f64 * t;
        let start_time = self.mover.start_time + start_delay;
        let arrival = start_time + trajectory.summary.duration;
        let mut problems = Vec::new();
        if !trajectory.summary.verification.passed() {
            problems
                .push(format!("the verifier found {} violations", trajectory.summary.verification.violations.len()));
        }
        if let Some(allow) = self.rules.max_start_delay {
            if start_delay > allow + 1e-9 {
                problems.push(format!(
                    "needs a start delay of {start_delay:.2} s, more than the allowed Δk_allow = {allow:.2} s"
                ));
            }
        }
        if let Some(deadline) = self.deadline {
            if arrival > deadline + 1e-9 {
                problems.push(format!("arrives at {arrival:.2} s, after the deadline {deadline:.2} s"));
            }
        }
        Planned {
            trajectory,
            start_time,
            start_delay,
            wait,
            arrival,
            via,
            assessment,
            admissible: problems.is_empty(),
            inadmissible: if problems.is_empty() { None } else { Some(problems.join("; ")) },
        }
    }

    /// The least wait of the given kind (none, at the start, or at the rest
    /// point `rest_at`) that makes `traj` clear, as a judged alternative.
    fn timed(
        &self,
        traj: &Trajectory,
        wait: Wait,
        rest_at: Option<usize>,
        via: Option<(Vector3<f64>, f64)>,
    ) -> Result<std::result::Result<Planned, String>> {
        let s = sampled(&self.mover.base, traj)?;
        let found = match wait {
            Wait::None => {
                let a = self.assess(&s, self.mover.start_time)?;
                if a.clear {
                    Ok((0, a))
                } else {
                    return Ok(Err(format!(
                        "still collides (margin {:.1} mm from {:.2} s)",
                        a.margin * 1e3,
                        a.first_contact.unwrap_or(f64::NAN)
                    )));
                }
            }
            Wait::Start => self.smallest_wait(&s, None)?,
            Wait::CollisionStart => match rest_at {
                Some(at) => self.smallest_wait(&s, Some(at))?,
                None => return Ok(Err("the plan has no rest point at l_s".into())),
            },
        };
        Ok(match found {
            Err(a) => Err(format!(
                "no wait of up to {:.2} s clears it: after the other robot has settled the margin is still {:.1} mm (from {:.2} s)",
                self.max_delay as f64 * self.period,
                a.margin * 1e3,
                a.first_contact.unwrap_or(f64::NAN)
            )),
            Ok((n, a)) => {
                let (start_periods, rest) = match wait {
                    Wait::CollisionStart => (0, rest_at.map(|at| (at, n))),
                    Wait::Start => (n, None),
                    Wait::None => (0, None),
                };
                Ok(self.finish(traj.clone(), start_periods, rest, via, a))
            }
        })
    }
}

/// Finds the alternatives `rules` admit for `mover` against `occupancy`,
/// verifies each and chooses the earliest admissible arrival (ties: the
/// smaller path deviation).
///
/// Returns a [`Resolution`] whether or not a solution exists: "no solution
/// under these constraints" is an answer, with [`Resolution::reason`] saying
/// what each alternative lacked.
///
/// # Errors
/// Invalid rules or geometry (not the absence of a solution).
pub fn resolve<A: Arm + Sync + ?Sized>(
    mover: &Mover<'_, A>,
    occupancy: &dyn Occupancy,
    rules: &Rules,
) -> Result<Resolution> {
    rules.validate()?;
    let original = mover.original;
    if original.is_empty() {
        return Err(Error::InvalidParameter { name: "original".into(), detail: "has no set points".into() });
    }
    let period = original.period;
    let case = rules.case();
    let original_arrival = mover.start_time + original.summary.duration;
    let deadline = rules.deadline.or(if rules.may_retime { None } else { Some(original_arrival) });
    if let Some(d) = rules.deadline {
        if d <= mover.start_time {
            return Err(Error::InvalidParameter {
                name: "deadline".into(),
                detail: format!("{d} s is not after the robot's start at {} s", mover.start_time),
            });
        }
    }
    let settle = occupancy.settles_at();
    // Waits are searched period by period up to the obstacle's settling
    // time, and never beyond MAX_WAIT_PERIODS (a typed "no wait of up to ..."
    // answer then, not an endless search).
    let max_delay =
        (((settle - mover.start_time) / period).ceil().max(0.0) + 2.0).min(MAX_WAIT_PERIODS as f64) as usize;
    let mut options = mover.options.clone();
    // The robot stands at its original start: keep its joint vector.
    options.start = Start::Joints(original.q[0]);
    if options.relaxation == plan::Relaxation::Printed {
        // Corners need a relaxation that ends at rest on the path.
        options.relaxation = plan::Relaxation::Stop;
    }
    let ctx = Context { mover, occupancy, rules, options, period, deadline, max_delay };

    let base_sampled = sampled(&mover.base, original)?;
    let first = ctx.assess(&base_sampled, mover.start_time)?;
    let mut candidates = vec![Candidate {
        strategy: Strategy::Original,
        outcome: Ok(ctx.finish(original.clone(), 0, None, None, first.clone())),
    }];
    if first.clear {
        // No conflict; the plan as it is must still meet the rules (a deadline).
        let original_ok = candidates[0].outcome.as_ref().is_ok_and(|p| p.admissible);
        let reason = candidates[0]
            .outcome
            .as_ref()
            .ok()
            .and_then(|p| p.inadmissible.clone())
            .map(|why| format!("no conflict, but the plan itself {why}"));
        return Ok(Resolution {
            case,
            conflict: false,
            window: None,
            window_delay: None,
            candidates,
            chosen: original_ok.then_some(0),
            reason,
            geometry: None,
        });
    }

    // The path in the world and the window the original curve meets first.
    let waypoints = waypoints_of(&original.segments);
    let world: Vec<Vector3<f64>> =
        waypoints.iter().map(|(p, _)| mover.base.rotation * p + mover.base.position).collect();
    let polyline = Polyline::new(dedup(&world))?;
    let windows = occupancy.windows(&polyline, period, base_sampled.deviation)?;
    let window = first_window(&windows, &base_sampled.lengths, mover.start_time, period);
    let total = *original.length.last().unwrap_or(&0.0);
    let (window_delay, l_stop) = match window {
        Some(w) => {
            // k_1: the last instant the original curve is short of l_s (the
            // box is closed, so reaching l_s at k_e would still touch it).
            let reach = base_sampled
                .lengths
                .iter()
                .position(|&s| s >= w.length_start)
                .unwrap_or(base_sampled.lengths.len() - 1);
            let t1 = mover.start_time + (reach as f64 - 1.0) * period;
            // Stop 1 mm short of l_s. Below L_S_ZERO the window starts at the
            // start of the path for practical purposes: l_s = 0 in Section 4.4.1.
            let stop = w.length_start - 1e-3;
            (
                Some((w.t_end - t1).max(0.0)),
                if w.length_start >= L_S_ZERO && stop < total - 1e-3 { Some(stop) } else { None },
            )
        }
        None => (None, None),
    };

    if case == Case::Four {
        let reason = "case 4: this robot may change neither its arrival time nor its path, so it cannot yield; the other robot must".to_string();
        return Ok(Resolution {
            case,
            conflict: true,
            window,
            window_delay,
            candidates,
            chosen: None,
            reason: Some(reason),
            geometry: None,
        });
    }

    // Time scheduling: in cases 1 and 2, and in case 3 when its deadline
    // leaves slack beyond the original arrival (judged against the deadline).
    // Against an obstacle that no longer moves, no timing can help.
    // The families of alternatives are independent: time scheduling, the
    // detour constructions of Section 4.4.2 (a thread per side) and the
    // detour around the settled robot run at once. Their order in the
    // result is fixed, whatever finishes first.
    let timing_family = || -> Result<Vec<Candidate>> {
        let mut out = Vec::new();
        let timing = rules.may_retime || rules.deadline.is_some_and(|d| d > original_arrival + 1e-9);
        if timing && settle <= mover.start_time {
            out.push(Candidate {
                strategy: Strategy::DelayAtStart,
                outcome: Err(format!(
                    "the other robot is at rest from {settle:.2} s, before this robot starts ({:.2} s): no timing avoids it, only a path change can",
                    mover.start_time
                )),
            });
        } else if timing {
            // OM1: the original plan, later.
            out.push(Candidate {
                strategy: Strategy::DelayAtStart,
                outcome: ctx.timed(original, Wait::Start, None, None)?,
            });
            // Procedure TS (and OM2, OM3): l_s in i segments, i = 1 .. δ4.
            match l_stop {
                None => out.push(Candidate {
                    strategy: Strategy::SpeedReduction { segments: 1, wait: Wait::None },
                    outcome: Err(match window {
                        Some(w) => format!(
                            "l_s = {:.1} mm, below {:.0} mm: the collision region begins at the start of the path, so only a delay at the start avoids it (Section 4.4.1)",
                            w.length_start * 1e3,
                            L_S_ZERO * 1e3
                        ),
                        None => "no collision window on the path".into(),
                    }),
                }),
                Some(stop) => {
                    // TS3-TS6: stop at the first i whose curve is clear; until
                    // then each i also gets the delays of OM2 and OM3.
                    for i in 1..=rules.max_segments {
                        let cuts: Vec<f64> = (1..=i).map(|j| stop * j as f64 / i as f64).collect();
                        let (waypoints, cut_index) = split_at(&original.segments, &cuts);
                        let plan = ctx.replan(&waypoints);
                        // The corner at l_s starts the segment of the last cut
                        // (corners of the original path before l_s count too).
                        let ls_segment = *cut_index.last().expect("one cut at least");
                        let mut cleared = false;
                        for wait in [Wait::None, Wait::Start, Wait::CollisionStart] {
                            if cleared {
                                break;
                            }
                            let strategy = Strategy::SpeedReduction { segments: i, wait };
                            let outcome = match &plan {
                                Err(e) => Err(format!("no plan: {e}")),
                                Ok(traj) => ctx.timed(traj, wait, corner_rest(traj, ls_segment), None)?,
                            };
                            cleared = wait == Wait::None && outcome.is_ok();
                            out.push(Candidate { strategy, outcome });
                        }
                        if cleared || plan.is_err() {
                            break;
                        }
                    }
                }
            }
        }

        Ok(out)
    };
    let path_family = || -> Result<(Vec<Candidate>, Option<DetourGeometry>)> {
        let mut out = Vec::new();
        if !rules.may_change_path {
            return Ok((out, None));
        }
        let geometry = match occupancy.path() {
            None => {
                out.push(Candidate {
                    strategy: Strategy::Detour { mirrored: false },
                    outcome: Err("the obstacle is given as collision windows without a path; a detour needs the other robot's path".into()),
                });
                None
            }
            Some(other) => modify_path(&ctx, other, &world, &base_sampled, window, &mut out)?,
        };
        Ok((out, geometry))
    };
    let settled_family = || -> Result<Vec<Candidate>> {
        if !rules.may_change_path || occupancy.path().is_none() {
            return Ok(Vec::new());
        }
        Ok(vec![Candidate { strategy: Strategy::AroundSettled, outcome: around_settled(&ctx, &world, &base_sampled)? }])
    };
    let (timed, paths, settled) = std::thread::scope(|scope| {
        let paths = scope.spawn(path_family);
        let settled = scope.spawn(settled_family);
        let timed = timing_family();
        let paths = paths.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
        let settled = settled.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
        (timed, paths, settled)
    });
    candidates.extend(timed?);
    let (found, geometry) = paths?;
    candidates.extend(found);
    candidates.extend(settled?);

    // The earliest admissible arrival; ties go to the smaller deviation.
    let mut chosen: Option<(usize, f64, f64)> = None;
    for (i, c) in candidates.iter().enumerate().skip(1) {
        if let Ok(p) = &c.outcome {
            if p.admissible && p.assessment.clear {
                let dev = p.via.map_or(0.0, |v| v.1);
                let better = match chosen {
                    None => true,
                    Some((_, a, d)) => p.arrival < a - 1e-9 || ((p.arrival - a).abs() <= 1e-9 && dev < d),
                };
                if better {
                    chosen = Some((i, p.arrival, dev));
                }
            }
        }
    }
    let reason = if chosen.is_none() {
        let lines: Vec<String> = candidates
            .iter()
            .skip(1)
            .map(|c| {
                format!(
                    "{}: {}",
                    c.strategy.name(),
                    match &c.outcome {
                        Err(e) => e.clone(),
                        Ok(p) => p.inadmissible.clone().unwrap_or_else(|| "not clear".into()),
                    }
                )
            })
            .collect();
        Some(format!("no solution under these constraints (case {}): {}", case.number(), lines.join("; ")))
    } else {
        None
    };
    Ok(Resolution {
        case,
        conflict: true,
        window,
        window_delay,
        candidates,
        chosen: chosen.map(|c| c.0),
        reason,
        geometry,
    })
}

fn dedup(points: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    let mut out: Vec<Vector3<f64>> = Vec::with_capacity(points.len());
    for p in points {
        if out.last().is_none_or(|q| (p - q).norm() > 1e-12) {
            out.push(*p);
        }
    }
    out
}

/// The window whose box the curve (lengths from `start`, period T) enters
/// first; else the earliest window.
fn first_window(windows: &[Window], lengths: &[f64], start: f64, period: f64) -> Option<Window> {
    let mut best: Option<(f64, Window)> = None;
    for w in windows {
        let hit = lengths
            .iter()
            .enumerate()
            .map(|(k, &s)| (start + k as f64 * period, s))
            .find(|&(t, s)| w.contains(t, s))
            .map(|(t, _)| t);
        if let Some(t) = hit {
            if best.is_none_or(|(bt, _)| t < bt) {
                best = Some((t, *w));
            }
        }
    }
    best.map(|b| b.1).or_else(|| windows.iter().copied().min_by(|a, b| a.t_start.total_cmp(&b.t_start)))
}

/// Section 4.4.2 categories (2) and (3) on the mover's segment that meets the
/// window (its first segment when there is none), against the obstacle's
/// segment nearest to it.
#[allow(clippy::too_many_arguments)]
fn modify_path<A: Arm + Sync + ?Sized>(
    ctx: &Context<'_, '_, A>,
    other: &Polyline,
    world: &[Vector3<f64>],
    base: &Sampled,
    window: Option<Window>,
    candidates: &mut Vec<Candidate>,
) -> Result<Option<DetourGeometry>> {
    let mover = ctx.mover;
    let lines = &mover.original.segments;
    // Which of the mover's segments to bend.
    let seg = window
        .and_then(|w| {
            let mut acc = 0.0;
            lines.iter().position(|l| {
                acc += l.length();
                w.length_start < acc
            })
        })
        .unwrap_or(0);
    let a2 = world[seg];
    let b2 = world[seg + 1];
    let verts = other.vertices();
    let (oi, _) = (0..verts.len().saturating_sub(1).max(1))
        .map(|i| {
            let (p0, p1) = if verts.len() == 1 { (verts[0], verts[0]) } else { (verts[i], verts[i + 1]) };
            (i, segment_closest(&p0, &p1, &a2, &b2).2)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    let (a1, b1) = if verts.len() == 1 { (verts[0], verts[0]) } else { (verts[oi], verts[oi + 1]) };
    // Eqs. (4.42)-(4.44) with r1 + r2 enlarged by both chord deviations and
    // the clearance, so that a path that keeps this distance passes the swept check.
    let radius = ctx.occupancy.detour_radius() + base.deviation + CONSTRUCTION_PAD;
    let meets = segment_closest(&a1, &b1, &a2, &b2).2 < 1e-9;
    let sides: &[f64] = if meets { &[1.0, -1.0] } else { &[1.0] };
    let inv = mover.base.rotation.transpose();
    let to_base = |p: &Vector3<f64>| inv * (p - mover.base.position);
    let line = &lines[seg];
    let through = |via: &Vector3<f64>, lambda_bar: f64| {
        let mut wps = waypoints_of(lines);
        wps.insert(seg + 1, (to_base(via), line.euler_at(lambda_bar)));
        wps
    };
    // Each side of the construction is independent: one thread each.
    let one_side = |side: f64| -> Result<(Vec<Candidate>, Option<DetourGeometry>)> {
        let strategy = Strategy::Detour { mirrored: side < 0.0 };
        let g = match detour_geometry(&a1, &b1, &a2, &b2, radius, side) {
            Ok(g) => g,
            Err(e) => return Ok((vec![Candidate { strategy, outcome: Err(e.to_string()) }], None)),
        };
        let plan = ctx.replan(&through(&g.c2, g.lambda_bar));
        let wait = if ctx.rules.may_retime || ctx.deadline.is_some() { Wait::Start } else { Wait::None };
        let outcome = match &plan {
            Err(e) => Err(format!("no plan through C2 = {:?} m: {e}", round3(&g.c2))),
            Ok(traj) => ctx.timed(traj, wait, None, Some((g.c2, g.d_act)))?,
        };
        let mut out = vec![Candidate { strategy, outcome }];
        // Procedure PM (category 3): the smallest Δd in (0, d_act] whose
        // required start delay is within Δk_allow (and the deadline).
        out.push(Candidate {
            strategy: Strategy::PathModification { mirrored: side < 0.0 },
            outcome: procedure_pm(ctx, &g, &through)?,
        });
        Ok((out, Some(g)))
    };
    let results: Vec<Result<(Vec<Candidate>, Option<DetourGeometry>)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = sides.iter().map(|&side| scope.spawn(move || one_side(side))).collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))).collect()
    });
    let mut best_geometry: Option<DetourGeometry> = None;
    for r in results {
        let (found, g) = r?;
        candidates.extend(found);
        if best_geometry.is_none() {
            best_geometry = g;
        }
    }
    Ok(best_geometry)
}

/// Via points of Section 4.2 around the obstacle's settled sphere, on the
/// mover's segment nearest to it, then the least start delay.
fn around_settled<A: Arm + ?Sized>(
    ctx: &Context<'_, '_, A>,
    world: &[Vector3<f64>],
    base: &Sampled,
) -> Result<std::result::Result<Planned, String>> {
    let Some(centre) = ctx.occupancy.settled_centre() else {
        return Ok(Err("the obstacle has no settled position".into()));
    };
    let lines = &ctx.mover.original.segments;
    let seg = (0..lines.len())
        .min_by(|&a, &b| {
            let da = point_segment(&centre, &world[a], &world[a + 1]).0;
            let db = point_segment(&centre, &world[b], &world[b + 1]).0;
            da.total_cmp(&db)
        })
        .unwrap_or(0);
    let problem = StationaryProblem {
        start: world[seg],
        end: world[seg + 1],
        centre,
        radius_sum: ctx.occupancy.detour_radius() + base.deviation + CONSTRUCTION_PAD,
        side: None,
    };
    let detour = match problem.detour(Measure::PathDeviation, ctx.rules.detour_allowance) {
        Ok(d) => d,
        Err(e) => return Ok(Err(format!("no detour around the settled sphere at {:?} m: {e}", round3(&centre)))),
    };
    if detour.crossing.is_none() {
        return Ok(Err("the path does not cross the settled robot's sphere; waiting alone decides".into()));
    }
    let inv = ctx.mover.base.rotation.transpose();
    let line = &lines[seg];
    let mut wps = waypoints_of(lines);
    let inner = &detour.points[1..detour.points.len() - 1];
    for (i, p) in inner.iter().enumerate() {
        // Orientation as on the original line at the point's projection.
        let lam = ((p - world[seg]).dot(&(world[seg + 1] - world[seg])) / (world[seg + 1] - world[seg]).norm_squared())
            .clamp(0.0, 1.0);
        wps.insert(seg + 1 + i, (inv * (p - ctx.mover.base.position), line.euler_at(lam)));
    }
    let deviation = inner.iter().map(|p| point_segment(p, &world[seg], &world[seg + 1]).0).fold(0.0, f64::max);
    match ctx.replan(&wps) {
        Err(e) => Ok(Err(format!("no plan around the settled sphere: {e}"))),
        Ok(traj) => {
            let wait = if ctx.rules.may_retime || ctx.deadline.is_some() { Wait::Start } else { Wait::None };
            ctx.timed(&traj, wait, None, Some((inner[inner.len() / 2], deviation)))
        }
    }
}

/// Waypoints of the path through a via point (world) with the Euler angles of the original line at lambda_bar.
type Through<'a> = dyn Fn(&Vector3<f64>, f64) -> Vec<(Vector3<f64>, Vector3<f64>)> + 'a;

fn round3(v: &Vector3<f64>) -> [f64; 3] {
    [(v.x * 1e3).round() / 1e3, (v.y * 1e3).round() / 1e3, (v.z * 1e3).round() / 1e3]
}

/// Procedure PM, steps PM1-PM7: bisection on Δd between C̄2 (Δd = 0) and C2
/// (Δd = d_act). A deviation is acceptable when its least start delay is within
/// Δk_allow and its arrival within the deadline; the best acceptable one found
/// in δ5 steps is kept (C2 itself needs no delay by construction, so the
/// search always has a fallback, which the verifier then confirms or not).
fn procedure_pm<A: Arm + ?Sized>(
    ctx: &Context<'_, '_, A>,
    g: &DetourGeometry,
    through: &Through<'_>,
) -> Result<std::result::Result<Planned, String>> {
    // Without Δk_allow any delay is allowed that keeps the deadline (case 3).
    let allow = ctx.rules.max_start_delay.unwrap_or(f64::INFINITY);
    let mut best: Option<Planned> = None;
    let mut last_failure = String::from("no deviation tried");
    // PM2: Δd(1) = d_act / 2.
    let mut delta_d = g.d_act / 2.0;
    for i in 1..=ctx.rules.bisections {
        let via = g.via(delta_d);
        // `None`: no plan at this deviation (out of reach, or off a joint
        // range); a larger one is no likelier to have one, so PM6 decreases it.
        let acceptable = match ctx.replan(&through(&via, g.lambda_bar)) {
            Err(e) => {
                last_failure = format!("Δd = {:.1} mm: no plan: {e}", delta_d * 1e3);
                None
            }
            Ok(traj) => match ctx.timed(&traj, Wait::Start, None, Some((via, delta_d)))? {
                Err(e) => {
                    last_failure = format!("Δd = {:.1} mm: {e}", delta_d * 1e3);
                    Some(false)
                }
                // PM4-PM5: the required delay against Δk_allow.
                Ok(p) => {
                    let ok = p.start_delay <= allow + 1e-9 && p.admissible;
                    if ok && best.as_ref().is_none_or(|b| delta_d < b.via.map_or(f64::INFINITY, |v| v.1)) {
                        best = Some(p);
                    } else if !ok {
                        last_failure = format!(
                            "Δd = {:.1} mm: {}",
                            delta_d * 1e3,
                            p.inadmissible.unwrap_or_else(|| format!("needs {:.2} s of delay", p.start_delay))
                        );
                    }
                    Some(ok)
                }
            },
        };
        // PM5 (increase the deviation) or PM6 (decrease it).
        let step = g.d_act / 2f64.powi(i as i32 + 1);
        delta_d = if acceptable.unwrap_or(true) { delta_d - step } else { delta_d + step };
    }
    Ok(best.ok_or_else(|| {
        format!(
            "Procedure PM found no deviation within Δk_allow in {} steps (last: {last_failure})",
            ctx.rules.bisections
        )
    }))
}
