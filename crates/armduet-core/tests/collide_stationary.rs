//! Section 4.2's detours around a stationary robot against brute force
//! (eqs. 4.20 and 4.25), their edge cases, and the collision inputs'
//! errors and determinism.
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1; 2 doubles
//! every count).

mod collide_support;
use collide_support::*;

// ---------------------------------------------------------------- stationary robot

/// Distance from x to the arc of radius r about q from a toward b (angle phi)
/// in the plane with unit normal n.
fn arc_dist(x: &V3, q: &V3, r: f64, a: &V3, n: &V3, phi: f64) -> f64 {
    let ua = (a - q).normalize();
    let ub = n.cross(&ua);
    let rel = x - q;
    let off = rel.dot(n);
    let (u, v) = (rel.dot(&ua), rel.dot(&ub));
    let ang = v.atan2(u);
    if (0.0..=phi).contains(&ang) {
        (off * off + (u.hypot(v) - r).powi(2)).sqrt()
    } else {
        let end = q + (ua * phi.cos() + ub * phi.sin()) * r;
        (x - a).norm().min((x - end).norm())
    }
}

fn polyline_dist(x: &V3, pts: &[V3]) -> f64 {
    pts.windows(2).map(|w| seg_dist(x, &w[0], &w[1])).fold(f64::INFINITY, f64::min)
}

fn expected_count(arc: f64, r: f64, d: f64) -> (usize, f64) {
    let ratio = (arc / 2.0) / (r / (r + d)).acos();
    (((ratio.ceil()) as usize).max(1), ratio)
}

