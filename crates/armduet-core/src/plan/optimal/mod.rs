//! The shortest on-line trajectory: the fewest servo periods K and path
//! ratios 0 = lambda_0 <= lambda_1 <= ... <= lambda_K = 1, at rest before and
//! after, whose finite-difference velocities, accelerations and jerks (eqs.
//! 3.5-3.7), torques (eq. 3.21) and hand speeds stay within bounds.
//!
//! Method: sequential linear programming on the branch table. For a trial
//! K, each iteration linearises q(lambda_k) about the current iterate
//! (q and dq/dlambda from the `BranchTable` of the scan, no IK) and the
//! torques about the current state, and solves an LP that minimises the
//! largest bound violation t inside a trust region, with the banded
//! interior-point solver of `band_lp`; the true violation
//! is then recomputed on the table. K is feasible once the violation is
//! <= 0 (with a small margin for the table's error). The smallest feasible K
//! is searched from a lower estimate, each trial starting from the previous
//! one's profile. The final set points come from exact IK at the chosen
//! lambdas and are checked again exactly; if rounding in the table left a
//! bound broken there, the same iteration runs on exact IK until it holds.

// Index loops over set points read as the thesis's k; iterators would hide the stencils.
#![allow(clippy::needless_range_loop)]

use crate::limits::Joints;
use crate::plan::band_lp::{BandLp, BandOutcome, BandRow};
use crate::plan::differences::{Differences, REST_TAIL};
use crate::plan::search::{History, Oracle};
use crate::plan::table::BranchTable;
use crate::pose::rotation_angle_between;
use crate::robot::Arm;
use crate::verify::POSITION_NOISE;

mod k_search;
mod rows;
mod seed;
mod solve;

pub use seed::scurve_time;
use seed::{quintic, resample, resample_in_time};

/// Statistics of an optimal plan.
#[derive(Debug, Clone, PartialEq)]
pub struct OptimalStats {
    /// Every K tried and whether it was feasible.
    pub tried: Vec<(usize, bool)>,
    /// Linear programs solved.
    pub lp_solves: usize,
}

/// Relative margin kept from every bound while planning on the table: the
/// table's error in q (1e-14 rad, see [`BranchTable`]) changes a third
/// difference at T = 10 ms by ~1e-9 of the jerk bound; 1e-7 covers that
/// with room, and the exact check at the end decides.
const MARGIN: f64 = 1e-7;

/// Part of the verifier's position-noise allowance (2^n 1e-13 rad on an
/// n-th difference, see [`POSITION_NOISE`]) the planner uses: half, so that
/// the verifier keeps a margin. It matters only at the shortest periods,
/// where exact IK's own rounding reaches a visible fraction of JB T^3.
const NOISE_SHARE: f64 = 0.5;

/// Share of that allowance within which a sequence is accepted: the LP aims
/// at NOISE_SHARE, and the difference absorbs the rounding of the finite
/// differences (and the table's error) at the shortest periods, where it
/// would otherwise stall the iteration a hair above the bound. At T = 10 ms
/// it is 1e-8 of JB T^3; at T = 0.1 ms 2 %, still a quarter of the
/// allowance short of the verifier.
const ACCEPT_SHARE: f64 = 0.75;

/// Finite-difference stencils of eqs. (3.5)-(3.7) on q(k), q(k-1), ...
const STENCILS: [&[f64]; 3] = [&[1.0, -1.0], &[1.0, -2.0, 1.0], &[1.0, -3.0, 3.0, -1.0]];

/// Where q(lambda) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Source {
    /// The branch table (planning).
    Table,
    /// Exact IK along the branch (the final set points).
    Exact,
}

/// The planner of one segment.
pub(crate) struct Planner<'p, 'a, A: Arm + ?Sized> {
    o: &'p Oracle<'a, A>,
    table: &'p BranchTable,
    q0: Joints,
    /// The period planned for (the segment's, or a multiple of it on a coarse level).
    period: f64,
    /// Table intervals whose interpolation error estimate (rad) exceeds this
    /// are evaluated by exact IK (see [`Planner::new`]).
    exact_above: f64,
    /// Raw bounds |stencil . q| <= bound[order][joint] (rad), margins applied, per source.
    bound_table: [[f64; 6]; 3],
    bound_exact: [[f64; 6]; 3],
    /// The same with [`ACCEPT_SHARE`] of the noise allowance: a sequence is
    /// accepted within these (the LP aims at the bounds above).
    accept_table: [[f64; 6]; 3],
    accept_exact: [[f64; 6]; 3],
    lp: BandLp,
    active: Vec<bool>,
    stats: OptimalStats,
}

impl<A: Arm + ?Sized> std::fmt::Debug for Planner<'_, '_, A> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Planner").field("q0", &self.q0).field("stats", &self.stats).finish()
    }
}

