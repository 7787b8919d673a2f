//! The whole-arm collision map against dense sampling of time and path,
//! the path-obstacle contacts, and the checks of motion inputs.
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1).

mod arm_support;
use arm_support::*;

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
