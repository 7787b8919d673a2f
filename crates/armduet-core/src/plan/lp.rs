//! A small linear-programming front end: rows are added as sparse (index,
//! coefficient) lists and variables may carry bounds. `solve_small` uses the
//! microlp simplex for the relaxation's LPs of a few dozen variables and
//! falls back to the Clarabel interior-point method. (The optimal planner's
//! large banded LPs have their own solver, [`band_lp`](super::band_lp).)

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};

/// A sparse row: (variable index, coefficient).
pub(crate) type Row = Vec<(usize, f64)>;

/// minimize c^T x subject to equality and inequality rows.
#[derive(Debug, Clone, Default)]
pub(crate) struct LinearProgram {
    n: usize,
    objective: Vec<f64>,
    bounds: Vec<(f64, f64)>,
    equalities: Vec<(Row, f64)>,
    inequalities: Vec<(Row, f64)>,
}

/// What the solver found.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Outcome {
    /// An optimal point and its objective value.
    Optimal { x: Vec<f64>, objective: f64 },
    /// The constraints admit no point.
    Infeasible,
    /// The solver stopped without an answer (status printed).
    Failed(String),
}

impl LinearProgram {
    pub(crate) fn new(n: usize) -> Self {
        Self { n, objective: vec![0.0; n], bounds: vec![(f64::NEG_INFINITY, f64::INFINITY); n], ..Default::default() }
    }

    /// lo <= x_j <= hi
    pub(crate) fn bound(&mut self, j: usize, lo: f64, hi: f64) {
        self.bounds[j] = (lo, hi);
    }

    #[cfg(test)]
    pub(crate) fn set_objective(&mut self, j: usize, c: f64) {
        self.objective[j] = c;
    }

    /// row . x <= rhs
    #[cfg(test)]
    pub(crate) fn le(&mut self, row: Row, rhs: f64) {
        self.inequalities.push((row, rhs));
    }

    /// lo <= row . x <= hi
    pub(crate) fn range(&mut self, row: Row, lo: f64, hi: f64) {
        let neg: Row = row.iter().map(|&(j, c)| (j, -c)).collect();
        self.inequalities.push((row, hi));
        self.inequalities.push((neg, -lo));
    }

    /// row . x = rhs
    pub(crate) fn eq(&mut self, row: Row, rhs: f64) {
        self.equalities.push((row, rhs));
    }

    /// Solves by the interior-point method, falling back to the simplex if it
    /// fails (the reference in the tests of the banded solver).
    #[cfg(test)]
    pub(crate) fn solve(&self) -> Outcome {
        match self.solve_interior_point() {
            Outcome::Failed(_) => self.solve_simplex(),
            done => done,
        }
    }

    /// Solves by the simplex (fast on small problems), falling back to the
    /// interior-point method if it fails numerically.
    pub(crate) fn solve_small(&self) -> Outcome {
        match self.solve_simplex() {
            Outcome::Failed(_) => self.solve_interior_point(),
            done => done,
        }
    }

    fn solve_simplex(&self) -> Outcome {
        use microlp::{ComparisonOp, OptimizationDirection, Problem};
        let mut p = Problem::new(OptimizationDirection::Minimize);
        let vars: Vec<_> = (0..self.n).map(|j| p.add_var(self.objective[j], self.bounds[j])).collect();
        let expr = |row: &Row| -> Vec<(microlp::Variable, f64)> { row.iter().map(|&(j, c)| (vars[j], c)).collect() };
        for (row, rhs) in &self.equalities {
            p.add_constraint(expr(row).as_slice(), ComparisonOp::Eq, *rhs);
        }
        for (row, rhs) in &self.inequalities {
            p.add_constraint(expr(row).as_slice(), ComparisonOp::Le, *rhs);
        }
        match p.solve() {
            Ok(microlp::SolveOutcome::Interrupted(_)) => Outcome::Failed("simplex interrupted".into()),
            Ok(microlp::SolveOutcome::Solution(sol)) => {
                let x: Vec<f64> = vars.iter().map(|v| sol.var_value(*v)).collect();
                if x.iter().all(|v| v.is_finite()) {
                    Outcome::Optimal { objective: sol.objective(), x }
                } else {
                    Outcome::Failed("non-finite simplex solution".into())
                }
            }
            Err(microlp::Error::Infeasible) => Outcome::Infeasible,
            Err(e) => Outcome::Failed(format!("{e}")),
        }
    }

