//! The fused posing of [`ArmPoser`] (standard DH, twists 0 and +-90 deg)
//! against the general path (link frames, then [`ArmGeometry::pose_into`]),
//! and the state-pair entry [`ArmPair`] against [`arm_arm_distance`].
//!
//! Tolerance 1e-12 m throughout: both paths compute the same DH product of
//! six links on metre-scale numbers, in another order and with a sine
//! within 1 ulp of libm's, so they differ by a few ulp of a metre per step
//! (about 1e-15 m; the largest seen here: 1.0e-15 m between end points, 5.6e-16 m between distances); a wrong sign, twist or frame
//! index shows as millimetres to metres. 1e-12 leaves three decades of
//! room for rounding and none for an error.

use armduet_core::collide::{arm_arm_distance, ArmGeometry, ArmPair, ArmPoser, PosedArm, Tool};
use armduet_core::dh::{DhChain, DhLink};
use armduet_core::error::Error;
use armduet_core::pose::Pose;
use armduet_core::puma560::thesis_chain;
use nalgebra::{Rotation3, Unit, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V3 = Vector3<f64>;
type V6 = Vector6<f64>;

const TOLERANCE: f64 = 1e-12;

fn random_q(rng: &mut ChaCha8Rng) -> V6 {
    // Beyond one turn too: the sine's range reduction is part of the path.
    V6::from_fn(|_, _| rng.random_range(-7.0..7.0))
}

fn random_base(rng: &mut ChaCha8Rng) -> Pose {
    let axis = Unit::new_normalize(V3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), 1.0));
    Pose {
        position: V3::new(rng.random_range(-2.0..2.0), rng.random_range(-2.0..2.0), rng.random_range(-0.5..0.5)),
        rotation: Rotation3::from_axis_angle(&axis, rng.random_range(-3.0..3.0)).into_inner(),
    }
}

/// Largest distance between corresponding capsule ends, and radii equal.
fn worst_gap(x: &PosedArm, y: &PosedArm) -> f64 {
    assert_eq!(x.kinds(), y.kinds());
    assert_eq!(x.frames(), y.frames());
    x.capsules()
        .iter()
        .zip(y.capsules())
        .map(|(p, q)| {
            assert_eq!(p.radius(), q.radius());
            (p.a() - q.a()).norm().max((p.b() - q.b()).norm())
        })
        .fold(0.0, f64::max)
}

fn puma_with_tool() -> ArmGeometry {
    ArmGeometry::puma560()
        .with_tool(Tool::Capsule { a: V3::new(0.0, 0.0, 0.02), b: V3::new(0.05, 0.0, 0.15), radius: 0.03 })
        .unwrap()
        .with_part(ArmGeometry::puma560_pedestal())
        .unwrap()
}

#[test]
fn fused_posing_equals_the_general_path() {
    let chain = thesis_chain();
    let mut rng = ChaCha8Rng::seed_from_u64(141);
    let mut worst: f64 = 0.0;
    for geometry in [ArmGeometry::puma560(), puma_with_tool(), ArmGeometry::wrist_sphere(0.07).unwrap()] {
        for _ in 0..2000 {
            let base = random_base(&mut rng);
            let poser = ArmPoser::dh(&geometry, &chain, &base).unwrap();
            assert!(poser.is_fused(), "the PUMA 560's twists are 0 and +-90 deg");
            let q = random_q(&mut rng);
            let fused = poser.pose(&q).unwrap();
            let general = geometry.pose(&base, &chain.frames(&q)).unwrap();
            worst = worst.max(worst_gap(&fused, &general));
        }
    }
    eprintln!("fused against general posing: largest end-point gap {worst:e} m");
    assert!(worst <= TOLERANCE, "fused and general posing differ by {worst:e} m");
}

