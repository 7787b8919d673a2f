//! Section 6.4 of the thesis, as `examples/04_section_6_4.py` does: the
//! thesis line (thesis method, the thesis's branch) against the assumed
//! collision box (traveled lengths 4.9-10.8 cm during 0.42-0.74 s), resolved
//! by pure delay and by Procedure TS, beside the thesis's times.
//!
//! `cargo run --release -p armduet-core --example 04_section_6_4`

use armduet_core::plan::{plan_line, Method, Phase, PlanOptions, Start};
use armduet_core::prelude::*;
use armduet_core::resolve::{resolve, AssumedWindows, Mover, Rules, Strategy, Wait, Window};

pub(crate) fn main() {
    let puma = Puma560::new();
    let mut options = PlanOptions::thesis(0.01, Method::Thesis);
    // The branch Chapter 6's numbers come from (READING.md).
    options.start = Start::Flags(Configuration::new(-1, -1, 1));
    let original = plan_line(&puma, &armduet_core::reference::thesis_line(), &options).expect("planned");
    let boxes =
        AssumedWindows::new(vec![Window { t_start: 0.42, t_end: 0.74, length_start: 0.049, length_end: 0.108 }])
            .expect("a valid box");
    let mover = Mover { arm: &puma, base: Pose::identity(), original: &original, options, start_time: 0.0 };
    let rules = Rules { may_retime: true, may_change_path: false, ..Rules::default() };
    let resolution = resolve(&mover, &boxes, &rules).expect("resolved");
    let arrival = |strategy: Strategy| {
        let p =
            resolution.candidates.iter().find(|c| c.strategy == strategy).and_then(|c| c.planned()).expect("planned");
        let relaxation = p.trajectory.phase.iter().rev().take_while(|&&ph| ph == Phase::Relaxation).count();
        (p.arrival, p.arrival - relaxation as f64 * p.trajectory.period)
    };
    let relax = original.phase.iter().rev().take_while(|&&ph| ph == Phase::Relaxation).count() as f64 * 0.01;
    let (delay, delay_bare) = arrival(Strategy::DelayAtStart);
    let (ts, ts_bare) = arrival(Strategy::SpeedReduction { segments: 1, wait: Wait::None });
    println!("Section 6.4 (times without the final relaxation beside the thesis's; with it after the slash)");
    println!(
        "  original arrival        {:.2} s / {:.2} s   thesis 1.66 s",
        original.summary.duration - relax,
        original.summary.duration
    );
    println!(
        "  required delay k_e - k_1 {:.2} s            thesis 0.14 s",
        resolution.window_delay.unwrap_or(f64::NAN)
    );
    println!("  arrival by pure delay   {delay_bare:.2} s / {delay:.2} s   thesis 1.80 s");
    println!("  arrival by Procedure TS {ts_bare:.2} s / {ts:.2} s   thesis 1.97 s (2.02 s with relaxation)");
    println!("  conclusion (1), TS later than the delay: {}", ts > delay);
    assert!(resolution.conflict && ts > delay);
}
