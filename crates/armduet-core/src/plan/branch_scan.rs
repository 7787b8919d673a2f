//! The branch scan: which IK branch a path starts on, followed continuously
//! along every line with its joint variation and singularities, and the
//! branch chosen for the plan.

use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::robot::{Arm, Configuration};

use super::*;

/// Samples per line in the branch scan: joint continuity is checked at
/// 1/1024 steps of lambda, the Jacobian's smallest singular value at every
/// fourth sample (1/256): a PUMA singularity crossed by a straight line
/// shows in either test over several samples.
pub(super) const SCAN_SAMPLES: usize = 1024;
/// Samples of the coarse scan that ranks candidate branches (no singular values).
pub(super) const RANK_SAMPLES: usize = 64;
/// Below this smallest singular value of J (m or rad per rad) a line is
/// declared to cross a singularity.
pub(super) const SINGULAR_SIGMA: f64 = 1e-5;

/// What the scan found along one branch.
#[derive(Debug, Clone)]
pub(crate) struct Scan {
    /// q at lambda = 1, reached continuously from the start.
    pub(crate) q_end: Joints,
    /// Total variation of each joint along the line (rad).
    pub(crate) variation: Joints,
    /// q and dq/dlambda at every sample (full scans only).
    pub(crate) table: Option<BranchTable>,
}

/// Whether the smallest singular value of J is at least `threshold`,
/// deciding cheaply where possible: with det J at hand (from the
/// elimination of [`solve_6`]), sigma_min >= |det J| / ||J||_F^5 (every other
/// singular value is at most ||J||_2 <= ||J||_F), and sigma_min =
/// 1 / ||J^-1||_2 >= 1 / ||J^-1||_F. Only when both bounds fall short is the
/// SVD computed. Returns the smallest singular value when it was computed
/// and is below the threshold.
pub(super) fn singular_below(j: &nalgebra::Matrix6<f64>, det: f64, threshold: f64) -> Option<f64> {
    let frob = j.norm();
    if det.abs() >= threshold * frob.powi(5) {
        return None;
    }
    if let Some(inv) = j.lu().try_inverse() {
        let inv_frob = inv.norm();
        if inv_frob.is_finite() && inv_frob * threshold <= 1.0 {
            return None;
        }
    }
    let sigma = j.singular_values().min();
    (sigma < threshold).then_some(sigma)
}

/// x with J x = b for a 6x6 J, by Gaussian elimination with partial
/// pivoting on the rows of [J | b] (the algorithm of an LU solve, without
/// keeping the factors: the scan needs one right-hand side per matrix), and
/// det J as the signed product of the pivots. None where a pivot is zero or
/// x is not finite (J singular to working precision).
///
/// [J | b] is held by columns, as nalgebra holds J: a row operation then
/// updates each column's rows below the pivot together (in vector
/// registers), and a row swap is one element per column. Each element sees
/// the same operations in the same order as in a row-by-row elimination.
pub(super) fn solve_6(j: &nalgebra::Matrix6<f64>, b: &nalgebra::Vector6<f64>) -> (Option<Joints>, f64) {
    let mut a = [[0.0f64; 6]; 7];
    for (c, column) in a.iter_mut().take(6).enumerate() {
        column.copy_from_slice(j.column(c).as_slice());
    }
    a[6].copy_from_slice(b.as_slice());
    let mut det = 1.0;
    // One elimination step per column, each with its bounds known at
    // compile time (so unrolled): the same operations in the same order as
    // the loop over k.
    if !(eliminate::<0>(&mut a, &mut det)
        && eliminate::<1>(&mut a, &mut det)
        && eliminate::<2>(&mut a, &mut det)
        && eliminate::<3>(&mut a, &mut det)
        && eliminate::<4>(&mut a, &mut det)
        && eliminate::<5>(&mut a, &mut det))
    {
        return (None, 0.0);
    }
    let mut x = [0.0; 6];
    back_substitute::<5>(&a, &mut x);
    back_substitute::<4>(&a, &mut x);
    back_substitute::<3>(&a, &mut x);
    back_substitute::<2>(&a, &mut x);
    back_substitute::<1>(&a, &mut x);
    back_substitute::<0>(&a, &mut x);
    let x = Joints::from(x);
    (x.iter().all(|v| v.is_finite()).then_some(x), det)
}

