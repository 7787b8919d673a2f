//! One control cycle in the core, per robot: the adaptive controller's full
//! step (feedforward, state, identification, control) and its stages, and
//! the baselines' steps, on the states of a closed-loop run of the thesis
//! line with an unknown 2.5 kg payload (T = 10 ms).
//!
//! `cargo bench -p armduet-core --bench control`. Each timing runs over the
//! run's 182 servo instants: one warm-up pass, then `PASSES` passes; it
//! prints the mean per call, the best pass's and the worst pass's mean. The
//! controller's state carries over between calls as in a real loop (the
//! identification keeps updating); `std::hint::black_box` keeps the work.
//! `ARMDUET_BENCH_PASSES` changes the number of passes. The operation counts
//! of `control::ops` are printed beside the thesis's Table 5.1.

use std::hint::black_box;
use std::time::Instant;

use armduet_core::control::ops::{feedback_counts, TABLE_5_1};
use armduet_core::control::plant::sphere_payload;
use armduet_core::control::rls::Rls;
use armduet_core::control::*;
use armduet_core::plan::{plan_line, Method, PlanOptions};
use armduet_core::prelude::*;
use nalgebra::{SMatrix, SVector, Vector3};

const DEFAULT_PASSES: usize = 2000;

fn time(n: usize, passes: usize, mut f: impl FnMut(usize)) -> (f64, f64, f64) {
    for k in 0..n {
        f(k);
    }
    let (mut total, mut best, mut worst) = (0.0, f64::INFINITY, 0.0f64);
    for _ in 0..passes {
        let t = Instant::now();
        for k in 0..n {
            f(k);
        }
        let ns = t.elapsed().as_nanos() as f64 / n as f64;
        total += ns;
        best = best.min(ns);
        worst = worst.max(ns);
    }
    (total / passes as f64, best, worst)
}

fn main() {
    let passes = std::env::var("ARMDUET_BENCH_PASSES").ok().and_then(|v| v.parse().ok()).unwrap_or(DEFAULT_PASSES);
    let line = armduet_core::reference::thesis_line();
    let puma = Puma560::new();
    let traj = plan_line(&puma, &line, &PlanOptions::thesis(0.01, Method::Optimal)).unwrap();
    let mut qs = traj.q.clone();
    qs.extend(std::iter::repeat_n(*traj.q.last().unwrap(), 20));
    let reference = reference_from_positions(&qs, 0.01);
    let payload = sphere_payload(2.5, Vector3::new(0.0, 0.0, 0.05), 0.03);
    let mut ctrl = AdaptiveController::new(puma.clone(), AdaptiveOptions::for_period(0.01)).unwrap();
    let mut plant = Rk4Plant::new(puma.clone(), payload, reference[0].q);
    let rec = run_closed_loop(&mut plant, &mut ctrl, &reference, 0.01, 10, &[]).unwrap();
    let n = reference.len();
    println!("control cycle, PUMA 560, {n} servo instants of the thesis line, {passes} passes (ns per call: mean / best pass / worst pass)");
    let show = |name: &str, (m, b, w): (f64, f64, f64)| println!("  {name:44} {m:9.1} {b:9.1} {w:9.1}");

    let mut adaptive = AdaptiveController::new(puma.clone(), AdaptiveOptions::for_period(0.01)).unwrap();
    let full = time(n, passes, |k| {
        black_box(adaptive.step(black_box(&reference[k]), black_box(&rec.q[k]), black_box(&rec.qd[k])).unwrap());
    });
    show("adaptive: full step (all stages)", full);
    let held = AdaptiveOptions { schedule_input: false, ..AdaptiveOptions::for_period(0.01) };
    let mut thesis_input = AdaptiveController::new(puma.clone(), held).unwrap();
    let unscheduled = time(n, passes, |k| {
        black_box(thesis_input.step(black_box(&reference[k]), black_box(&rec.q[k]), black_box(&rec.qd[k])).unwrap());
    });
    show("  same, input not scheduled (G in torques)", unscheduled);
    println!("  the scheduled input M = J D^-1 costs {:.2}x the unscheduled step (one run)", full.0 / unscheduled.0);
    show(
        "  feedforward u_n (Newton-Euler)",
        time(n, passes, |k| {
            let sp = black_box(&reference[k]);
            black_box(puma.inverse_dynamics(&sp.q, &sp.qd, &sp.qdd, &Payload::none()));
        }),
    );
    show(
        "  state: measured + nominal (2 FK, 2 J)",
        time(n, passes, |k| {
            let a = CartesianState::measure(&puma, black_box(&rec.q[k]), black_box(&rec.qd[k]));
            let b = CartesianState::measure(&puma, black_box(&reference[k].q), black_box(&reference[k].qd));
            black_box(a.minus(&b));
        }),
    );
    let mut rls = Rls::<19, 12>::new(SMatrix::zeros(), 1e3, 0.98);
    rls.trace_bound = Some(1e6);
    let phis: Vec<SVector<f64, 19>> =
        (0..n).map(|k| SVector::from_fn(|i, _| ((k * 19 + i) as f64 * 0.37).sin() * 1e-2)).collect();
    let ys: Vec<SVector<f64, 12>> =
        (0..n).map(|k| SVector::from_fn(|i, _| ((k * 12 + i) as f64 * 0.21).cos() * 1e-3)).collect();
    show(
        "  identification, eq. (5.32), 12 rows",
        time(n, passes, |k| {
            black_box(rls.update(black_box(&phis[k]), black_box(&ys[k])));
        }),
    );
    let mut ff = Feedforward::new(puma.clone(), Payload::none());
    show(
        "baseline: feedforward step",
        time(n, passes, |k| {
            black_box(ff.step(&reference[k], &rec.q[k], &rec.qd[k]).unwrap());
        }),
    );
    let mut pd = JointPd::tuned(puma.clone(), Payload::none(), &reference[0].q, 20.0, 1.0).unwrap();
    show(
        "baseline: joint PD step",
        time(n, passes, |k| {
            black_box(pd.step(&reference[k], &rec.q[k], &rec.qd[k]).unwrap());
        }),
    );
    let mut ct = ComputedTorque::new(puma.clone(), Payload::none(), 20.0, 1.0).unwrap();
    show(
        "baseline: computed torque step",
        time(n, passes, |k| {
            black_box(ct.step(&reference[k], &rec.q[k], &rec.qd[k]).unwrap());
        }),
    );
    println!("target <= 10 us per robot; thesis Table 5.2: 17.8 ms on a PDP-11/45 -> ratio {:.0}x", 17.8e6 / full.0);
    println!("operation counts (n = 6): this implementation's feedback stages beside Table 5.1");
    for c in feedback_counts() {
        println!("  armduet   {:44} mul {:5} add {:5}", c.stage, c.mul, c.add);
    }
    for (stage, mul, add) in TABLE_5_1 {
        println!("  Table 5.1 {stage:44} mul {mul:5} add {add:5}");
    }
}