#[test]
fn stationary_detours_stay_outside_and_match_eqs_4_20_and_4_25() {
    let mut rng = ChaCha8Rng::seed_from_u64(31);
    let mut clamped = 0;
    let mut cases = 0;
    for case in 0..300 * scale() {
        let q = cube(&mut rng, 1.0);
        let r = rng.random_range(0.05..0.3);
        let dir = unit(&mut rng);
        let n = perpendicular(&mut rng, &dir);
        let h = if case % 10 == 0 { 0.0 } else { r * rng.random_range(0.0..0.99) };
        let foot = q + n * h;
        let w = foot - dir * rng.random_range(r + 0.001..2.0);
        let z = foot + dir * rng.random_range(r + 0.001..2.0);
        let allowable = r * rng.random_range(1e-4..0.3);
        let problem = StationaryProblem { start: w, end: z, centre: q, radius_sum: r, side: None };
        let cr = problem.crossing().unwrap().expect("the line crosses the sphere");
        // A and B on the sphere and on the line.
        assert!(((cr.a - q).norm() - r).abs() < 1e-12 && ((cr.b - q).norm() - r).abs() < 1e-12, "case {case}");
        assert!(seg_dist(&cr.a, &w, &z) < 1e-12 && seg_dist(&cr.b, &w, &z) < 1e-12);
        let phi = (cr.a - q).cross(&(cr.b - q)).norm().atan2((cr.a - q).dot(&(cr.b - q)));
        assert!((phi - cr.phi).abs() < 1e-9 || h == 0.0, "case {case}: phi {} vs {phi}", cr.phi);
        // Tangential planes (eqs. 4.7, 4.8) touch at A and B; C lies on both and on TP_Q.
        assert!(cr.plane_a.signed_distance(&cr.a).abs() < 1e-12 && cr.plane_b.signed_distance(&cr.b).abs() < 1e-12);
        assert!(cr.plane_a.signed_distance(&q) < 0.0);
        if let Some(c) = cr.tangent_meet {
            let scale = (c - q).norm();
            assert!(
                cr.plane_a.signed_distance(&c).abs() < 1e-9 * scale
                    && cr.plane_b.signed_distance(&c).abs() < 1e-9 * scale
            );
            assert!(cr.plane_q.signed_distance(&c).abs() < 1e-9 * scale);
        }
        for measure in [Measure::CurveDeviation, Measure::PathDeviation] {
            let det = problem.detour(measure, allowable).unwrap();
            // Every segment stays outside (touching allowed); 1e-12 R covers
            // the rounding of tangent points and via points.
            for s in det.points.windows(2) {
                let dist = seg_dist(&q, &s[0], &s[1]);
                assert!(dist >= r * (1.0 - 1e-12), "case {case} {measure:?}: segment {s:?} at {dist} < {r}");
                assert!((s[1] - s[0]).norm() > 1e-12);
            }
            assert_eq!(det.points[0], w);
            assert_eq!(*det.points.last().unwrap(), z);
            // Counts of eqs. (4.20) and (4.25).
            let arc = match measure {
                Measure::CurveDeviation => {
                    assert!((det.arc - cr.phi).abs() < 1e-15);
                    phi
                }
                Measure::PathDeviation => {
                    let delta = ((r - allowable) / r).acos(); // eq. (4.22)
                    let free = det.departure != Some(w) && det.rejoin != Some(z);
                    if free {
                        assert!((det.arc - (cr.phi - 2.0 * delta)).abs() < 1e-9, "case {case}: eq. (4.23)");
                    } else {
                        clamped += 1;
                        assert!(det.arc >= cr.phi - 2.0 * delta - 1e-9);
                    }
                    det.arc
                }
            };
            let (c, ratio) = expected_count(arc, r, allowable);
            if (ratio - ratio.round()).abs() > 1e-9 {
                assert_eq!(det.via_count, c, "case {case} {measure:?}: ratio {ratio}");
            }
            assert_eq!(det.via_points.len(), det.via_count);
            // Via points deviate R (sec(arc / 2c) - 1) from the curve (eq. 4.18), within the allowance.
            let sec = 1.0 / (arc / (2.0 * det.via_count as f64)).cos();
            for v in &det.via_points {
                assert!(((v - q).norm() - r * sec).abs() < 1e-9, "case {case}");
            }
            assert!(det.deviation <= allowable * (1.0 + 1e-9));
            if det.via_count >= 2 {
                let fewer = 1.0 / (arc / (2.0 * (det.via_count - 1) as f64)).cos();
                assert!(r * (fewer - 1.0) > allowable * (1.0 - 1e-9), "case {case}: c - 1 would do");
            }
            // Deviation from the reference path W-A, arc A-B, B-Z, both ways, sampled.
            let reference_dist = |x: &V3| {
                seg_dist(x, &w, &cr.a).min(seg_dist(x, &cr.b, &z)).min(arc_dist(x, &q, r, &cr.a, &cr.normal, cr.phi))
            };
            let bound = match measure {
                Measure::CurveDeviation => r * (sec - 1.0),
                Measure::PathDeviation => allowable,
            };
            for s in det.points.windows(2) {
                for i in 0..=200 {
                    let x = s[0] + (s[1] - s[0]) * (i as f64 / 200.0);
                    assert!(reference_dist(&x) <= bound * (1.0 + 1e-9) + 1e-12, "case {case} {measure:?}");
                }
            }
            for i in 0..=400 {
                let t = i as f64 / 400.0;
                let ua = (cr.a - q).normalize();
                let x = q + (ua * (t * cr.phi).cos() + cr.normal.cross(&ua) * (t * cr.phi).sin()) * r;
                assert!(polyline_dist(&x, &det.points) <= bound * (1.0 + 1e-9) + 1e-12, "case {case} {measure:?}: arc");
            }
        }
        // Measure (2) never needs more via points (Section 4.2.4).
        let c1 = problem.detour(Measure::CurveDeviation, allowable).unwrap().via_count;
        let c2 = problem.detour(Measure::PathDeviation, allowable).unwrap().via_count;
        assert!(c2 <= c1, "case {case}: {c2} > {c1}");
        cases += 1;
    }
    assert!(clamped > 0 && clamped < cases, "clamped corners {clamped} of {cases}");
}

