//! The optimal planner against a committed reference of its earlier
//! durations: a faster planner must never plan a longer trajectory.
//!
//! `tests/data/plan_reference.csv` holds 2,000 seeded random PUMA 560 lines
//! and periods (8-30 ms, one case in five with torque bounds and a payload)
//! and the number of periods the optimal planner of commit 8e55b19 (sequential
//! linear programming) needed for each, or the kind of error it refused
//! with. The file was written once by `write_reference` below (see its
//! header for the command) and is not edited by hand.
//!
//! `optimal_is_never_longer_than_the_reference` replans the cases with the
//! current planner: every plan must pass the independent verifier and take
//! no more periods than the reference; a case the reference refused as
//! infeasible may now have a verified plan (counted); path and reachability
//! refusals come from the branch scan and must stay the same.
//!
//! Sizes: `ARMDUET_PLAN_REFERENCE_CASES` (default 200, every tenth case;
//! 2000 runs them all). `ARMDUET_PLAN_SWEEP_CASES` (default 0) runs that many
//! fresh random lines (another seed) and prints the compute-time
//! distribution (median, 99th percentile, maximum); BENCHMARKS.md records the
//! 10,000-line run.

use std::fmt::Write as _;
use std::path::PathBuf;

use armduet_core::error::Error;
use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine};
use armduet_core::prelude::*;
use armduet_core::verify::{LINE_TOLERANCE, ORIENTATION_TOLERANCE};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Cases in the reference file.
const REFERENCE_CASES: usize = 2000;
/// Seed of the reference cases.
const REFERENCE_SEED: u64 = 12;
/// Seed of the timing sweep (different lines from the reference).
const SWEEP_SEED: u64 = 1012;

fn reference_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/plan_reference.csv")
}

fn env_count(name: &str, default: usize) -> usize {
    std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

/// One planning request: a line, a period, and the torque setting.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Case {
    p0: Vector3<f64>,
    e0: Vector3<f64>,
    p1: Vector3<f64>,
    e1: Vector3<f64>,
    period: f64,
    torque: bool,
    payload_kg: f64,
}

impl Case {
    fn line(&self) -> StraightLine {
        StraightLine::new(self.p0, self.e0, self.p1, self.e1, Orientation::Euler).expect("finite")
    }

    fn options(&self) -> PlanOptions {
        let mut o = PlanOptions::thesis(self.period, Method::Optimal);
        o.limits.torque = self.torque;
        // A point mass 5 cm beyond the flange along its axis.
        o.limits.payload = Payload::point(self.payload_kg, Vector3::new(0.0, 0.0, 0.05));
        o
    }
}

/// Rounds to `digits` decimals, so that the file holds the case exactly
/// (the reference was computed on the rounded numbers).
fn round(v: f64, digits: i32) -> f64 {
    let s = 10f64.powi(digits);
    (v * s).round() / s
}

/// A random line the arm can start, drawn as in `tests/plan.rs`: a random
/// in-range q gives the start pose; the end is 5-40 cm away with up to 40 deg
/// of extra Euler rotation. Period 8-30 ms; one case in five with torque
/// bounds and a payload of 0-2.5 kg. Positions rounded to 1 um, angles to 1
/// urad, the period to 10 us.
fn draw_case(rng: &mut ChaCha8Rng, puma: &Puma560, n: usize) -> Case {
    let r = puma.joint_ranges();
    let q = Joints::from_fn(|i, _| rng.random_range(r.min[i]..r.max[i]));
    let start = puma.fk(&q);
    let e0 = start.euler();
    let dir =
        Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize();
    let p1 = start.position + dir * rng.random_range(0.05..0.4);
    let e1 = e0 + Vector3::new(rng.random_range(-0.7..0.7), rng.random_range(-0.3..0.3), rng.random_range(-0.7..0.7));
    let e1 = Vector3::new(e1.x, e1.y.clamp(-1.5, 1.5), e1.z);
    let period = rng.random_range(0.008..0.03);
    let payload: f64 = rng.random_range(0.0..2.5);
    let torque = n % 5 == 0;
    let r6 = |v: Vector3<f64>| v.map(|x| round(x, 6));
    Case {
        p0: r6(start.position),
        e0: r6(e0),
        p1: r6(p1),
        e1: r6(e1),
        period: round(period, 5),
        torque,
        payload_kg: if torque { round(payload, 3) } else { 0.0 },
    }
}

/// The name of an error kind in the file.
fn kind(e: &Error) -> &'static str {
    match e {
        Error::Infeasible { .. } => "Infeasible",
        Error::Path { .. } => "Path",
        Error::Unreachable { .. } => "Unreachable",
        Error::NoSolution { .. } => "NoSolution",
        Error::InvalidParameter { .. } => "InvalidParameter",
        Error::Singular { .. } => "Singular",
        _ => "Other",
    }
}

const HEADER_COLUMNS: &str =
    "case,p0x,p0y,p0z,e0a,e0b,e0c,p1x,p1y,p1z,e1a,e1b,e1c,period,torque,payload_kg,outcome,periods,verified,compute_ms";

