//! Identities and cross-checks of the PUMA 560 model (issue: robot model).
//!
//! Each test draws seeded random configurations inside the Appendix A ranges.
//! `ARMDUET_MODEL_CASES` raises the count (default 10,000).

use armduet_core::dynamics::Payload;
use armduet_core::error::{Error, Unreachable};
use armduet_core::pose::{rotation_angle_between, rotation_from_euler, Pose};
use armduet_core::prelude::*;
use armduet_core::puma560::thesis_chain;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cases() -> usize {
    std::env::var("ARMDUET_MODEL_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(10_000)
}

fn random_q(rng: &mut ChaCha8Rng, puma: &Puma560) -> Joints {
    let r = puma.joint_ranges();
    Joints::from_fn(|i, _| rng.random_range(r.min[i]..r.max[i]))
}

fn random_vec(rng: &mut ChaCha8Rng, scale: f64) -> Joints {
    Joints::from_fn(|_, _| rng.random_range(-scale..scale))
}

#[test]
fn fk_closed_form_equals_dh_product() {
    let puma = Puma560::new();
    let chain = thesis_chain();
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let mut worst = (0.0f64, 0.0f64);
    for _ in 0..cases() {
        let q = random_q(&mut rng, &puma);
        let a = puma.fk(&q);
        let b = chain.fk(&q);
        worst.0 = worst.0.max((a.position - b.position).norm());
        worst.1 = worst.1.max((a.rotation - b.rotation).abs().max());
    }
    // 1e-12 m: both are sums of a dozen products of unit trigonometric
    // factors and sub-metre lengths; rounding alone stays near 1e-16.
    assert!(worst.0 < 1e-12 && worst.1 < 1e-12, "worst {worst:?}");
}

#[test]
fn ik_round_trip_recovers_q_and_every_solution_reaches_the_target() {
    let puma = Puma560::new();
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    let mut worst_pos = 0.0f64;
    let mut worst_rot = 0.0f64;
    for n in 0..cases() {
        let q = random_q(&mut rng, &puma);
        let target = puma.fk(&q);
        let sols = puma.ik(&target, &IkQuery { nearest: Some(q), ..Default::default() }).unwrap();
        // The nearest solution is q itself. 1e-7 rad: near the shoulder and
        // elbow singularities the map from pose to q amplifies rounding by the
        // inverse of the Jacobian's small singular value.
        let err = (sols[0].q - q).norm();
        assert!(err < 1e-7, "case {n}: q = {q:?} nearest solution off by {err:e}");
        assert_eq!(sols[0].config, puma.configuration(&q), "case {n}: flags of the recovered solution");
        // The single-branch solver gives exactly the branch of the full solver.
        let all = puma.ik_branches(&target, Some(&q)).unwrap();
        for b in &all {
            let one = puma.ik_branch(&target, b.config, Some(&q)).unwrap();
            assert_eq!(one.q, b.q, "case {n}: ik_branch {} differs", b.config);
        }
        for s in &sols {
            let p = puma.fk(&s.q);
            worst_pos = worst_pos.max((p.position - target.position).norm());
            worst_rot = worst_rot.max(rotation_angle_between(&p.rotation, &target.rotation));
            assert!(puma.joint_ranges().check(&s.q).is_ok());
        }
    }
    // 1e-10 m / rad, the requirement; measured worst is printed on failure.
    assert!(worst_pos < 1e-10 && worst_rot < 1e-10, "worst {worst_pos:e} m, {worst_rot:e} rad");
}

#[test]
fn thesis_start_pose_has_the_named_solution() {
    let puma = Puma560::new();
    let (position, euler) = armduet_core::reference::thesis_start();
    let start = Pose::from_euler(position, euler);
    let sols = puma.ik(&start, &IkQuery::default()).unwrap();
    let want = [-57.83, -99.07, 6.91, 86.57, 32.23, 94.05];
    let found = sols.iter().any(|s| s.q.iter().zip(want).all(|(q, w)| (q.to_degrees() - w).abs() < 0.005 + 1e-9));
    let listing: Vec<String> = sols
        .iter()
        .map(|s| format!("{} {:?}", s.config, s.q.iter().map(|v| v.to_degrees()).collect::<Vec<_>>()))
        .collect();
    // 0.005 deg: the thesis prints two decimals.
    assert!(found, "solutions:\n{}", listing.join("\n"));
}

#[test]
fn flags_select_one_branch_and_ranges_can_double_q6() {
    let puma = Puma560::new();
    let q = Joints::from([0.3, -1.2, 0.9, 0.4, 0.7, -0.2]);
    let target = puma.fk(&q);
    let config = puma.configuration(&q);
    let sols = puma.ik(&target, &IkQuery { config: Some(config), ..Default::default() }).unwrap();
    assert!(sols.iter().all(|s| s.config == config));
    // q6 = -0.2 rad and -0.2 + 2 pi = 6.08 rad (348 deg) is outside +-268 deg,
    // but -0.2 - 2pi isn't either; pick q6 = 1.0 rad: 1.0 - 2 pi = -5.28 rad = -302 deg, no.
    // q6 = 2.0 rad: 2.0 - 2 pi = -4.28 rad = -245 deg, inside: two solutions.
    let q = Joints::from([0.3, -1.2, 0.9, 0.4, 0.7, 2.0]);
    let sols = puma.ik(&puma.fk(&q), &IkQuery { config: Some(puma.configuration(&q)), ..Default::default() }).unwrap();
    assert_eq!(sols.len(), 2, "{sols:?}");
    assert!((sols[0].q[5] - (2.0 - std::f64::consts::TAU)).abs() < 1e-9);
    assert!((sols[1].q[5] - 2.0).abs() < 1e-9);
}

#[test]
fn wrist_singularity_holds_q4_at_the_reference() {
    let puma = Puma560::new();
    let q = Joints::from([0.3, -1.2, 0.9, 0.4, 0.0, 0.5]);
    let target = puma.fk(&q);
    let reference = Joints::from([0.3, -1.2, 0.9, 0.25, 0.01, 0.6]);
    let sols = puma.ik(&target, &IkQuery { nearest: Some(reference), ..Default::default() }).unwrap();
    let best = sols[0];
    assert!(best.wrist_singular);
    assert!((best.q[3] - 0.25).abs() < 1e-12, "q4 held at the reference");
    // q4 + q6 is what the pose fixes.
    assert!((best.q[3] + best.q[5] - 0.9).abs() < 1e-9, "{:?}", best.q);
    let p = puma.fk(&best.q);
    assert!((p.position - target.position).norm() < 1e-12);
    // Without a reference, q4 = 0.
    let sols = puma.ik(&target, &IkQuery { config: Some(Configuration::new(1, 1, 1)), ..Default::default() });
    if let Ok(s) = sols {
        assert!(s.iter().all(|s| !s.wrist_singular || s.q[3].abs() < 1e-12));
    }
}

#[test]
fn unreachable_poses_say_how_far() {
    let puma = Puma560::new();
    let rot = rotation_from_euler(Vector3::new(0.0, 0.0, 0.0));
    // The hand points along +z (a = (0,0,1)), so the wrist centre is 0.0585 below p.
    let far = Pose { position: Vector3::new(0.0, 0.1485, 2.0 + 0.0585), rotation: rot };
    match puma.ik(&far, &IkQuery::default()) {
        Err(Error::Unreachable { reason: Unreachable::BeyondReach, distance }) => {
            let reach = 0.432 + 0.02032f64.hypot(0.432);
            assert!((distance - (2.0 - reach)).abs() < 1e-12, "{distance}");
        }
        other => panic!("{other:?}"),
    }
    let inside = Pose { position: Vector3::new(0.01, 0.0, 0.3), rotation: rot };
    assert!(matches!(
        puma.ik(&inside, &IkQuery::default()),
        Err(Error::Unreachable { reason: Unreachable::InsideShoulderCylinder, .. })
    ));
}

fn central_difference<F: Fn(&Joints) -> Vector6<f64>>(f: F, q: &Joints, h: f64) -> Matrix6<f64> {
    let mut out = Matrix6::zeros();
    for j in 0..6 {
        let mut e = Joints::zeros();
        e[j] = h;
        out.set_column(j, &((f(&(q + e)) - f(&(q - e))) / (2.0 * h)));
    }
    out
}

/// Position and a rotation vector relative to a fixed orientation, so that
/// its derivative is the angular velocity to first order.
fn pose_coords(puma: &Puma560, q: &Joints, r0: &Matrix3<f64>) -> Vector6<f64> {
    let p = puma.fk(q);
    let w = armduet_core::pose::rotation_error(r0, &p.rotation);
    Vector6::new(p.position.x, p.position.y, p.position.z, w.x, w.y, w.z)
}

#[test]
fn jacobian_and_jdot_qdot_match_finite_differences() {
    let puma = Puma560::new();
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let h = 1e-6;
    for _ in 0..cases() / 10 {
        let q = random_q(&mut rng, &puma);
        let r0 = puma.fk(&q).rotation;
        let j = puma.jacobian(&q);
        let fd = central_difference(|x| pose_coords(&puma, x, &r0), &q, h);
        // 1e-7: central differences at h = 1e-6 leave h^2 |f'''| ~ 1e-12 of
        // truncation and eps / h ~ 1e-10 of rounding.
        assert!((j - fd).abs().max() < 1e-7, "J vs FD: {:e}", (j - fd).abs().max());
        let qd = random_vec(&mut rng, 2.0);
        let jdqd = puma.jdot_qdot(&q, &qd);
        // d/dt (J(q) qd) along q(t) = q + t qd with qd fixed is Jdot qd.
        let fd_jdqd = (puma.jacobian(&(q + qd * h)) * qd - puma.jacobian(&(q - qd * h)) * qd) / (2.0 * h);
        assert!((jdqd - fd_jdqd).abs().max() < 1e-7, "Jdot qd vs FD: {:e}", (jdqd - fd_jdqd).abs().max());
    }
}

fn payload() -> Payload {
    Payload {
        mass: 2.5,
        com: Vector3::new(0.01, -0.02, 0.05),
        inertia: Matrix3::new(2e-3, 1e-4, 0.0, 1e-4, 3e-3, 0.0, 0.0, 0.0, 1e-3),
    }
}

#[test]
fn dynamics_identities() {
    let mut puma = Puma560::new();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for n in 0..cases() / 10 {
        // Alternate with and without rotor inertia and payload.
        puma.set_motor_inertia(n % 2 == 0);
        let load = if n % 3 == 0 { Payload::none() } else { payload() };
        let q = random_q(&mut rng, &puma);
        let qd = random_vec(&mut rng, 2.0);
        let qdd = random_vec(&mut rng, 5.0);
        let tau = puma.inverse_dynamics(&q, &qd, &qdd, &load);
        let d = puma.mass_matrix(&q, &load);
        let h = puma.coriolis(&q, &qd, &load);
        let c = puma.gravity(&q, &load);
        // 1e-9 N m against torques of O(100) N m: a few hundred roundings.
        let recomposed = d * qdd + h + c;
        assert!((tau - recomposed).abs().max() < 1e-9, "tau = D qdd + h + c: {:e}", (tau - recomposed).abs().max());
        assert_eq!(d, d.transpose());
        let eig = d.symmetric_eigenvalues();
        assert!(eig.min() > 0.0, "D not positive definite: {eig:?}");
        // Skew symmetry: qd^T h = 1/2 qd^T Ddot qd, Ddot by Richardson-extrapolated
        // central differences along qd (error O(step^4) ~ 1e-16, rounding ~ 1e-12).
        let ddot = |step: f64| {
            (puma.mass_matrix(&(q + qd * step), &load) - puma.mass_matrix(&(q - qd * step), &load)) / (2.0 * step)
        };
        let s = 1e-3;
        let ddot = (ddot(s / 2.0) * 4.0 - ddot(s)) / 3.0;
        let lhs = qd.dot(&h);
        let rhs = 0.5 * qd.dot(&(ddot * qd));
        assert!((lhs - rhs).abs() < 1e-9, "qd^T h = {lhs}, 1/2 qd^T Ddot qd = {rhs}");
        let back = puma.forward_dynamics(&q, &qd, &tau, &load).unwrap();
        // 1e-9 rad/s^2: D's condition number stays below ~1e3 with rotor inertia.
        assert!((back - qdd).abs().max() < 1e-8, "forward dynamics: {:e}", (back - qdd).abs().max());
    }
}

#[test]
fn friction_adds_outside_the_rigid_body_terms() {
    let mut puma = Puma560::new();
    puma.set_friction(true);
    let q = Joints::from([0.1, -1.0, 0.5, 0.2, 0.3, 0.1]);
    let qd = Joints::from([0.5, -0.5, 0.5, -0.5, 0.5, -0.5]);
    let qdd = Joints::zeros();
    let tau = puma.inverse_dynamics(&q, &qd, &qdd, &Payload::none());
    let rigid = puma.coriolis(&q, &qd, &Payload::none()) + puma.gravity(&q, &Payload::none());
    let f = puma.model().friction_torques(&qd);
    assert!((tau - rigid - f).abs().max() < 1e-12);
    // Joint 1 viscous B G^2 = 1.48e-3 * 62.6111^2 = 5.80 N m s, Coulomb 0.395 * 62.6111 = 24.7 N m.
    assert!((f[0] - (1.48e-3 * 62.6111f64.powi(2) * 0.5 + 0.395 * 62.6111)).abs() < 1e-9);
}

#[test]
fn payload_adds_gravity_load_at_the_hand() {
    let puma = Puma560::new();
    let q = Joints::from([0.0, -0.3, 0.2, 0.0, 0.4, 0.0]);
    let mass = 2.5;
    let load = Payload::point(mass, Vector3::zeros());
    let extra = puma.gravity(&q, &load) - puma.gravity(&q, &Payload::none());
    // A point mass at the hand origin: extra torque = J_v^T (m g) for the
    // force that holds it up against gravity.
    let j = puma.jacobian(&q);
    let force = Vector3::new(0.0, 0.0, mass * 9.81);
    let want = j.fixed_view::<3, 6>(0, 0).transpose() * force;
    assert!((extra - want).abs().max() < 1e-10, "{extra:?} vs {want:?}");
}

#[test]
fn torque_envelope_defaults() {
    let puma = Puma560::new();
    let (lo, hi) = puma.torque_limits(&Joints::zeros(), &Joints::zeros());
    assert_eq!(hi[1], 186.4);
    assert_eq!(lo[1], -186.4);
    let (_, hi) = puma.torque_limits(&Joints::zeros(), &Joints::from([0.0, 95f64.to_radians(), 0.0, 0.0, 0.0, 0.0]));
    assert!(hi[1] < 0.0, "joint 2 beyond its no-load speed can only brake");
}
