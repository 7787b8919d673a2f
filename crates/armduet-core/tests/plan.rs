//! The straight-line planner on the thesis's cases (Sections 6.1-6.3) and on
//! seeded random lines. Every plan is checked by the independent verifier.

use armduet_core::dynamics::Payload;
use armduet_core::error::Error;
use armduet_core::plan::{
    self, path_through, plan_line, plan_path, Method, Orientation, PlanOptions, Start, StraightLine,
};
use armduet_core::prelude::*;
use armduet_core::verify::{LINE_TOLERANCE, ORIENTATION_TOLERANCE};
use nalgebra::Vector3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn deg(a: f64, b: f64, c: f64) -> Vector3<f64> {
    Vector3::new(a.to_radians(), b.to_radians(), c.to_radians())
}

/// Table 6.1's line.
fn thesis_line() -> StraightLine {
    armduet_core::reference::thesis_line()
}

/// The in-range configuration the issue names for the thesis line (deg).
const NAMED_START_DEG: [f64; 6] = [-57.83, -99.07, 6.91, 86.57, 32.23, 94.05];

fn assert_verified(traj: &plan::Trajectory, what: &str) {
    let r = &traj.summary.verification;
    let shown: Vec<String> = r.violations.iter().take(10).map(|v| v.to_string()).collect();
    assert!(r.passed(), "{what}: {} violations:\n{}", r.violations.len(), shown.join("\n"));
    // 1e-9 m / rad: the requirement; IK and FK keep it near 1e-16.
    assert!(r.max_line_deviation <= LINE_TOLERANCE && r.max_orientation_error <= ORIENTATION_TOLERANCE, "{what}");
}

#[test]
fn thesis_line_both_methods_at_10_and_20_ms_from_the_named_configuration() {
    let puma = Puma560::new();
    for period in [0.01, 0.02] {
        for method in [Method::Thesis, Method::Optimal] {
            let traj = plan_line(&puma, &thesis_line(), &PlanOptions::thesis(period, method)).unwrap();
            let what = format!("{method:?} at {period} s");
            assert_verified(&traj, &what);
            let q0: Vec<f64> = traj.summary.q_start.iter().map(|v| v.to_degrees()).collect();
            for (a, b) in q0.iter().zip(NAMED_START_DEG) {
                // 0.005 deg: the named vector is printed with two decimals.
                assert!((a - b).abs() < 0.005, "{what}: start {q0:?}");
            }
            // Ends exactly on the final pose, at rest (the verifier's rest tail passed too).
            let end = puma.fk(traj.q.last().unwrap());
            assert!((end.position - Vector3::new(0.0, 0.44, 0.48)).norm() < 1e-12, "{what}");
        }
    }
}

#[test]
fn optimal_reaches_the_discrete_optimum() {
    let puma = Puma560::new();
    // The figures: 161 periods at 10 ms, 80 at 20 ms, 53 at 30 ms.
    for (period, max_duration) in [(0.01, 1.62), (0.02, 1.61), (0.03, 1.60)] {
        let traj = plan_line(&puma, &thesis_line(), &PlanOptions::thesis(period, Method::Optimal)).unwrap();
        assert_verified(&traj, &format!("optimal at {period}"));
        assert!(traj.summary.duration <= max_duration + 1e-9, "{period}: {} s", traj.summary.duration);
    }
}

