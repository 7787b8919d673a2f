//! Robot-model timings in the core: per-call cost of FK, IK, Jacobian,
//! Jdot qdot and the dynamics of the PUMA 560 (closed forms, DH Newton-Euler,
//! composite-rigid-body mass matrix), and of the general chain: the PUMA as
//! a `SerialChain`, the OPW (KUKA KR6 R900, ABB IRB 2400) and UR (UR5e)
//! families' closed-form IK, and the numerical IK (the KR6 solved by damped
//! least squares), per solution.
//!
//! `cargo bench -p armduet-core --bench model` (add
//! `CARGO_TARGET_DIR=/tmp/target-bench` to keep clear of other builds).
//! Each operation runs over the same 1,000 seeded random states (joint
//! ranges of Appendix A, qdot within +-2 rad/s, qddot within +-5 rad/s^2),
//! one warm-up pass and then `PASSES` timed passes; it prints the mean time
//! per call over all passes, the best pass's mean (the least disturbed by
//! other processes on a shared machine) and the worst pass's mean, since a
//! control loop cares about the slow case. Inputs and outputs go through
//! `std::hint::black_box` so that nothing is hoisted or discarded.
//! `ARMDUET_BENCH_PASSES` changes the number of passes.

use std::hint::black_box;
use std::time::Instant;

use armduet_core::prelude::*;
use nalgebra::Matrix3;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

const STATES: usize = 1000;
const DEFAULT_PASSES: usize = 300;

struct State {
    q: Joints,
    qd: Joints,
    qdd: Joints,
    tau: Joints,
    pose: Pose,
}

fn states(arm: &dyn Arm) -> Vec<State> {
    let mut rng = ChaCha8Rng::seed_from_u64(20261213);
    let r = arm.joint_ranges();
    (0..STATES)
        .map(|_| {
            let q = Joints::from_fn(|i, _| rng.random_range(r.min[i].max(-3.1)..r.max[i].min(3.1)));
            let qd = Joints::from_fn(|_, _| rng.random_range(-2.0..2.0));
            let qdd = Joints::from_fn(|_, _| rng.random_range(-5.0..5.0));
            let tau = Joints::from_fn(|_, _| rng.random_range(-50.0..50.0));
            State { q, qd, qdd, tau, pose: arm.fk(&q) }
        })
        .collect()
}

/// Times `f` on every state, `passes` times; returns the mean, best-pass and
/// worst-pass ns per call.
fn time<T>(data: &[State], passes: usize, f: impl Fn(&State) -> T) -> (f64, f64, f64) {
    for s in data {
        black_box(f(black_box(s)));
    }
    let mut total = 0.0;
    let mut best = f64::INFINITY;
    let mut worst: f64 = 0.0;
    for _ in 0..passes {
        let start = Instant::now();
        for s in data {
            black_box(f(black_box(s)));
        }
        let ns = start.elapsed().as_nanos() as f64 / data.len() as f64;
        total += ns;
        best = best.min(ns);
        worst = worst.max(ns);
    }
    (total / passes as f64, best, worst)
}

fn main() {
    let passes = std::env::var("ARMDUET_BENCH_PASSES").ok().and_then(|v| v.parse().ok()).unwrap_or(DEFAULT_PASSES);
    let puma = Puma560::new();
    let data = states(&puma);
    let none = Payload::none();
    let load = Payload {
        mass: 2.5,
        com: [0.012, -0.021, 0.055].into(),
        inertia: Matrix3::new(0.012, 0.001, -0.0005, 0.001, 0.015, 0.0008, -0.0005, 0.0008, 0.009),
    };
    let query = IkQuery::default();

    println!("PUMA 560 model, {STATES} seeded states x {passes} passes (ns per call)");
    // Other work on the machine shows in the mean and worst columns; say how much there was.
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        let avg: Vec<&str> = load.split_whitespace().take(3).collect();
        println!("load average before the run: {}", avg.join(" "));
    }
    println!("{:<30} {:>10} {:>10} {:>10}", "operation", "mean", "best pass", "worst pass");
    let row = |name: &str, (mean, best, worst): (f64, f64, f64)| {
        println!("{name:<30} {mean:>10.1} {best:>10.1} {worst:>10.1}")
    };
    row("fk", time(&data, passes, |s| puma.fk(&s.q)));
    row("ik_branches (all 8)", time(&data, passes, |s| puma.ik_branches(&s.pose, None)));
    row("ik (in range, sorted)", time(&data, passes, |s| puma.ik(&s.pose, &query)));
    row("jacobian", time(&data, passes, |s| puma.jacobian(&s.q)));
    row("jdot_qdot", time(&data, passes, |s| puma.jdot_qdot(&s.q, &s.qd)));
    row("inverse_dynamics (RNE)", time(&data, passes, |s| puma.inverse_dynamics(&s.q, &s.qd, &s.qdd, &none)));
    row("inverse_dynamics, payload", time(&data, passes, |s| puma.inverse_dynamics(&s.q, &s.qd, &s.qdd, &load)));
    row("gravity", time(&data, passes, |s| puma.gravity(&s.q, &none)));
    row("mass_matrix", time(&data, passes, |s| puma.mass_matrix(&s.q, &none)));
    row("forward_dynamics", time(&data, passes, |s| puma.forward_dynamics(&s.q, &s.qd, &s.tau, &none)));

    // The general chain: the same PUMA as a SerialChain and ChainModel.
    let general = puma.chain_model();
    println!("general chain (the PUMA 560 as a SerialChain)");
    row("chain fk", time(&data, passes, |s| general.chain().fk(&s.q)));
    row("chain jacobian", time(&data, passes, |s| general.chain().jacobian(&s.q)));
    row("chain RNE", time(&data, passes, |s| general.inverse_dynamics(&s.q, &s.qd, &s.qdd, &none)));
    row("chain mass matrix (CRBA)", time(&data, passes, |s| general.mass_matrix(&s.q, &none)));
    row("PUMA as OPW chain: ik_branches", {
        let serial = armduet_core::registry::puma_as_serial();
        time(&data, passes, |s| serial.ik_branches(&s.pose, None))
    });
    for name in ["kuka_kr6_r900", "abb_irb2400", "ur5e", "ur10e"] {
        let arm = armduet_core::registry::serial_arm(name).expect("built in");
        let d = states(&arm);
        println!("{name} ({} family)", arm.family());
        row("  fk", time(&d, passes, |s| arm.fk(&s.q)));
        row("  RNE", time(&d, passes, |s| arm.inverse_dynamics(&s.q, &s.qd, &s.qdd, &none)));
        row("  mass matrix (CRBA)", time(&d, passes, |s| arm.mass_matrix(&s.q, &none)));
        row("  ik_branches (all)", time(&d, passes, |s| arm.ik_branches(&s.pose, None)));
    }
    // Numerical IK: damped least squares from each branch of the closed form,
    // per solution found (the KR6, whose closed form gives the seeds and the check).
    let kr6 = armduet_core::registry::serial_arm("kuka_kr6_r900").expect("built in").with_numeric_ik();
    let d = states(&kr6);
    let found: usize = d.iter().map(|s| kr6.ik_branches(&s.pose, None).map_or(0, |b| b.len())).sum();
    let (mean, best, worst) = time(&d, passes.min(20), |s| kr6.ik_branches(&s.pose, None));
    let per = found as f64 / d.len() as f64;
    println!("numeric IK ({per:.2} solutions per pose found)");
    row("  per solution", (mean / per, best / per, worst / per));
}