/// Column K of [`solve_6`]'s elimination (`a` holds [J | b] by columns):
/// the largest pivot of rows K..6 swapped into row K (negating det), det
/// times the pivot, and column K eliminated below it. False where the
/// column is zero. Columns left of K are not swapped: their rows below the
/// diagonal are never read again.
// Row and column indices read as the elimination's; iterators would hide them.
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn eliminate<const K: usize>(a: &mut [[f64; 6]; 7], det: &mut f64) -> bool {
    let mut pivot_row = K;
    let mut largest = a[K][K].abs();
    for r in K + 1..6 {
        if a[K][r].abs() > largest {
            largest = a[K][r].abs();
            pivot_row = r;
        }
    }
    if largest == 0.0 {
        return false;
    }
    if pivot_row != K {
        for c in K..7 {
            a[c].swap(pivot_row, K);
        }
        *det = -*det;
    }
    let pivot = a[K][K];
    *det *= pivot;
    let mut f = [0.0; 6];
    for r in K + 1..6 {
        f[r] = a[K][r] / pivot;
    }
    for c in K + 1..7 {
        let top = a[c][K];
        for r in K + 1..6 {
            a[c][r] -= f[r] * top;
        }
    }
    true
}

/// Row K of [`solve_6`]'s back substitution (rows above K are next).
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn back_substitute<const K: usize>(a: &[[f64; 6]; 7], x: &mut [f64; 6]) {
    let mut s = a[6][K];
    for c in K + 1..6 {
        s -= a[c][K] * x[c];
    }
    x[K] = s / a[K][K];
}

/// Follows the line on `config` from `q_start` at 1/`samples` steps of
/// lambda: the line must stay in the workspace, in the joint ranges, away
/// from singularities (checked at every fourth sample when
/// `singular_values`), and continuous (no branch change). With `record` the
/// samples are kept as the branch's [`BranchTable`].
#[allow(clippy::too_many_arguments)]
pub(crate) fn scan<A: Arm + ?Sized>(
    arm: &A,
    line: &StraightLine,
    config: Configuration,
    q_start: Joints,
    segment: Option<usize>,
    samples: usize,
    singular_values: bool,
    record: bool,
) -> Result<Scan> {
    let ik = BranchIk { arm, line, config };
    let ranges = arm.joint_ranges();
    let mut q = q_start;
    let mut variation = Joints::zeros();
    let singular = |lambda: f64, q: &Joints| Error::Singular {
        what: "the Jacobian",
        detail: format!("at lambda = {lambda:.9}, q = {:?} rad", q.as_slice()),
    };
    let path_error = |lambda: f64, e: Error| Error::Path { lambda, segment, detail: e.to_string() };
    // dq/dlambda = J^-1 tangent, with det J kept for the singularity test.
    // J of the arm's general chain (`trig.rs` sines and cosines; equal to
    // `Arm::jacobian` to rounding, 1e-14, see tests/arms.rs): the scan only
    // tests the samples and tabulates them, the set points come from IK.
    let chain = arm.chain_model().chain();
    let slope = |q: &Joints, tangent: &nalgebra::Vector6<f64>| {
        let j = chain.jacobian(q);
        let (dq, det) = solve_6(&j, tangent);
        (j, det, dq)
    };
    let (_, _, dq0) = slope(&q, &line.tangent(0.0));
    let mut dq_prev = dq0.ok_or_else(|| path_error(0.0, singular(0.0, &q)))?;
    let mut table = record.then(|| BranchTable::with_capacity(samples));
    if let Some(t) = table.as_mut() {
        t.push(q, dq_prev);
    }
    let h = 1.0 / samples as f64;
    for j in 1..=samples {
        let lambda = j as f64 / samples as f64;
        // The pose for the IK and the tangent for dq/dlambda share the
        // line's trigonometry (the same values as `q_at` and `tangent`).
        let (pose, tangent) = line.pose_and_tangent(lambda);
        let next = ik.q_at_pose(&pose, &q).map_err(|e| path_error(lambda, e))?;
        if let Err(e) = ranges.check(&next) {
            return Err(Error::Path {
                lambda,
                segment,
                detail: format!("the {config} branch leaves its joint range: {e}"),
            });
        }
        let (jac, det, dq) = slope(&next, &tangent);
        if singular_values && (j % 4 == 0 || j == samples) {
            if let Some(sigma) = singular_below(&jac, det, SINGULAR_SIGMA) {
                return Err(Error::Path { lambda, segment, detail: format!("the line crosses a singularity: smallest singular value of J is {sigma:.3e} < {SINGULAR_SIGMA:.0e}") });
            }
        }
        let dq = dq.ok_or_else(|| path_error(lambda, singular(lambda, &next)))?;
        let step = next - q;
        for i in 0..6 {
            // A smooth branch moves by about the mean slope times the step; a
            // jump several times larger (plus a floor) is a branch change.
            let expected = 0.5 * (dq[i].abs() + dq_prev[i].abs()) * h;
            if step[i].abs() > 4.0 * expected + 1e-3 {
                return Err(Error::Path {
                    lambda,
                    segment,
                    detail: format!(
                        "joint {} jumps by {:.4} rad between lambda {:.6} and {:.6}: the {config} branch changes (a singularity is crossed)",
                        i + 1,
                        step[i],
                        lambda - h,
                        lambda
                    ),
                });
            }
        }
        variation += step.abs();
        q = next;
        dq_prev = dq;
        if let Some(t) = table.as_mut() {
            t.push(q, dq);
        }
    }
    if let Some(t) = table.as_mut() {
        t.finish();
    }
    Ok(Scan { q_end: q, variation, table })
}