/// A reference row: the case, and what the reference planner did.
#[derive(Debug, Clone)]
struct Row {
    case: Case,
    /// "planned" or an error kind.
    outcome: String,
    /// Periods K of the plan (set points - 1).
    periods: Option<usize>,
    verified: bool,
}

fn parse_reference() -> Vec<Row> {
    let text = std::fs::read_to_string(reference_path()).expect("tests/data/plan_reference.csv is committed");
    let mut rows = Vec::new();
    for line in text.lines().filter(|l| !l.starts_with('#') && !l.starts_with("case,")) {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 20, "{line}");
        let x = |i: usize| -> f64 { f[i].parse().unwrap_or_else(|_| panic!("column {i} of {line}")) };
        let v = |i: usize| Vector3::new(x(i), x(i + 1), x(i + 2));
        rows.push(Row {
            case: Case {
                p0: v(1),
                e0: v(4),
                p1: v(7),
                e1: v(10),
                period: x(13),
                torque: f[14] == "1",
                payload_kg: x(15),
            },
            outcome: f[16].to_string(),
            periods: f[17].parse().ok(),
            verified: f[18] == "1",
        });
    }
    rows
}

/// One line's outcome: "planned" or the error's kind, the periods K (None: refused), verified, compute time (ms).
type Outcome = (String, Option<usize>, bool, f64);

/// Writes the reference file with the planner of this commit. Run by hand,
/// once (about half an hour on two cores):
/// `cargo test --release -p armduet-core --test plan_reference -- --ignored write_reference`
#[test]
#[ignore = "writes tests/data/plan_reference.csv; run by hand"]
fn write_reference() {
    let puma = Puma560::new();
    let mut rng = ChaCha8Rng::seed_from_u64(REFERENCE_SEED);
    let cases: Vec<Case> = (0..REFERENCE_CASES).map(|n| draw_case(&mut rng, &puma, n)).collect();
    let workers = std::thread::available_parallelism().map_or(1, |n| n.get()).min(2);
    let results: Vec<Outcome> = std::thread::scope(|scope| {
        let handles: Vec<_> = (0..workers)
            .map(|w| {
                let cases = &cases;
                let puma = &puma;
                scope.spawn(move || {
                    let mut out = Vec::new();
                    for (n, c) in cases.iter().enumerate().filter(|(n, _)| n % workers == w) {
                        let clock = std::time::Instant::now();
                        let r = plan_line(puma, &c.line(), &c.options());
                        let ms = clock.elapsed().as_secs_f64() * 1e3;
                        let row = match r {
                            Ok(t) => ("planned".to_string(), Some(t.len() - 1), t.summary.verification.passed(), ms),
                            Err(e) => (kind(&e).to_string(), None, false, ms),
                        };
                        if n % 100 == 0 {
                            eprintln!("reference case {n}/{}: {} {:?}", cases.len(), row.0, row.1);
                        }
                        out.push((n, row));
                    }
                    out
                })
            })
            .collect();
        let mut all: Vec<(usize, Outcome)> = handles.into_iter().flat_map(|h| h.join().expect("worker")).collect();
        all.sort_by_key(|(n, _)| *n);
        all.into_iter().map(|(_, r)| r).collect()
    });
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let mut text = String::new();
    writeln!(text, "# generated, do not edit: by the optimal planner (sequential LP) of commit {commit} with").unwrap();
    writeln!(text, "# cargo test --release -p armduet-core --test plan_reference -- --ignored write_reference")
        .unwrap();
    writeln!(
        text,
        "# (seed {REFERENCE_SEED}, {REFERENCE_CASES} cases; PlanOptions::thesis(period, Optimal), Start::Auto;"
    )
    .unwrap();
    writeln!(text, "# positions m, Euler angles rad, period s; periods = set points - 1; compute_ms is wall clock, informative only)").unwrap();
    writeln!(text, "{HEADER_COLUMNS}").unwrap();
    for (n, (c, (outcome, periods, verified, ms))) in cases.iter().zip(&results).enumerate() {
        let v = |x: &Vector3<f64>| format!("{},{},{}", x.x, x.y, x.z);
        writeln!(
            text,
            "{n},{},{},{},{},{},{},{},{outcome},{},{},{ms:.1}",
            v(&c.p0),
            v(&c.e0),
            v(&c.p1),
            v(&c.e1),
            c.period,
            u8::from(c.torque),
            c.payload_kg,
            periods.map_or(String::new(), |p| p.to_string()),
            u8::from(*verified),
        )
        .unwrap();
    }
    std::fs::create_dir_all(reference_path().parent().unwrap()).unwrap();
    std::fs::write(reference_path(), text).unwrap();
}

