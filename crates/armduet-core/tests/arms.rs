//! Every arm family against the others: the general chain against the
//! PUMA 560's closed forms, the DH form against the chain, the analytic IK
//! of the OPW and UR families and the numerical fallback (round trips),
//! the dynamics identities of the general chain, the registry's data files
//! and the URDF loader's errors.
//!
//! `ARMDUET_ARM_CASES` sets the seeded configurations per arm (default 10,000,
//! the issue's count; the numerical solver gets half as many poses).

use std::sync::Arc;

use armduet_core::dh::DhForm;
use armduet_core::dynamics::Payload;
use armduet_core::error::Error;
use armduet_core::opw::{opw_wrist_centre, OpwParameters};
use armduet_core::pose::{rotation_angle_between, Pose};
use armduet_core::prelude::*;
use armduet_core::registry;
use armduet_core::urdf::arm_from_urdf;
use nalgebra::{Matrix3, Matrix6, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn cases() -> usize {
    std::env::var("ARMDUET_ARM_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(10_000)
}

fn random_q(rng: &mut ChaCha8Rng, arm: &dyn Arm) -> Joints {
    let r = arm.joint_ranges();
    // Ranges wider than a turn are sampled over one turn about zero.
    Joints::from_fn(|i, _| rng.random_range(r.min[i].max(-3.1)..r.max[i].min(3.1)))
}

fn random_vec(rng: &mut ChaCha8Rng, scale: f64) -> Joints {
    Joints::from_fn(|_, _| rng.random_range(-scale..scale))
}

fn payload() -> Payload {
    Payload {
        mass: 2.0,
        com: Vector3::new(0.01, -0.02, 0.05),
        inertia: Matrix3::from_diagonal(&Vector3::new(2e-3, 3e-3, 1e-3)),
    }
}

#[test]
fn puma_general_chain_equals_the_closed_forms() {
    let puma = Puma560::new();
    // Rotor inertia off, friction on, lunar gravity: read from `model` at each call.
    let variant = Puma560::with_options(false, true, 1.62);
    let chain = puma.chain_model().chain();
    let load = payload();
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut worst = [0.0f64; 7];
    for _ in 0..cases() {
        let q = random_q(&mut rng, &puma);
        let (qd, qdd) = (random_vec(&mut rng, 2.0), random_vec(&mut rng, 5.0));
        let a = puma.fk(&q);
        let b = chain.fk(&q);
        worst[0] = worst[0].max((a.position - b.position).norm()).max((a.rotation - b.rotation).abs().max());
        let fa = puma.link_frames(&q);
        let fb = chain.link_frames(&q);
        for k in 0..7 {
            worst[1] = worst[1].max((fa[k].position - fb[k].position).norm());
        }
        worst[2] = worst[2].max((puma.model().chain.jacobian(&q) - chain.jacobian(&q)).abs().max());
        worst[3] = worst[3].max((puma.model().chain.jdot_qdot(&q, &qd) - chain.jdot_qdot(&q, &qd)).abs().max());
        let t_dh = puma.model().inverse_dynamics(&q, &qd, &qdd, &load);
        let t_gen = puma.chain_model().inverse_dynamics(&q, &qd, &qdd, &load);
        worst[4] = worst[4].max((t_dh - t_gen).abs().max());
        // CRBA (the PUMA's mass matrix now) against the Newton-Euler columns it replaced.
        let m_rne = puma.model().mass_matrix(&q, &load);
        let m_crba = puma.mass_matrix(&q, &load);
        worst[5] = worst[5].max((m_rne - m_crba).abs().max());
        worst[6] = worst[6]
            .max((puma.model().gravity_torques(&q, &load) - puma.chain_model().gravity_torques(&q, &load)).abs().max());
        // The arm's inverse dynamics (the general recursion with the DH
        // model's switches) against the DH recursion, rotor inertia and
        // friction switched both ways.
        for arm in [&puma, &variant] {
            let dh = arm.model().inverse_dynamics(&q, &qd, &qdd, &load);
            worst[4] = worst[4].max((arm.inverse_dynamics(&q, &qd, &qdd, &load) - dh).abs().max());
            let c = arm.model().coriolis_torques(&q, &qd, &load);
            worst[4] = worst[4].max((arm.coriolis(&q, &qd, &load) - c).abs().max());
            let g = arm.model().gravity_torques(&q, &load);
            worst[6] = worst[6].max((arm.gravity(&q, &load) - g).abs().max());
        }
    }
    // FK, frames, Jacobians: 1e-14 m. The same products of unit factors and
    // sub-metre lengths in another order: rounding only.
    assert!(worst[0] < 1e-14 && worst[1] < 1e-14 && worst[2] < 1e-14 && worst[3] < 1e-13, "{worst:?}");
    // Torques and inertias: 1e-12 N m / kg m^2 on values up to ~100 N m and
    // ~5 kg m^2: relative 1e-14, rounding of two orderings of the same sums.
    assert!(worst[4] < 1e-12 && worst[5] < 1e-13 && worst[6] < 1e-12, "{worst:?}");
}

fn all_arms() -> Vec<(String, Arc<dyn Arm>)> {
    registry::names().into_iter().map(|n| (n.to_string(), registry::arm(n).unwrap())).collect()
}

#[test]
fn registry_lists_every_data_file_and_refuses_unknown_names() {
    let names = registry::names();
    for n in ["puma560", "ur5e", "ur10e", "kuka_kr6_r900", "abb_irb2400"] {
        assert!(names.contains(&n), "{names:?}");
    }
    let err = registry::arm("ur7").unwrap_err();
    assert!(matches!(err, Error::Model { .. }), "{err}");
    let msg = err.to_string();
    assert!(msg.contains("\"ur7\"") && msg.contains("ur5e") && msg.contains("abb_irb2400"), "{msg}");
    for n in &names {
        let a = registry::serial_arm(n).unwrap();
        assert_eq!(a.info.joint_names.len(), if *n == "puma560" { 0 } else { 6 }, "{n}");
        if *n != "puma560" {
            assert!(!a.info.sources.is_empty() && a.smoothness_limits().is_some(), "{n}");
        }
    }
}

#[test]
fn every_arm_has_a_closed_form_family() {
    for (name, _) in all_arms() {
        let a = registry::serial_arm(&name).unwrap();
        let want = if name.starts_with("ur") { "ur" } else { "opw" };
        assert_eq!(a.family(), want, "{name}");
    }
}

#[test]
fn dh_form_reproduces_each_chain() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    for (name, arm) in all_arms() {
        let dh = DhForm::of_chain(arm.chain_model().chain()).unwrap();
        let mut worst = 0.0f64;
        for _ in 0..200 {
            let q = random_q(&mut rng, arm.as_ref());
            let a = arm.chain_model().chain().fk(&q);
            let b = dh.fk(&q);
            worst = worst.max((a.position - b.position).norm()).max((a.rotation - b.rotation).abs().max());
        }
        // 1e-13: two products of six rigid motions at metre scale.
        assert!(worst < 1e-13, "{name}: {worst:e}");
    }
}

#[test]
fn opw_tables_give_the_urdf_chains() {
    let kr6 = OpwParameters {
        a1: 0.025,
        a2: -0.035,
        b: 0.0,
        c1: 0.400,
        c2: 0.455,
        c3: 0.420,
        c4: 0.080,
        offsets: [0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0, 0.0],
        sign_corrections: [-1, 1, 1, -1, 1, -1],
    };
    let irb = OpwParameters {
        a1: 0.100,
        a2: -0.135,
        b: 0.0,
        c1: 0.615,
        c2: 0.705,
        c3: 0.755,
        c4: 0.085,
        offsets: [0.0, 0.0, -std::f64::consts::FRAC_PI_2, 0.0, 0.0, 0.0],
        sign_corrections: [1; 6],
    };
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    for (name, p) in [("kuka_kr6_r900", kr6), ("abb_irb2400", irb)] {
        let arm = registry::arm(name).unwrap();
        let chain = p.chain().unwrap();
        for _ in 0..500 {
            let q = random_q(&mut rng, arm.as_ref());
            let urdf = arm.fk(&q);
            let opw = chain.fk(&q);
            // The flange: same position; tool0 differs from the OPW flange frame by the URDF's fixed turn.
            assert!((urdf.position - opw.position).norm() < 1e-12, "{name} q {q:?}");
            let c = opw_wrist_centre(&p, &q);
            let wrist = arm.link_frames(&q)[5].position;
            assert!((c - wrist).norm() < 1e-12, "{name}: wrist centre {c:?} vs {wrist:?}");
        }
    }
}

fn round_trip(name: &str, arm: &dyn Arm, n: usize, seed: u64) -> (usize, [usize; 8]) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut recovered = 0;
    let mut counts = [0usize; 8];
    for k in 0..n {
        let q = random_q(&mut rng, arm);
        let target = arm.fk(&q);
        let sols = arm.ik_branches(&target, Some(&q)).unwrap_or_else(|e| panic!("{name} case {k}: {e}"));
        counts[sols.len() - 1] += 1;
        for s in &sols {
            let p = arm.fk(&s.q);
            let dp = (p.position - target.position).norm();
            let dr = rotation_angle_between(&p.rotation, &target.rotation);
            // The issue's 1e-10 m and 1e-10 rad for every returned solution.
            assert!(dp < 1e-10 && dr < 1e-10, "{name} case {k} {}: {dp:e} m {dr:e} rad", s.config);
            assert_eq!(arm.configuration(&s.q), s.config, "{name} case {k}: label of {:?}", s.q);
        }
        let wrap = |v: f64| armduet_core::pose::wrap_angle(v);
        let best = sols
            .iter()
            .map(|s| (0..6).map(|i| wrap(s.q[i] - q[i]).abs()).fold(0.0, f64::max))
            .fold(f64::INFINITY, f64::min);
        // Away from singularities (|det J| > 1e-3), the generating q is among the branches to 1e-7 rad.
        if arm.jacobian(&q).determinant().abs() > 1e-3 {
            assert!(best < 1e-7, "{name} case {k}: q {q:?} not recovered ({best:e} rad)");
            recovered += 1;
        }
    }
    (recovered, counts)
}