/// A lower estimate of the duration (s) of a line on a branch: the slowest
/// joint's rest-to-rest time over its total travel.
pub(super) fn duration_estimate(scan: &Scan, limits: &PlanLimits) -> f64 {
    let b = &limits.smoothness;
    (0..6)
        .map(|i| optimal::scurve_time(scan.variation[i], b.velocity[i], b.acceleration[i], b.jerk[i]))
        .fold(0.0, f64::max)
}

/// Scans every segment of a path in turn on one branch, each from the
/// previous segment's end; returns the scans or the first failure.
pub(super) fn scan_path<A: Arm + ?Sized>(
    arm: &A,
    lines: &[StraightLine],
    config: Configuration,
    q0: Joints,
    samples: usize,
    singular_values: bool,
    record: bool,
) -> Result<Vec<Scan>> {
    let mut out = Vec::with_capacity(lines.len());
    let mut q = q0;
    for (s, line) in lines.iter().enumerate() {
        let segment = (lines.len() > 1).then_some(s);
        let sc = scan(arm, line, config, q, segment, samples, singular_values, record)?;
        q = sc.q_end;
        out.push(sc);
    }
    Ok(out)
}

/// How far along a path an error got: (segment, lambda), for choosing which failure to report.
pub(super) fn progress_of(e: &Error) -> (usize, f64) {
    match e {
        Error::Path { lambda, segment, .. } => (segment.unwrap_or(0), *lambda),
        _ => (0, 0.0),
    }
}

