//! Tracks, detection at servo instants and the swept check of Chapters
//! 2.4-2.5 against brute force: dense sampling in time, with the sphere
//! test evaluated in double-double arithmetic so that the reference is
//! exact for the given floating-point inputs even at tangency.
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1; 2 doubles
//! every count).

mod collide_support;
use collide_support::*;

// ---------------------------------------------------------------- tracks and detection

#[test]
fn common_grid_is_the_union_of_sample_times_with_rest_outside() {
    let a = Track::new((0..5).map(|i| V3::new(i as f64, 0.0, 0.0)).collect(), 0.01, 0.0).unwrap();
    let b = Track::new((0..4).map(|i| V3::new(0.0, i as f64, 0.0)).collect(), 0.015, 0.005).unwrap();
    let g = common_grid(&a, &b);
    let times: Vec<f64> = g.iter().map(|g| g.time).collect();
    let expect = [0.0, 0.005, 0.01, 0.02, 0.03, 0.035, 0.04, 0.05];
    assert_eq!(times.len(), expect.len(), "{times:?}");
    for (t, e) in times.iter().zip(expect) {
        assert!((t - e).abs() < 1e-15, "{times:?}");
    }
    // 0.02 s is sample 2 of a and sample 1 of b: one instant, both indices.
    assert_eq!((g[3].index_a, g[3].index_b), (Some(2), Some(1)));
    assert_eq!((g[1].index_a, g[1].index_b), (None, Some(0)));
    // Before its start b rests at its first position, after its end a at its last.
    assert_eq!(b.position_at(0.0), V3::new(0.0, 0.0, 0.0));
    assert_eq!(a.position_at(0.05), V3::new(4.0, 0.0, 0.0));
    assert!((a.position_at(0.005) - V3::new(0.5, 0.0, 0.0)).norm() < 1e-12);
    // Equal periods and offsets: the tracks' own instants.
    let c = Track::new(vec![V3::zeros(); 7], 0.01, 0.0).unwrap();
    let d = Track::new(vec![V3::zeros(); 7], 0.01, 0.0).unwrap();
    let g = common_grid(&c, &d);
    assert_eq!(g.len(), 7);
    assert!(g.iter().enumerate().all(|(i, x)| x.index_a == Some(i) && x.index_b == Some(i)));
}

#[test]
fn detection_reports_first_last_colliding_instants_and_min_margin() {
    // Dyadic positions so that the distances are exact: x = (i - 10) / 8.
    let a = Track::new((0..21).map(|i| V3::new((i as f64 - 10.0) * 0.125, 0.0, 0.0)).collect(), 0.01, 0.0).unwrap();
    let b = Track::new(vec![V3::zeros()], 0.01, 0.0).unwrap();
    let det = detect(&a, &b, 0.125, 0.25).unwrap();
    // |x| < 0.375 at i = 8..=12; i = 7 and 13 touch (margin 0), not a collision.
    assert_eq!((det.first_collision, det.last_collision), (Some(8), Some(12)));
    assert_eq!(det.distances[7] - det.radius_sum, 0.0);
    assert_eq!(det.min_margin, -0.375);
    assert_eq!(det.min_margin_index, 10);
    assert!((det.min_margin_time() - 0.1).abs() < 1e-15);
    assert!((det.first_collision_time().unwrap() - 0.08).abs() < 1e-15);
}

