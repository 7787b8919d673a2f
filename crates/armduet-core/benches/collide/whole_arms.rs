//! The whole-arm cases: two PUMA 560s, all capsule pairs with both arms'
//! forward kinematics (the general path and the fused [`ArmPair`]), the
//! swept check and the whole-arm collision map.

use std::hint::black_box;

use armduet_core::collide::{
    arm_arm_distance, arm_collision_map, capsule_capsule, detect_swept_arms, ArmGeometry, ArmPair, ArmPath, ArmPoser,
    ArmSamples, ArmTrack, MapTime, PosedArm,
};
use armduet_core::pose::Pose;
use armduet_core::puma560::thesis_chain;
use nalgebra::{Rotation3, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use crate::{report, time};

type V3 = Vector3<f64>;
type V6 = Vector6<f64>;

/// Two PUMA 560s with their bases 1.3 m apart, facing each other.
fn bases() -> [Pose; 2] {
    let b = Pose {
        position: V3::new(1.3, 0.0, 0.0),
        rotation: Rotation3::from_axis_angle(&V3::z_axis(), std::f64::consts::PI).into_inner(),
    };
    [Pose::identity(), b]
}

/// Joint vectors from `a` to `b` over `n` set points with a smooth
/// accelerate/decelerate law.
fn joint_line(a: V6, b: V6, n: usize) -> Vec<V6> {
    (0..n)
        .map(|k| {
            let u = k as f64 / (n - 1) as f64;
            a + (b - a) * (u * u * (3.0 - 2.0 * u))
        })
        .collect()
}

pub(crate) fn whole_arms(passes: usize) {
    let chain = thesis_chain();
    let geometry = ArmGeometry::puma560();
    let [base_a, base_b] = bases();
    println!();
    println!("whole arms: two PUMA 560s (6 capsules each), bases 1.3 m apart, facing");

    // State pairs: arm A swings through the region in front of arm B.
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let states: Vec<(V6, V6)> = (0..1000)
        .map(|_| {
            let mut q = || {
                V6::new(
                    rng.random_range(-1.3..0.3),
                    rng.random_range(-1.0..0.0),
                    rng.random_range(0.5..2.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                )
            };
            (q(), q())
        })
        .collect();
    let (mut pa, mut pb) = (PosedArm::default(), PosedArm::default());
    let mut colliding = 0;
    for (qa, qb) in &states {
        geometry.pose_into(&base_a, &chain.frames(qa), &mut pa).unwrap();
        geometry.pose_into(&base_b, &chain.frames(qb), &mut pb).unwrap();
        if arm_arm_distance(&pa, &pb).separation.distance < 0.0 {
            colliding += 1;
        }
    }
    println!("  {} random state pairs, {colliding} of them colliding", states.len());
    let n = states.len() as f64;
    report(
        "FK of both arms + pose + whole-arm distance (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (qa, qb) in black_box(&states) {
                geometry.pose_into(&base_a, &chain.frames(qa), &mut pa).unwrap();
                geometry.pose_into(&base_b, &chain.frames(qb), &mut pb).unwrap();
                acc += arm_arm_distance(&pa, &pb).separation.distance;
            }
            acc
        }),
    );
    // The fused path: both arms posed from q into reusable storage.
    let mut pair = ArmPair::new(
        ArmPoser::dh(&geometry, &chain, &base_a).unwrap(),
        ArmPoser::dh(&geometry, &chain, &base_b).unwrap(),
    );
    assert!(pair.arms()[0].is_fused() && pair.arms()[1].is_fused());
    report(
        "ArmPair::distance: fused FK + pose + distance (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (qa, qb) in black_box(&states) {
                acc += pair.distance(qa, qb).unwrap().separation.distance;
            }
            acc
        }),
    );
    report(
        "fused FK + pose of both arms, no distance (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let [poser_a, poser_b] = pair.arms();
            for (qa, qb) in black_box(&states) {
                poser_a.pose_into(qa, &mut pa).unwrap();
                poser_b.pose_into(qb, &mut pb).unwrap();
            }
            pa.capsules()[0].a().x + pb.capsules()[0].a().x
        }),
    );
    report(
        "FK of both arms + pose + all 36 pairs, no pruning (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = f64::INFINITY;
            for (qa, qb) in black_box(&states) {
                geometry.pose_into(&base_a, &chain.frames(qa), &mut pa).unwrap();
                geometry.pose_into(&base_b, &chain.frames(qb), &mut pb).unwrap();
                for x in pa.capsules() {
                    for y in pb.capsules() {
                        acc = acc.min(capsule_capsule(x, y).distance);
                    }
                }
            }
            acc
        }),
    );
    let frames: Vec<_> = states.iter().map(|(qa, qb)| (chain.frames(qa), chain.frames(qb))).collect();
    let posed: Vec<_> = frames
        .iter()
        .map(|(fa, fb)| (geometry.pose(&base_a, fa).unwrap(), geometry.pose(&base_b, fb).unwrap()))
        .collect();
    report(
        "pose both arms from their frames (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            for (fa, fb) in black_box(&frames) {
                geometry.pose_into(&base_a, fa, &mut pa).unwrap();
                geometry.pose_into(&base_b, fb, &mut pb).unwrap();
            }
            pa.capsules()[0].a().x + pb.capsules()[0].a().x
        }),
    );
    report(
        "whole-arm distance of posed arms (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (a, b) in black_box(&posed) {
                acc += arm_arm_distance(a, b).separation.distance;
            }
            acc
        }),
    );
    report(
        "one capsule-capsule distance (per pair, 36 per state pair)",
        "ns",
        36.0 * n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (a, b) in black_box(&posed) {
                for x in a.capsules() {
                    for y in b.capsules() {
                        acc += armduet_core::collide::separation::capsule_capsule(x, y).distance;
                    }
                }
            }
            acc
        }),
    );
    report(
        "FK of both arms only (per state pair)",
        "ns",
        n,
        time(passes / 10, || {
            let mut acc = 0.0;
            for (qa, qb) in black_box(&states) {
                acc += chain.frames(qa)[6].position.x + chain.frames(qb)[6].position.x;
            }
            acc
        }),
    );

    // The swept check and the map on 200-set-point motions whose forearms
    // cross: arm A swings about its waist in front of arm B, which reaches
    // towards A.
    let k = 200;
    let qa = joint_line(V6::new(-1.3, -0.5, 1.2, 0.0, 0.3, 0.0), V6::new(0.3, -0.3, 1.0, 0.5, 0.6, 0.3), k);
    let qb = joint_line(V6::new(0.4, -0.8, 1.6, 0.0, 0.2, 0.0), V6::new(-0.4, -0.4, 1.1, -0.4, 0.5, 0.2), k);
    let frames_a: Vec<_> = qa.iter().map(|q| chain.frames(q)).collect();
    let frames_b: Vec<_> = qb.iter().map(|q| chain.frames(q)).collect();
    let build = |fa: &[[Pose; 7]], fb: &[[Pose; 7]]| {
        let ta = ArmTrack::new(ArmSamples::linear(&geometry, &base_a, fa, &qa).unwrap(), 0.01, 0.0).unwrap();
        let tb = ArmTrack::new(ArmSamples::linear(&geometry, &base_b, fb, &qb).unwrap(), 0.01, 0.0).unwrap();
        (ta, tb)
    };
    let (ta, tb) = build(&frames_a, &frames_b);
    let sw = detect_swept_arms(&ta, &tb, 0.01).unwrap();
    println!(
        "  swept, {k} x {k} set points at 10 ms: {} contact interval(s) {:?}, min distance {:.4} m",
        sw.contacts.len(),
        sw.contacts.iter().map(|c| (c.interval.start, c.interval.end)).collect::<Vec<_>>(),
        sw.min_distance
    );
    let per = (k - 1) as f64;
    report(
        "swept check, two arms, clearance 1 cm (per servo interval)",
        "ns",
        per,
        time(passes / 10, || detect_swept_arms(black_box(&ta), black_box(&tb), 0.01).unwrap()),
    );
    report(
        "FK + posing + deviation bounds + swept check (per servo interval)",
        "ns",
        per,
        time(passes / 10, || {
            let fa: Vec<_> = qa.iter().map(|q| chain.frames(q)).collect();
            let fb: Vec<_> = qb.iter().map(|q| chain.frames(q)).collect();
            let (ta, tb) = build(&fa, &fb);
            detect_swept_arms(&ta, &tb, 0.01).unwrap()
        }),
    );

    // Map: arm A's 200 instants against arm B's path, sampled at its 200 set points.
    let lengths: Vec<f64> = {
        let mut acc = 0.0;
        let mut v = vec![0.0];
        for w in qb.windows(2) {
            acc += (chain.fk(&w[1]).position - chain.fk(&w[0]).position).norm();
            v.push(acc);
        }
        v
    };
    let path = ArmPath::new(ArmSamples::linear(&geometry, &base_b, &frames_b, &qb).unwrap(), lengths.clone()).unwrap();
    let map = arm_collision_map(&ta, &path, 0.01, MapTime::Cells).unwrap();
    println!(
        "  map of {k} x {k}: {} intervals, {} region(s) {:?}",
        map.intervals().len(),
        map.regions().len(),
        map.regions().iter().map(|r| (r.k_start, r.k_end, r.length_start, r.length_end)).collect::<Vec<_>>()
    );
    report(
        "whole-arm collision map, 200 x 200, time cells",
        "us",
        1.0,
        time(passes / 10, || arm_collision_map(black_box(&ta), black_box(&path), 0.01, MapTime::Cells).unwrap()),
    );
    report(
        "whole-arm collision map, 200 x 200, instants",
        "us",
        1.0,
        time(passes / 10, || arm_collision_map(black_box(&ta), black_box(&path), 0.01, MapTime::Instants).unwrap()),
    );
    report(
        "FK + posing + bounds of both + map, 200 x 200, time cells",
        "us",
        1.0,
        time(passes / 10, || {
            let fa: Vec<_> = qa.iter().map(|q| chain.frames(q)).collect();
            let fb: Vec<_> = qb.iter().map(|q| chain.frames(q)).collect();
            let ta = ArmTrack::new(ArmSamples::linear(&geometry, &base_a, &fa, &qa).unwrap(), 0.01, 0.0).unwrap();
            let path =
                ArmPath::new(ArmSamples::linear(&geometry, &base_b, &fb, &qb).unwrap(), lengths.clone()).unwrap();
            arm_collision_map(&ta, &path, 0.01, MapTime::Cells).unwrap()
        }),
    );
}