/// The start joint vector and configuration, and the scans along the path.
pub(super) fn choose_start<A: Arm + ?Sized>(
    arm: &A,
    lines: &[StraightLine],
    options: &PlanOptions,
) -> Result<(Joints, Configuration, Vec<Scan>)> {
    let start_pose = lines[0].pose_at(0.0);
    let candidates: Vec<(Joints, Configuration)> = match options.start {
        Start::Joints(q) => {
            arm.joint_ranges().check(&q)?;
            let pose = arm.fk(&q);
            let dp = (pose.position - start_pose.position).norm();
            let dr = crate::pose::rotation_angle_between(&pose.rotation, &start_pose.rotation);
            if dp > 1e-9 || dr > 1e-9 {
                return Err(Error::InvalidParameter {
                    name: "start joint vector".into(),
                    detail: format!("its hand pose is {dp:.3e} m and {dr:.3e} rad from the line's start"),
                });
            }
            vec![(q, arm.configuration(&q))]
        }
        Start::Flags(config) => arm
            .ik(&start_pose, &crate::robot::IkQuery { config: Some(config), ..Default::default() })?
            .into_iter()
            .map(|s| (s.q, config))
            .collect(),
        Start::Auto => {
            arm.ik(&start_pose, &crate::robot::IkQuery::default())?.into_iter().map(|s| (s.q, s.config)).collect()
        }
    };
    // Rank the candidates by a coarse scan, then scan the best fully (falling
    // back to the next if the full scan finds a singularity the coarse one missed).
    let mut ranked: Vec<(f64, f64, Joints, Configuration)> = Vec::new();
    let mut failures: Vec<(Configuration, Error)> = Vec::new();
    for (q, config) in candidates {
        match scan_path(arm, lines, config, q, RANK_SAMPLES, false, false) {
            Ok(scans) => {
                let estimate: f64 = scans.iter().map(|sc| duration_estimate(sc, &options.limits)).sum();
                ranked.push((estimate, q.norm(), q, config));
            }
            Err(e) => failures.push((config, e)),
        }
    }
    // Prefer the fastest; among equals (q6 differing by a turn), the smaller |q|.
    ranked.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    for (_, _, q, config) in ranked {
        match scan_path(arm, lines, config, q, SCAN_SAMPLES, true, options.method == Method::Optimal) {
            Ok(scans) => return Ok((q, config, scans)),
            Err(e) => failures.push((config, e)),
        }
    }
    // Report the branch that got farthest, and list the others.
    failures.sort_by(|a, b| {
        let (sa, la) = progress_of(&a.1);
        let (sb, lb) = progress_of(&b.1);
        sb.cmp(&sa).then(lb.total_cmp(&la))
    });
    let mut failures = failures.into_iter();
    let Some((config, farthest)) = failures.next() else {
        return Err(Error::NoSolution { detail: "no start configuration".into() });
    };
    if options.start != Start::Auto && failures.len() == 0 {
        return Err(farthest);
    }
    let (segment, lambda) = progress_of(&farthest);
    let others: Vec<String> = failures.map(|(c, e)| format!("[{c}] {e}")).collect();
    Err(Error::Path {
        lambda,
        segment: (lines.len() > 1).then_some(segment),
        detail: format!(
            "no configuration branch follows the whole path; the farthest, {config}, fails: {farthest}{}",
            if others.is_empty() { String::new() } else { format!(" (other branches: {})", others.join("; ")) }
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix6, Vector6};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn solve_6_matches_the_lu_solve_and_determinant() {
        let mut rng = ChaCha8Rng::seed_from_u64(6);
        for _ in 0..1000 {
            let j = Matrix6::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let b = Vector6::from_fn(|_, _| rng.random_range(-1.0..1.0));
            let lu = j.lu();
            let (x, det) = solve_6(&j, &b);
            let (x, want) = (x.expect("a random matrix is regular"), lu.solve(&b).expect("regular"));
            // The same elimination in another order of operations: the
            // residual is rounding, 1e-12 of |x| for these condition numbers
            // (random 6x6 matrices reach 1e3-1e4).
            assert!((j * x - b).amax() < 1e-12 * (1.0 + x.amax()), "{}", (j * x - b).amax());
            assert!((x - want).amax() < 1e-9 * (1.0 + want.amax()));
            assert!((det - lu.determinant()).abs() <= 1e-12 * lu.determinant().abs().max(1e-3));
        }
        // A singular matrix (two equal rows) has no solution and det 0.
        let mut j = Matrix6::identity();
        j.set_row(1, &j.row(0).into_owned());
        let (x, det) = solve_6(&j, &Vector6::repeat(1.0));
        assert!(x.is_none() && det == 0.0);
    }
}
