//! Plans the thesis's line (Table 6.1) with both methods and prints the summary.
//!
//! `cargo run --release -p armduet-core --example 01_thesis_line [PERIOD_S]`

use armduet_core::plan::{plan_line, Method, PlanOptions};
use armduet_core::prelude::*;

pub(crate) fn main() {
    let period: f64 = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(0.01);
    let line = armduet_core::reference::thesis_line(); // Table 6.1
    let puma = Puma560::new();
    for method in [Method::Thesis, Method::Optimal] {
        let mut options = PlanOptions::thesis(period, method);
        if let Ok(flags) = std::env::var("ARMDUET_FLAGS") {
            let f: Vec<i8> = flags.split(',').map(|v| v.trim().parse().expect("flags like -1,-1,1")).collect();
            options.start = armduet_core::plan::Start::Flags(Configuration::new(f[0], f[1], f[2]));
        }
        match plan_line(&puma, &line, &options) {
            Ok(traj) => {
                let s = &traj.summary;
                let q0: Vec<String> = s.q_start.iter().map(|v| format!("{:.2}", v.to_degrees())).collect();
                println!(
                    "{method:?}: {} set points, {:.2} s, branch {} from [{}] deg, verified: {} ({} violations), max line deviation {:.2e} m, {:.3} ms",
                    s.set_points,
                    s.duration,
                    s.config,
                    q0.join(", "),
                    s.verification.passed(),
                    s.verification.violations.len(),
                    s.verification.max_line_deviation,
                    s.compute_time * 1e3
                );
                for v in s.verification.violations.iter().take(5) {
                    println!("   {v}");
                }
                for r in &s.thesis {
                    println!(
                        "   FW {} / BW {:?}, break points {:?}, ESLT {}, relaxation used {}",
                        r.forward_points, r.backward_points, r.break_points, r.eslt, r.relaxation_used
                    );
                    for p in &r.passes {
                        println!("     {p}");
                    }
                    for c in &r.candidates {
                        println!(
                            "     bp {:3} {} k_g {} err {:.3} mm {:.3} deg v {:.1} mm/s a {:.0} mm/s2, m {} -> total {} ; after printed {:.3} mm {:.3} deg",
                            c.break_point,
                            if c.reachable { "REACH" } else { "-----" },
                            c.k,
                            c.position_error_mm,
                            c.orientation_error_deg,
                            c.velocity_error_mm_s,
                            c.acceleration_error_mm_s2,
                            c.m_eq_3_76,
                            c.set_points + c.relaxation_points,
                            c.after_printed_mm,
                            c.after_printed_deg
                        );
                    }
                }
                for o in &s.optimal {
                    println!("   tried {:?}, {} LPs", o.tried, o.lp_solves);
                }
                assert!(s.verification.passed(), "{method:?}: the verifier refuses the plan");
            }
            Err(e) => panic!("{method:?}: error: {e}"),
        }
    }
}