/// A point of the search: lambdas, their joint vectors, and the violation.
#[derive(Debug, Clone)]
pub(crate) struct Iterate {
    pub(crate) lambdas: Vec<f64>,
    pub(crate) qs: Vec<Joints>,
    pub(crate) violation: f64,
    /// Every bound holds (within the acceptance bounds).
    pub(crate) feasible: bool,
}

impl<'p, 'a, A: Arm + ?Sized> Planner<'p, 'a, A> {
    pub(crate) fn new(o: &'p Oracle<'a, A>, table: &'p BranchTable, q0: Joints) -> Self {
        let mut p = Self {
            o,
            table,
            q0,
            period: o.period,
            exact_above: 0.0,
            bound_table: [[0.0; 6]; 3],
            bound_exact: [[0.0; 6]; 3],
            accept_table: [[0.0; 6]; 3],
            accept_exact: [[0.0; 6]; 3],
            lp: BandLp::default(),
            active: Vec::new(),
            stats: OptimalStats { tried: Vec::new(), lp_solves: 0 },
        };
        p.set_period(o.period);
        // The table may be off by at most 1/16 of what the segment's finest
        // bounds leave: the margin and the noise allowance of the third
        // difference, whose stencil weights add to 8 (a factor 2 to spare).
        let allowance = NOISE_SHARE * 8.0 * POSITION_NOISE;
        let jerk = o.limits.smoothness.jerk.min() * o.period.powi(3);
        p.exact_above = (MARGIN * jerk + allowance) / 16.0;
        p
    }

    /// Plans for period `t` from now on (coarse levels use multiples of the segment's).
    fn set_period(&mut self, t: f64) {
        let b = &self.o.limits.smoothness;
        let raw = |margin: f64, share: f64| -> [[f64; 6]; 3] {
            std::array::from_fn(|order| {
                let limits = [b.velocity, b.acceleration, b.jerk][order];
                let p = order as i32 + 1;
                std::array::from_fn(|i| limits[i] * t.powi(p) * (1.0 - margin) + share * 2f64.powi(p) * POSITION_NOISE)
            })
        };
        self.period = t;
        self.bound_table = raw(MARGIN, NOISE_SHARE);
        self.bound_exact = raw(0.0, NOISE_SHARE);
        self.accept_table = raw(MARGIN, ACCEPT_SHARE);
        self.accept_exact = raw(0.0, ACCEPT_SHARE);
    }

    pub(crate) fn into_stats(self) -> OptimalStats {
        self.stats
    }

    /// q(lambda) from the table, or from exact IK (near the table's value)
    /// where the table marks its interpolation as not accurate enough.
    fn q_table(&self, lambda: f64) -> Option<Joints> {
        let q = self.table.q(lambda);
        if self.table.error_at(lambda) > self.exact_above {
            self.o.ik.q_at(lambda.clamp(0.0, 1.0), &q).ok()
        } else {
            Some(q)
        }
    }

    /// dq/dlambda from the table (or from J^-1 tangent where it marks exact IK).
    fn slope(&self, lambda: f64) -> Joints {
        self.slope_with(lambda, None)
    }

    /// [`Planner::slope`], given the exact q at `lambda` when the caller has
    /// it: where the table marks exact IK, [`Planner::q_table`] made the
    /// same IK call (same lambda, same reference, the table's q, so the same
    /// bits), and an iterate on the table holds its answer.
    fn slope_with(&self, lambda: f64, exact_q: Option<&Joints>) -> Joints {
        let (q, dq) = self.table.q_dq(lambda);
        if self.table.error_at(lambda) > self.exact_above {
            let q = match exact_q {
                Some(q) => Ok(*q),
                None => self.o.ik.q_at(lambda.clamp(0.0, 1.0), &q),
            };
            if let Ok(q) = q {
                if let Ok(d) = self.o.ik.dq_dlambda(lambda, &q) {
                    return d;
                }
            }
        }
        dq
    }

    /// The joint vectors of a lambda sequence.
    fn joint_path(&self, lambdas: &[f64], source: Source) -> Option<Vec<Joints>> {
        match source {
            Source::Table => lambdas.iter().map(|&l| self.q_table(l)).collect(),
            Source::Exact => {
                let mut out = Vec::with_capacity(lambdas.len());
                let mut reference = self.q0;
                for &l in lambdas {
                    let q = self.o.ik.q_at(l.clamp(0.0, 1.0), &reference).ok()?;
                    reference = q;
                    out.push(q);
                }
                Some(out)
            }
        }
    }

    fn evaluate(&self, lambdas: Vec<f64>, source: Source) -> Option<Iterate> {
        let qs = self.joint_path(&lambdas, source)?;
        let (violation, feasible) = self.violation(&qs, &lambdas, source);
        Some(Iterate { lambdas, qs, violation, feasible })
    }