#[test]
fn thesis_method_on_the_thesis_branch_matches_chapter_6() {
    // The branch whose final joint velocities match Table 6.4 (READING.md).
    let puma = Puma560::new();
    let mut options = PlanOptions::thesis(0.01, Method::Thesis);
    options.start = Start::Flags(Configuration::new(-1, -1, 1));
    let traj = plan_line(&puma, &thesis_line(), &options).unwrap();
    assert_verified(&traj, "thesis branch");
    let r = &traj.summary.thesis[0];
    // Table 6.1: 121 forward and 121 backward search points; we count k = 0 too.
    assert!((118..=124).contains(&r.forward_points), "forward {}", r.forward_points);
    assert!(r.backward_points.is_some_and(|b| (118..=124).contains(&b)), "backward {:?}", r.backward_points);
    assert!(!r.eslt);
    // The 84th set point (k = 83, counting k = 0 as the first) is the thesis's break point.
    assert_eq!(r.break_points.len(), 1);
    assert!((81..=86).contains(&r.break_points[0]), "break point {:?}", r.break_points);
    let chosen = r.chosen.as_ref().unwrap();
    // Table 6.3 row 84: 0.041 mm, 0.006 deg, 11.2 mm/s, 303 mm/s^2 before relaxation.
    assert!(chosen.position_error_mm < 1.0 && chosen.orientation_error_deg < 0.15, "{chosen:?}");
    assert!((250.0..350.0).contains(&chosen.acceleration_error_mm_s2), "{chosen:?}");
    // Earlier break points do not reach the end, later ones do (Table 6.3's pattern).
    for c in &r.candidates {
        assert_eq!(c.reachable, c.break_point >= r.break_points[0], "candidate {}", c.break_point);
    }
    // The stop relaxation lands exactly on the final pose (about 26 periods, READING.md).
    assert!((15..=40).contains(&r.relaxation_used), "{}", r.relaxation_used);
}

#[test]
fn spline_relaxation_on_the_thesis_branch() {
    // Section 3.4.3's cubic-spline relaxation from the final search point to
    // the end pose at rest, on the branch of Chapter 6, at the periods of
    // Sections 6.1.1 and 6.1.2, and joining the segments of Section 6.3.
    let puma = Puma560::new();
    let thesis_branch = |period: f64| {
        let mut options = PlanOptions::thesis(period, Method::Thesis);
        options.start = Start::Flags(Configuration::new(-1, -1, 1));
        options.relaxation = plan::Relaxation::Spline;
        options
    };
    for period in [0.01, 0.02, 0.03] {
        let traj = plan_line(&puma, &thesis_line(), &thesis_branch(period)).unwrap();
        assert_verified(&traj, &format!("spline at {period} s"));
        let end = puma.fk(traj.q.last().unwrap());
        // The last sample is the final joint vector itself: FK noise only.
        assert!((end.position - Vector3::new(0.0, 0.44, 0.48)).norm() < 1e-12, "{period}");
        let r = &traj.summary.thesis[0];
        // A spline ends at rest within VB/AB/JB in a few tenths of a second
        // (observed 38 periods at 20 ms and 22 at 30 ms; at 10 ms it failed
        // before its start matched the set points' parabola).
        assert!((3..=80).contains(&r.relaxation_used), "{period}: {} relaxation points", r.relaxation_used);
    }
    let lines = path_through(
        &[
            armduet_core::reference::thesis_start(),
            armduet_core::reference::thesis_end(),
            armduet_core::reference::section_6_3_end(),
        ],
        Orientation::Euler,
    )
    .unwrap();
    let traj = plan_path(&puma, &lines, &thesis_branch(0.01)).unwrap();
    assert_verified(&traj, "spline, connected segments");
    let (pos, rot) = traj.summary.corner_errors[0];
    assert!(pos < 1e-12 && rot < 1e-12, "corner error {pos} m {rot} rad");
}