#[test]
fn stationary_line_through_the_centre() {
    let q = V3::new(0.25, 0.5, 0.125);
    let r = 0.25;
    let problem = StationaryProblem {
        start: q - V3::new(1.0, 0.0, 0.0),
        end: q + V3::new(1.0, 0.0, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    let cr = problem.crossing().unwrap().unwrap();
    assert!(cr.through_centre && cr.tangent_meet.is_none());
    assert!((cr.phi - PI).abs() < 1e-15);
    let d = 0.01;
    for measure in [Measure::CurveDeviation, Measure::PathDeviation] {
        let det = problem.detour(measure, d).unwrap();
        assert!(det.via_count >= 2);
        for s in det.points.windows(2) {
            assert!(seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12), "{measure:?} {s:?}");
        }
        // Default side: world +z.
        assert!(det.via_points.iter().all(|v| v.z > q.z && (v.y - q.y).abs() < 1e-12));
    }
    let m1 = problem.detour(Measure::CurveDeviation, d).unwrap();
    assert_eq!(m1.via_count, via_count_curve_deviation(PI, r, d).unwrap());
    assert_eq!(m1.via_count, expected_count(PI, r, d).0);
    let m2 = problem.detour(Measure::PathDeviation, d).unwrap();
    let phi_prime = PI - 2.0 * corner_angle(r, d).unwrap();
    assert_eq!(m2.via_count, via_count_path_deviation(phi_prime, r, d).unwrap());
    assert!(m2.via_count < m1.via_count, "{} vs {}", m2.via_count, m1.via_count);
    // A side hint turns the detour; one via point cannot turn through 180 deg.
    let side = StationaryProblem { side: Some(V3::new(0.0, -1.0, 0.0)), ..problem };
    let det = side.detour(Measure::CurveDeviation, d).unwrap();
    assert!(det.via_points.iter().all(|v| v.y < q.y));
    assert!(matches!(problem.detour_with_count(Measure::CurveDeviation, d, 1), Err(Error::InvalidParameter { .. })));
    let two = problem.detour_with_count(Measure::CurveDeviation, d, 2).unwrap();
    assert!((two.via_points[0] - q).norm() > r);
    // A line along z through the centre: the default hint is parallel; another axis is used.
    let vertical = StationaryProblem { start: q - V3::new(0.0, 0.0, 1.0), end: q + V3::new(0.0, 0.0, 1.0), ..problem };
    let det = vertical.detour(Measure::PathDeviation, d).unwrap();
    for s in det.points.windows(2) {
        assert!(seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12));
    }
}

