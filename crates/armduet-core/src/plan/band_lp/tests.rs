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
