//! Times the planner on the thesis line (development aid):
//! `cargo bench -p armduet-core --bench profile_plan -- [thesis|optimal] [REPEATS] [PERIOD_S]`.
//!
//! Another line, for example a case printed by the sweep of
//! `tests/plan_reference.rs`: `... -- optimal 3 0.02086 P0X,P0Y,P0Z,E0A,E0B,E0C,P1X,P1Y,P1Z,E1A,E1B,E1C`
//! (m and rad, Euler angles as in `Orientation::Euler`; the start branch as
//! `PlanOptions::thesis` chooses it, as the sweep does; torque bounds off).
use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, Start, StraightLine};
use armduet_core::prelude::*;
use nalgebra::Vector3;
use std::time::Instant;
fn main() {
    // `cargo bench` appends `--bench` to the arguments; it is not ours.
    let args: Vec<String> = std::env::args().filter(|a| a != "--bench").collect();
    let method = if args.get(1).is_some_and(|a| a == "optimal") { Method::Optimal } else { Method::Thesis };
    let repeats: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(5);
    let period: f64 = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(0.01);
    let custom: Option<Vec<f64>> = args.get(4).map(|s| {
        let v: Vec<f64> = s.split(',').map(|x| x.trim().parse().expect("a number")).collect();
        assert_eq!(v.len(), 12, "a line is 12 numbers: p0, e0, p1, e1");
        v
    });
    let line = match &custom {
        None => armduet_core::reference::thesis_line(),
        Some(v) => {
            let v3 = |i: usize| Vector3::new(v[i], v[i + 1], v[i + 2]);
            StraightLine::new(v3(0), v3(3), v3(6), v3(9), Orientation::Euler).expect("a finite line")
        }
    };
    let puma = Puma560::new();
    let mut o = PlanOptions::thesis(period, method);
    if custom.is_none() {
        o.start = Start::Flags(Configuration::new(1, 1, 1));
    }
    for _ in 0..repeats {
        let t0 = Instant::now();
        let tr = plan_line(&puma, &line, &o).unwrap();
        println!(
            "{method:?}: {:.3} ms (compute {:.3} ms), {} points",
            t0.elapsed().as_secs_f64() * 1e3,
            tr.summary.compute_time * 1e3,
            tr.len()
        );
        // The work that sets the "thesis" floor: the search points of FW and
        // BW, one MFW pass per candidate break point of Procedure BR (each
        // ~15 exact IK calls a point), and the relaxation's periods (the six
        // final simplex LPs have m + 2 variables).
        for r in &tr.summary.thesis {
            let mfw_points: usize = r.candidates.iter().map(|c| c.k - c.break_point).sum();
            println!(
                "  thesis: FW {} / BW {:?} search points, ESLT {}, {} MFW passes of {} points, {} relaxation periods",
                r.forward_points,
                r.backward_points,
                r.eslt,
                r.candidates.len(),
                mfw_points,
                r.relaxation_used
            );
        }
        // A fingerprint of the set points (every bit of q and lambda), to
        // tell a change of result from a change of speed between binaries.
        let fingerprint =
            tr.q.iter()
                .flat_map(|q| q.iter().copied())
                .chain(tr.lambda.iter().copied())
                .fold(0xcbf2_9ce4_8422_2325u64, |h, v| (h ^ v.to_bits()).wrapping_mul(0x0100_0000_01b3));
        println!("  set points fingerprint {fingerprint:016x}, duration {:.3} s", tr.summary.duration);
        for st in &tr.summary.optimal {
            println!("  optimal: {} LP solves, K tried {:?}", st.lp_solves, st.tried);
        }
    }
}
