//! The band Cholesky factorisation behind [`BandLp`](super::BandLp)'s
//! normal equations (half-bandwidth 3: two x in one row are at most three apart).

// Index loops mirror the algebra of the band storage.
#![allow(clippy::needless_range_loop)]

/// In-place Cholesky N = L L^T of a symmetric positive definite band matrix
/// (half-bandwidth 3): on return band[j][k] holds L[j][j-k] for k > 0 and
/// band[j][0] holds 1 / L[j][j]. A tiny
/// relative regularisation guards pivots lost to rounding.
pub(crate) fn factor_band(band: &mut [[f64; 4]]) -> bool {
    let n = band.len();
    for j in 0..n {
        for k in (1..=3.min(j)).rev() {
            let i = j - k;
            // L[j][i] = (N[j][i] - sum_{p} L[j][p] L[i][p]) / L[i][i], p from max(0, j-3) to i-1.
            let mut sum = band[j][k];
            for p in (j.saturating_sub(3))..i {
                sum -= band[j][j - p] * band[i][i - p];
            }
            band[j][k] = sum * band[i][0];
        }
        let mut d = band[j][0] * (1.0 + 1e-14);
        for p in (j.saturating_sub(3))..j {
            d -= band[j][j - p] * band[j][j - p];
        }
        if !(d > 0.0) || !d.is_finite() {
            return false;
        }
        band[j][0] = 1.0 / d.sqrt();
    }
    true
}

/// Solves L L^T v = b in place with the factor of [`factor_band`] (which
/// keeps 1 / L[j][j] on the diagonal).
pub(crate) fn solve_band(band: &[[f64; 4]], v: &mut [f64]) {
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
