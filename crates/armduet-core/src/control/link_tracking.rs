//! Link tracking error of an executed motion against its plan: how far any
//! end point of any collision part (link capsules, tool) lies from where the
//! plan puts it, the number the whole-arm clearance of an executed motion is
//! bounded by.

use crate::collide::{ArmGeometry, PosedArm};
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::pose::Pose;
use crate::robot::Arm;

/// The largest distance (m) between an executed and a planned end point of
/// `geometry`'s parts over every instant: max over k, parts and ends (a, b)
/// of |p(q_k) - p(q_ref,k)|, each posed from the arm's link frames with its
/// base at `base` (world).
///
/// Why it is the number that matters: the distance between two capsules is
/// 1-Lipschitz in each end point of their axes (the closest points are convex
/// combinations of the ends, so moving every end by at most e moves every
/// point of the axis by at most e); every executed clearance is therefore at
/// least the planned one less the two robots' link tracking errors (less one
/// robot's, against a fixed obstacle).
///
/// # Errors
/// [`Error::InvalidParameter`] when `q` and `q_ref` have different lengths
/// or none; as [`ArmGeometry::pose`] for a frame that places a part beyond
/// the coordinate bound.
pub fn link_tracking_error<A: Arm + ?Sized>(
    arm: &A,
    geometry: &ArmGeometry,
    base: &Pose,
    q: &[Joints],
    q_ref: &[Joints],
) -> Result<f64> {
    if q.len() != q_ref.len() || q.is_empty() {
        return Err(Error::InvalidParameter {
            name: "q_ref".into(),
            detail: format!(
                "has {} rows, q has {}; one planned joint vector per executed one, at least one",
                q_ref.len(),
                q.len()
            ),
        });
    }
    let (mut executed, mut planned) = (PosedArm::default(), PosedArm::default());
    let mut worst = 0.0_f64;
    for (a, b) in q.iter().zip(q_ref) {
        geometry.pose_into(base, &arm.link_frames(a), &mut executed)?;
        geometry.pose_into(base, &arm.link_frames(b), &mut planned)?;
        for (e, p) in executed.capsules().iter().zip(planned.capsules()) {
            worst = worst.max((e.a() - p.a()).norm()).max((e.b() - p.b()).norm());
        }
    }
    Ok(worst)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::puma560::Puma560;

    /// A turn of joint 1 alone by delta turns every part about the base z axis
    /// (joint 1's axis), so each end of a part on links 1-6 moves by the chord
    /// 2 r sin(delta / 2), r its distance from that axis, and a part fixed to the
    /// base (frame 0) not at all: the error is the chord of the farthest moving end.
    #[test]
    fn a_joint_1_turn_moves_the_farthest_end_by_its_chord() {
        let puma = Puma560::new();
        let geometry = ArmGeometry::puma560();
        let q_ref: Vec<Joints> =
            (0..5).map(|k| Joints::from([0.1 * k as f64, -0.5, 0.3, 0.2, 0.4 + 0.1 * k as f64, -0.1])).collect();
        let delta = 0.01;
        let q: Vec<Joints> = q_ref.iter().map(|j| j + Joints::from([delta, 0.0, 0.0, 0.0, 0.0, 0.0])).collect();
        let base = Pose::identity();
        let mut expected = 0.0_f64;
        for j in &q_ref {
            let posed = geometry.pose(&base, &puma.link_frames(j)).unwrap();
            for (c, part) in posed.capsules().iter().zip(geometry.parts()) {
                if part.frame == 0 {
                    continue;
                }
                for p in [c.a(), c.b()] {
                    expected = expected.max(2.0 * p.x.hypot(p.y) * (delta / 2.0).sin());
                }
            }
        }
        let got = link_tracking_error(&puma, &geometry, &base, &q, &q_ref).unwrap();
        // 1e-12 m: the chord formula and the posed difference agree to a few roundings
        // of coordinates below 1 m.
        assert!((got - expected).abs() < 1e-12, "{got} vs {expected}");
        assert_eq!(link_tracking_error(&puma, &geometry, &base, &q_ref, &q_ref).unwrap(), 0.0);
        assert!(link_tracking_error(&puma, &geometry, &base, &q, &q_ref[1..]).is_err());
        assert!(link_tracking_error(&puma, &geometry, &base, &[], &[]).is_err());
    }
}
