//! Whole-arm distances against independent brute force: capsule pairs
//! and capsule-obstacle pairs against convex minimisation and dense
//! sampling, the whole-arm distance against every pair, and the PUMA 560
//! geometry on its links. (Against coal: `tests/test_collide_arms.py`.)
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1).

mod arm_support;
use arm_support::*;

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