#[test]
fn analytic_ik_round_trips_for_every_arm() {
    for (i, (name, arm)) in all_arms().into_iter().enumerate() {
        let (recovered, counts) = round_trip(&name, arm.as_ref(), cases(), 20 + i as u64);
        eprintln!("{name}: {recovered} of {} recovered; branch counts (1..8 solutions): {counts:?}", cases());
        assert!(recovered * 10 > cases() * 9, "{name}: only {recovered} away from singularities");
        // The PUMA (a1 = 0, symmetric shoulder) always gives eight branches;
        // arms with a shoulder offset a1 (OPW) or a wrist offset (UR) lose the
        // branches whose other shoulder side cannot reach, never all.
        if name == "puma560" {
            assert_eq!(counts[7], cases(), "{name}: {counts:?}");
        }
    }
    // The PUMA as a general chain: the OPW-family solver gives the closed form's branches.
    let general = registry::puma_as_serial();
    assert_eq!(general.family(), "opw");
    round_trip("puma560 (general chain)", &general, cases() / 4, 30);
}

#[test]
fn general_chain_dynamics_identities() {
    let load = payload();
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    for (name, arm) in all_arms() {
        let m = arm.chain_model();
        for _ in 0..200 {
            let q = random_q(&mut rng, arm.as_ref());
            let (qd, qdd) = (random_vec(&mut rng, 2.0), random_vec(&mut rng, 5.0));
            let tau = m.inverse_dynamics(&q, &qd, &qdd, &load);
            let d = m.mass_matrix(&q, &load);
            let rebuilt = d * qdd + m.coriolis_torques(&q, &qd, &load) + m.gravity_torques(&q, &load);
            let scale = 1.0 + tau.abs().max();
            // 1e-12 relative: rounding of the two algorithms (RNE, CRBA).
            assert!((tau - rebuilt).abs().max() < 1e-12 * scale, "{name}: {:e}", (tau - rebuilt).abs().max());
            let sym = (d - d.transpose()).abs().max();
            assert!(sym < 1e-12 * (1.0 + d.abs().max()), "{name}: asymmetry {sym:e}");
            assert!(d.cholesky().is_some(), "{name}: D not positive definite");
            let back = m.forward_dynamics(&q, &qd, &tau, &load).unwrap();
            assert!((back - qdd).abs().max() < 1e-9, "{name}");
        }
    }
}

