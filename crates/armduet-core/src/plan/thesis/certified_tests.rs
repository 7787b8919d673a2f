//! The certified bisection decisions against the exact oracle, side by side.

use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::{plan_from, Tuning};
use crate::limits::Joints;
use crate::path::line::{Orientation, StraightLine};
use crate::plan::search::{at_rest, Certify, Oracle, PlanLimits, SearchStats};
use crate::puma560::Puma560;
use crate::robot::{Arm, Configuration};

/// Runs Chapter 3's whole procedure on `line` with the exact oracle and with
/// the audited certified one; asserts the same plan (every lambda and q bit
/// for bit, the same candidates) and returns the audited run's counts and
/// the exact run's IK calls.
fn both_ways(puma: &Puma560, line: &StraightLine, config: Configuration, period: f64) -> (SearchStats, u64) {
    let limits = PlanLimits::thesis();
    let reversed = line.reversed();
    let Ok(q0) = puma.ik_branch(&line.pose_at(0.0), config, None) else { return (SearchStats::default(), 0) };
    let Ok(q1) = puma.ik_branch(&line.pose_at(1.0), config, Some(&q0.q)) else {
        return (SearchStats::default(), 0);
    };
    let run = |mode: Certify| {
        let mut o = Oracle::new(puma, line, config, period, &limits);
        let mut back = Oracle::new(puma, &reversed, config, period, &limits);
        o.certify = mode;
        back.certify = mode;
        let plan = plan_from(&o, &back, &Tuning::default(), 0.0, at_rest(q0.q), true, q1.q);
        let (a, b) = (o.stats.get(), back.stats.get());
        let stats = SearchStats {
            exact_ik: a.exact_ik + b.exact_ik,
            certified: a.certified + b.certified,
            uncertified_points: a.uncertified_points + b.uncertified_points,
            mismatches: a.mismatches + b.mismatches,
            redone: a.redone + b.redone,
        };
        (plan, stats)
    };
    let (exact, exact_stats) = run(Certify::Off);
    let (audited, stats) = run(Certify::Audit);
    let (fast, fast_stats) = run(Certify::On);
    assert_eq!(exact, audited, "audited certified plan differs on {line:?}");
    assert_eq!(exact, fast, "certified plan differs on {line:?}");
    println!("  certified run: {fast_stats:?}");
    (SearchStats { exact_ik: fast_stats.exact_ik, ..stats }, exact_stats.exact_ik)
}

#[test]
fn certified_plan_matches_exact_on_the_thesis_line() {
    let puma = Puma560::new();
    let line = crate::reference::thesis_line();
    for period in [0.01, 0.02] {
        let (stats, exact_ik) = both_ways(&puma, &line, Configuration::new(1, 1, 1), period);
        println!("thesis line, T = {period}: {stats:?}, exact search {exact_ik} IK calls");
        assert_eq!(stats.mismatches, 0);
        // The point of it: at 10 ms most steps need no IK (4,838 exact calls
        // against 20,425 when this was written; docs/investigations.md); at
        // 20 ms the steps are longer and fewer brackets close.
        let ceiling = if period < 0.015 { exact_ik / 2 } else { exact_ik };
        assert!(stats.exact_ik < ceiling, "{stats:?} against {exact_ik}");
    }
}

/// Seeded random lines drawn as in `tests/plan_reference.rs` (torque off: the
/// oracle is a box). `ARMDUET_CERTIFIED_LINES` sets the number (default 12).
#[test]
fn certified_decisions_match_exact() {
    let lines: usize = std::env::var("ARMDUET_CERTIFIED_LINES").ok().and_then(|s| s.parse().ok()).unwrap_or(12);
    let puma = Puma560::new();
    let mut rng = ChaCha8Rng::seed_from_u64(1212);
    let mut total = SearchStats::default();
    let mut exact_total = 0;
    let r = *puma.joint_ranges();
    for _ in 0..lines {
        let q = Joints::from_fn(|i, _| rng.random_range(r.min[i]..r.max[i]));
        let start = puma.fk(&q);
        let e0 = start.euler();
        let dir = Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
            .normalize();
        let p1 = start.position + dir * rng.random_range(0.05..0.4);
        let e1 =
            e0 + Vector3::new(rng.random_range(-0.7..0.7), rng.random_range(-0.3..0.3), rng.random_range(-0.7..0.7));
        let e1 = Vector3::new(e1.x, e1.y.clamp(-1.5, 1.5), e1.z);
        let orientation = if rng.random_bool(0.8) { Orientation::Euler } else { Orientation::Slerp };
        let period = rng.random_range(0.008..0.03);
        let line = StraightLine::new(start.position, e0, p1, e1, orientation).unwrap();
        let (s, e) = both_ways(&puma, &line, puma.configuration(&q), period);
        total.exact_ik += s.exact_ik;
        total.certified += s.certified;
        total.mismatches += s.mismatches;
        total.redone += s.redone;
        total.uncertified_points += s.uncertified_points;
        exact_total += e;
    }
    println!("{lines} random lines: {total:?}, exact search {exact_total} IK calls");
    assert_eq!(total.mismatches, 0, "{total:?}");
    // Hundreds of certified bisection decisions at the least.
    assert!(total.certified > 300, "{total:?}");
}
