//! The "thesis" method against a committed snapshot of its output (the planner
//! may get faster, never change its result).
//!
//! `tests/data/thesis_snapshot.txt` holds, for a few requests on the thesis
//! line (and the two-segment path of Section 6.3), every set point's joint
//! vector and the break-point data of Procedures BR and ESLT, as the planner
//! of commit 8e55b19 produced them (written by `write_snapshot` below). The
//! check asks for the same number of set points, the same joint vectors to
//! 1e-12 rad, and identical break points, search-point counts and Table 6.3
//! candidates (lambda to 1e-12).

use std::fmt::Write as _;
use std::path::PathBuf;

use armduet_core::plan::{path_through, plan_path, Method, Orientation, PlanOptions, Start, StraightLine, Trajectory};
use armduet_core::prelude::*;
use nalgebra::Vector3;

fn snapshot_path() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/thesis_snapshot.txt")
}

/// Table 6.1's line, and the Section 6.3 corner after it.
fn poses() -> [(Vector3<f64>, Vector3<f64>); 3] {
    use armduet_core::reference::{section_6_3_end, thesis_end, thesis_start};
    [thesis_start(), thesis_end(), section_6_3_end()]
}

/// The snapshot's requests: (name, path, options).
fn requests() -> Vec<(&'static str, Vec<StraightLine>, PlanOptions)> {
    let p = poses();
    let line = path_through(&p[..2], Orientation::Euler).unwrap();
    let path = path_through(&p, Orientation::Euler).unwrap();
    let thesis = |period: f64| PlanOptions::thesis(period, Method::Thesis);
    let mut flags = thesis(0.01);
    flags.start = Start::Flags(Configuration::new(-1, -1, 1));
    let mut right = thesis(0.01);
    right.start = Start::Flags(Configuration::new(1, 1, 1));
    let mut torque = thesis(0.01);
    torque.limits.torque = true;
    torque.limits.payload = Payload::point(2.5, Vector3::new(0.0, 0.0, 0.05));
    vec![
        ("thesis_line_10ms_auto", line.clone(), thesis(0.01)),
        ("thesis_line_10ms_flags_1_1_1", line.clone(), right),
        ("thesis_line_20ms_auto", line.clone(), thesis(0.02)),
        ("thesis_line_30ms_auto", line.clone(), thesis(0.03)),
        ("thesis_line_10ms_thesis_branch", line.clone(), flags),
        ("thesis_line_10ms_torque_2_5kg", line, torque),
        ("section_6_3_path_10ms", path, thesis(0.01)),
    ]
}

/// The snapshot text of one plan: break-point data, then every set point.
fn describe(name: &str, t: &Trajectory) -> String {
    let s = &t.summary;
    let mut out = String::new();
    writeln!(out, "case {name}").unwrap();
    writeln!(out, "set_points {}", t.len()).unwrap();
    writeln!(out, "break_points {:?}", s.break_points).unwrap();
    writeln!(out, "relaxation_points {}", s.relaxation_points).unwrap();
    for (seg, r) in s.thesis.iter().enumerate() {
        writeln!(
            out,
            "segment {seg} forward_points {} backward_points {:?} eslt {} break_points {:?} relaxation_used {}",
            r.forward_points, r.backward_points, r.eslt, r.break_points, r.relaxation_used
        )
        .unwrap();
        for c in &r.candidates {
            writeln!(out, "candidate {} {} {} {:e}", c.break_point, c.reachable, c.k, c.lambda).unwrap();
        }
        if let Some(c) = &r.chosen {
            writeln!(out, "chosen {} {} {} {:e}", c.break_point, c.reachable, c.k, c.lambda).unwrap();
        }
    }
    for (k, q) in t.q.iter().enumerate() {
        let v: Vec<String> = q.iter().map(|x| format!("{x:e}")).collect();
        writeln!(out, "q {k} {}", v.join(" ")).unwrap();
    }
    out
}

/// Writes the snapshot with the planner of this commit. Run by hand, once:
/// `cargo test --release -p armduet-core --test plan_thesis_snapshot -- --ignored write_snapshot`
#[test]
#[ignore = "writes tests/data/thesis_snapshot.txt; run by hand"]
fn write_snapshot() {
    let puma = Puma560::new();
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "--short", "HEAD"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_default();
    let mut text = String::new();
    writeln!(text, "# generated, do not edit: the \"thesis\" method's output at commit {commit}, written by").unwrap();
    writeln!(text, "# cargo test --release -p armduet-core --test plan_thesis_snapshot -- --ignored write_snapshot")
        .unwrap();
    for (name, lines, options) in requests() {
        let t = plan_path(&puma, &lines, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(t.summary.verification.passed(), "{name}");
        text.push_str(&describe(name, &t));
    }
    std::fs::create_dir_all(snapshot_path().parent().unwrap()).unwrap();
    std::fs::write(snapshot_path(), text).unwrap();
}

/// Compares two snapshot texts: every non-`q` line exactly, except that
/// floating-point fields of candidate lines may differ by 1e-12; `q` lines
/// joint by joint to 1e-12 rad.
fn compare(name: &str, expected: &str, got: &str) {
    let e: Vec<&str> = expected.lines().collect();
    let g: Vec<&str> = got.lines().collect();
    assert_eq!(e.len(), g.len(), "{name}: {} snapshot lines, {} now ({} / {})", e.len(), g.len(), e[1], g[1]);
    for (a, b) in e.iter().zip(&g) {
        let fa: Vec<&str> = a.split_whitespace().collect();
        let fb: Vec<&str> = b.split_whitespace().collect();
        assert_eq!(fa.len(), fb.len(), "{name}: `{a}` became `{b}`");
        let numeric = matches!(fa[0], "q" | "candidate" | "chosen");
        for (x, y) in fa.iter().zip(&fb) {
            if let (true, Ok(x), Ok(y)) = (numeric, x.parse::<f64>(), y.parse::<f64>()) {
                // 1e-12 rad (or lambda): the "same set points"; IK
                // reproduces a joint vector to ~1e-15.
                assert!((x - y).abs() <= 1e-12, "{name}: `{a}` became `{b}`");
            } else {
                assert_eq!(x, y, "{name}: `{a}` became `{b}`");
            }
        }
    }
}

#[test]
fn thesis_method_reproduces_its_snapshot() {
    let text = std::fs::read_to_string(snapshot_path()).expect("tests/data/thesis_snapshot.txt is committed");
    let body: String = text.lines().filter(|l| !l.starts_with('#')).map(|l| format!("{l}\n")).collect();
    let mut sections: Vec<(String, String)> = Vec::new();
    for line in body.lines() {
        if let Some(name) = line.strip_prefix("case ") {
            sections.push((name.to_string(), String::new()));
        }
        let last = sections.last_mut().expect("a case line first");
        last.1.push_str(line);
        last.1.push('\n');
    }
    let puma = Puma560::new();
    let requests = requests();
    assert_eq!(sections.len(), requests.len());
    for ((name, lines, options), (snap_name, expected)) in requests.into_iter().zip(&sections) {
        assert_eq!(name, snap_name);
        let t = plan_path(&puma, &lines, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(t.summary.verification.passed(), "{name}");
        compare(name, expected, &describe(name, &t));
    }
}