#[test]
fn numerical_ik_solves_a_chain_without_closed_form() {
    // The UR5e with its wrist-2 axis tilted by 1 deg: no closed form fits.
    let ur = registry::serial_arm("ur5e").unwrap();
    let c = *ur.chain_model().chain();
    let mut joints = *c.joints();
    let tilt = nalgebra::Rotation3::from_axis_angle(&Vector3::x_axis(), 1f64.to_radians());
    joints[4].rotation *= tilt.matrix();
    let chain = armduet_core::chain::SerialChain::assemble(joints, *c.offsets(), *c.link_in_body(), *c.tip());
    let arm = SerialArm::new(
        "tilted UR5e",
        chain,
        *ur.chain_model().links(),
        ur.chain_model().drives,
        *ur.joint_ranges(),
        *ur.torque_envelope(),
    )
    .unwrap();
    assert_eq!(arm.family(), "numeric");
    let n = cases() / 2;
    let mut rng = ChaCha8Rng::seed_from_u64(15);
    let mut found = 0;
    let mut branches = 0;
    for k in 0..n {
        let q = random_q(&mut rng, &arm);
        let target = arm.fk(&q);
        let Ok(sols) = arm.ik_branches(&target, None) else { continue };
        let mut hit = false;
        for s in &sols {
            let p = arm.fk(&s.q);
            assert!((p.position - target.position).norm() < 1e-10, "case {k}");
            assert!(rotation_angle_between(&p.rotation, &target.rotation) < 1e-10, "case {k}");
            hit = true;
        }
        found += usize::from(hit);
        branches += sols.len();
    }
    eprintln!("numeric: {found} of {n} reachable poses solved, {:.2} branches on average", branches as f64 / n as f64);
    // The issue's 99.9 % of reachable poses (every pose here is reachable: it is the FK of a q).
    assert!(found * 1000 >= n * 999, "{found} of {n}");
}

