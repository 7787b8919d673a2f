//! Chapter 5 on the core's RK4 plant, as `examples/03_adaptive_control.py`
//! does on MuJoCo: the adaptive controller beside computed torque at its
//! tuned gain on the thesis line (T = 10 ms) with a 2.5 kg payload neither
//! is told of, plus 0.2 s at rest; hand errors, maximum and RMS.
//!
//! `cargo run --release -p armduet-core --example 03_adaptive_control`

use armduet_core::control::plant::sphere_payload;
use armduet_core::control::*;
use armduet_core::plan::{plan_line, Method, PlanOptions};
use armduet_core::prelude::*;
use nalgebra::Vector3;

const PERIOD: f64 = 0.01;

pub(crate) fn main() {
    let puma = Puma560::new();
    let traj = plan_line(&puma, &armduet_core::reference::thesis_line(), &PlanOptions::thesis(PERIOD, Method::Optimal))
        .expect("the thesis line is planned");
    let mut q = traj.q.clone();
    q.extend(std::iter::repeat_n(*traj.q.last().expect("set points"), 20));
    let reference = reference_from_positions(&q, PERIOD);
    // 2.5 kg, 5 cm out along the hand's z axis, a 3 cm sphere.
    let payload = sphere_payload(2.5, Vector3::new(0.0, 0.0, 0.05), 0.03);
    let tuned = tune_baseline(&puma, Baseline::ComputedTorque, PERIOD, &Joints::zeros(), &Payload::none(), 1.0)
        .expect("a stable gain exists at 10 ms");
    let mut adaptive =
        AdaptiveController::new(puma.clone(), AdaptiveOptions::for_period(PERIOD)).expect("valid options");
    let mut computed = ComputedTorque::new(puma.clone(), Payload::none(), tuned.omega, 1.0).expect("valid gain");
    println!("thesis line, T = 10 ms, unknown payload 2.5 kg; computed torque at omega = {:.1} rad/s", tuned.omega);
    let mut rms = Vec::new();
    for (name, controller) in [("adaptive", &mut adaptive as &mut dyn Controller), ("computed torque", &mut computed)] {
        let mut plant = Rk4Plant::new(puma.clone(), payload, reference[0].q);
        let run = run_closed_loop(&mut plant, controller, &reference, PERIOD, 10, &[]).expect("the loop runs");
        println!(
            "  {name:16} position max {:.3} mm, RMS {:.3} mm; orientation max {:.4} deg",
            run.max_position_error() * 1e3,
            run.rms_position_error() * 1e3,
            run.max_orientation_error().to_degrees()
        );
        rms.push(run.rms_position_error());
    }
    println!("  computed torque / adaptive RMS: {:.1}x", rms[1] / rms[0]);
}
