//! The whole-arm swept check against the true motion sampled 1,000 times
//! finer than the servo period: the chord deviation bound for every part
//! end point, no missed contact between arms or against obstacles, and
//! when and which pair is reported.
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1);
//! `ARMDUET_SWEPT_MOTIONS` sets the number of two-arm motions of the swept
//! check (default 100; the 2,000: see docs/testing.md for the time).

mod arm_support;
use arm_support::*;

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