#[test]
fn swept_check_finds_a_collision_only_between_servo_instants() {
    // a crosses 2 m in one period; b sits 5 cm off its path.
    let a = Track::new(vec![V3::new(-1.0, 0.0, 0.0), V3::new(1.0, 0.0, 0.0)], 0.01, 0.0).unwrap();
    let b = Track::new(vec![V3::new(0.0, 0.05, 0.0)], 0.01, 0.0).unwrap();
    assert!(!detect(&a, &b, 0.05, 0.05).unwrap().collides());
    let sw = detect_swept(&a, &b, 0.05, 0.05, 0.0, 0.0).unwrap();
    assert!(sw.collides());
    assert!((sw.min_distance - 0.05).abs() < 1e-15);
    assert!((sw.min_distance_time - 0.005).abs() < 1e-15);
    // |x| < sqrt(0.1^2 - 0.05^2) while x = -1 + 200 t.
    let half = (0.01f64 - 0.0025).sqrt() / 200.0;
    assert_eq!(sw.contacts.len(), 1);
    assert!((sw.contacts[0].start - (0.005 - half)).abs() < 1e-15);
    assert!((sw.contacts[0].end - (0.005 + half)).abs() < 1e-15);

    // Two moving spheres, different periods and offsets, passing each other
    // head on between every pair of samples of either track.
    let a = Track::new((0..3).map(|i| V3::new(-1.0 + i as f64, 0.0, 0.0)).collect(), 0.010, 0.0).unwrap();
    let b = Track::new((0..4).map(|i| V3::new(1.2 - 0.8 * i as f64, 0.02, 0.0)).collect(), 0.008, 0.001).unwrap();
    let det = detect(&a, &b, 0.03, 0.03).unwrap();
    assert!(!det.collides(), "{:?}", det.distances);
    let sw = detect_swept(&a, &b, 0.03, 0.03, 0.0, 0.0).unwrap();
    assert!(sw.collides());
    // Closed form: a at -1 + 100 t, b at 1.2 - 100 (t - 0.001) = 1.3 - 100 t on
    // the overlap of their spans; x_a = x_b at t = 0.0115.
    assert!((sw.min_distance_time - 0.0115).abs() < 1e-12, "{sw:?}");
    assert!((sw.min_distance - 0.02).abs() < 1e-12);
}

/// Chord-model position, written independently of the crate.
#[test]
fn swept_check_agrees_with_sampling_1000_times_finer() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut found, mut clear, mut short_misses) = (0, 0, 0);
    for case in 0..400 * scale() {
        progress("swept vs sampling", case, 400 * scale());
        let (ta, tb) = (rng.random_range(0.005..0.02), rng.random_range(0.005..0.02));
        let (oa, ob) = (rng.random_range(0.0..0.03), rng.random_range(0.0..0.03));
        let (na, nb) = (rng.random_range(3..25), rng.random_range(3..25));
        let pa = random_walk(&mut rng, na, 0.08);
        let pb = random_walk(&mut rng, nb, 0.08);
        let (ra, rb) = (rng.random_range(0.05..0.25), rng.random_range(0.05..0.25));
        let a = Track::new(pa.clone(), ta, oa).unwrap();
        let b = Track::new(pb.clone(), tb, ob).unwrap();
        let sw = detect_swept(&a, &b, ra, rb, 0.0, 0.0).unwrap();
        let t0 = oa.min(ob);
        let t1 = a.end().max(b.end());
        let dt = ta.min(tb) / 1000.0;
        let steps = ((t1 - t0) / dt).ceil() as usize;
        let mut brute_min = f64::INFINITY;
        let mut hits = Vec::new();
        for m in 0..=steps {
            let t = (t0 + m as f64 * dt).min(t1);
            let d = (lerp_at(&pa, ta, oa, t) - lerp_at(&pb, tb, ob, t)).norm();
            brute_min = brute_min.min(d);
            if d < ra + rb {
                hits.push(t);
            }
        }
        // The closed form is exact for the chord model: never above a sample.
        assert!(sw.min_distance <= brute_min + 1e-12, "case {case}: {} > {brute_min}", sw.min_distance);
        // Every colliding sample lies in a reported contact.
        for &t in &hits {
            assert!(
                sw.contacts.iter().any(|c| c.start - 1e-12 <= t && t <= c.end + 1e-12),
                "case {case}: sample at {t} s collides but no contact covers it: {:?}",
                sw.contacts
            );
        }
        // Every reported contact holds a colliding sample, unless it is too
        // short for the sampling to see.
        for c in &sw.contacts {
            if !hits.iter().any(|&t| c.start - 1e-12 <= t && t <= c.end + 1e-12) {
                assert!(c.end - c.start < 2.0 * dt, "case {case}: contact {c:?} has no colliding sample");
                short_misses += 1;
            }
        }
        if hits.is_empty() {
            clear += 1;
        } else {
            found += 1;
        }
    }
    eprintln!(
        "swept vs 1000x sampling: {found} colliding, {clear} clear, {short_misses} contacts shorter than the sampling"
    );
    assert!(found >= 80 && clear >= 80, "found {found}, clear {clear}: the draw does not cover both outcomes");
    assert!(short_misses <= 2, "{short_misses} contacts shorter than the sampling");
}