#[test]
fn the_speed_scaling_search_finds_a_line_feasible_only_slower() {
    // A 12.6 cm line (found by a seeded random search at T = 100 ms) on which
    // the thesis method fails at Table 6.2's bounds: the deceleration pass
    // from the best break point stops 9.6 mm short of the end, no step of it
    // within joint 4's acceleration bound. The same motion played slower
    // (VB s, AB s^2, JB s^3) plans, and the error reports that s. (The
    // optimal method plans the line at full speed, in 1.1 s.)
    let puma = Puma560::new();
    let line = StraightLine::new(
        Vector3::new(0.7048574959914493, 0.05515416714195267, 0.3930367220560854),
        Vector3::new(1.116937157047304, -0.3795278042821614, 0.3135830660971261),
        Vector3::new(0.6191824887055134, 0.14518932197334958, 0.4137092654516984),
        Vector3::new(1.1225086332330168, -0.5438037811971197, 0.7758097948148912),
        Orientation::Euler,
    )
    .unwrap();
    let mut options = PlanOptions::thesis(0.1, Method::Thesis);
    options.start = Start::Joints(Joints::from([
        -0.058203130481372156,
        -0.052621633101070486,
        0.7411604488687051,
        1.433876151507965,
        -1.1309928378333571,
        -0.3927288765349104,
    ]));
    let scale = match plan_line(&puma, &line, &options) {
        Err(Error::Infeasible { speed_scale: Some(s), detail }) => {
            assert!(detail.contains("deceleration pass stopped"), "{detail}");
            s
        }
        other => panic!("expected an infeasible plan with a speed scale, got {other:?}"),
    };
    // The bisection's bracket is 1 % wide; feasibility is not monotone in s
    // here (0.87 and 0.88 fail, 0.86 and 0.90 plan), so only the reported
    // scale itself is promised to plan. Observed 0.8616.
    assert!(scale > 0.5 && scale < 1.0, "{scale}");
    let mut slower = options.clone();
    slower.limits.smoothness = options.limits.smoothness.time_scaled(scale);
    let traj = plan_line(&puma, &line, &slower).unwrap();
    assert_verified(&traj, &format!("the thesis method at speed scale {scale}"));
    assert!(plan_line(&puma, &line, &PlanOptions { method: Method::Optimal, ..options }).is_ok());
}

#[test]
fn torque_bounds_with_and_without_payload() {
    let puma = Puma560::new();
    for mass in [0.0, 2.5] {
        for method in [Method::Optimal, Method::Thesis] {
            let mut options = PlanOptions::thesis(0.01, method);
            options.limits.torque = true;
            options.limits.payload = Payload::point(mass, Vector3::new(0.0, 0.0, 0.05));
            let traj = plan_line(&puma, &thesis_line(), &options).unwrap();
            assert_verified(&traj, &format!("{method:?} torque on, payload {mass} kg"));
            // The torque usage is reported for every joint.
            assert!(traj.summary.verification.usage.iter().all(|u| u[3].peak_ratio > 0.0));
        }
    }
}

#[test]
fn section_6_3_connected_segments() {
    let puma = Puma560::new();
    let lines = path_through(
        &[
            armduet_core::reference::thesis_start(),
            armduet_core::reference::thesis_end(),
            armduet_core::reference::section_6_3_end(),
        ],
        Orientation::Euler,
    )
    .unwrap();
    for method in [Method::Optimal, Method::Thesis] {
        let traj = plan_path(&puma, &lines, &PlanOptions::thesis(0.01, method)).unwrap();
        assert_verified(&traj, &format!("{method:?} connected"));
        // The corner is reached exactly (stop at the corner).
        let (pos, rot) = traj.summary.corner_errors[0];
        assert!(pos < 1e-12 && rot < 1e-12, "corner error {pos} m {rot} rad");
        assert!(traj.segment.contains(&1));
    }
}