fn assert_verified(traj: &armduet_core::plan::Trajectory, what: &str) {
    let r = &traj.summary.verification;
    let shown: Vec<String> = r.violations.iter().take(10).map(|v| v.to_string()).collect();
    assert!(r.passed(), "{what}: {} violations:\n{}", r.violations.len(), shown.join("\n"));
    // 1e-9 m / rad: every on-line set point on the line (the verifier's tolerance).
    assert!(r.max_line_deviation <= LINE_TOLERANCE && r.max_orientation_error <= ORIENTATION_TOLERANCE, "{what}");
}

/// The p-th quantile (0..=1) of sorted values, nearest rank.
fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let idx = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len()) - 1;
    sorted[idx]
}

#[test]
fn optimal_is_never_longer_than_the_reference() {
    let rows = parse_reference();
    assert_eq!(rows.len(), REFERENCE_CASES, "the reference file is complete");
    let wanted = env_count("ARMDUET_PLAN_REFERENCE_CASES", 200).clamp(1, rows.len());
    // An even spread over the file: every (2000 / wanted)-th case.
    let stride = rows.len() / wanted;
    let puma = Puma560::new();
    let (mut planned, mut shorter, mut newly_planned, mut refused) = (0, 0, 0, 0);
    let mut times = Vec::new();
    for (n, row) in rows.iter().enumerate().step_by(stride).take(wanted) {
        let result = plan_line(&puma, &row.case.line(), &row.case.options());
        let what = format!("reference case {n} ({:?})", row.case);
        match (&result, row.outcome.as_str()) {
            (Ok(traj), _) => {
                assert_verified(traj, &what);
                times.push(traj.summary.compute_time);
                let k = traj.len() - 1;
                match row.periods.filter(|_| row.verified) {
                    Some(reference) => {
                        assert!(k <= reference, "{what}: {k} periods, the reference took {reference}");
                        shorter += usize::from(k < reference);
                    }
                    // The reference refused (or gave no verified plan): a verified plan now is better.
                    None => {
                        assert!(
                            matches!(row.outcome.as_str(), "Infeasible" | "planned"),
                            "{what}: planned, but the reference refused with {} (a branch-scan refusal must stay)",
                            row.outcome
                        );
                        newly_planned += 1;
                    }
                }
                planned += 1;
            }
            (Err(e), "planned") => panic!("{what}: refused ({e}); the reference planned {:?} periods", row.periods),
            (Err(e), reference) => {
                assert_eq!(kind(e), reference, "{what}: refused with {e}; the reference refused with {reference}");
                refused += 1;
            }
        }
    }
    times.sort_by(f64::total_cmp);
    eprintln!(
        "reference: {planned} plans ({shorter} shorter than the reference, {newly_planned} where it refused), \
         {refused} refusals of the same kind; compute time median {:.2} ms, p99 {:.2} ms, max {:.2} ms",
        quantile(&times, 0.5) * 1e3,
        quantile(&times, 0.99) * 1e3,
        times.last().copied().unwrap_or(f64::NAN) * 1e3
    );
    assert!(planned >= wanted / 4, "only {planned} plans of {wanted} cases");
}

#[test]
fn fresh_random_lines_compute_time_distribution() {
    let total = env_count("ARMDUET_PLAN_SWEEP_CASES", 0);
    if total == 0 {
        return;
    }
    let puma = Puma560::new();
    let mut rng = ChaCha8Rng::seed_from_u64(SWEEP_SEED);
    let (mut planned, mut refused) = (0, 0);
    let mut times = Vec::new();
    let mut slowest = (0.0, 0);
    let mut by_kind: std::collections::BTreeMap<&'static str, usize> = Default::default();
    for n in 0..total {
        let case = draw_case(&mut rng, &puma, n);
        let clock = std::time::Instant::now();
        let result = plan_line(&puma, &case.line(), &case.options());
        let call = clock.elapsed().as_secs_f64();
        match result {
            Ok(traj) => {
                assert_verified(&traj, &format!("sweep case {n} ({case:?})"));
                times.push(traj.summary.compute_time);
                planned += 1;
            }
            Err(e) => {
                assert!(
                    matches!(
                        e,
                        Error::Infeasible { .. }
                            | Error::Path { .. }
                            | Error::Unreachable { .. }
                            | Error::NoSolution { .. }
                    ),
                    "sweep case {n}: unexpected error {e:?}"
                );
                *by_kind.entry(kind(&e)).or_default() += 1;
                refused += 1;
                // Refusals are timed as whole calls (there is no summary).
                times.push(call);
            }
        }
        if call > slowest.0 {
            slowest = (call, n);
        }
        if n > 0 && n % (total / 10).max(1) == 0 {
            eprintln!("sweep: {n}/{total}");
        }
    }
    times.sort_by(f64::total_cmp);
    eprintln!(
        "sweep of {total} fresh lines: {planned} verified plans, {refused} refusals {by_kind:?}; \
         time per case median {:.2} ms, p99 {:.2} ms, max {:.2} ms (whole call {:.2} ms, case {})",
        quantile(&times, 0.5) * 1e3,
        quantile(&times, 0.99) * 1e3,
        times.last().copied().unwrap_or(f64::NAN) * 1e3,
        slowest.0 * 1e3,
        slowest.1
    );
}