#[test]
fn swept_check_with_deviation_bound_is_sound_for_curved_motion() {
    // True motion p(t) = p0 + v t + amp sin(w t); its acceleration is at most
    // |amp| w^2. Tracks hold its samples; the deviation bound comes from
    // chord_deviation, brute force samples the true motion 1000 times finer.
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut found, mut clear, mut conservative) = (0, 0, 0);
    for case in 0..300 * scale() {
        progress("swept with deviation", case, 300 * scale());
        let period = rng.random_range(0.005..0.02);
        let n = rng.random_range(5..30);
        let mk = |rng: &mut ChaCha8Rng| {
            let p0 = cube(rng, 0.15);
            let v = unit(rng) * rng.random_range(0.0..1.5);
            let amp = unit(rng) * rng.random_range(0.0..0.1);
            let w = rng.random_range(5.0..60.0);
            (p0, v, amp, w)
        };
        let (ma, mb) = (mk(&mut rng), mk(&mut rng));
        let at = |m: &(V3, V3, V3, f64), t: f64| m.0 + m.1 * t + m.2 * (m.3 * t).sin();
        let samples = |m: &(V3, V3, V3, f64)| (0..n).map(|i| at(m, i as f64 * period)).collect::<Vec<_>>();
        let a = Track::new(samples(&ma), period, 0.0).unwrap();
        let b = Track::new(samples(&mb), period, 0.0).unwrap();
        let dev_a = chord_deviation(period, ma.2.norm() * ma.3 * ma.3).unwrap();
        let dev_b = chord_deviation(period, mb.2.norm() * mb.3 * mb.3).unwrap();
        let (ra, rb) = (0.1, 0.1);
        let sw = detect_swept(&a, &b, ra, rb, dev_a, dev_b).unwrap();
        let end = (n - 1) as f64 * period;
        let dt = period / 1000.0;
        let mut true_min = f64::INFINITY;
        for m in 0..=((n - 1) * 1000) {
            let t = (m as f64 * dt).min(end);
            true_min = true_min.min((at(&ma, t) - at(&mb, t)).norm());
        }
        let collides = true_min < ra + rb;
        if collides {
            assert!(sw.collides(), "case {case}: true paths collide (min {true_min}) but none reported");
            found += 1;
        } else {
            clear += 1;
            if sw.collides() {
                conservative += 1;
            }
        }
        // The bound itself: the true distance never falls below the chord
        // model's by more than both deviations.
        assert!(true_min >= sw.min_distance - dev_a - dev_b - 1e-12, "case {case}");
        if sw.min_margin >= 0.0 {
            assert!(!collides, "case {case}");
        }
    }
    eprintln!("swept with deviation: {found} colliding (all reported), {clear} clear, {conservative} of them reported");
    assert!(found >= 50 && clear >= 50, "found {found}, clear {clear}");
    // Conservative reports are near misses within the deviation band.
    assert!(conservative < clear / 2, "{conservative} of {clear} clear cases reported");
}

#[test]
fn chord_deviation_helpers() {
    assert_eq!(chord_deviation(0.01, 8.0).unwrap(), 1e-4);
    let acc = [V3::new(3.0, 4.0, 0.0), V3::new(0.0, 0.0, 1.0), V3::new(0.0, 0.0, 2.0)];
    // max over intervals of (|a_i| + |a_i+1| + J T) / 2 = (5 + 1 + 100 * 0.01) / 2 = 3.5
    let d = chord_deviation_from_samples(0.01, &acc, 100.0).unwrap();
    assert!((d - 1e-4 / 8.0 * 3.5).abs() < 1e-18);
    assert_eq!(chord_deviation_from_samples(0.01, &acc[..1], 0.0).unwrap(), 1e-4 / 8.0 * 5.0);
    assert!(matches!(chord_deviation(0.0, 1.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(chord_deviation(0.01, -1.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(chord_deviation_from_samples(0.01, &[], 0.0), Err(Error::InvalidParameter { .. })));
}
