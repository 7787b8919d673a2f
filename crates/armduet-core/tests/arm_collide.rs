//! Whole arms, tools and fixed obstacles (issue 14) against independent
//! brute force: the exact distances against convex minimisation and dense
//! sampling, the chord deviation bound and the swept check against the
//! true motion sampled 1,000 times finer than the servo period, and the
//! whole-arm collision map against dense sampling of time and path. (The
//! distances are also checked against coal in
//! `tests/test_collide_bindings.py`.)
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1);
//! `ARMDUET_SWEPT_MOTIONS` sets the number of two-arm motions of the swept
//! check (default 100; the 2,000: see docs/testing.md for the time).

use std::f64::consts::PI;

use armduet_core::collide::arm::FRAME_COUNT;
use armduet_core::collide::{
    arm_arm_distance, arm_collision_map, arm_obstacle_distance, capsule_box, capsule_capsule, capsule_half_space,
    capsule_sphere, detect_swept_arms, detect_swept_obstacles, path_obstacle_contacts, sphere_sphere, ArmGeometry,
    ArmPath, ArmSamples, ArmTrack, Capsule, Cuboid, HalfSpace, JointBounds, MapTime, Part, PartKind, Shape, Sphere,
    Tool,
};
use armduet_core::dh::DhChain;
use armduet_core::error::Error;
use armduet_core::pose::Pose;
use armduet_core::puma560::thesis_chain;
use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

type V3 = Vector3<f64>;
type V6 = Vector6<f64>;

