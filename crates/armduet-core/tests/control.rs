//! The Chapter 5 controller and its plant: RLS identities, the RK4 plant's
//! energy, the model Jacobians against a simulated step, and closed-loop
//! tracking of the thesis line with an unknown 2.5 kg payload.

use armduet_core::control::linearize::{discretise, perturbation_jacobians};
use armduet_core::control::plant::sphere_payload;
use armduet_core::control::rls::Rls;
use armduet_core::control::*;
use armduet_core::plan::{plan_line, Method, PlanOptions};
use armduet_core::prelude::*;
use nalgebra::{SMatrix, SVector, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn thesis_reference(period: f64) -> Vec<SetPoint> {
    let line = armduet_core::reference::thesis_line();
    let traj = plan_line(&Puma560::new(), &line, &PlanOptions::thesis(period, Method::Optimal)).unwrap();
    let mut q = traj.q.clone();
    // 0.2 s at rest on the end pose, so the settling after the motion counts too.
    q.extend(std::iter::repeat_n(*traj.q.last().unwrap(), 20));
    reference_from_positions(&q, period)
}

#[test]
fn rls_recovers_a_known_linear_system_exactly() {
    // x(k+1) = F x + G u + E with 4 states, 2 inputs, excited by random inputs.
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let f = SMatrix::<f64, 4, 4>::from_fn(|_, _| rng.random_range(-0.4..0.4));
    let g = SMatrix::<f64, 4, 2>::from_fn(|_, _| rng.random_range(-1.0..1.0));
    let e = SVector::<f64, 4>::from_fn(|_, _| rng.random_range(-0.1..0.1));
    let mut rls = Rls::<7, 4>::new(SMatrix::zeros(), 1e8, 1.0);
    let mut x = SVector::<f64, 4>::zeros();
    for _ in 0..60 {
        let u = SVector::<f64, 2>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let next = f * x + g * u + e;
        let mut phi = SVector::<f64, 7>::zeros();
        phi.fixed_rows_mut::<4>(0).copy_from(&x);
        phi.fixed_rows_mut::<2>(4).copy_from(&u);
        phi[6] = 1.0;
        rls.update(&phi, &next);
        x = next;
    }
    let mut truth = SMatrix::<f64, 7, 4>::zeros();
    truth.fixed_view_mut::<4, 4>(0, 0).copy_from(&f.transpose());
    truth.fixed_view_mut::<2, 4>(4, 0).copy_from(&g.transpose());
    truth.fixed_view_mut::<1, 4>(6, 0).copy_from(&e.transpose());
    // With P(0) = 1e8 I the prior's pull is 1e-8 relative; noise-free data
    // then pins theta to ~1e-8 (observed ~1e-10).
    let err = (rls.theta - truth).abs().max();
    assert!(err < 1e-7, "RLS error {err:e}");
}

#[test]
fn rls_with_forgetting_tracks_a_parameter_change() {
    // A scalar gain that jumps from 2 to 3: rho = 0.9 forgets the old value.
    let estimate = |rho: f64| {
        let mut rls = Rls::<1, 1>::new(SMatrix::zeros(), 1e3, rho);
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for k in 0..200 {
            let gain = if k < 100 { 2.0 } else { 3.0 };
            let u: f64 = rng.random_range(-1.0..1.0);
            rls.update(&SVector::from([u]), &SVector::from([gain * u]));
        }
        rls.theta[0]
    };
    // The old data keep a weight of about rho^100 = 2.7e-5 of the new: 1e-4.
    assert!((estimate(0.9) - 3.0).abs() < 1e-4, "{}", estimate(0.9));
    // Without forgetting, both halves count alike: the estimate sits between.
    assert!((estimate(1.0) - 2.5).abs() < 0.2, "{}", estimate(1.0));
}

#[test]
fn rk4_plant_conserves_energy_without_torque_or_gravity() {
    let mut arm = Puma560::new();
    arm.set_gravity(Vector3::zeros());
    let mut plant = Rk4Plant::new(arm, Payload::none(), Joints::from([0.3, -0.8, 0.5, 0.2, 0.9, -0.4]));
    plant.qd = Joints::from([0.8, -0.6, 1.0, 1.5, -1.2, 2.0]);
    let e0 = plant.kinetic_energy();
    for _ in 0..100 {
        plant.advance(&Joints::zeros(), 0.01, 10).unwrap();
    }
    let drift = (plant.kinetic_energy() - e0).abs() / e0;
    // RK4 at h = 1 ms over 1 s: local error ~ (h omega)^5 with joint rates of
    // a few rad/s, global drift ~1e-9 relative; 1e-7 leaves a wide margin
    // while a wrong sign in any Coriolis term shows up at ~1e-2.
    assert!(drift < 1e-7, "relative energy drift {drift:e}");
}

#[test]
fn model_jacobians_predict_a_simulated_step() {
    // F(0), G(0) of eq. (5.34) against the plant's own step from a perturbed
    // state: x(1) - x_n(1) ~ F dx + G du to first order.
    let arm = Puma560::new();
    let period = 0.01;
    let reference = thesis_reference(period);
    let k = 60;
    let sp = reference[k];
    let un = arm.inverse_dynamics(&sp.q, &sp.qd, &sp.qdd, &Payload::none());
    let (a, b) = perturbation_jacobians(&arm, &sp, &un, &Payload::none()).unwrap();
    let (f, g) = discretise(&a, &b, period);
    let dq = Joints::from([1e-4, -2e-4, 1e-4, 3e-4, -2e-4, 1e-4]);
    let dqd = Joints::from([1e-3, 2e-3, -1e-3, 2e-3, 1e-3, -3e-3]);
    let du = Joints::from([0.5, -1.0, 0.3, 0.05, -0.04, 0.02]);
    let step = |q: Joints, qd: Joints, u: Joints| {
        let mut p = Rk4Plant::new(arm.clone(), Payload::none(), q);
        p.qd = qd;
        p.advance(&u, period, 20).unwrap();
        CartesianState::measure(&arm, &p.q, &p.qd)
    };
    let nominal_next = step(sp.q, sp.qd, un);
    let perturbed_next = step(sp.q + dq, sp.qd + dqd, un + du);
    let actual = perturbed_next.minus(&nominal_next);
    let x0 = CartesianState::measure(&arm, &(sp.q + dq), &(sp.qd + dqd))
        .minus(&CartesianState::measure(&arm, &sp.q, &sp.qd));
    let predicted = f * x0 + g * du;
    let scale = actual.norm();
    // Second-order terms: |dq|^2 ~ 1e-7 against |dx| ~ 1e-3: 1 % of the
    // step is ample for linearisation and the truncated series of (5.34).
    assert!((predicted - actual).norm() < 1e-2 * scale, "predicted {predicted:?}\nactual {actual:?}");
}

fn run(controller: &mut dyn Controller, payload: Payload) -> RunRecord {
    let reference = thesis_reference(0.01);
    let mut plant = Rk4Plant::new(Puma560::new(), payload, reference[0].q);
    run_closed_loop(&mut plant, controller, &reference, 0.01, 10, &[]).unwrap()
}

#[test]
fn adaptive_tracks_the_thesis_line_with_an_unknown_payload() {
    let puma = Puma560::new();
    let payload = sphere_payload(2.5, Vector3::new(0.0, 0.0, 0.05), 0.03);
    let mut adaptive = AdaptiveController::new(puma.clone(), AdaptiveOptions::for_period(0.01)).unwrap();
    let a = run(&mut adaptive, payload);
    // Computed torque at its tuned gain, the fastest-decaying stable one (82.8 rad/s at 10 ms).
    let tuned = tune_baseline(&puma, Baseline::ComputedTorque, 0.01, &Joints::zeros(), &Payload::none(), 1.0).unwrap();
    let mut ct = ComputedTorque::new(puma.clone(), Payload::none(), tuned.omega, 1.0).unwrap();
    let c = run(&mut ct, payload);
    // The targets at T = 10 ms: 1 mm, 0.1 deg (observed 0.49 mm, 0.062 deg).
    assert!(a.max_position_error() < 1e-3, "max {} mm", a.max_position_error() * 1e3);
    assert!(a.max_orientation_error().to_degrees() < 0.1, "max {} deg", a.max_orientation_error().to_degrees());
    // And >= 5x lower RMS than the tuned computed torque on the nominal model
    // (observed about 14x on MuJoCo; the RK4 plant is the same model).
    assert!(
        a.rms_position_error() * 5.0 < c.rms_position_error(),
        "adaptive {} mm, computed torque {} mm RMS",
        a.rms_position_error() * 1e3,
        c.rms_position_error() * 1e3
    );
    assert!(a.saturated.iter().all(|&m| m == 0));
    // The identification's one-step prediction of the position rows ends
    // well below the first period's disturbance (0.2 mm).
    let pe = adaptive.prediction_error();
    assert!(Vector3::new(pe[0], pe[1], pe[2]).norm() < 2e-5, "{pe:?}");
}

#[test]
fn fixed_model_one_step_control_is_worse_than_adaptive() {
    // The same law without identification (F(0), G(0), E = 0) cannot cancel the payload.
    let puma = Puma560::new();
    let payload = sphere_payload(2.5, Vector3::new(0.0, 0.0, 0.05), 0.03);
    let mut fixed =
        AdaptiveController::new(puma.clone(), AdaptiveOptions { adapt: false, ..AdaptiveOptions::for_period(0.01) })
            .unwrap();
    let mut adaptive = AdaptiveController::new(puma, AdaptiveOptions::for_period(0.01)).unwrap();
    let f = run(&mut fixed, payload);
    let a = run(&mut adaptive, payload);
    assert!(
        a.rms_position_error() * 3.0 < f.rms_position_error(),
        "{} vs {}",
        a.rms_position_error(),
        f.rms_position_error()
    );
}

#[test]
fn wrong_nominal_payload_and_a_mid_move_pick_stay_within_the_targets() {
    // The two cases of example 03 the thesis's form of the law misses, on
    // the core's plant (the same model as the controller's, so only the
    // payload differs): the controller believes 2.5 kg while the hand holds
    // none, and 2.5 kg picked up at 0.8 s that it is not told of.
    let puma = Puma560::new();
    let load = sphere_payload(2.5, Vector3::new(0.0, 0.0, 0.05), 0.03);
    let reference = thesis_reference(0.01);
    let believe = |options: AdaptiveOptions| AdaptiveOptions { payload: load, ..options };
    let wrong = |options: AdaptiveOptions| {
        let mut c = AdaptiveController::new(puma.clone(), believe(options)).unwrap();
        let mut plant = Rk4Plant::new(puma.clone(), Payload::none(), reference[0].q);
        run_closed_loop(&mut plant, &mut c, &reference, 0.01, 10, &[]).unwrap()
    };
    let defaults = wrong(AdaptiveOptions::for_period(0.01));
    // 1 mm and 0.1 deg, the targets (observed on MuJoCo: 0.38 mm, 0.048 deg).
    assert!(defaults.max_position_error() < 1e-3, "{} mm", defaults.max_position_error() * 1e3);
    assert!(defaults.max_orientation_error().to_degrees() < 0.1);
    // F(0), G(0) of the believed model (eq. 5.34 as printed): the gain
    // ratio exceeds the deadbeat law's 4/3 and the transient grows past the
    // target (4.2 mm on MuJoCo).
    let believed = wrong(AdaptiveOptions { gain_model: GainModel::Believed, ..AdaptiveOptions::for_period(0.01) });
    assert!(believed.max_position_error() > 2.0 * defaults.max_position_error());
    let pick = |options: AdaptiveOptions| {
        let mut c = AdaptiveController::new(puma.clone(), options).unwrap();
        let mut plant = Rk4Plant::new(puma.clone(), Payload::none(), reference[0].q);
        let change = PayloadChange { time: 0.8, payload: load };
        run_closed_loop(&mut plant, &mut c, &reference, 0.01, 10, &[change]).unwrap()
    };
    let p = pick(AdaptiveOptions::for_period(0.01));
    assert!(p.max_position_error() < 1e-3, "{} mm", p.max_position_error() * 1e3);
    assert!(p.max_orientation_error().to_degrees() < 0.1, "{} deg", p.max_orientation_error().to_degrees());
    // Without the bias drift the step in E is learned more slowly: a larger peak.
    let slow = pick(AdaptiveOptions { bias_drift: 0.0, ..AdaptiveOptions::for_period(0.01) });
    assert!(slow.max_position_error() > p.max_position_error());
}

#[test]
fn rls_drift_keeps_a_floor_under_the_bias_covariance() {
    // A constant regressor excited for 500 steps: without drift P shrinks
    // towards (1 - rho); with drift q it stays at or above q, so a step in
    // the parameter is followed with a gain of at least q / (q + rho).
    let run = |drift: Option<(usize, f64)>| {
        let mut rls = Rls::<1, 1>::new(SMatrix::zeros(), 1e3, 0.98);
        rls.drift = drift;
        let phi = SVector::from([1.0]);
        for k in 0..500 {
            let y = if k < 400 { 0.0 } else { 1.0 };
            rls.update(&phi, &SVector::from([y]));
        }
        (rls.p[(0, 0)], rls.theta[0])
    };
    let (p0, theta0) = run(None);
    let (p1, theta1) = run(Some((0, 1.0)));
    // (1 - rho) = 0.02 is the fixed point of p -> (p - p^2 / (p + rho)) / rho.
    assert!((p0 - 0.0204).abs() < 1e-3, "{p0}");
    assert!(p1 >= 1.0, "{p1}");
    // 100 steps after the jump: the drifting estimate has it to 1e-12; the
    // other has 1 - rho^100 ~ 0.87 of it.
    assert!((theta1 - 1.0).abs() < 1e-12, "{theta1}");
    assert!((theta0 - 1.0).abs() > 0.05, "{theta0}");
}

#[test]
fn baseline_tuning_finds_the_closed_form_optimum_and_limit() {
    // Computed torque on an exact model: for x = omega T and zeta = 1 the
    // loop matrix has trace 2 - 2x - x^2/2 and determinant 1 - 2x + x^2/2;
    // the spectral radius is least where the trace is 0, x = 2 (sqrt 2 - 1),
    // with radius sqrt(-det) = 0.5601, and the loop is stable for x < 1.
    let puma = Puma560::new();
    let q0 = thesis_reference(0.01)[0].q;
    let x_best = 2.0 * (2f64.sqrt() - 1.0);
    let det = 1.0 - 2.0 * x_best + x_best * x_best / 2.0;
    for period in [0.005, 0.01, 0.02] {
        let t = tune_baseline(&puma, Baseline::ComputedTorque, period, &q0, &Payload::none(), 1.0).unwrap();
        // 1e-3 relative: the golden section stops at 1e-4, and the radius
        // is flat to second order at a kink only from one side.
        assert!((t.omega * period - x_best).abs() < 1e-3 * x_best, "{period}: x = {}", t.omega * period);
        assert!((t.spectral_radius - (-det).sqrt()).abs() < 1e-4, "{}", t.spectral_radius);
        let limit = t.stability_limit.unwrap() * period;
        assert!((limit - 1.0).abs() < 1e-3, "{period}: limit x = {limit}");
        // The scan is in increasing omega and below 1 inside the limit.
        assert!(t.scan.windows(2).all(|w| w[0].0 <= w[1].0));
        assert!(t.scan.iter().all(|&(w, r)| (w * period > 1.0 - 1e-3) || r < 1.0));
    }
    // Joint PD with D_ii(q0) gains ignores the coupling of D: a lower optimum and limit.
    let pd = tune_baseline(&puma, Baseline::JointPd, 0.01, &q0, &Payload::none(), 1.0).unwrap();
    assert!(pd.omega < 80.0 && pd.spectral_radius > 0.6, "{pd:?}");
    assert!(pd.stability_limit.unwrap() < 100.0);
    // The closed-form radius at one omega, through the public function.
    let mut ct = ComputedTorque::new(puma.clone(), Payload::none(), 50.0, 1.0).unwrap();
    let r = tuning::closed_loop_spectral_radius(&puma, &mut ct, &q0, 0.01, &Payload::none()).unwrap();
    let x: f64 = 0.5;
    let (tr, det) = (2.0 - 2.0 * x - x * x / 2.0, 1.0 - 2.0 * x + x * x / 2.0);
    let disc = tr * tr - 4.0 * det;
    let want = (tr.abs() + disc.sqrt()) / 2.0;
    // The closed form holds the acceleration over the period; the arm holds
    // the torque, and gravity changes with q within the period (observed
    // 1.4e-5 at 10 ms). 1e-4 keeps that and catches any wrong ZOH term (x/2 ~ 0.25).
    assert!((r - want).abs() < 1e-4, "{r} vs {want}");
}

#[test]
fn bad_input_is_a_typed_error() {
    let puma = Puma560::new();
    let mut c = AdaptiveController::new(puma.clone(), AdaptiveOptions::for_period(0.01)).unwrap();
    let sp = thesis_reference(0.01)[0];
    let mut q = sp.q;
    q[2] = f64::NAN;
    assert!(matches!(c.step(&sp, &q, &Joints::zeros()), Err(Error::NonFinite { name: "q", index: 2, .. })));
    let bad = AdaptiveOptions { rho: 1.5, ..AdaptiveOptions::for_period(0.01) };
    assert!(matches!(AdaptiveController::new(puma, bad), Err(Error::InvalidParameter { .. })));
}

/// Counts heap allocations made by the thread that sets `COUNTING`.
struct CountingAlloc;

static ALLOCATIONS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
thread_local! {
    static COUNTING: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

unsafe impl std::alloc::GlobalAlloc for CountingAlloc {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: CountingAlloc = CountingAlloc;

#[test]
fn a_control_cycle_does_not_allocate() {
    let puma = Puma560::new();
    let reference = thesis_reference(0.01);
    let mut plant =
        Rk4Plant::new(puma.clone(), sphere_payload(2.5, Vector3::new(0.0, 0.0, 0.05), 0.03), reference[0].q);
    let mut warm = AdaptiveController::new(puma.clone(), AdaptiveOptions::for_period(0.01)).unwrap();
    let rec = run_closed_loop(&mut plant, &mut warm, &reference, 0.01, 10, &[]).unwrap();
    let mut controllers: Vec<Box<dyn Controller>> = vec![
        Box::new(AdaptiveController::new(puma.clone(), AdaptiveOptions::for_period(0.01)).unwrap()),
        Box::new(Feedforward::new(puma.clone(), Payload::none())),
        Box::new(JointPd::tuned(puma.clone(), Payload::none(), &reference[0].q, 20.0, 1.0).unwrap()),
        Box::new(ComputedTorque::new(puma, Payload::none(), 20.0, 1.0).unwrap()),
    ];
    // The counter sees this thread's allocations (so the zeros below can fail).
    COUNTING.with(|f| f.set(true));
    std::hint::black_box(vec![1.0f64; 8]);
    COUNTING.with(|f| f.set(false));
    assert!(ALLOCATIONS.load(std::sync::atomic::Ordering::Relaxed) > 0);
    for c in controllers.iter_mut() {
        ALLOCATIONS.store(0, std::sync::atomic::Ordering::Relaxed);
        COUNTING.with(|f| f.set(true));
        // Every step, the first one (which starts the identification) included.
        for (k, r) in reference.iter().enumerate() {
            std::hint::black_box(c.step(r, &rec.q[k], &rec.qd[k]).unwrap());
        }
        COUNTING.with(|f| f.set(false));
        assert_eq!(ALLOCATIONS.load(std::sync::atomic::Ordering::Relaxed), 0, "{} allocated", c.name());
    }
}

/// The KR6 R900's move of the `ur5e_kr6_table` scenario as a joint-space
/// blend (quintic in time, at rest at both ends): joint 1 turns from 32.5 to
/// -24.4 deg, the others as in the planned line; then 0.2 s at rest.
fn kr6_turn_reference(period: f64) -> Vec<SetPoint> {
    let deg = |v: [f64; 6]| Joints::from_iterator(v.iter().map(|a| a.to_radians()));
    let (start, end) = (deg([32.5, -40.4, 93.5, 0.0, 36.9, -147.5]), deg([-24.4, -44.2, 102.1, 0.0, 32.1, -204.4]));
    let n = 120;
    let q: Vec<Joints> = (0..=n + 20)
        .map(|k| {
            let s = (k.min(n) as f64) / n as f64;
            let blend = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
            start + (end - start) * blend
        })
        .collect();
    reference_from_positions(&q, period)
}

#[test]
fn scheduled_input_keeps_the_one_step_law_stable_when_joint_1_turns_57_degrees() {
    // Issue: the frozen G(0) of eq. (5.34) turns away from the plant's as
    // joint 1 turns (gain-ratio eigenvalues exp(+-i 57 deg) at the end), and
    // the deadbeat law loses stability; with G(k) = G_w M(k) it keeps it.
    let kr6 = arm("kuka_kr6_r900").unwrap();
    let payload = sphere_payload(2.0, Vector3::new(0.0, 0.0, 0.05), 0.03);
    let reference = kr6_turn_reference(0.01);
    let run = |options: AdaptiveOptions| {
        let mut c = AdaptiveController::new(kr6.clone(), options).unwrap();
        let mut plant = Rk4Plant::new(kr6.clone(), payload, reference[0].q);
        run_closed_loop(&mut plant, &mut c, &reference, 0.01, 10, &[]).unwrap()
    };
    let defaults = AdaptiveOptions::for_period(0.01);
    let scheduled = run(defaults);
    let frozen_fixed = run(AdaptiveOptions { schedule_input: false, adapt: false, ..defaults });
    let scheduled_fixed = run(AdaptiveOptions { adapt: false, ..defaults });
    // The targets, 1 mm and 0.1 deg, with the defaults (observed 0.23 mm, 0.049 deg).
    assert!(scheduled.max_position_error() < 1e-3, "{} mm", scheduled.max_position_error() * 1e3);
    assert!(
        scheduled.max_orientation_error().to_degrees() < 0.1,
        "{} deg",
        scheduled.max_orientation_error().to_degrees()
    );
    // Without identification the scheduled law is stable (it cannot cancel
    // the payload's weight: observed 0.42 mm), the frozen one is not
    // (observed 22 mm): at least 10x the error.
    assert!(
        frozen_fixed.max_position_error() > 10.0 * scheduled_fixed.max_position_error(),
        "frozen {} mm, scheduled {} mm",
        frozen_fixed.max_position_error() * 1e3,
        scheduled_fixed.max_position_error() * 1e3
    );
}