#[test]
fn stationary_edge_cases() {
    let q = V3::zeros();
    let r = 0.25;
    // A line that misses, and one exactly tangent (touching is allowed): unchanged.
    for y in [0.5, 0.25] {
        let p = StationaryProblem {
            start: V3::new(-1.0, y, 0.0),
            end: V3::new(1.0, y, 0.0),
            centre: q,
            radius_sum: r,
            side: None,
        };
        assert!(p.crossing().unwrap().is_none());
        let det = p.detour(Measure::CurveDeviation, 0.01).unwrap();
        assert_eq!(det.points, vec![p.start, p.end]);
        assert_eq!(det.via_count, 0);
    }
    // Start inside: no path avoids the sphere.
    let inside = StationaryProblem {
        start: V3::new(0.1, 0.0, 0.0),
        end: V3::new(1.0, 0.0, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    match inside.detour(Measure::CurveDeviation, 0.01) {
        Err(Error::InvalidParameter { name, detail }) => {
            assert_eq!(name, "start");
            assert!(detail.contains("inside"), "{detail}");
        }
        other => panic!("{other:?}"),
    }
    // Start on the sphere: A = W, no duplicate point.
    let on = StationaryProblem {
        start: V3::new(-0.25, 0.0, 0.0),
        end: V3::new(1.0, 0.125, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    for measure in [Measure::CurveDeviation, Measure::PathDeviation] {
        let det = on.detour(measure, 0.01).unwrap();
        assert!(det.points.windows(2).all(|s| (s[1] - s[0]).norm() > 1e-12));
        assert!(det.points.windows(2).all(|s| seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12)));
    }
    // A large allowance: Measure (2) leaves at W itself (C would lie before W).
    let near = StationaryProblem {
        start: V3::new(-0.3, 0.1, 0.0),
        end: V3::new(2.0, 0.1, 0.0),
        centre: q,
        radius_sum: r,
        side: None,
    };
    let det = near.detour(Measure::PathDeviation, 0.1).unwrap();
    assert_eq!(det.departure, Some(near.start));
    assert!(det.points.windows(2).all(|s| seg_dist(&q, &s[0], &s[1]) >= r * (1.0 - 1e-12)));
    // Count helpers (eqs. 4.20, 4.25, 4.22).
    assert_eq!(via_count_curve_deviation(PI / 2.0, 1.0, 0.1).unwrap(), 2);
    assert!((corner_angle(1.0, 0.5).unwrap() - PI / 3.0).abs() < 1e-15);
    assert!(matches!(via_count_curve_deviation(PI, 1.0, 1e-20), Err(Error::InvalidParameter { .. })));
    assert!(matches!(via_count_curve_deviation(PI, 1.0, 0.0), Err(Error::InvalidParameter { .. })));
}

// ---------------------------------------------------------------- inputs and determinism

#[test]
fn bad_inputs_are_errors_with_numbers() {
    let ok = vec![V3::zeros(), V3::new(1.0, 0.0, 0.0)];
    assert!(matches!(Track::new(vec![], 0.01, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(Track::new(ok.clone(), 0.0, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(Track::new(ok.clone(), f64::NAN, 0.0), Err(Error::NonFinite { .. })));
    match Track::new(vec![V3::zeros(), V3::new(0.0, f64::INFINITY, 0.0)], 0.01, 0.0) {
        Err(Error::NonFinite { index, .. }) => assert_eq!(index, 4),
        other => panic!("{other:?}"),
    }
    assert!(matches!(Track::new(vec![V3::new(1e300, 0.0, 0.0)], 0.01, 0.0), Err(Error::InvalidParameter { .. })));
    let t = Track::new(ok.clone(), 0.01, 0.0).unwrap();
    assert!(matches!(detect(&t, &t, -0.1, 0.1), Err(Error::InvalidParameter { .. })));
    assert!(matches!(detect_swept(&t, &t, 0.1, 0.1, f64::NAN, 0.0), Err(Error::NonFinite { .. })));
    assert!(matches!(Polyline::new(vec![]), Err(Error::InvalidParameter { .. })));
    let path = Polyline::new(ok.clone()).unwrap();
    assert!(matches!(CollisionMap::new(&[], &path, 0.1), Err(Error::InvalidParameter { .. })));
    assert!(matches!(CollisionMap::new(&ok, &path, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(CollisionMap::new(&[V3::new(f64::NAN, 0.0, 0.0)], &path, 0.1), Err(Error::NonFinite { .. })));
    let map = CollisionMap::new(&ok, &path, 0.1).unwrap();
    assert!(matches!(map.check_curve(&[]), Err(Error::InvalidParameter { .. })));
    assert!(matches!(map.check_curve(&[0.0, f64::NAN]), Err(Error::NonFinite { .. })));
    assert!(matches!(line_sphere(&ok[0], &ok[1], &ok[0], 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(
        point_segment_distance(&V3::new(f64::NAN, 0.0, 0.0), &ok[0], &ok[1]),
        Err(Error::NonFinite { .. })
    ));
    let p = StationaryProblem { start: ok[0], end: ok[1], centre: V3::new(0.5, 1.0, 0.0), radius_sum: 0.5, side: None };
    assert!(matches!(p.detour(Measure::CurveDeviation, 0.0), Err(Error::InvalidParameter { .. })));
    assert!(matches!(p.detour(Measure::CurveDeviation, f64::NAN), Err(Error::NonFinite { .. })));
    // A message carries the numbers.
    let msg = Track::new(ok, -0.01, 0.0).unwrap_err().to_string();
    assert!(msg.contains("-1e-2"), "{msg}");
}

#[test]
fn outputs_are_deterministic_and_symmetric() {
    let mut rng = ChaCha8Rng::seed_from_u64(41);
    let c = map_case(&mut rng, Kind::MultiRegion, 1);
    let path = Polyline::line(c.p0, c.p1).unwrap();
    let m1 = CollisionMap::new(&c.centres, &path, c.r).unwrap();
    let m2 = CollisionMap::new(&c.centres, &path, c.r).unwrap();
    assert_eq!(m1, m2);
    let a = Track::new(random_walk(&mut rng, 30, 0.05), 0.01, 0.0).unwrap();
    let b = Track::new(random_walk(&mut rng, 20, 0.05), 0.013, 0.004).unwrap();
    let s1 = detect_swept(&a, &b, 0.1, 0.05, 0.001, 0.0).unwrap();
    assert_eq!(s1, detect_swept(&a, &b, 0.1, 0.05, 0.001, 0.0).unwrap());
    // Swapping the robots swaps nothing that matters.
    let s2 = detect_swept(&b, &a, 0.05, 0.1, 0.0, 0.001).unwrap();
    assert!((s1.min_distance - s2.min_distance).abs() < 1e-15);
    assert_eq!(s1.contacts.len(), s2.contacts.len());
    let d1 = detect(&a, &b, 0.1, 0.05).unwrap();
    let d2 = detect(&b, &a, 0.05, 0.1).unwrap();
    assert_eq!(d1.distances, d2.distances);
}