#[test]
fn urdf_round_trip_and_errors() {
    let good = r#"<robot name="six">
      <link name="base"/>
      <link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
      <link name="l2"><inertial><origin xyz="0.1 0 0"/><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
      <link name="l3"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
      <link name="l4"><inertial><mass value="1"/><inertia ixx="0.01" iyy="0.01" izz="0.01"/></inertial></link>
      <link name="l5"/>
      <link name="l6"><inertial><mass value="0.2"/><inertia ixx="0.001" iyy="0.001" izz="0.001"/></inertial></link>
      <link name="tool"/>
      <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="100" velocity="2"/></joint>
      <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="100" velocity="2"/></joint>
      <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0 0 0.4"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="100" velocity="2"/></joint>
      <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/><origin xyz="0.1 0 0"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="10" velocity="2"/></joint>
      <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/><origin xyz="0.3 0 0"/><axis xyz="0 1 0"/><limit lower="-2" upper="2" effort="10" velocity="2"/></joint>
      <joint name="j6" type="continuous"><parent link="l5"/><child link="l6"/><axis xyz="1 0 0"/></joint>
      <joint name="jt" type="fixed"><parent link="l6"/><child link="tool"/><origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/></joint>
    </robot>"#;
    let arm = arm_from_urdf(good, "six.urdf", None, None).unwrap();
    assert_eq!(arm.family(), "opw");
    assert_eq!(arm.info.missing_inertials, vec!["l5".to_string()]);
    let err = arm.check_dynamics().unwrap_err().to_string();
    assert!(err.contains("l5") && err.contains("inertial"), "{err}");
    let q = Joints::from([0.1, 0.2, -0.3, 0.4, 0.5, 0.6]);
    let p = arm.fk(&q);
    let sols = arm.ik(&p, &IkQuery { nearest: Some(q), ..Default::default() }).unwrap();
    assert!((sols[0].q - q).norm() < 1e-9);
    let bad = |text: &str, want: &[&str]| {
        let e = arm_from_urdf(text, "bad.urdf", None, None).unwrap_err();
        assert!(matches!(e, Error::Model { .. }), "{e}");
        let m = e.to_string();
        for w in want {
            assert!(m.contains(w), "{m:?} lacks {w:?}");
        }
    };
    bad("<robot name='x'><link name='a'></robot>", &["bad.urdf", "malformed"]);
    bad(
        &good.replace(r#"<joint name="j3" type="revolute">"#, r#"<joint name="j3" type="prismatic">"#),
        &["\"j3\"", "prismatic"],
    );
    bad(
        &good.replace(r#"<joint name="j4" type="revolute">"#, r#"<joint name="j4" type="fixed">"#),
        &["5 revolute", "six"],
    );
    bad(&good.replace(r#"<child link="tool"/>"#, r#"<child link="tool2"/>"#), &["tool2", "not defined"]);
    bad(
        &good.replace(
            r#"<limit lower="-2" upper="2" effort="100" velocity="2"/></joint>
      <joint name="j3""#,
            r#"</joint>
      <joint name="j3""#,
        ),
        &["\"j2\"", "limit"],
    );
    let extra = good.replace("</robot>", r#"<link name="l7"/><joint name="j7" type="revolute"><parent link="tool"/><child link="l7"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint></robot>"#);
    let e = arm_from_urdf(&extra, "seven.urdf", None, None).unwrap_err().to_string();
    assert!(e.contains("7 revolute") && e.contains("j7"), "{e}");
    // With tip_link the seventh joint is left out.
    assert!(arm_from_urdf(&extra, "seven.urdf", None, Some("tool")).is_ok());
}

#[test]
fn link_frames_of_the_puma_are_the_dh_frames() {
    let puma = Puma560::new();
    let q = Joints::from([0.3, -0.2, 0.5, 0.1, -0.4, 0.7]);
    assert_eq!(puma.link_frames(&q), puma.model().chain.frames(&q));
    let shared: Arc<dyn Arm> = Arc::new(puma.clone());
    assert_eq!(shared.link_frames(&q), puma.model().chain.frames(&q));
    assert_eq!(shared.fk(&q), puma.fk(&q));
    let _ = (Pose::identity(), Matrix6::<f64>::zeros());
}

#[test]
fn urdf_export_reads_back_as_the_same_arm() {
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let load = Payload::none();
    for (name, arm) in all_arms() {
        let text = armduet_core::urdf::to_urdf(arm.as_ref(), &name);
        let back = arm_from_urdf(&text, &name, None, None).unwrap();
        for _ in 0..50 {
            let q = random_q(&mut rng, arm.as_ref());
            let (qd, qdd) = (random_vec(&mut rng, 2.0), random_vec(&mut rng, 5.0));
            assert!((arm.fk(&q).position - back.fk(&q).position).norm() < 1e-12, "{name}");
            // Rotor inertia is not part of URDF: compare the rigid bodies.
            let a = arm.chain_model().inverse_dynamics(&q, &qd, &qdd, &load)
                - Joints::from_fn(|i, _| {
                    arm.chain_model().drives[i].reflected_inertia()
                        * qdd[i]
                        * f64::from(u8::from(arm.chain_model().motor_inertia))
                });
            let b = back.inverse_dynamics(&q, &qd, &qdd, &load);
            assert!((a - b).abs().max() < 1e-9, "{name}: {:e}", (a - b).abs().max());
        }
    }
}