    fn solve_interior_point(&self) -> Outcome {
        // Variable bounds become rows for the conic form.
        let mut with_bounds = self.clone();
        for (j, &(lo, hi)) in self.bounds.iter().enumerate() {
            if hi.is_finite() {
                with_bounds.inequalities.push((vec![(j, 1.0)], hi));
            }
            if lo.is_finite() {
                with_bounds.inequalities.push((vec![(j, -1.0)], -lo));
            }
        }
        with_bounds.solve_conic()
    }

    fn solve_conic(&self) -> Outcome {
        let m_eq = self.equalities.len();
        let m = m_eq + self.inequalities.len();
        let mut triplets: Vec<(usize, usize, f64)> = Vec::new();
        let mut b = Vec::with_capacity(m);
        for (r, (row, rhs)) in self.equalities.iter().chain(self.inequalities.iter()).enumerate() {
            for &(j, c) in row {
                if c != 0.0 {
                    triplets.push((j, r, c));
                }
            }
            b.push(*rhs);
        }
        triplets.sort_by_key(|a| (a.0, a.1));
        let mut colptr = vec![0usize; self.n + 1];
        let mut rowval = Vec::with_capacity(triplets.len());
        let mut nzval = Vec::with_capacity(triplets.len());
        // Merge duplicates (the same variable twice in a row).
        let mut last: Option<(usize, usize)> = None;
        for &(j, r, c) in &triplets {
            if last == Some((j, r)) {
                *nzval.last_mut().expect("nonempty") += c;
                continue;
            }
            colptr[j + 1] += 1;
            rowval.push(r);
            nzval.push(c);
            last = Some((j, r));
        }
        for j in 0..self.n {
            colptr[j + 1] += colptr[j];
        }
        let a = CscMatrix::new(m, self.n, colptr, rowval, nzval);
        let p = CscMatrix::<f64>::zeros((self.n, self.n));
        let mut cones = Vec::new();
        if m_eq > 0 {
            cones.push(SupportedConeT::ZeroConeT(m_eq));
        }
        if m > m_eq {
            cones.push(SupportedConeT::NonnegativeConeT(m - m_eq));
        }
        let settings = DefaultSettingsBuilder::default()
            .verbose(false)
            .max_iter(200)
            .tol_gap_abs(1e-10)
            .tol_gap_rel(1e-10)
            .tol_feas(1e-10)
            .build()
            .expect("valid settings");
        let mut solver = match DefaultSolver::new(&p, &self.objective, &a, &b, &cones, settings) {
            Ok(s) => s,
            Err(e) => return Outcome::Failed(format!("{e:?}")),
        };
        solver.solve();
        let sol = &solver.solution;
        match sol.status {
            SolverStatus::Solved | SolverStatus::AlmostSolved => {
                if sol.x.iter().all(|v| v.is_finite()) {
                    Outcome::Optimal { x: sol.x.clone(), objective: sol.obj_val }
                } else {
                    Outcome::Failed("non-finite solution".into())
                }
            }
            SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => Outcome::Infeasible,
            other => Outcome::Failed(format!("{other:?}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_lp() {
        // max x + y s.t. x + 2y <= 4, 3x + y <= 6, x, y >= 0 -> (1.6, 1.2).
        let mut lp = LinearProgram::new(2);
        lp.set_objective(0, -1.0);
        lp.set_objective(1, -1.0);
        lp.le(vec![(0, 1.0), (1, 2.0)], 4.0);
        lp.le(vec![(0, 3.0), (1, 1.0)], 6.0);
        lp.le(vec![(0, -1.0)], 0.0);
        lp.le(vec![(1, -1.0)], 0.0);
        match lp.solve() {
            Outcome::Optimal { x, .. } => {
                assert!((x[0] - 1.6).abs() < 1e-7 && (x[1] - 1.2).abs() < 1e-7, "{x:?}");
            }
            other => panic!("{other:?}"),
        }
        lp.eq(vec![(0, 1.0)], 5.0);
        assert_eq!(lp.solve(), Outcome::Infeasible);
    }
}