    /// The minimum-time plan. `estimate` is an estimate of K (periods, at
    /// the segment's period); no K above `max_periods` is tried.
    ///
    /// Coarse to fine: the problem is first solved at period 2^L T (about
    /// [`COARSE_PERIODS`] periods), where the LPs are small and the quintic
    /// seed's poor first linearisation is cheap to correct; each finer level
    /// starts from the coarser profile (same shape in time) and its duration,
    /// so that its first trial is nearly feasible and close to the optimal K.
    pub(crate) fn plan(&mut self, estimate: f64, max_periods: usize) -> Option<(Vec<f64>, Vec<Joints>)> {
        let t_final = self.o.period;
        // The phase-plane seed (velocity and acceleration bounds only) gives the
        // shape and a duration; the quintic and the S-curve estimate stand in
        // where it has none.
        let (grid, times) = self.phase_plane_seed();
        let seed_duration = *times.last().expect("grid");
        let seeded = seed_duration.is_finite() && seed_duration > 0.0;
        // The seed's lambda at time t (piecewise linear between its grid points).
        let seed_at = |t: f64| -> f64 {
            let g = times.partition_point(|&x| x <= t).clamp(1, grid.len() - 1);
            let f = ((t - times[g - 1]) / (times[g] - times[g - 1])).clamp(0.0, 1.0);
            grid[g - 1] + f * (grid[g] - grid[g - 1])
        };
        let estimate = if seeded { seed_duration / t_final } else { estimate };
        let mut levels = 0u32;
        while levels < 8
            && estimate / f64::from(2u32 << levels) >= COARSE_PERIODS as f64
            && std::env::var("ARMDUET_NO_LEVELS").is_err()
        {
            levels += 1;
        }
        let mut profile: Vec<f64> = Vec::new();
        let mut duration = estimate * t_final;
        let mut best = None;
        for level in (0..=levels).rev() {
            let factor = f64::from(1u32 << level);
            self.set_period(t_final * factor);
            let max_k = (max_periods / (1usize << level)).max(2);
            let first = if level == levels {
                // The coarsest level starts from the best of the seed, a
                // quintic rest-to-rest shape at the seed's duration, and
                // blends of the two: the seed is time-optimal without jerk
                // (its acceleration jumps where a bound starts or stops
                // binding), the quintic smooth but slow where the path is
                // easy; a blend keeps most of the seed's shape with less of
                // its jerk, and the SLP from the least violation needs the
                // fewest LPs. Each candidate costs one pass over the table.
                let k = ((duration / self.period).round() as usize).clamp(2, max_k);
                let quintic = quintic(k);
                if seeded {
                    let sampled: Vec<f64> = (0..=k)
                        .map(|i| if i == k { 1.0 } else { seed_at(seed_duration * i as f64 / k as f64) })
                        .collect();
                    let mut chosen: Option<Iterate> = None;
                    for w in SEED_BLENDS {
                        let blend: Vec<f64> = sampled.iter().zip(&quintic).map(|(s, q)| s + w * (q - s)).collect();
                        if let Some(it) = self.evaluate(blend, Source::Table) {
                            if it.violation < chosen.as_ref().map_or(f64::INFINITY, |c| c.violation) {
                                chosen = Some(it);
                            }
                        }
                    }
                    match chosen {
                        Some(it) => it,
                        None => self.evaluate(quintic, Source::Table)?,
                    }
                } else {
                    self.evaluate(quintic, Source::Table)?
                }
            } else {
                // A motion of K periods spans (K + 2) T (see `resample`). The first
                // trial is one period shorter than the coarser level's duration: the
                // search then needs that trial and one more whether or not it holds.
                let k = (((duration / self.period).round() as usize).saturating_sub(3)).clamp(2, max_k);
                self.restart(&profile, k)?
            };
            let it = self.search_k(first, max_k)?;
            duration = (it.lambdas.len() + 1) as f64 * self.period;
            profile = it.lambdas.clone();
            best = Some(it);
        }
        let best = best?;
        // Exact IK at the chosen lambdas, checked exactly; where the table's
        // rounding left a bound broken, iterate on exact IK, then one more period.
        let mut lambdas = best.lambdas;
        for _ in 0..4 {
            let exact = self.evaluate(lambdas.clone(), Source::Exact)?;
            if exact.feasible {
                return Some((exact.lambdas, exact.qs));
            }
            let polished = self.solve_k(exact, Source::Exact);
            if polished.feasible {
                return Some((polished.lambdas, polished.qs));
            }
            let k_total = polished.lambdas.len() - 1;
            if k_total + 1 > max_periods {
                return None;
            }
            let it = self.try_k(&polished.lambdas, k_total + 1)?;
            lambdas = it.lambdas;
        }
        None
    }
}

/// Consecutive numerically failed LPs after which [`Planner::solve_k`] gives up on a K.
const MAX_LP_FAILURES: u32 = 2;

/// Weights of the quintic in the blends of the phase-plane seed and the
/// quintic that the coarsest level of [`Planner::plan`] tries (0: the
/// seed, 1: the quintic); the least violation is taken, the seed first
/// among equals.
const SEED_BLENDS: [f64; 5] = [0.0, 0.25, 0.5, 0.75, 1.0];

/// Periods of the coarsest level of [`Planner::plan`].
const COARSE_PERIODS: usize = 24;