#[test]
fn typed_errors_for_impossible_requests() {
    let puma = Puma560::new();
    // An unreachable end is refused before any branch is followed.
    let (start, start_euler) = armduet_core::reference::thesis_start();
    let far =
        StraightLine::new(start, start_euler, Vector3::new(1.5, 0.0, 0.4), deg(0.0, 90.0, 90.0), Orientation::Euler)
            .unwrap();
    assert!(matches!(
        plan_line(&puma, &far, &PlanOptions::thesis(0.01, Method::Optimal)),
        Err(Error::Unreachable { .. })
    ));
    // Both ends reachable, the line through the shoulder-offset cylinder: a path error at the lambda where it fails.
    let through = StraightLine::new(
        start,
        start_euler,
        Vector3::new(0.14, -0.56, 0.39),
        deg(0.0, 90.0, 90.0),
        Orientation::Euler,
    )
    .unwrap();
    match plan_line(&puma, &through, &PlanOptions::thesis(0.01, Method::Optimal)) {
        Err(Error::Path { lambda, detail, .. }) => {
            assert!(lambda > 0.2 && lambda < 0.5 && detail.contains("shoulder"), "{lambda} {detail}")
        }
        other => panic!("{other:?}"),
    }
    let mut options = PlanOptions::thesis(0.0, Method::Optimal);
    assert!(matches!(plan_line(&puma, &thesis_line(), &options), Err(Error::InvalidParameter { .. })));
    options.period = 0.01;
    options.limits.smoothness.jerk[2] = -1.0;
    match plan_line(&puma, &thesis_line(), &options) {
        Err(Error::InvalidParameter { name, .. }) => assert_eq!(name, "jerk[3]"),
        other => panic!("{other:?}"),
    }
}

/// Progress of a long property loop: a stderr line every tenth of the cases
/// (seen with `cargo test -- --nocapture`; ARMDUET_QUIET=1 silences it).
fn progress(test: &str, case: usize, total: usize) {
    let every = (total / 10).max(1);
    if case > 0 && case % every == 0 && std::env::var("ARMDUET_QUIET").map_or(true, |v| v.is_empty() || v == "0") {
        eprintln!("{test}: {case}/{total} cases");
    }
}

fn cases() -> usize {
    std::env::var("ARMDUET_PLAN_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(200)
}

/// A random line the arm can start: a random in-range q gives the start
/// pose; the end is 5-40 cm away with up to 40 deg of extra Euler rotation.
fn random_line(rng: &mut ChaCha8Rng, puma: &Puma560) -> StraightLine {
    let r = puma.joint_ranges();
    let q = Joints::from_fn(|i, _| rng.random_range(r.min[i]..r.max[i]));
    let start = puma.fk(&q);
    let e0 = start.euler();
    let dir =
        Vector3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)).normalize();
    let p1 = start.position + dir * rng.random_range(0.05..0.4);
    let e1 = e0 + Vector3::new(rng.random_range(-0.7..0.7), rng.random_range(-0.3..0.3), rng.random_range(-0.7..0.7));
    let e1 = Vector3::new(e1.x, e1.y.clamp(-1.5, 1.5), e1.z);
    StraightLine::new(start.position, e0, p1, e1, Orientation::Euler).unwrap()
}

#[test]
fn random_lines_give_a_verified_plan_or_a_typed_error() {
    let puma = Puma560::new();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut planned, mut refused, mut scaled) = (0, 0, 0);
    for n in 0..cases() {
        progress("random lines", n, cases());
        let line = random_line(&mut rng, &puma);
        // Periods drawn from 8-30 ms (shorter periods only make the plans longer;
        // the 3-5 ms end is exercised by the Python tests on the thesis line).
        let period = rng.random_range(0.008..0.03);
        // Every fourth case also runs the thesis method.
        let methods: &[Method] = if n % 4 == 0 { &[Method::Optimal, Method::Thesis] } else { &[Method::Optimal] };
        for &method in methods {
            let clock = std::time::Instant::now();
            let result = plan_line(&puma, &line, &PlanOptions::thesis(period, method));
            if std::env::var("ARMDUET_PLAN_TIMES").is_ok() {
                eprintln!(
                    "case {n} {method:?} T={period}: {:.0} ms {}",
                    clock.elapsed().as_secs_f64() * 1e3,
                    match &result {
                        Ok(t) => format!("{} points", t.len()),
                        Err(e) => format!("{e}").chars().take(80).collect(),
                    }
                );
            }
            match result {
                Ok(traj) => {
                    assert_verified(&traj, &format!("case {n} {method:?}"));
                    planned += 1;
                }
                Err(Error::Infeasible { speed_scale: Some(scale), .. }) => {
                    // The reported scaling must itself give a verified plan.
                    assert!(scale > 0.0 && scale < 1.0, "case {n}: scale {scale}");
                    let mut slower = PlanOptions::thesis(period, method);
                    slower.limits.smoothness = slower.limits.smoothness.time_scaled(scale);
                    let traj =
                        plan_line(&puma, &line, &slower).unwrap_or_else(|e| panic!("case {n} at scale {scale}: {e}"));
                    assert_verified(&traj, &format!("case {n} {method:?} scaled {scale}"));
                    scaled += 1;
                    refused += 1;
                }
                Err(
                    Error::Path { .. }
                    | Error::Infeasible { .. }
                    | Error::Unreachable { .. }
                    | Error::NoSolution { .. },
                ) => refused += 1,
                Err(other) => panic!("case {n} {method:?}: unexpected error {other:?}"),
            }
        }
    }
    eprintln!("random lines: {planned} verified plans, {refused} typed refusals ({scaled} with a speed scaling that was re-planned and verified)");
    // The sample must exercise the planner, not only the refusals.
    assert!(planned >= cases() / 4, "only {planned} plans of {} cases", cases());
}

