//! The collision map of Section 4.3 against brute force along the path
//! (exact sphere test), its regions, points and zero-length paths, and the
//! curve check.
//!
//! `ARMDUET_COLLIDE_CASES` scales the randomized tests (default 1; 2 doubles
//! every count).

mod collide_support;
use collide_support::*;

// ---------------------------------------------------------------- collision map

#[test]
fn collision_map_matches_brute_force_on_random_line_pairs() {
    const TOL: f64 = 1e-9; // in lambda = traveled length / l_f
    let kinds = [Kind::Crossing, Kind::Skew, Kind::Parallel, Kind::Tangent, Kind::MultiRegion];
    let mut rng = ChaCha8Rng::seed_from_u64(21);
    let per_kind = 110 * scale();
    let mut ties = 0usize;
    let mut touching = 0usize;
    let mut multi = 0usize;
    let mut worst = 0.0f64;
    let mut colliding_cases = [0usize; 5];
    for (ki, &kind) in kinds.iter().enumerate() {
        for variant in 0..per_kind {
            progress("map vs brute force", ki * per_kind + variant, kinds.len() * per_kind);
            let c = map_case(&mut rng, kind, variant);
            let path = Polyline::line(c.p0, c.p1).unwrap();
            let l = path.length();
            let map = CollisionMap::new(&c.centres, &path, c.r).unwrap();
            let brute: Vec<Option<(f64, f64)>> =
                c.centres.iter().map(|centre| brute_segment(&c.p0, &c.p1, centre, c.r)).collect();
            let mut tie_here = false;
            for (k, &b) in brute.iter().enumerate() {
                let m = map.intervals_at(k);
                assert!(m.len() <= 1, "{kind:?} {variant} k {k}: a line gives one interval, got {m:?}");
                let m = m.first().map(|iv| (iv.lo / l, iv.hi / l));
                match (m, b) {
                    (Some(m), Some(b)) => {
                        let err = (m.0 - b.0).abs().max((m.1 - b.1).abs());
                        worst = worst.max(err);
                        assert!(err <= TOL, "{kind:?} {variant} k {k}: map {m:?} brute {b:?} differ by {err:e}");
                        // Near tangency: plain f64 roots would be off by more than TOL here.
                        if m.1 - m.0 < 1e-6 {
                            touching += 1;
                        }
                    }
                    (None, None) => {}
                    (Some(x), None) | (None, Some(x)) => {
                        // Only a set narrower than the tolerance may be seen by
                        // one and not the other (a double root at rounding level).
                        assert!(x.1 - x.0 <= 2.0 * TOL, "{kind:?} {variant} k {k}: map {m:?} brute {b:?}");
                        ties += 1;
                        tie_here = true;
                    }
                }
            }
            // Regions of a single segment are runs of non-empty instants.
            let mut runs: Vec<(usize, usize, f64, f64)> = Vec::new();
            for (k, b) in brute.iter().enumerate() {
                if let Some((lo, hi)) = *b {
                    match runs.last_mut() {
                        Some(run) if run.1 + 1 == k => {
                            run.1 = k;
                            run.2 = run.2.min(lo);
                            run.3 = run.3.max(hi);
                        }
                        _ => runs.push((k, k, lo, hi)),
                    }
                }
            }
            if !tie_here {
                let regions = map.regions();
                assert_eq!(regions.len(), runs.len(), "{kind:?} {variant}: regions {regions:?} runs {runs:?}");
                for (g, run) in regions.iter().zip(&runs) {
                    assert_eq!((g.k_start, g.k_end), (run.0, run.1), "{kind:?} {variant}");
                    assert!((g.length_start / l - run.2).abs() <= TOL && (g.length_end / l - run.3).abs() <= TOL);
                }
            }
            if !runs.is_empty() {
                colliding_cases[ki] += 1;
            }
            if runs.len() >= 2 {
                multi += 1;
            }
        }
    }
    eprintln!(
        "map vs brute force: {} cases, worst {worst:.2e} in lambda, {touching} near-tangent instants (width < 1e-6), {ties} ties, {multi} multi-region maps, colliding per kind {colliding_cases:?}",
        kinds.len() * per_kind
    );
    assert!(colliding_cases.iter().all(|&n| n >= per_kind / 3), "{colliding_cases:?}");
    assert!(multi >= per_kind / 2, "only {multi} multi-region maps");
    assert!(
        touching >= 10,
        "only {touching} near-tangent instants (width < 1e-6): the tangent cases do not reach tangency"
    );
    assert!(ties <= per_kind / 10, "{ties} ties");
}

