//! sin and cos of joint angles without a libm call: the general chain's
//! kinematics and dynamics take six `sin_cos` per call, which cost about
//! 85 ns of a 150 ns forward kinematics on this machine class (libm's sin
//! and cos are two calls each, with branches on the argument's size).
//!
//! Method (Cody and Waite, *Software Manual for the Elementary Functions*,
//! 1980, ch. 8): k = round(x 2/pi), r = x - k pi/2 with pi/2 split in three
//! parts (the first two of 33 significant bits, so that k times them is
//! exact for |k| < 2^20), then sin r and cos r by their Taylor series on
//! |r| <= pi/4 to degrees 17 and 16 (truncation below 1e-19, a thousandth
//! of an ulp), and the quadrant k mod 4 picks and signs them. Without
//! branches on the data, so the six angles of a chain go through the same
//! instructions (and the compiler may pair them in vector registers).
//!
//! Accuracy: within 1 ulp of 1 (2.2e-16) of libm's values for |x| <= 1e5
//! rad (the test below checks 10^6 seeded arguments); larger or non-finite
//! arguments go to libm.

/// Above this |x| (rad) the arguments go to libm (the three-part reduction
/// is exact far beyond it; joint angles are within a few turns).
const LIMIT: f64 = 1.0e5;
/// pi/2 to 33 significant bits.
const PIO2_1: f64 = 1.570_796_326_734_125_6;
/// The next 33 bits of pi/2.
const PIO2_2: f64 = 6.077_100_506_303_966e-11;
/// The rest of pi/2 (to 53 bits).
const PIO2_3: f64 = 2.022_266_248_795_950_6e-21;
/// 1.5 * 2^52: adding it rounds to an integer, which lands in the low bits.
const ROUND: f64 = 6_755_399_441_055_744.0;

/// (sin x, cos x) for |x| <= [`LIMIT`], by the method of the module documentation.
#[inline(always)]
fn kernel(x: f64) -> (f64, f64) {
    let shifted = x * std::f64::consts::FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    // The low bits of `shifted` are k in two's complement: k mod 4 is the quadrant.
    let quadrant = shifted.to_bits();
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    let z = r * r;
    // Taylor coefficients (-1)^n / (2n+1)! and (-1)^n / (2n)!.
    let s = r + r
        * z
        * (-1.0 / 6.0
            + z * (1.0 / 120.0
                + z * (-1.0 / 5040.0
                    + z * (1.0 / 362_880.0
                        + z * (-1.0 / 39_916_800.0
                            + z * (1.0 / 6_227_020_800.0
                                + z * (-1.0 / 1_307_674_368_000.0 + z * (1.0 / 355_687_428_096_000.0))))))));
    let c = 1.0 - 0.5 * z
        + z * z
            * (1.0 / 24.0
                + z * (-1.0 / 720.0
                    + z * (1.0 / 40_320.0
                        + z * (-1.0 / 3_628_800.0
                            + z * (1.0 / 479_001_600.0
                                + z * (-1.0 / 87_178_291_200.0 + z * (1.0 / 20_922_789_888_000.0)))))));
    // Quadrant q: sin x = (s, c, -s, -c)[q], cos x = (c, -s, -c, s)[q], by bit selection.
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin = ((sb & !swap) | (cb & swap)) ^ ((quadrant & 2) << 62);
    let cos = ((cb & !swap) | (sb & swap)) ^ ((quadrant.wrapping_add(1) & 2) << 62);
    (f64::from_bits(sin), f64::from_bits(cos))
}

/// (sin x, cos x), within 2.2e-16 of libm's.
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= LIMIT {
        kernel(x)
    } else {
        x.sin_cos()
    }
}

/// (sin, cos) of six angles at once: the joint angles of a chain.
#[inline(always)]
pub fn sin_cos_6(x: &[f64; 6]) -> ([f64; 6], [f64; 6]) {
    let mut s = [0.0; 6];
    let mut c = [0.0; 6];
    if x.iter().all(|v| v.abs() <= LIMIT) {
        for i in 0..6 {
            (s[i], c[i]) = kernel(x[i]);
        }
    } else {
        for i in 0..6 {
            (s[i], c[i]) = x[i].sin_cos();
        }
    }
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn matches_libm_to_one_ulp_of_one() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let mut worst: f64 = 0.0;
        for i in 0..1_000_000 {
            // Joint angles (a few turns) and the whole reduced range up to the limit.
            let x = if i % 2 == 0 { rng.random_range(-20.0..20.0) } else { rng.random_range(-LIMIT..LIMIT) };
            let (s, c) = sin_cos(x);
            let (ls, lc) = x.sin_cos();
            worst = worst.max((s - ls).abs()).max((c - lc).abs());
        }
        // 2.2e-16 = one ulp of 1: the Taylor truncation is 1e-19, the rest is
        // the rounding of the reduction and of Horner's scheme (libm itself
        // is within half an ulp of the true value).
        assert!(worst <= f64::EPSILON, "worst difference from libm {worst:e}");
    }

    #[test]
    fn exact_points_and_fallback() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        // The quadrant boundaries keep their signs.
        let (s, c) = sin_cos(std::f64::consts::PI);
        assert!(s.abs() < 1e-15 && c == -1.0);
        let (s, c) = sin_cos(-std::f64::consts::FRAC_PI_2);
        assert!(s == -1.0 && c.abs() < 1e-15);
        // Beyond the limit and non-finite: libm's values.
        assert_eq!(sin_cos(3.0e7), 3.0e7f64.sin_cos());
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        let six = [0.1, -2.0, 3.0, 1.0e6, 0.5, -0.7];
        let (s, c) = sin_cos_6(&six);
        for i in 0..6 {
            assert_eq!((s[i], c[i]), six[i].sin_cos(), "a large angle sends all six to libm");
        }
    }
}