/// Hostile input, family 1: tiny positive bounds are refused from the periods
/// lower bound before anything is allocated, with a typed error naming the
/// bound, its value and the work it would take; never an abort. Both methods.
#[test]
fn tiny_positive_limits_are_refused_before_any_allocation() {
    let puma = Puma560::new();
    type Edit = fn(&mut PlanOptions);
    let cases: [(&str, Edit); 4] = [
        ("VB", |o| o.limits.smoothness.velocity = Joints::repeat(1e-6)),
        ("VB", |o| o.limits.smoothness.velocity = Joints::repeat(1e-300)),
        ("AB", |o| o.limits.smoothness.acceleration = Joints::repeat(1e-12)),
        ("VB", |o| o.limits.smoothness.velocity = Joints::repeat(1e-3)),
    ];
    for method in [Method::Optimal, Method::Thesis] {
        for (bound, set) in cases {
            let mut o = PlanOptions::thesis(0.01, method);
            set(&mut o);
            match plan_line(&puma, &thesis_line(), &o) {
                Err(Error::Infeasible { detail, .. }) => {
                    // The message names the bound, the periods it needs and the cap.
                    assert!(
                        detail.contains(bound) && detail.contains("periods") && detail.contains("max_periods"),
                        "{method:?}: {detail}"
                    );
                }
                other => panic!("{method:?} {bound}: {other:?}"),
            }
        }
    }
}

/// Hostile input, family 2: the README's hand speed limits plan in time
/// proportional to the set points (a verified plan, at least as long as
/// the move at hand_speed allows), and a period whose motion needs more
/// periods than `max_periods` is refused at once, naming the cap.
#[test]
fn hand_speed_limits_and_small_periods_finish_or_are_refused() {
    let puma = Puma560::new();
    let line = thesis_line();
    let length = line.length();
    for hand_speed in [0.5, 0.05] {
        let mut o = PlanOptions::thesis(0.01, Method::Optimal);
        o.limits.hand_speed = Some(hand_speed);
        o.limits.hand_angular_speed = Some(60f64.to_radians());
        let t = plan_line(&puma, &line, &o).expect("plans");
        assert!(t.summary.verification.passed(), "{hand_speed}");
        // No motion covers the line faster than length / hand_speed (1e-9 s of rounding).
        assert!(t.summary.duration >= length / hand_speed - 1e-9, "{hand_speed}: {}", t.summary.duration);
    }
    // T = 0.1 ms needs ~16,300 periods on this line: with max_periods 1,000 it
    // is refused by the lower bound (1.59 s / 0.1 ms) before planning.
    let mut o = PlanOptions::thesis(0.0001, Method::Optimal);
    o.max_periods = 1000;
    match plan_line(&puma, &line, &o) {
        Err(Error::Infeasible { detail, .. }) => assert!(detail.contains("max_periods = 1000"), "{detail}"),
        other => panic!("{other:?}"),
    }
}
