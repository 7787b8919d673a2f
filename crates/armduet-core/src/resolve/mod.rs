//! Conflict resolution (thesis Sections 2.5, 4.3.2 and 4.4): given the
//! yielding robot's planned move and what it must avoid, change its timing
//! or its path so that it finishes safely and soon.
//!
//! The yielding robot (the thesis's robot 2) has [`Rules`]: whether its
//! arrival time may move and whether its path may change; together they give
//! the case of Section 2.5 ([`Case`]). [`resolve`] builds every alternative
//! the case admits, verifies each, and keeps the earliest arrival:
//!
//! - [`timing`]: time scheduling on the same path (case 1; case 2 category
//!   (1)), the curve families of Fig. 4.12 — a delay at the start (OM1), a
//!   stop at the collision start length l_s with a wait there (OM3), and
//!   speed reduction by Procedure TS (OM4/OM5), alone or with a delay at the
//!   start (OM2) or at l_s (OM3);
//! - [`path`]: path modification (cases 2 and 3), the detour via C2 of
//!   eqs. (4.36)-(4.46) (category (2)) and Procedure PM's bisection on the
//!   deviation Δd subject to an allowed start delay Δk_allow (category (3));
//! - [`settled`]: beyond the thesis, when another robot comes to rest where
//!   it blocks the path, a wait for it and via points around its settled
//!   sphere (Section 4.2's construction, Measure (2)).
//!
//! Every alternative is judged against every obstacle ([`Obstacles`]) by the
//! [`Occupancy`] test: for a robot, the swept check between servo instants
//! with chord-deviation bounds for both robots and a required clearance (of
//! the wrist spheres, [`MovingRobot`], or, beyond the thesis, of the whole
//! arms, tools and fixed obstacles, [`WholeArmOccupancy`]); for windows given
//! directly (Section 6.4's assumed box), step TS4 at every
//! servo instant. Every trajectory returned has passed the planner's
//! independent verifier.
//!
//! [`cell`] coordinates three to eight robots with tasks of several moves:
//! each robot in a priority order is resolved against all before it.
//!
//! Times are absolute seconds on the workcell's clock; delays are whole servo
//! periods, because set points are.

pub mod arm_occupancy;
mod beat;
pub mod cell;
mod context;
mod moving;
mod obstacles;
pub mod occupancy;
pub mod outcome;
pub mod path;
pub mod rules;
mod sampled;
pub mod settled;
pub mod timing;
mod waits;
mod windows;

pub use arm_occupancy::{arm_samples, joint_bounds, CellArm, JointSamples, WholeArmOccupancy};
pub use context::{PlanCache, Span, MAX_WAIT_PERIODS};
pub use occupancy::{
    next_wait, Assessment, AssumedWindows, JointMotion, Motion, MovingRobot, Obstacles, Occupancy, Scan, Window,
};
pub use outcome::{Alternative, Limit, Outcome, Planned, PmLack, PmStep, Rejection};
pub use path::{detour_geometry, segment_closest, DetourGeometry};
pub use rules::{Case, Rules, Strategy, Wait};
pub use timing::L_S_ZERO;

use context::{sampled, Context};
use timing::Conflict;

use crate::error::Result;
use crate::plan::{PlanOptions, Trajectory};
use crate::prelude::{Arm, Pose};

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
    /// Every alternative tried, in order; the first is the original plan.
    pub candidates: Vec<Alternative>,
    /// Index of the chosen one (the earliest admissible arrival), if any.
    pub chosen: Option<usize>,
    /// The category (2) construction, when path changes were tried.
    pub geometry: Option<DetourGeometry>,
    /// The obstacle the original motion comes closest to (index in the obstacles).
    pub blocking: usize,
}

impl Resolution {
    /// The chosen alternative.
    pub fn chosen(&self) -> Option<&Planned> {
        self.chosen.and_then(|i| self.candidates[i].planned())
    }

    /// Why nothing was chosen (None when something was).
    pub fn reason(&self) -> Option<String> {
        if self.chosen.is_some() {
            return None;
        }
        if !self.conflict {
            let why = self.candidates.first().and_then(|c| c.planned()).and_then(Planned::inadmissible)?;
            return Some(format!("no conflict, but the plan itself {why}"));
        }
        if self.case == Case::Four {
            return Some("case 4: this robot may change neither its arrival time nor its path, so it cannot yield; the other robot must".into());
        }
        let lines: Vec<String> = self
            .candidates
            .iter()
            .skip(1)
            .map(|c| {
                let why = match &c.outcome {
                    Outcome::Rejected(r) => r.to_string(),
                    Outcome::Planned(p) => p.inadmissible().unwrap_or_else(|| "not clear".into()),
                };
                format!("{}: {why}", c.strategy.name())
            })
            .collect();
        Some(format!("no solution under these constraints (case {}): {}", self.case.number(), lines.join("; ")))
    }
}

