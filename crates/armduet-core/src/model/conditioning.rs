//! How well a Jacobian is conditioned: the ratio of its largest to its
//! smallest singular value (the 2-norm condition number), which grows
//! without bound at a kinematic singularity.

use nalgebra::Matrix6;

/// The 2-norm condition number of `jacobian`: largest over smallest singular
/// value (infinite at a singularity, where the smallest is 0).
pub fn condition_number(jacobian: &Matrix6<f64>) -> f64 {
    let s = jacobian.singular_values();
    s.max() / s.min()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector6;

    #[test]
    fn condition_of_a_diagonal_is_the_ratio_of_its_extremes() {
        let j = Matrix6::from_diagonal(&Vector6::new(2.0, -8.0, 1.0, 0.5, 4.0, 3.0));
        // 1e-12: a handful of roundings in the SVD of a well-scaled matrix.
        assert!((condition_number(&j) - 16.0).abs() < 1e-12);
        assert!(condition_number(&Matrix6::zeros()).is_nan() || condition_number(&Matrix6::zeros()).is_infinite());
        let mut singular = Matrix6::identity();
        singular[(5, 5)] = 0.0;
        assert!(condition_number(&singular).is_infinite());
    }
}
