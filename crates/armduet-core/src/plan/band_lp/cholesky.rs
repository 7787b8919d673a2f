//! The band Cholesky factorisation behind [`BandLp`](super::BandLp)'s
//! normal equations (half-bandwidth 3: two x in one row are at most three apart).
//!
//! The first three rows of the factor have fewer than three entries left of
//! the diagonal and take the general loops; every later row has exactly
//! three, written out (the same operations in the same order, so the same
//! factor bit for bit, without the loop bounds).

// Index loops mirror the algebra of the band storage.
#![allow(clippy::needless_range_loop)]

/// The relative regularisation of each pivot: it guards pivots lost to rounding.
const PIVOT_GUARD: f64 = 1.0 + 1e-14;

/// In-place Cholesky N = L L^T of a symmetric positive definite band matrix
/// (half-bandwidth 3): on return band[j][k] holds L[j][j-k] for k > 0 and
/// band[j][0] holds 1 / L[j][j]. A tiny
/// relative regularisation guards pivots lost to rounding.
pub(crate) fn factor_band(band: &mut [[f64; 4]]) -> bool {
    let n = band.len();
    for j in 0..n.min(3) {
        for k in (1..=j).rev() {
            let i = j - k;
            // L[j][i] = (N[j][i] - sum_{p} L[j][p] L[i][p]) / L[i][i], p from 0 to i-1.
            let mut sum = band[j][k];
            for p in 0..i {
                sum -= band[j][j - p] * band[i][i - p];
            }
            band[j][k] = sum * band[i][0];
        }
        let mut d = band[j][0] * PIVOT_GUARD;
        for p in 0..j {
            d -= band[j][j - p] * band[j][j - p];
        }
        if !(d > 0.0) || !d.is_finite() {
            return false;
        }
        band[j][0] = 1.0 / d.sqrt();
    }
    for j in 3..n {
        let [r3, r2, r1] = [band[j - 3], band[j - 2], band[j - 1]];
        let row = &mut band[j];
        // L[j][j-3], L[j][j-2], L[j][j-1] in turn, then the pivot.
        let l3 = row[3] * r3[0];
        let l2 = (row[2] - l3 * r2[1]) * r2[0];
        let l1 = (row[1] - l3 * r1[2] - l2 * r1[1]) * r1[0];
        let d = row[0] * PIVOT_GUARD - l3 * l3 - l2 * l2 - l1 * l1;
        if !(d > 0.0) || !d.is_finite() {
            return false;
        }
        *row = [1.0 / d.sqrt(), l1, l2, l3];
    }
    true
}

/// Solves L L^T v = b in place with the factor of [`factor_band`] (which
/// keeps 1 / L[j][j] on the diagonal).
pub(crate) fn solve_band(band: &[[f64; 4]], v: &mut [f64]) {
    let n = band.len();
    if n < 4 {
        return solve_band_short(band, v);
    }
    // Forward: v[j] = (v[j] - L[j][j-1..j-3] . v) / L[j][j]; the first three rows have fewer terms.
    v[0] *= band[0][0];
    v[1] = (v[1] - band[1][1] * v[0]) * band[1][0];
    v[2] = (v[2] - band[2][2] * v[0] - band[2][1] * v[1]) * band[2][0];
    for j in 3..n {
        let r = &band[j];
        v[j] = (v[j] - r[3] * v[j - 3] - r[2] * v[j - 2] - r[1] * v[j - 1]) * r[0];
    }
    // Backward: v[j] = (v[j] - L[j+1..j+3][j] . v) / L[j][j]; the last three rows have fewer terms.
    v[n - 1] *= band[n - 1][0];
    v[n - 2] = (v[n - 2] - band[n - 1][1] * v[n - 1]) * band[n - 2][0];
    v[n - 3] = (v[n - 3] - band[n - 2][1] * v[n - 2] - band[n - 1][2] * v[n - 1]) * band[n - 3][0];
    for j in (0..n - 3).rev() {
        v[j] = (v[j] - band[j + 1][1] * v[j + 1] - band[j + 2][2] * v[j + 2] - band[j + 3][3] * v[j + 3]) * band[j][0];
    }
}

/// [`solve_band`] by the general loops (any n; the fast path needs n >= 4).
fn solve_band_short(band: &[[f64; 4]], v: &mut [f64]) {
    let n = band.len();
    for j in 0..n {
        let mut sum = v[j];
        for p in (j.saturating_sub(3))..j {
            sum -= band[j][j - p] * v[p];
        }
        v[j] = sum * band[j][0];
    }
    for j in (0..n).rev() {
        let mut sum = v[j];
        for p in (j + 1)..(j + 4).min(n) {
            sum -= band[p][p - j] * v[p];
        }
        v[j] = sum * band[j][0];
    }
}

/// [`solve_band`] for two right-hand sides, interleaved (two independent
/// recurrences in flight; each gets the operations of [`solve_band`]).
pub(crate) fn solve_band_2(band: &[[f64; 4]], v: &mut [f64], w: &mut [f64]) {
    let n = band.len();
    if n < 4 {
        solve_band_short(band, v);
        return solve_band_short(band, w);
    }
    v[0] *= band[0][0];
    w[0] *= band[0][0];
    v[1] = (v[1] - band[1][1] * v[0]) * band[1][0];
    w[1] = (w[1] - band[1][1] * w[0]) * band[1][0];
    v[2] = (v[2] - band[2][2] * v[0] - band[2][1] * v[1]) * band[2][0];
    w[2] = (w[2] - band[2][2] * w[0] - band[2][1] * w[1]) * band[2][0];
    for j in 3..n {
        let r = &band[j];
        v[j] = (v[j] - r[3] * v[j - 3] - r[2] * v[j - 2] - r[1] * v[j - 1]) * r[0];
        w[j] = (w[j] - r[3] * w[j - 3] - r[2] * w[j - 2] - r[1] * w[j - 1]) * r[0];
    }
    v[n - 1] *= band[n - 1][0];
    w[n - 1] *= band[n - 1][0];
    v[n - 2] = (v[n - 2] - band[n - 1][1] * v[n - 1]) * band[n - 2][0];
    w[n - 2] = (w[n - 2] - band[n - 1][1] * w[n - 1]) * band[n - 2][0];
    v[n - 3] = (v[n - 3] - band[n - 2][1] * v[n - 2] - band[n - 1][2] * v[n - 1]) * band[n - 3][0];
    w[n - 3] = (w[n - 3] - band[n - 2][1] * w[n - 2] - band[n - 1][2] * w[n - 1]) * band[n - 3][0];
    for j in (0..n - 3).rev() {
        let (l1, l2, l3, d) = (band[j + 1][1], band[j + 2][2], band[j + 3][3], band[j][0]);
        v[j] = (v[j] - l1 * v[j + 1] - l2 * v[j + 2] - l3 * v[j + 3]) * d;
        w[j] = (w[j] - l1 * w[j + 1] - l2 * w[j + 2] - l3 * w[j + 3]) * d;
    }
}