fn scale() -> usize {
    std::env::var("ARMDUET_COLLIDE_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1).max(1)
}

fn motions() -> usize {
    std::env::var("ARMDUET_SWEPT_MOTIONS").ok().and_then(|s| s.parse().ok()).unwrap_or(100).max(1)
}

fn progress(test: &str, case: usize, total: usize) {
    let every = (total / 10).max(1);
    if case > 0 && case % every == 0 && std::env::var("ARMDUET_QUIET").map_or(true, |v| v.is_empty() || v == "0") {
        eprintln!("{test}: {case}/{total} cases");
    }
}

fn unit(rng: &mut ChaCha8Rng) -> V3 {
    loop {
        let v = V3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

fn cube(rng: &mut ChaCha8Rng, half: f64) -> V3 {
    V3::new(rng.random_range(-half..half), rng.random_range(-half..half), rng.random_range(-half..half))
}

fn rotation(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    Rotation3::from_scaled_axis(unit(rng) * rng.random_range(0.0..PI)).into_inner()
}

fn random_capsule(rng: &mut ChaCha8Rng) -> Capsule {
    let a = cube(rng, 0.5);
    let b = match rng.random_range(0..10) {
        0 => a,                     // a sphere
        1 => a + unit(rng) * 1e-13, // below POINT_LENGTH
        _ => a + unit(rng) * rng.random_range(0.0..0.6),
    };
    Capsule::new(a, b, rng.random_range(0.0..0.15)).unwrap()
}

// ------------------------------------------------------------ brute force

/// Minimum of a convex function on [0, 1] by golden-section search to 1e-15.
fn convex_min(f: impl Fn(f64) -> f64) -> (f64, f64) {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let m1 = hi - g * (hi - lo);
        let m2 = lo + g * (hi - lo);
        if f(m1) <= f(m2) {
            hi = m2;
        } else {
            lo = m1;
        }
        if hi - lo < 1e-16 {
            break;
        }
    }
    let t = 0.5 * (lo + hi);
    let candidates = [(f(0.0), 0.0), (f(1.0), 1.0), (f(t), t)];
    candidates.into_iter().fold((f64::INFINITY, 0.0), |m, c| if c.0 < m.0 { c } else { m })
}

fn point_segment(p: &V3, a: &V3, b: &V3) -> f64 {
    let d = b - a;
    let t = if d.norm_squared() == 0.0 { 0.0 } else { ((p - a).dot(&d) / d.norm_squared()).clamp(0.0, 1.0) };
    (a + d * t - p).norm()
}

/// Segment-segment distance: the distance from a point of segment 1 to
/// segment 2 is convex in the point's parameter.
fn brute_segments(a: &Capsule, b: &Capsule) -> f64 {
    convex_min(|s| point_segment(&(a.a() + (a.b() - a.a()) * s), &b.a(), &b.b())).0
}

fn point_box(p: &V3, bx: &Cuboid) -> f64 {
    let l = bx.pose().rotation.transpose() * (p - bx.pose().position);
    let h = bx.half_extents();
    let q = V3::new(l.x.clamp(-h.x, h.x), l.y.clamp(-h.y, h.y), l.z.clamp(-h.z, h.z));
    (l - q).norm()
}

/// Penetration depth of a segment in a box, independently: the Minkowski
/// difference box - segment is the convex hull of the 16 points
/// (box vertex - segment end), and the depth is the least support value
/// max_v n . v over its face normals. Every face normal is the normal of a
/// plane through three of the points, and any other unit direction's
/// support value is at least the depth, so the least over all triples'
/// normals is the depth.
fn brute_depth(a: &Capsule, bx: &Cuboid) -> f64 {
    let r = bx.pose().rotation;
    let h = bx.half_extents();
    let mut pts = Vec::with_capacity(16);
    for sx in [-1.0, 1.0] {
        for sy in [-1.0, 1.0] {
            for sz in [-1.0, 1.0] {
                let v = bx.pose().position + r * V3::new(sx * h.x, sy * h.y, sz * h.z);
                pts.push(v - a.a());
                pts.push(v - a.b());
            }
        }
    }
    let support = |n: &V3| pts.iter().map(|p| n.dot(p)).fold(f64::NEG_INFINITY, f64::max);
    let mut best = f64::INFINITY;
    for i in 0..pts.len() {
        for j in i + 1..pts.len() {
            for k in j + 1..pts.len() {
                let n = (pts[j] - pts[i]).cross(&(pts[k] - pts[i]));
                if n.norm() < 1e-12 {
                    continue;
                }
                let n = n.normalize();
                best = best.min(support(&n)).min(support(&-n));
            }
        }
    }
    best
}

// ------------------------------------------------------------ distances

#[test]
fn capsule_distances_match_brute_force_and_are_consistent() {
    let mut rng = ChaCha8Rng::seed_from_u64(140);
    let n = 3000 * scale();
    let mut overlapping = [0usize; 4];
    for case in 0..n {
        progress("capsule distances", case, n);
        let a = random_capsule(&mut rng);
        let b = random_capsule(&mut rng);
        let s = Sphere::new(cube(&mut rng, 0.5), rng.random_range(0.0..0.2)).unwrap();
        let bx = Cuboid::new(
            Pose { position: cube(&mut rng, 0.3), rotation: rotation(&mut rng) },
            V3::new(rng.random_range(0.0..0.3), rng.random_range(0.0..0.3), rng.random_range(0.0..0.3)),
        )
        .unwrap();
        let hs = HalfSpace::new(unit(&mut rng), rng.random_range(-0.3..0.3)).unwrap();
        // Brute force: convex minimisation over the first segment's parameter.
        let want = [
            brute_segments(&a, &b) - a.radius() - b.radius(),
            point_segment(&s.centre(), &a.a(), &a.b()) - a.radius() - s.radius(),
            convex_min(|t| point_box(&(a.a() + (a.b() - a.a()) * t), &bx)).0 - a.radius(),
            (hs.normal().dot(&a.a()) - hs.offset()).min(hs.normal().dot(&a.b()) - hs.offset()) - a.radius(),
        ];
        let got = [capsule_capsule(&a, &b), capsule_sphere(&a, &s), capsule_box(&a, &bx), capsule_half_space(&a, &hs)];
        for (kind, (g, w)) in got.iter().zip(want).enumerate() {
            // The segment-box brute force is exact only while apart; inside,
            // it is checked against sampled directions below.
            if kind == 2 && w <= -a.radius() + 1e-12 {
                overlapping[2] += 1;
                let depth = brute_depth(&a, &bx);
                let exact = -g.distance - a.radius();
                // Both are minima of support values, to rounding (1e-12 m).
                assert!((exact - depth).abs() < 1e-12, "case {case}: depth {exact} vs {depth}: {a:?} {bx:?} {g:?}");
            } else {
                // Golden-section search on a convex function reaches the
                // minimum to ~1e-8 in the parameter, so the distance to
                // ~1e-15; 1e-12 m leaves room for the coordinates' rounding.
                assert!((g.distance - w).abs() < 1e-12, "case {case} kind {kind}: {} vs {w}: {a:?} {bx:?}", g.distance);
                if w < 0.0 {
                    overlapping[kind] += 1;
                }
            }
            // point_a - point_b = distance * normal, normal unit.
            assert!((g.normal.norm() - 1.0).abs() < 1e-12, "case {case} kind {kind}");
            assert!((g.point_a - g.point_b - g.normal * g.distance).norm() < 1e-12, "case {case} kind {kind}");
        }
        // The closest points lie on the shapes' surfaces when apart.
        let cc = &got[0];
        if cc.distance > 0.0 {
            assert!((point_segment(&cc.point_a, &a.a(), &a.b()) - a.radius()).abs() < 1e-12);
            assert!((point_segment(&cc.point_b, &b.a(), &b.b()) - b.radius()).abs() < 1e-12);
        }
        let cb = &got[2];
        if cb.distance > 0.0 {
            assert!(point_box(&cb.point_b, &bx) < 1e-12, "case {case}: box point off the box");
            assert!((point_segment(&cb.point_a, &a.a(), &a.b()) - a.radius()).abs() < 1e-12);
        }
        // Symmetry.
        let ba = capsule_capsule(&b, &a);
        assert!((ba.distance - cc.distance).abs() < 1e-15 * (1.0 + cc.distance.abs()) + 1e-15, "case {case}");
    }
    eprintln!("overlapping pairs: {overlapping:?} of {n}");
    assert!(overlapping.iter().all(|&c| c > n / 50), "{overlapping:?}: draw should cover overlaps");
}

#[test]
fn degenerate_parallel_and_touching_cases() {
    let c = |a: [f64; 3], b: [f64; 3], r: f64| Capsule::new(V3::from(a), V3::from(b), r).unwrap();
    // Parallel, overlapping in projection: the line distance.
    let d = capsule_capsule(&c([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.1), &c([0.5, 0.3, 0.0], [2.0, 0.3, 0.0], 0.05));
    assert!((d.distance - 0.15).abs() < 1e-15);
    // Parallel, apart along the axis: end to end.
    let d = capsule_capsule(&c([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0), &c([1.5, 0.0, 0.0], [2.0, 0.0, 0.0], 0.0));
    assert!((d.distance - 0.5).abs() < 1e-15 && (d.point_a - V3::x()).norm() < 1e-15);
    // Anti-parallel and nearly parallel (1e-9 rad): the same distance to 1e-15.
    let d1 = capsule_capsule(&c([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0), &c([2.0, 0.2, 0.0], [0.3, 0.2, 0.0], 0.0));
    let d2 = capsule_capsule(&c([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0), &c([2.0, 0.2, 0.0], [0.3, 0.2, 1.7e-9], 0.0));
    assert!((d1.distance - 0.2).abs() < 1e-15 && (d2.distance - 0.2).abs() < 1e-15);
    // Crossing cores: depth r1 + r2, normal perpendicular to both.
    let d = capsule_capsule(&c([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.1), &c([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], 0.2));
    assert!((d.distance + 0.3).abs() < 1e-15 && (d.normal.z.abs() - 1.0).abs() < 1e-15);
    // Touching spheres: distance exactly 0.
    let s = |p: [f64; 3], r: f64| Sphere::new(V3::from(p), r).unwrap();
    assert_eq!(sphere_sphere(&s([0.0, 0.0, 0.0], 0.25), &s([0.5, 0.0, 0.0], 0.25)).distance, 0.0);
    // Concentric spheres: depth r1 + r2 with a unit normal.
    let d = sphere_sphere(&s([0.1, 0.2, 0.3], 0.25), &s([0.1, 0.2, 0.3], 0.5));
    assert_eq!(d.distance, -0.75);
    assert!((d.normal.norm() - 1.0).abs() < 1e-15);
    // A capsule lying on the floor: distance 0 for the whole axis.
    let floor = HalfSpace::new(V3::z(), 0.0).unwrap();
    let d = capsule_half_space(&c([0.0, 0.0, 0.1], [1.0, 0.0, 0.1], 0.1), &floor);
    assert_eq!(d.distance, 0.0);
    assert!((d.point_a - V3::new(0.5, 0.0, 0.0)).norm() < 1e-15);
    // A capsule resting on a box face, parallel to it; one through its centre.
    let bx = Cuboid::axis_aligned(V3::zeros(), V3::new(0.5, 0.5, 0.5)).unwrap();
    let d = capsule_box(&c([-0.2, 0.0, 0.6], [0.3, 0.0, 0.6], 0.1), &bx);
    assert!(d.distance.abs() < 1e-15, "{}", d.distance);
    let d = capsule_box(&c([-2.0, 0.1, 0.0], [2.0, 0.1, 0.0], 0.05), &bx);
    // Least overlap along y: 0.5 - 0.1 = 0.4, plus the radius.
    assert!((d.distance + 0.4 + 0.05).abs() < 1e-15, "{}", d.distance);
    // A sphere at a box corner.
    let d = capsule_box(&Sphere::new(V3::new(1.0, 1.0, 1.0), 0.1).unwrap().as_capsule(), &bx);
    assert!((d.distance - (0.75f64.sqrt() - 0.1)).abs() < 1e-15);
    // Zero-size box: a point.
    let p = Cuboid::axis_aligned(V3::new(0.0, 0.0, 1.0), V3::zeros()).unwrap();
    let d = capsule_box(&c([-1.0, 0.0, 0.0], [1.0, 0.0, 0.0], 0.0), &p);
    assert!((d.distance - 1.0).abs() < 1e-15);
}

#[test]
fn shapes_refuse_bad_input_with_the_name() {
    let nan = f64::NAN;
    assert!(matches!(Capsule::new(V3::new(nan, 0.0, 0.0), V3::zeros(), 0.1), Err(Error::NonFinite { name: "a", .. })));
    assert!(matches!(Capsule::new(V3::zeros(), V3::zeros(), -0.1), Err(Error::InvalidParameter { .. })));
    assert!(matches!(HalfSpace::new(V3::zeros(), 0.0), Err(Error::InvalidParameter { .. })));
    let skew = Pose { position: V3::zeros(), rotation: Matrix3::new(1.0, 0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0) };
    assert!(matches!(Cuboid::new(skew, V3::repeat(0.1)), Err(Error::NotARotation { .. })));
    assert!(matches!(Cuboid::axis_aligned(V3::zeros(), V3::new(0.1, -0.1, 0.1)), Err(Error::InvalidParameter { .. })));
    let h = HalfSpace::new(V3::new(0.0, 0.0, 2.0), 1.0).unwrap();
    assert_eq!((h.normal(), h.offset()), (V3::z(), 0.5));
    let bad = Part { kind: PartKind::Tool, frame: 7, a: V3::zeros(), b: V3::zeros(), radius: 0.1 };
    match ArmGeometry::new(vec![bad]) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "parts[0] (tool).frame"),
        other => panic!("{other:?}"),
    }
    assert!(ArmGeometry::wrist_sphere(0.0).is_err());
}

// ------------------------------------------------------------ arms

struct Cell {
    chain: DhChain,
    geometry: ArmGeometry,
    bases: [Pose; 2],
}

fn yaw(angle: f64, position: V3) -> Pose {
    Pose { position, rotation: Rotation3::from_axis_angle(&V3::z_axis(), angle).into_inner() }
}

/// Two PUMAs facing each other across `gap` m, with a tool on the first.
fn cell(rng: &mut ChaCha8Rng, gap: f64) -> Cell {
    let geometry = ArmGeometry::puma560();
    let geometry = if rng.random_bool(0.5) {
        geometry
            .with_tool(Tool::Capsule { a: V3::new(0.0, 0.0, 0.0), b: V3::new(0.0, 0.0, 0.12), radius: 0.03 })
            .unwrap()
    } else {
        geometry.with_tool(Tool::Sphere { centre: V3::new(0.0, 0.0, 0.05), radius: 0.05 }).unwrap()
    };
    let wobble = rng.random_range(-0.3..0.3);
    Cell {
        chain: thesis_chain(),
        geometry,
        bases: [
            yaw(wobble, V3::zeros()),
            yaw(PI + rng.random_range(-0.3..0.3), V3::new(gap, rng.random_range(-0.2..0.2), 0.0)),
        ],
    }
}

fn random_q(rng: &mut ChaCha8Rng) -> V6 {
    V6::from_fn(|i, _| match i {
        0 => rng.random_range(-0.8..0.8),
        1 => rng.random_range(-1.6..0.2),
        2 => rng.random_range(-0.5..2.5),
        _ => rng.random_range(-1.5..1.5),
    })
}

fn posed(cell: &Cell, arm: usize, q: &V6) -> armduet_core::collide::PosedArm {
    cell.geometry.pose(&cell.bases[arm], &cell.chain.frames(q)).unwrap()
}

#[test]
fn whole_arm_distance_is_the_least_pair_and_pruning_changes_nothing() {
    let mut rng = ChaCha8Rng::seed_from_u64(141);
    let floor = HalfSpace::new(V3::z(), -0.6).unwrap();
    let table = Cuboid::axis_aligned(V3::new(0.6, 0.0, -0.45), V3::new(0.3, 0.4, 0.05)).unwrap();
    let post = Capsule::new(V3::new(0.6, 0.3, -0.4), V3::new(0.6, 0.3, 0.2), 0.04).unwrap();
    let ball = Sphere::new(V3::new(0.5, -0.3, 0.1), 0.05).unwrap();
    let obstacles = [Shape::HalfSpace(floor), Shape::Box(table), Shape::Capsule(post), Shape::Sphere(ball)];
    for case in 0..500 * scale() {
        let arg_c = rng.random_range(0.8..1.6);
        let c = cell(&mut rng, arg_c);
        let (a, b) = (posed(&c, 0, &random_q(&mut rng)), posed(&c, 1, &random_q(&mut rng)));
        let got = arm_arm_distance(&a, &b);
        let mut want = (f64::INFINITY, 0, 0);
        for (i, x) in a.capsules().iter().enumerate() {
            for (j, y) in b.capsules().iter().enumerate() {
                let d = capsule_capsule(x, y).distance;
                if d < want.0 {
                    want = (d, i, j);
                }
            }
        }
        assert_eq!((got.separation.distance, got.part_a, got.part_b), want, "case {case}");
        let o = arm_obstacle_distance(&a, &obstacles).unwrap();
        let mut want = (f64::INFINITY, 0, 0);
        for (i, x) in a.capsules().iter().enumerate() {
            for (j, y) in obstacles.iter().enumerate() {
                let d = armduet_core::collide::capsule_shape(x, y).distance;
                if d < want.0 {
                    want = (d, i, j);
                }
            }
        }
        assert_eq!((o.separation.distance, o.part, o.obstacle), want, "case {case}");
    }
}

#[test]
fn wrist_sphere_geometry_is_the_thesis_model() {
    // One sphere at the hand origin: the whole-arm distance is the centre
    // distance less both radii, the quantity Section 2.4 compares.
    let chain = thesis_chain();
    let mut rng = ChaCha8Rng::seed_from_u64(142);
    let (ga, gb) = (ArmGeometry::wrist_sphere(0.07).unwrap(), ArmGeometry::wrist_sphere(0.05).unwrap());
    let base_b = yaw(PI, V3::new(1.0, 0.1, 0.0));
    for _ in 0..200 {
        let (qa, qb) = (random_q(&mut rng), random_q(&mut rng));
        let a = ga.pose(&Pose::identity(), &chain.frames(&qa)).unwrap();
        let b = gb.pose(&base_b, &chain.frames(&qb)).unwrap();
        let (ca, cb) = (chain.fk(&qa).position, base_b.compose(&chain.fk(&qb)).position);
        let d = arm_arm_distance(&a, &b);
        assert_eq!(d.separation.distance, (ca - cb).norm() - 0.07 - 0.05);
        assert_eq!(a.kinds()[0], PartKind::WristSphere);
    }
}

#[test]
fn puma560_capsules_sit_on_the_links() {
    // At q = 0 (Appendix A): the upper arm along x0 from the shoulder to the
    // elbow at x = a2, the forearm up z0 from the elbow, the flange at the hand.
    let g = ArmGeometry::puma560();
    let chain = thesis_chain();
    let arm = g.pose(&Pose::identity(), &chain.frames(&V6::zeros())).unwrap();
    let c = arm.capsules();
    assert_eq!(c.len(), 6);
    let hand = chain.fk(&V6::zeros()).position;
    // The joints each link carries lie inside its capsule: the shoulder
    // (frame 1 origin) in link 1; the upper arm's ends on the shoulder and
    // elbow axes (x2 = -a2 and 0, z2 = 0) in link 2; the elbow (frame 3
    // origin) in link 3; the wrist centre in links 4 and 5; the hand origin
    // in link 6.
    let frames = chain.frames(&V6::zeros());
    let world = |f: usize, p: V3| frames[f].rotation * p + frames[f].position;
    let checks = [
        (0, world(1, V3::zeros())),
        (1, world(2, V3::new(-0.432, 0.0, 0.0))),
        (1, world(2, V3::zeros())),
        (2, world(3, V3::zeros())),
        (3, world(4, V3::zeros())),
        (4, world(5, V3::zeros())),
        (5, hand),
    ];
    for (i, p) in checks {
        assert!(point_segment(&p, &c[i].a(), &c[i].b()) <= c[i].radius(), "link {}: {p:?} outside", i + 1);
    }
    // The forearm's axis points up z0 at q = 0.
    let axis = (c[2].b() - c[2].a()).normalize();
    assert!((axis - V3::z()).norm() < 1e-12, "{axis:?}");
    assert_eq!(arm.kinds().iter().map(|k| k.to_string()).collect::<Vec<_>>()[1], "link 2");
}

// ------------------------------------------------------------ motions

/// A true joint motion and the bounds that go with it.
#[derive(Clone, Copy)]
enum TrueMotion {
    /// Linear between set points q_l (the linear-joint convention).
    Linear,
    /// q(t) = q0 + v t + amp sin(w t + phase), joint by joint.
    Smooth { q0: V6, v: V6, amp: V6, w: f64, phase: V6 },
}

struct Motion {
    kind: TrueMotion,
    /// Number of set points.
    n: usize,
    q: Vec<V6>,
    period: f64,
    start: f64,
}

impl Motion {
    fn at(&self, t: f64) -> V6 {
        let n = self.n;
        let s = ((t - self.start) / self.period).clamp(0.0, (n - 1) as f64);
        match self.kind {
            TrueMotion::Linear => {
                let i = (s.floor() as usize).min(n.saturating_sub(2));
                if n == 1 {
                    return self.q[0];
                }
                let f = s - i as f64;
                self.q[i] + (self.q[i + 1] - self.q[i]) * f
            }
            TrueMotion::Smooth { q0, v, amp, w, phase } => {
                let tt = s * self.period;
                V6::from_fn(|i, _| q0[i] + v[i] * tt + amp[i] * (w * tt + phase[i]).sin())
            }
        }
    }

    fn bounds(&self) -> Vec<JointBounds> {
        match self.kind {
            TrueMotion::Linear => self.q.windows(2).map(|w| JointBounds::linear(&w[0], &w[1])).collect(),
            TrueMotion::Smooth { v, amp, w, .. } => {
                let speed = v.abs() + amp.abs() * w;
                let acc = amp.abs() * (w * w);
                vec![JointBounds::timed(self.period, &speed, &acc).unwrap(); self.q.len() - 1]
            }
        }
    }
}

/// The thesis's joint speed bounds are 1.66-2.62 rad/s (Table 6.2); a
/// `slow` motion keeps every joint below `SLOW_SPEED`, the others move from
/// one random joint vector to another within the motion's few periods (up
/// to hundreds of rad/s: a stress test of the deviation bound).
const SLOW_SPEED: f64 = 2.0;

fn random_motion(rng: &mut ChaCha8Rng, n: usize, period: f64, start: f64) -> Motion {
    random_motion_at(rng, n, period, start, false)
}

fn random_motion_at(rng: &mut ChaCha8Rng, n: usize, period: f64, start: f64, slow: bool) -> Motion {
    let span = (n - 1) as f64 * period;
    let qa = random_q(rng);
    let qb = if slow {
        let dir = V6::from_fn(|_, _| rng.random_range(-1.0..1.0));
        qa + dir * (0.5 * SLOW_SPEED * span)
    } else {
        random_q(rng)
    };
    let wobble = if slow { 0.02 * span } else { 0.05 };
    if rng.random_bool(0.5) {
        // Set points on a smooth path with a wobble; linear in between.
        let wob = V6::from_fn(|_, _| rng.random_range(-wobble..wobble));
        let q = (0..n)
            .map(|l| {
                let u = l as f64 / (n - 1).max(1) as f64;
                qa + (qb - qa) * (u * u * (3.0 - 2.0 * u)) + wob * (7.0 * u).sin()
            })
            .collect();
        Motion { kind: TrueMotion::Linear, n, q, period, start }
    } else {
        let v = (qb - qa) / span.max(period);
        let (amp_max, w) = if slow { (0.01, rng.random_range(2.0..25.0)) } else { (0.05, rng.random_range(2.0..25.0)) };
        let amp = V6::from_fn(|_, _| rng.random_range(-amp_max..amp_max));
        let phase = V6::from_fn(|_, _| rng.random_range(0.0..2.0 * PI));
        let kind = TrueMotion::Smooth { q0: qa, v, amp, w, phase };
        let mut m = Motion { kind, n, q: Vec::new(), period, start };
        m.q = (0..n).map(|l| m.at(start + l as f64 * period)).collect();
        m
    }
}

fn frames_of(chain: &DhChain, q: &[V6]) -> Vec<[Pose; FRAME_COUNT]> {
    q.iter().map(|q| chain.frames(q)).collect()
}

fn track(c: &Cell, arm: usize, m: &Motion) -> ArmTrack {
    let samples = ArmSamples::new(&c.geometry, &c.bases[arm], &frames_of(&c.chain, &m.q), &m.bounds()).unwrap();
    ArmTrack::new(samples, m.period, m.start).unwrap()
}

#[test]
fn deviation_bound_holds_for_every_part_end_point() {
    // The chord error of every capsule end point, sampled 1000 times per
    // interval, never exceeds the part's deviation bound.
    let mut rng = ChaCha8Rng::seed_from_u64(143);
    let mut worst_ratio = 0.0f64;
    for case in 0..100 * scale() {
        let c = cell(&mut rng, 1.0);
        let period = rng.random_range(0.005..0.03);
        let arg_m = rng.random_range(2..8);
        let m = random_motion(&mut rng, arg_m, period, 0.0);
        let tr = track(&c, 0, &m);
        let s = tr.samples();
        for l in 0..s.len() - 1 {
            for k in 0..=1000 {
                let u = k as f64 / 1000.0;
                let t = (l as f64 + u) * period;
                let true_parts = posed(&c, 0, &m.at(t));
                for (p, cap) in true_parts.capsules().iter().enumerate() {
                    let (c0, c1) = (s.at(l)[p], s.at(l + 1)[p]);
                    let ea = (cap.a() - (c0.a() + (c1.a() - c0.a()) * u)).norm();
                    let eb = (cap.b() - (c0.b() + (c1.b() - c0.b()) * u)).norm();
                    let bound = s.deviation(l, p);
                    assert!(ea.max(eb) <= bound + 1e-13, "case {case} interval {l} part {p}: {} > {bound}", ea.max(eb));
                    if bound > 1e-9 {
                        worst_ratio = worst_ratio.max(ea.max(eb) / bound);
                    }
                }
            }
        }
    }
    eprintln!("largest chord error / bound: {worst_ratio:.3}");
    assert!(worst_ratio > 0.05, "the bound should not be vacuous ({worst_ratio})");
}

#[test]
fn swept_check_never_misses_a_contact_of_the_true_motion() {
    // Two-arm motions; the true motion is sampled 1000 times per servo
    // interval, and every sampled time where the arms come closer than the
    // clearance must lie in a reported contact. Some cases use different
    // periods and start times (the union grid).
    let mut rng = ChaCha8Rng::seed_from_u64(144);
    let total = motions();
    // Counts per kind of motion: [fast, slow].
    let (mut colliding, mut clear, mut reported_clear) = ([0; 2], [0; 2], [0; 2]);
    let (mut true_contact_time, mut reported_time) = ([0.0; 2], [0.0; 2]);
    for case in 0..total {
        progress("whole-arm swept", case, total);
        let slow = case % 2 == 1;
        // A slow motion moves little, so it is drawn again (up to 100 times)
        // until the arms pass within 5 cm of touching half-way: the
        // motions near contact are the ones that test the bound.
        let (c, ma, mb, period, pb) = loop {
            let arg_c = rng.random_range(0.9..1.6);
            let c = cell(&mut rng, arg_c);
            let period = rng.random_range(0.005..0.03);
            let n = if slow { rng.random_range(10..40) } else { rng.random_range(2..12) };
            let ma = random_motion_at(&mut rng, n, period, 0.0, slow);
            let (pb, sb) = if case % 4 >= 2 {
                (period * rng.random_range(0.6..1.6), rng.random_range(-0.02..0.02))
            } else {
                (period, 0.0)
            };
            let nb = (((n - 1) as f64 * period) / pb).ceil() as usize + 1;
            let mb = random_motion_at(&mut rng, nb.clamp(2, 60), pb, sb, slow);
            let mid = 0.5 * (n - 1) as f64 * period;
            let d = arm_arm_distance(&posed(&c, 0, &ma.at(mid)), &posed(&c, 1, &mb.at(mid))).separation.distance;
            if !slow || d.abs() < 0.05 || rng.random_range(0..100) == 0 {
                break (c, ma, mb, period, pb);
            }
        };
        let clearance = if rng.random_bool(0.5) { 0.0 } else { rng.random_range(0.0..0.03) };
        let (ta, tb) = (track(&c, 0, &ma), track(&c, 1, &mb));
        let sw = detect_swept_arms(&ta, &tb, clearance).unwrap();
        let (t0, t1) = (ta.start().min(tb.start()), ta.end().max(tb.end()));
        let steps = (((t1 - t0) / period.min(pb)) * 1000.0).ceil() as usize;
        let kind = usize::from(slow);
        let mut hit = false;
        for k in 0..=steps {
            let t = t0 + (t1 - t0) * k as f64 / steps as f64;
            let d = arm_arm_distance(&posed(&c, 0, &ma.at(t)), &posed(&c, 1, &mb.at(t))).separation.distance;
            assert!(sw.lower_bound <= d + 1e-12, "case {case}: lower bound {} above true {d} at {t}", sw.lower_bound);
            if d < clearance {
                hit = true;
                true_contact_time[kind] += (t1 - t0) / steps as f64;
                let inside =
                    sw.contacts.iter().any(|ct| ct.interval.start - 1e-12 <= t && t <= ct.interval.end + 1e-12);
                assert!(inside, "case {case}: true distance {d} < {clearance} at t = {t} outside {:?}", sw.contacts);
            }
        }
        reported_time[kind] += sw.contacts.iter().map(|ct| ct.interval.end - ct.interval.start).sum::<f64>();
        assert_eq!(sw.collides(), sw.lower_bound < clearance, "case {case}");
        assert!(sw.min_distance >= sw.lower_bound, "case {case}");
        if hit {
            colliding[kind] += 1;
        } else {
            clear[kind] += 1;
            if sw.collides() {
                reported_clear[kind] += 1;
            }
        }
    }
    for (kind, name) in [(0, "fast (up to ~100s of rad/s)"), (1, "slow (joints <= 2 rad/s)")] {
        eprintln!(
            "whole-arm swept vs 1000x sampling, {name}: {} colliding (all reported), {} clear ({} of them \
             reported: near misses within the bound); reported contact time {:.4} s for {:.4} s of true contact",
            colliding[kind], clear[kind], reported_clear[kind], reported_time[kind], true_contact_time[kind]
        );
    }
    let (all_colliding, all_clear) = (colliding[0] + colliding[1], clear[0] + clear[1]);
    assert!(all_colliding >= total / 10 && all_clear >= total / 10, "colliding {colliding:?}, clear {clear:?}");
    // Fast motions have deviation bounds of centimetres, and near misses
    // within them are reported; at the thesis's speeds the bound is a
    // fraction of a millimetre and few clear motions are reported.
    assert!(reported_clear[0] * 2 < clear[0].max(1), "fast: {} of {} clear reported", reported_clear[0], clear[0]);
    assert!(reported_clear[1] * 10 <= clear[1], "slow: {} of {} clear reported", reported_clear[1], clear[1]);
}

#[test]
fn swept_obstacle_check_never_misses() {
    let mut rng = ChaCha8Rng::seed_from_u64(145);
    let floor = HalfSpace::new(V3::z(), -0.55).unwrap();
    let table = Cuboid::new(yaw(0.3, V3::new(0.55, 0.1, -0.35)), V3::new(0.2, 0.3, 0.05)).unwrap();
    let post = Capsule::new(V3::new(0.4, -0.4, -0.5), V3::new(0.4, -0.4, 0.4), 0.05).unwrap();
    let obstacles = [Shape::HalfSpace(floor), Shape::Box(table), Shape::Capsule(post)];
    let (mut colliding, mut clear) = (0, 0);
    for case in 0..100 * scale() {
        let c = cell(&mut rng, 1.2);
        let period = rng.random_range(0.005..0.03);
        let arg_m = rng.random_range(2..10);
        let m = random_motion(&mut rng, arg_m, period, 0.0);
        let tr = track(&c, 0, &m);
        let clearance = rng.random_range(0.0..0.02);
        let sw = detect_swept_obstacles(&tr, &obstacles, clearance).unwrap();
        let steps = (tr.len() - 1) * 1000;
        let mut hit = false;
        for k in 0..=steps {
            let t = tr.end() * k as f64 / steps.max(1) as f64;
            let d = arm_obstacle_distance(&posed(&c, 0, &m.at(t)), &obstacles).unwrap().separation.distance;
            if d < clearance {
                hit = true;
                assert!(
                    sw.contacts.iter().any(|ct| ct.interval.start - 1e-12 <= t && t <= ct.interval.end + 1e-12),
                    "case {case}: {d} at {t}"
                );
            }
        }
        if hit {
            colliding += 1;
        } else {
            clear += 1;
        }
    }
    eprintln!("swept obstacles: {colliding} colliding, {clear} clear");
    assert!(colliding >= 10 && clear >= 10, "colliding {colliding}, clear {clear}");
}

#[test]
fn swept_check_reports_when_and_which_pair() {
    // One arm swings about its waist through the other, which rests: a
    // single contact, covering the instants of contact and no more than a
    // servo period beyond them, named by a moving link.
    let chain = thesis_chain();
    let g = ArmGeometry::puma560();
    let n = 50;
    let qa: Vec<V6> =
        (0..n).map(|l| V6::new(-1.3 + 1.6 * l as f64 / (n - 1) as f64, -0.5, 1.2, 0.0, 0.0, 0.0)).collect();
    let qb: Vec<V6> = vec![V6::new(0.0, -0.5, 1.2, 0.0, 0.0, 0.0); n];
    // The gap at which the arms meet mid-motion but are apart at both ends.
    let dist = |gap: f64, q: &V6| {
        let base_b = yaw(PI, V3::new(gap, 0.0, 0.0));
        let a = g.pose(&Pose::identity(), &chain.frames(q)).unwrap();
        let b = g.pose(&base_b, &chain.frames(&qb[0])).unwrap();
        arm_arm_distance(&a, &b).separation.distance
    };
    let gap = (0..200)
        .map(|i| 0.8 + 0.01 * i as f64)
        .find(|&gap| dist(gap, &qa[n / 2]) < -0.01 && dist(gap, &qa[0]) > 0.02 && dist(gap, &qa[n - 1]) > 0.02)
        .expect("a gap where the arms meet mid-motion");
    let bases = [Pose::identity(), yaw(PI, V3::new(gap, 0.0, 0.0))];
    let ta =
        ArmTrack::new(ArmSamples::linear(&g, &bases[0], &frames_of(&chain, &qa), &qa).unwrap(), 0.01, 0.0).unwrap();
    let tb =
        ArmTrack::new(ArmSamples::linear(&g, &bases[1], &frames_of(&chain, &qb), &qb).unwrap(), 0.01, 0.0).unwrap();
    let sw = detect_swept_arms(&ta, &tb, 0.0).unwrap();
    assert_eq!(sw.contacts.len(), 1, "{:?}", sw.contacts);
    let ct = sw.contacts[0];
    assert!(ct.interval.start > 0.0 && ct.interval.end < 0.49, "{ct:?}");
    // The reported interval holds every sampled instant of contact and
    // starts within a servo period of the first.
    let colliding: Vec<f64> = (0..n).filter(|&l| dist(gap, &qa[l]) < 0.0).map(|l| l as f64 * 0.01).collect();
    let (first, last) = (colliding[0], colliding[colliding.len() - 1]);
    assert!(ct.interval.start <= first && ct.interval.end >= last, "{ct:?} vs {first}..{last}");
    assert!(first - ct.interval.start < 0.01 && ct.interval.end - last < 0.01, "{ct:?} vs {first}..{last}");
    let kinds = ta.samples().kinds();
    assert!(matches!(kinds[ct.first], PartKind::Link(2..=6)), "{:?}", kinds[ct.first]);
    assert!(sw.min_distance < 0.0 && sw.lower_bound <= sw.min_distance);
}

// ------------------------------------------------------------ the map

#[test]
fn whole_arm_map_never_misses_a_colliding_cell() {
    // Robot 1 on its servo instants, robot 2 along its path; for every
    // column k, times within half a period of t_k and lengths within each
    // path cell are sampled 20 x 20, and every (t, s) closer than the
    // clearance must lie in an interval of column k. Robot 2's configuration
    // between path samples is linear in the cell's parameter, as its bounds say.
    let mut rng = ChaCha8Rng::seed_from_u64(146);
    let (mut hits, mut cells, mut reported_len, mut true_len) = (0usize, 0usize, 0.0, 0.0);
    for case in 0..40 * scale() {
        let arg_c = rng.random_range(0.9..1.4);
        let c = cell(&mut rng, arg_c);
        let period = rng.random_range(0.01..0.04);
        let arg_m1 = rng.random_range(2..10);
        let m1 = random_motion(&mut rng, arg_m1, period, 0.0);
        let n2 = rng.random_range(2..12);
        let (qa, qb) = (random_q(&mut rng), random_q(&mut rng));
        let q2: Vec<V6> = (0..n2).map(|j| qa + (qb - qa) * (j as f64 / (n2 - 1) as f64)).collect();
        let lengths: Vec<f64> = {
            let mut acc = 0.0;
            let mut v = vec![0.0];
            for w in q2.windows(2) {
                acc += (c.chain.fk(&w[1]).position - c.chain.fk(&w[0]).position).norm() + 1e-3;
                v.push(acc);
            }
            v
        };
        let path_samples = ArmSamples::linear(&c.geometry, &c.bases[1], &frames_of(&c.chain, &q2), &q2).unwrap();
        let path = ArmPath::new(path_samples, lengths.clone()).unwrap();
        let t1 = track(&c, 0, &m1);
        let clearance = rng.random_range(0.0..0.03);
        let map = arm_collision_map(&t1, &path, clearance, MapTime::Cells).unwrap();
        let instants = arm_collision_map(&t1, &path, clearance, MapTime::Instants).unwrap();
        assert_eq!(map.steps(), t1.len());
        for k in 0..t1.len() {
            let tk = t1.sample_time(k);
            for it in 0..=20 {
                let t = (tk - 0.5 * period + period * it as f64 / 20.0).clamp(t1.start(), t1.end());
                let arm1 = posed(&c, 0, &m1.at(t));
                for j in 0..n2 - 1 {
                    for is in 0..=20 {
                        let u = is as f64 / 20.0;
                        let q = q2[j] + (q2[j + 1] - q2[j]) * u;
                        let s = lengths[j] + (lengths[j + 1] - lengths[j]) * u;
                        let d = arm_arm_distance(&arm1, &posed(&c, 1, &q)).separation.distance;
                        cells += 1;
                        if d < clearance {
                            hits += 1;
                            true_len += 1.0;
                            assert!(
                                map.interval_containing(k, s).is_some(),
                                "case {case}: (k {k}, t {t}, s {s}) at {d} < {clearance} not in {:?}",
                                map.intervals_at(k)
                            );
                            if t == tk {
                                assert!(instants.interval_containing(k, s).is_some(), "case {case}: instants map");
                            }
                        }
                    }
                }
            }
            reported_len += map.intervals_at(k).iter().map(|iv| iv.hi - iv.lo).sum::<f64>();
        }
        // Regions: every interval belongs to one, windows hold their intervals.
        for iv in map.intervals() {
            let r = map.regions()[iv.region];
            assert!(r.k_start <= iv.k && iv.k <= r.k_end && r.length_start <= iv.lo && iv.hi <= r.length_end);
        }
    }
    eprintln!("whole-arm map: {hits} colliding samples of {cells} (all inside intervals); reported length {reported_len:.3} m");
    assert!(hits > 100 && hits * 2 < cells, "hits {hits} of {cells}");
    let _ = true_len;
}

#[test]
fn whole_arm_map_is_tight_on_a_crossing_at_the_thesis_speeds() {
    // Two PUMAs 1.3 m apart, arm 1 swinging about its waist in front of arm
    // 2 at up to 1.6 rad/s (10 ms servo), arm 2's path sampled at 150 set
    // points. The true collision set is sampled at 5 times per time cell and
    // 8 points per path cell; the map must hold it (conservative) and not
    // by much more: reported length per column within 5 mm of traveled
    // length, summed, of the sampled true length plus one path cell per
    // boundary.
    let chain = thesis_chain();
    let g = ArmGeometry::puma560();
    let bases = [Pose::identity(), yaw(PI, V3::new(1.3, 0.0, 0.0))];
    let k = 150;
    let smooth = |a: V6, b: V6, n: usize| -> Vec<V6> {
        (0..n)
            .map(|i| {
                let u = i as f64 / (n - 1) as f64;
                a + (b - a) * (u * u * (3.0 - 2.0 * u))
            })
            .collect()
    };
    let q1 = smooth(V6::new(-1.3, -0.5, 1.2, 0.0, 0.3, 0.0), V6::new(0.3, -0.3, 1.0, 0.5, 0.6, 0.3), k);
    let q2 = smooth(V6::new(0.4, -0.8, 1.6, 0.0, 0.2, 0.0), V6::new(-0.4, -0.4, 1.1, -0.4, 0.5, 0.2), k);
    let speed = q1.windows(2).map(|w| (w[1] - w[0]).abs().max() / 0.01).fold(0.0, f64::max);
    assert!(speed < 2.0, "{speed} rad/s");
    let t1 =
        ArmTrack::new(ArmSamples::linear(&g, &bases[0], &frames_of(&chain, &q1), &q1).unwrap(), 0.01, 0.0).unwrap();
    let mut lengths = vec![0.0];
    for w in q2.windows(2) {
        let step = (chain.fk(&w[1]).position - chain.fk(&w[0]).position).norm();
        lengths.push(lengths.last().unwrap() + step);
    }
    let path = ArmPath::new(ArmSamples::linear(&g, &bases[1], &frames_of(&chain, &q2), &q2).unwrap(), lengths.clone())
        .unwrap();
    let clearance = 0.01;
    const SUB: usize = 8;
    let map = arm_collision_map(&t1, &path, clearance, MapTime::Cells).unwrap();
    let (mut true_len, mut reported_len, mut boundaries) = (0.0, 0.0, 0usize);
    let mut max_cell = 0.0f64;
    for kk in 0..k {
        // The union over the time cell of the sampled colliding s.
        let mut hit = vec![false; (k - 1) * SUB + 1];
        for it in 0..5 {
            let t = (kk as f64 * 0.01 - 0.005 + 0.01 * it as f64 / 4.0).clamp(0.0, (k - 1) as f64 * 0.01);
            let l = (t / 0.01).floor().min((k - 2) as f64) as usize;
            let u = t / 0.01 - l as f64;
            let qa = q1[l] + (q1[l + 1] - q1[l]) * u;
            let arm1 = g.pose(&bases[0], &chain.frames(&qa)).unwrap();
            for (m, h) in hit.iter_mut().enumerate() {
                let (j, v) = ((m / SUB).min(k - 2), (m as f64 / SUB as f64) - (m / SUB).min(k - 2) as f64);
                let qb = q2[j] + (q2[j + 1] - q2[j]) * v;
                let d = arm_arm_distance(&arm1, &g.pose(&bases[1], &chain.frames(&qb)).unwrap()).separation.distance;
                if d < clearance {
                    *h = true;
                    let s = lengths[j] + (lengths[j + 1] - lengths[j]) * v;
                    assert!(map.interval_containing(kk, s).is_some(), "column {kk}: s = {s} ({d} m) not in the map");
                }
            }
        }
        for m in 0..hit.len() - 1 {
            let j = (m / SUB).min(k - 2);
            let ds = (lengths[j + 1] - lengths[j]) / SUB as f64;
            max_cell = max_cell.max(lengths[j + 1] - lengths[j]);
            if hit[m] && hit[m + 1] {
                true_len += ds;
            }
            if hit[m] != hit[m + 1] {
                boundaries += 1;
            }
        }
        reported_len += map.intervals_at(kk).iter().map(|iv| iv.hi - iv.lo).sum::<f64>();
    }
    eprintln!(
        "whole-arm map, {k} x {k} crossing at <= {speed:.2} rad/s: reported {reported_len:.4} m of traveled length \
         over all columns, sampled true {true_len:.4} m, {boundaries} boundaries, largest path cell {max_cell:.4} m"
    );
    assert!(true_len > 1.0, "the crossing should collide ({true_len} m)");
    assert!(reported_len >= true_len, "conservative: {reported_len} < {true_len}");
    assert!(
        reported_len <= true_len + boundaries as f64 * (0.005 + max_cell),
        "loose: {reported_len} m reported for {true_len} m"
    );
}

#[test]
fn path_obstacle_contacts_never_miss() {
    let mut rng = ChaCha8Rng::seed_from_u64(147);
    let table = Cuboid::axis_aligned(V3::new(0.55, 0.0, -0.3), V3::new(0.25, 0.35, 0.04)).unwrap();
    let floor = HalfSpace::new(V3::z(), -0.5).unwrap();
    let obstacles = [Shape::Box(table), Shape::HalfSpace(floor)];
    let mut hits = 0;
    for case in 0..60 * scale() {
        let c = cell(&mut rng, 1.2);
        let n = rng.random_range(2..15);
        let (qa, qb) = (random_q(&mut rng), random_q(&mut rng));
        let q: Vec<V6> = (0..n).map(|j| qa + (qb - qa) * (j as f64 / (n - 1) as f64)).collect();
        let lengths: Vec<f64> = (0..n).map(|j| j as f64 * 0.01).collect();
        let samples = ArmSamples::linear(&c.geometry, &c.bases[0], &frames_of(&c.chain, &q), &q).unwrap();
        let path = ArmPath::new(samples, lengths.clone()).unwrap();
        let clearance = 0.01;
        let contacts = path_obstacle_contacts(&path, &obstacles, clearance).unwrap();
        for j in 0..n - 1 {
            for is in 0..=200 {
                let u = is as f64 / 200.0;
                let arm = posed(&c, 0, &(q[j] + (q[j + 1] - q[j]) * u));
                let s = lengths[j] + 0.01 * u;
                for (p, cap) in arm.capsules().iter().enumerate() {
                    for (o, ob) in obstacles.iter().enumerate() {
                        let d = armduet_core::collide::capsule_shape(cap, ob).distance;
                        if d < clearance {
                            hits += 1;
                            assert!(
                                contacts.iter().any(|ct| ct.part == p
                                    && ct.obstacle == o
                                    && ct.lo - 1e-12 <= s
                                    && s <= ct.hi + 1e-12),
                                "case {case}: part {p} obstacle {o} at s {s}: {d}"
                            );
                        }
                    }
                }
            }
        }
    }
    assert!(hits > 100, "{hits}");
}

#[test]
fn motion_inputs_are_checked() {
    let g = ArmGeometry::puma560();
    let chain = thesis_chain();
    let q = vec![V6::zeros(), V6::repeat(0.1)];
    let frames = frames_of(&chain, &q);
    assert!(matches!(ArmSamples::new(&g, &Pose::identity(), &frames, &[]), Err(Error::InvalidParameter { .. })));
    assert!(matches!(ArmSamples::linear(&g, &Pose::identity(), &frames, &q[..1]), Err(Error::InvalidParameter { .. })));
    let mut bad = frames.clone();
    bad[1][3].position.x = f64::NAN;
    match ArmSamples::linear(&g, &Pose::identity(), &bad, &q) {
        Err(Error::InvalidParameter { name, .. }) => assert!(name.contains("sample 1"), "{name}"),
        other => panic!("{other:?}"),
    }
    let s = ArmSamples::linear(&g, &Pose::identity(), &frames, &q).unwrap();
    assert!(ArmTrack::new(s.clone(), 0.0, 0.0).is_err());
    assert!(ArmPath::new(s.clone(), vec![0.1, 0.0]).is_err());
    let t = ArmTrack::new(s, 0.01, 0.0).unwrap();
    assert!(detect_swept_arms(&t, &t, -1.0).is_err());
    assert!(JointBounds::timed(0.01, &V6::repeat(-1.0), &V6::zeros()).is_err());
}
