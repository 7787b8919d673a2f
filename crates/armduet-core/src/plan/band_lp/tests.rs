//! The banded interior-point solver against the general LP solver on random
//! problems of the planner's shape.

use super::*;
use crate::plan::lp::{LinearProgram, Outcome};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Random minimax problems of the planner's shape against Clarabel/microlp.
#[test]
fn matches_the_general_solver_on_random_banded_minimax_problems() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    for case in 0..40 {
        let n = rng.random_range(1..60);
        let mut band = BandLp::default();
        band.reset(n, -1.0);
        let mut general = LinearProgram::new(n + 1);
        general.set_objective(n, 1.0);
        general.bound(n, -1.0, 1e3);
        for j in 0..n {
            let (lo, hi) = (-rng.random_range(0.01..1.0), rng.random_range(0.01..1.0));
            band.lo[j] = lo;
            band.hi[j] = hi;
            general.bound(j, lo, hi);
        }
        for _ in 0..rng.random_range(n..4 * n + 4) {
            let col = rng.random_range(0..n);
            let len = rng.random_range(1..=4).min(n - col);
            let mut a = [0.0; 4];
            for v in a.iter_mut().take(len) {
                *v = rng.random_range(-30.0..30.0);
            }
            let with_t = rng.random_bool(0.8);
            let b = rng.random_range(-2.0..2.0);
            let t_coef = if with_t { -1.0 } else { 0.0 };
            let row = BandRow { col, len, a, t_coef, b: if with_t { b } else { b.abs() } };
            let mut sparse: Vec<(usize, f64)> = (0..len).map(|i| (col + i, a[i])).collect();
            if with_t {
                sparse.push((n, -1.0));
            }
            general.le(sparse, row.b);
            band.rows.push(row);
        }
        let x0 = vec![0.0; n];
        let ours = band.solve(&x0);
        let reference = general.solve();
        match (ours, reference) {
            (BandOutcome::Optimal { .. }, Outcome::Optimal { objective, .. }) => {
                // 1e-6: both solvers stop at relative gaps near 1e-9 on O(1) data.
                assert!(
                    (band.t - objective).abs() < 1e-6 * (1.0 + objective.abs()),
                    "case {case}: {} vs {objective}",
                    band.t
                );
                for r in &band.rows {
                    assert!(r.value(&band.x, band.t) <= r.b + 1e-7, "case {case}: row violated");
                }
            }
            (BandOutcome::Failed(_), Outcome::Infeasible) => {}
            (a, b) => panic!("case {case}: ours {a:?}, reference {b:?}"),
        }
    }
}

/// A random minimax problem of the planner's shape (rows of up to four
/// consecutive x, most with t), without the general solver's copy.
fn random_band_problem(rng: &mut ChaCha8Rng) -> BandLp {
    let n = rng.random_range(1..60);
    let mut band = BandLp::default();
    band.reset(n, -1.0);
    for j in 0..n {
        band.lo[j] = -rng.random_range(0.01..1.0);
        band.hi[j] = rng.random_range(0.01..1.0);
    }
    for _ in 0..rng.random_range(n..4 * n + 4) {
        let col = rng.random_range(0..n);
        let len = rng.random_range(1..=4).min(n - col);
        let mut a = [0.0; 4];
        for v in a.iter_mut().take(len) {
            *v = rng.random_range(-30.0..30.0);
        }
        let with_t = rng.random_bool(0.8);
        let b = rng.random_range(-2.0..2.0);
        band.rows.push(BandRow {
            col,
            len,
            a,
            t_coef: if with_t { -1.0 } else { 0.0 },
            b: if with_t { b } else { b.abs() },
        });
    }
    band
}

/// The early stop of `witness_below`: a witness is a point of the problem
/// (boxes and rows met exactly, not to the solver's tolerance) whose t is
/// below the threshold and not below the optimum; with the threshold
/// under the optimum no witness can exist, and the full solve's answer comes back.
#[test]
fn a_witness_is_a_point_below_the_threshold_and_never_below_the_optimum() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut witnesses = 0;
    for case in 0..60 {
        let mut band = random_band_problem(&mut rng);
        let x0 = vec![0.0; band.n];
        let BandOutcome::Optimal { .. } = band.solve(&x0) else { continue };
        let optimum = band.t;
        let full_x = band.x.clone();
        for (offset, expect_witness_possible) in [(0.05, true), (-0.05, false)] {
            band.witness_below = Some(optimum + offset);
            match band.solve(&x0) {
                BandOutcome::Witness { .. } => {
                    assert!(expect_witness_possible, "case {case}: a witness below the optimum {optimum}");
                    witnesses += 1;
                    // 1e-7: the optimum itself is known to the solver's 1e-8 relative tolerance.
                    assert!(band.t >= optimum - 1e-7 && band.t < optimum + offset, "case {case}: t {}", band.t);
                    for j in 0..band.n {
                        assert!(band.x[j] >= band.lo[j] && band.x[j] <= band.hi[j], "case {case}: box {j}");
                    }
                    for r in &band.rows {
                        // Exactly, up to the rounding of one four-term dot product.
                        assert!(
                            r.value(&band.x, band.t) <= r.b + 1e-12 * (1.0 + r.b.abs()),
                            "case {case}: row violated"
                        );
                    }
                }
                BandOutcome::Optimal { .. } => {
                    // The same iterates as without a threshold until it would have stopped.
                    assert_eq!(band.t, optimum, "case {case}");
                    assert_eq!(band.x, full_x, "case {case}");
                }
                BandOutcome::Failed(e) => panic!("case {case}: {e}"),
            }
        }
    }
    // The comparison is about early stops: most problems give one.
    assert!(witnesses >= 20, "only {witnesses} witnesses in 60 problems");
}

/// The band solves against a dense reference: L L^T v = b for random band
/// factors of every size from 1 (the short path) to 12, one and two
/// right-hand sides (the interleaved sweep must give the same numbers).
#[test]
fn band_solves_match_the_dense_factor() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for n in 1..=12 {
        // A diagonally dominant band matrix (half-bandwidth 3), its factor in place.
        let mut band = vec![[0.0f64; 4]; n];
        for (j, row) in band.iter_mut().enumerate() {
            row[0] = 8.0 + rng.random_range(0.0..1.0);
            for (k, v) in row.iter_mut().enumerate().skip(1) {
                *v = if k <= j { rng.random_range(-1.0..1.0) } else { 0.0 };
            }
        }
        let dense = nalgebra::DMatrix::from_fn(n, n, |r, c| {
            let (hi, lo) = (r.max(c), r.min(c));
            if hi - lo <= 3 {
                band[hi][hi - lo]
            } else {
                0.0
            }
        });
        assert!(cholesky::factor_band(&mut band), "n = {n}");
        let b: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let c: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
        let mut v = b.clone();
        cholesky::solve_band(&band, &mut v);
        let (mut v2, mut w2) = (b.clone(), c.clone());
        cholesky::solve_band_2(&band, &mut v2, &mut w2);
        let mut w = c.clone();
        cholesky::solve_band(&band, &mut w);
        assert_eq!(v, v2, "n = {n}");
        assert_eq!(w, w2, "n = {n}");
        // 1e-12: a well-conditioned (diagonally dominant) system of order <= 12.
        let residual = &dense * nalgebra::DVector::from_vec(v) - nalgebra::DVector::from_vec(b);
        assert!(residual.amax() < 1e-12, "n = {n}: residual {}", residual.amax());
    }
}