/// Brute-force intervals of a polyline in traveled length: per segment, then
/// merged where adjacent segments meet at a vertex.
fn brute_polyline(verts: &[V3], c: &V3, r: f64) -> Vec<(f64, f64)> {
    let mut out: Vec<(f64, f64)> = Vec::new();
    let mut s0 = 0.0;
    for w in verts.windows(2) {
        let len = (w[1] - w[0]).norm();
        let piece = if len < 1e-12 {
            ((c - w[0]).norm() <= r).then_some((s0, s0 + len))
        } else {
            brute_segment(&w[0], &w[1], c, r).map(|(a, b)| (s0 + a * len, s0 + b * len))
        };
        if let Some((lo, hi)) = piece {
            match out.last_mut() {
                Some(last) if lo - last.1 <= 1e-12 => last.1 = last.1.max(hi),
                _ => out.push((lo, hi)),
            }
        }
        s0 += len;
    }
    out
}

#[test]
fn collision_map_of_polylines_matches_brute_force_and_merges_at_vertices() {
    let mut rng = ChaCha8Rng::seed_from_u64(22);
    let mut merged_across_vertex = 0;
    for case in 0..150 * scale() {
        progress("polyline maps", case, 150 * scale());
        let mut verts = vec![cube(&mut rng, 0.5)];
        for _ in 0..rng.random_range(1..6) {
            let last = *verts.last().unwrap();
            verts.push(last + unit(&mut rng) * rng.random_range(0.1..0.5));
            if rng.random_range(0..4) == 0 {
                verts.push(*verts.last().unwrap()); // zero-length segment
            }
        }
        let path = Polyline::new(verts.clone()).unwrap();
        let l = path.length();
        let r = rng.random_range(0.05..0.3);
        let mut centres = Vec::new();
        let (a, b) = (cube(&mut rng, 0.7), cube(&mut rng, 0.7));
        sample_leg(&a, &b, 40, case % 2 == 0, &mut centres);
        centres.push(b);
        let map = CollisionMap::new(&centres, &path, r).unwrap();
        for (k, c) in centres.iter().enumerate() {
            let want = brute_polyline(&verts, c, r);
            let got = map.intervals_at(k);
            assert_eq!(got.len(), want.len(), "case {case} k {k}: map {got:?} brute {want:?}");
            for (g, w) in got.iter().zip(&want) {
                assert!((g.lo - w.0).abs() <= 1e-9 * l && (g.hi - w.1).abs() <= 1e-9 * l, "case {case} k {k}");
                let inner = path.cumulative_lengths()[1..path.cumulative_lengths().len() - 1]
                    .iter()
                    .any(|&s| g.lo < s - 1e-9 && s + 1e-9 < g.hi);
                if inner {
                    merged_across_vertex += 1;
                }
            }
        }
    }
    assert!(merged_across_vertex > 20, "only {merged_across_vertex} intervals span a vertex");
}

#[test]
fn collision_map_regions_follow_continuous_connectivity() {
    let r = 0.1;
    // Single segment; robot 1 jumps across it between two instants so that the
    // intervals at k = 1 and 2 are disjoint in length: still one region (the
    // sublevel set within a step is convex).
    let path = Polyline::line(V3::new(0.0, 0.0, 0.0), V3::new(2.0, 0.0, 0.0)).unwrap();
    let centres =
        vec![V3::new(0.0, 0.5, 0.0), V3::new(0.5, 0.05, 0.0), V3::new(1.0, -0.05, 0.0), V3::new(1.5, -0.5, 0.0)];
    let map = CollisionMap::new(&centres, &path, r).unwrap();
    let (i1, i2) = (map.intervals_at(1)[0], map.intervals_at(2)[0]);
    assert!(i1.hi < i2.lo, "{i1:?} {i2:?}");
    assert_eq!(map.regions().len(), 1);
    assert_eq!((map.regions()[0].k_start, map.regions()[0].k_end), (1, 2));

    // A V: two arms meeting at (1, 1, 0). Robot 1 jumps from the first arm to
    // the second far below the vertex: two regions. Passing through the vertex: one.
    let v = Polyline::new(vec![V3::new(0.0, 0.0, 0.0), V3::new(1.0, 1.0, 0.0), V3::new(2.0, 0.0, 0.0)]).unwrap();
    let low = vec![V3::new(0.3, 0.3, 0.05), V3::new(1.7, 0.3, 0.05)];
    let map = CollisionMap::new(&low, &v, r).unwrap();
    assert_eq!(map.regions().len(), 2, "{:?}", map.regions());
    // Near the vertex: at each instant only one arm is within reach (the
    // vertex is 0.115 m away), but the chord passes 0.0825 m from the vertex.
    let high = vec![V3::new(0.92, 0.92, 0.02), V3::new(1.08, 0.92, 0.02)];
    let map = CollisionMap::new(&high, &v, r).unwrap();
    let s_v = v.cumulative_lengths()[1];
    assert!(map.intervals_at(0)[0].hi < s_v && map.intervals_at(1)[0].lo > s_v);
    assert_eq!(map.regions().len(), 1, "{:?}", map.regions());
    // At the vertex itself the two arms' intervals merge into one.
    let at_vertex = vec![V3::new(1.0, 0.95, 0.0)];
    let map = CollisionMap::new(&at_vertex, &v, r).unwrap();
    assert_eq!(map.intervals_at(0).len(), 1);
    assert!(map.intervals_at(0)[0].lo < s_v && s_v < map.intervals_at(0)[0].hi);
    // An empty instant separates regions.
    let gap = vec![V3::new(1.0, 0.0, 0.0), V3::new(1.0, 0.5, 0.0), V3::new(1.0, 0.0, 0.0)];
    let map = CollisionMap::new(&gap, &path, r).unwrap();
    assert_eq!(map.regions().len(), 2);
}