#[test]
fn other_twists_and_serial_chains_take_the_general_path() {
    let mut rng = ChaCha8Rng::seed_from_u64(142);
    let geometry = puma_with_tool();
    // A DH table with a 60 deg twist: not fused, the same as DhChain::frames.
    let mut odd = thesis_chain();
    odd.links[3] = DhLink { alpha: std::f64::consts::FRAC_PI_3, ..odd.links[3] };
    let serial = thesis_chain().to_chain();
    for _ in 0..500 {
        let base = random_base(&mut rng);
        let q = random_q(&mut rng);
        let poser = ArmPoser::dh(&geometry, &odd, &base).unwrap();
        assert!(!poser.is_fused());
        assert_eq!(poser.pose(&q).unwrap(), geometry.pose(&base, &odd.frames(&q)).unwrap());
        // The general chain of the same PUMA: its link frames are the DH
        // frames, so it agrees with the fused path to rounding.
        let general = ArmPoser::serial(&geometry, &serial, &base).unwrap();
        assert!(!general.is_fused());
        assert_eq!(general.pose(&q).unwrap(), geometry.pose(&base, &serial.link_frames(&q)).unwrap());
        let fused = ArmPoser::dh(&geometry, &thesis_chain(), &base).unwrap().pose(&q).unwrap();
        let gap = worst_gap(&fused, &general.pose(&q).unwrap());
        assert!(gap <= TOLERANCE, "fused and serial-chain posing differ by {gap:e} m");
    }
}

#[test]
fn state_pair_distance_equals_the_general_whole_arm_distance() {
    let chain = thesis_chain();
    let geometry = puma_with_tool();
    let mut rng = ChaCha8Rng::seed_from_u64(143);
    // Bases 1.3 m apart, facing each other (the bench's cell).
    let base_a = Pose::identity();
    let base_b = Pose {
        position: V3::new(1.3, 0.0, 0.0),
        rotation: Rotation3::from_axis_angle(&V3::z_axis(), std::f64::consts::PI).into_inner(),
    };
    let mut pair = ArmPair::new(
        ArmPoser::dh(&geometry, &chain, &base_a).unwrap(),
        ArmPoser::dh(&ArmGeometry::puma560(), &chain, &base_b).unwrap(),
    );
    let (mut colliding, mut worst): (usize, f64) = (0, 0.0);
    for _ in 0..3000 {
        // Arm A swings in front of arm B (as the bench draws them), so that
        // both colliding and clear pairs occur.
        let q = |rng: &mut ChaCha8Rng| {
            V6::new(
                rng.random_range(-1.3..0.3),
                rng.random_range(-1.0..0.0),
                rng.random_range(0.5..2.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
        };
        let (qa, qb) = (q(&mut rng), q(&mut rng));
        let fast = pair.distance(&qa, &qb).unwrap();
        let a = geometry.pose(&base_a, &chain.frames(&qa)).unwrap();
        let b = ArmGeometry::puma560().pose(&base_b, &chain.frames(&qb)).unwrap();
        let general = arm_arm_distance(&a, &b);
        worst = worst.max((fast.separation.distance - general.separation.distance).abs());
        assert_eq!((fast.part_a, fast.part_b), (general.part_a, general.part_b));
        assert!((fast.separation.point_a - general.separation.point_a).norm() <= TOLERANCE);
        colliding += usize::from(general.separation.distance < 0.0);
        assert_eq!(pair.posed()[0], pair.arms()[0].pose(&qa).unwrap(), "the scratch holds the last pose");
    }
    eprintln!("state-pair distance against the general path: largest difference {worst:e} m, {colliding} colliding");
    assert!(worst <= TOLERANCE, "state-pair distance differs by {worst:e} m");
    assert!(colliding > 0 && colliding < 3000, "{colliding} of 3000 colliding: both kinds must be seen");
}

#[test]
fn bad_joint_angles_and_bases_are_named() {
    let chain: DhChain = thesis_chain();
    let geometry = ArmGeometry::puma560();
    let poser = ArmPoser::dh(&geometry, &chain, &Pose::identity()).unwrap();
    let mut q = V6::zeros();
    q[4] = f64::NAN;
    match poser.pose(&q) {
        Err(Error::NonFinite { name: "q", index: 4, .. }) => {}
        other => panic!("expected NonFinite q[4], got {other:?}"),
    }
    let mut base = Pose::identity();
    base.rotation[(0, 0)] = 2.0;
    assert!(matches!(ArmPoser::dh(&geometry, &chain, &base), Err(Error::NotARotation { .. })));
    base = Pose::identity();
    base.position.y = f64::INFINITY;
    assert!(ArmPoser::dh(&geometry, &chain, &base).is_err());
}