/// The yielding robot: its model, base pose in the world, its original plan
/// (whose path, in the base frame, and options are reused for every new
/// plan) and when that plan starts (s).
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
    let parts = [occupancy];
    resolve_among(mover, Obstacles::new(&parts)?, rules, Span::default(), None)
}

/// [`resolve`] against several obstacles at once, with the mover judged on
/// `span` and its new plans kept in (and taken from) `cache`.
///
/// # Errors
/// As [`resolve`].
pub fn resolve_among<A: Arm + Sync + ?Sized>(
    mover: &Mover<'_, A>,
    obstacles: Obstacles<'_>,
    rules: &Rules,
    span: Span,
    cache: Option<&PlanCache>,
) -> Result<Resolution> {
    resolve_pruned(mover, obstacles, rules, span, cache, false)
}

/// [`resolve_among`], and with `prune` Procedure TS's splits are skipped
/// once none of them can be chosen: the same choice, with fewer
/// alternatives listed (for cells of three robots or more, whose outputs
/// need not list every alternative; two-robot outputs list them all).
///
/// # Errors
/// As [`resolve`].
pub(crate) fn resolve_pruned<A: Arm + Sync + ?Sized>(
    mover: &Mover<'_, A>,
    obstacles: Obstacles<'_>,
    rules: &Rules,
    span: Span,
    cache: Option<&PlanCache>,
    prune: bool,
) -> Result<Resolution> {
    let mut ctx = Context::new(mover, obstacles, rules, span, cache)?;
    ctx.prune = prune;
    let case = rules.case();
    let base = sampled(&mover.base, mover.original)?;
    let (first, blocking) = ctx.obstacles.assess(&ctx.motion(&base, mover.start_time))?;
    let clear = first.clear;
    let original = ctx.finish(mover.original.clone(), 0, None, None, first);
    let mut candidates = vec![Alternative { strategy: Strategy::Original, outcome: Outcome::Planned(original) }];
    let mut resolution = Resolution {
        case,
        conflict: !clear,
        window: None,
        window_delay: None,
        candidates: vec![],
        chosen: None,
        geometry: None,
        blocking,
    };
    if clear {
        // No conflict; the plan as it is must still meet the rules (a deadline).
        resolution.chosen = candidates[0].planned().is_some_and(Planned::admissible).then_some(0);
        resolution.candidates = candidates;
        return Ok(resolution);
    }
    let conflict = Conflict::of(&ctx, &base, blocking)?;
    resolution.window = conflict.window.map(|w| w.1);
    resolution.window_delay = conflict.window_delay;
    if case == Case::Four {
        resolution.candidates = candidates;
        return Ok(resolution);
    }
    // The families of alternatives are independent: time scheduling, the
    // detour constructions of Section 4.4.2 (a thread per side) and the
    // detour around the settled robot run at once. Their order in the
    // result is fixed, whatever finishes first.
    // Without path changes both geometric families are empty at once: no
    // thread is worth starting for them.
    let (timed, paths, settled) = if rules.may_change_path {
        std::thread::scope(|scope| {
            let paths = scope.spawn(|| path::family(&ctx, &conflict, &base));
            let settled = scope.spawn(|| settled::family(&ctx, &conflict, &base));
            let timed = timing::family(&ctx, &conflict);
            (timed, joined(paths), joined(settled))
        })
    } else {
        (timing::family(&ctx, &conflict), path::family(&ctx, &conflict, &base), settled::family(&ctx, &conflict, &base))
    };
    candidates.extend(timed?);
    let (found, geometry) = paths?;
    candidates.extend(found);
    candidates.extend(settled?);
    resolution.chosen = choose(&candidates);
    resolution.candidates = candidates;
    resolution.geometry = geometry;
    Ok(resolution)
}

fn joined<T>(handle: std::thread::ScopedJoinHandle<'_, T>) -> T {
    handle.join().unwrap_or_else(|p| std::panic::resume_unwind(p))
}

/// The earliest admissible clear arrival among the alternatives after the
/// original; ties go to the smaller deviation.
fn choose(candidates: &[Alternative]) -> Option<usize> {
    let mut chosen: Option<(usize, f64, f64)> = None;
    for (i, p) in candidates.iter().enumerate().skip(1).filter_map(|(i, c)| c.planned().map(|p| (i, p))) {
        if p.admissible() && p.assessment.clear {
            let dev = p.deviation();
            let better = match chosen {
                None => true,
                Some((_, a, d)) => p.arrival < a - 1e-9 || ((p.arrival - a).abs() <= 1e-9 && dev < d),
            };
            if better {
                chosen = Some((i, p.arrival, dev));
            }
        }
    }
    chosen.map(|c| c.0)
}