#[test]
fn collision_map_handles_points_and_zero_length_paths() {
    let r = 0.25;
    // A path of one vertex, and one of repeated vertices: zero total length.
    for verts in [vec![V3::zeros()], vec![V3::zeros(), V3::zeros(), V3::zeros()]] {
        let path = Polyline::new(verts).unwrap();
        let map = CollisionMap::new(&[V3::new(0.25, 0.0, 0.0), V3::new(0.5, 0.0, 0.0)], &path, r).unwrap();
        assert_eq!(map.intervals_at(0).len(), 1);
        assert_eq!((map.intervals_at(0)[0].lo, map.intervals_at(0)[0].hi), (0.0, 0.0));
        assert!(map.intervals_at(1).is_empty());
    }
    // Exact tangency in dyadic coordinates: a double root, a zero-width interval.
    let path = Polyline::line(V3::new(-1.0, 0.25, 0.0), V3::new(1.0, 0.25, 0.0)).unwrap();
    let map = CollisionMap::new(&[V3::new(0.5, 0.0, 0.0)], &path, r).unwrap();
    let iv = map.intervals_at(0);
    assert_eq!(iv.len(), 1);
    assert_eq!((iv[0].lo, iv[0].hi), (1.5, 1.5));
    // One ulp farther: nothing.
    let map = CollisionMap::new(&[V3::new(0.5, -f64::EPSILON / 8.0, 0.0)], &path, r).unwrap();
    assert!(map.intervals_at(0).is_empty());
}

#[test]
fn curve_check_reports_first_contact_touching_and_entering() {
    let path = Polyline::line(V3::new(0.0, 0.0, 0.0), V3::new(1.0, 0.0, 0.0)).unwrap();
    // Robot 1 descends onto the middle of the path and leaves again: its
    // centre is 0.05 + 0.03 |k - 10| m above it, within 0.1 m at k = 9..=11.
    let centres: Vec<V3> = (0..=20).map(|k| V3::new(0.5, 0.05 + 0.03 * (k as f64 - 10.0).abs(), 0.0)).collect();
    let map = CollisionMap::new(&centres, &path, 0.1).unwrap();
    assert_eq!(map.regions().len(), 1);
    let region = map.regions()[0];
    // A curve that stays ahead of the region.
    let ahead: Vec<f64> = (0..=20).map(|k| 0.05 * k as f64).collect();
    let check = map.check_curve(&ahead).unwrap();
    assert_eq!((region.k_start, region.k_end), (9, 11));
    // At k = 9 robot 2 is at 0.45, inside [0.5 - 0.06, 0.5 + 0.06].
    let first = check.first().copied().unwrap();
    assert_eq!(first.k, 9);
    assert!((first.length - 0.45).abs() < 1e-15 && first.depth > 0.0);
    assert!(check.enters());
    assert_eq!(check.regions(), vec![0]);
    // A curve waiting before l_s stays clear.
    let wait: Vec<f64> = (0..=20).map(|_| region.length_start - 0.01).collect();
    assert!(map.check_curve(&wait).unwrap().is_clear());
    // Touching the boundary exactly: a contact of depth 0.
    let k = (region.k_start + region.k_end) / 2;
    let mut touch = wait.clone();
    touch[k] = map.intervals_at(k)[0].lo;
    let check = map.check_curve(&touch).unwrap();
    assert_eq!(check.contacts.len(), 1);
    assert_eq!((check.contacts[0].k, check.contacts[0].depth), (k, 0.0));
    assert!(!check.enters());
    // A longer curve than the map: robot 1 rests at its last instant.
    let long: Vec<f64> = (0..40).map(|_| 0.5).collect();
    let check = map.check_curve(&long).unwrap();
    assert_eq!(check.contacts.last().unwrap().k, region.k_end);
    // Resampling a curve of another period onto the map's grid.
    let other = resample_lengths(&[0.0, 0.3, 0.6], 0.02, 0.0, 0.01, 0.0, 6).unwrap();
    let expect = [0.0, 0.15, 0.3, 0.45, 0.6, 0.6];
    assert!(other.iter().zip(expect).all(|(a, b)| (a - b).abs() < 1e-12), "{other:?}");
}
