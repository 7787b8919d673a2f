//! Straight-line planner timings and memory in the core, on the thesis line
//! (Table 6.1, `reference::thesis_line`) with the bounds of Table 6.2, torque
//! bounds off.
//!
//! `CARGO_TARGET_DIR=/tmp/target-plan cargo bench -p armduet-core --bench plan`
//!
//! Timing: each case plans once to warm up, then `REPEATS` times (default
//! 10, `ARMDUET_PLAN_REPEATS` changes it). It prints the mean and the worst
//! of two clocks: "call", the wall-clock time of the whole `plan_line` call
//! (options check, branch choice and scan, planning, verification and the
//! derived per-set-point quantities of the output), and "core", the
//! planner's own `summary.compute_time`. Targets: "thesis" <= 1 ms and
//! "optimal" <= 5 ms of core compute. The fixed-branch cases use
//! `Start::Flags(1, 1, 1)` (the thesis's right-arm, elbow-up, wrist-up
//! branch), so the scan of all eight branches done by `Start::Auto` is not
//! in the loop; the Auto cases show what that scan adds.
//!
//! Memory: a counting global allocator records the peak heap in use during
//! one `plan_line` call (above what was in use before it) and the heap
//! still held by the returned `Trajectory`; the plan is repeated at
//! T = 5, 10, 20 ms so that both can be set against the number of set
//! points. The per-set-point arrays of the output are also counted from
//! their capacities (Vec<Joints> 48 bytes an entry, Vec<Vector3> 24, ...).

use std::alloc::{GlobalAlloc, Layout, System};
use std::hint::black_box;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use armduet_core::plan::{plan_line, Method, PlanOptions, Start, StraightLine, Trajectory};
use armduet_core::prelude::*;

/// The system allocator, counting the bytes in use and their peak.
struct Counting;

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grew(bytes: usize) {
    let now = IN_USE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(now, Ordering::Relaxed);
}

// SAFETY: every call is forwarded unchanged to `System`; only counters are added.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = System.alloc_zeroed(layout);
        if !p.is_null() {
            grew(layout.size());
        }
        p
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout);
        IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = System.realloc(ptr, layout, new_size);
        if !p.is_null() {
            IN_USE.fetch_sub(layout.size(), Ordering::Relaxed);
            grew(new_size);
        }
        p
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

const DEFAULT_REPEATS: usize = 10;

fn thesis_line() -> StraightLine {
    armduet_core::reference::thesis_line()
}

fn options(period: f64, method: Method, start: Start) -> PlanOptions {
    let mut o = PlanOptions::thesis(period, method);
    o.start = start;
    o
}

/// Bytes of the output's per-set-point arrays, from their capacities.
fn array_bytes(t: &Trajectory) -> usize {
    fn cap<T>(v: &Vec<T>) -> usize {
        v.capacity() * std::mem::size_of::<T>()
    }
    cap(&t.q)
        + cap(&t.qd)
        + cap(&t.qdd)
        + cap(&t.jerk)
        + cap(&t.tau)
        + cap(&t.lambda)
        + cap(&t.segment)
        + cap(&t.length)
        + cap(&t.position)
        + cap(&t.euler)
        + cap(&t.velocity)
        + cap(&t.omega)
        + cap(&t.acceleration)
        + cap(&t.omega_dot)
        + cap(&t.phase)
}

fn describe(t: &Trajectory) -> String {
    let s = &t.summary;
    let q0: Vec<String> = s.q_start.iter().map(|v| format!("{:.2}", v.to_degrees())).collect();
    format!(
        "{} set points, {:.2} s, verified {}, max line deviation {:.1e} m, q_start [{}] deg",
        s.set_points,
        s.duration,
        s.verification.passed(),
        s.verification.max_line_deviation,
        q0.join(", ")
    )
}

fn main() {
    let repeats =
        std::env::var("ARMDUET_PLAN_REPEATS").ok().and_then(|v| v.parse().ok()).unwrap_or(DEFAULT_REPEATS).max(1);
    let puma = Puma560::new();
    let line = thesis_line();
    let flags = Start::Flags(Configuration::new(1, 1, 1));

    println!("Straight-line planner, thesis line (Tables 6.1, 6.2), torque bounds off; {repeats} timed repeats after one warm-up");
    if let Ok(load) = std::fs::read_to_string("/proc/loadavg") {
        let avg: Vec<&str> = load.split_whitespace().take(3).collect();
        println!("load average before the run: {}", avg.join(" "));
    }
    let cases = [
        ("thesis", Method::Thesis, 0.010, flags, "flags 1,1,1"),
        ("thesis", Method::Thesis, 0.020, flags, "flags 1,1,1"),
        ("optimal", Method::Optimal, 0.010, flags, "flags 1,1,1"),
        ("optimal", Method::Optimal, 0.020, flags, "flags 1,1,1"),
        ("thesis", Method::Thesis, 0.010, Start::Auto, "auto"),
        ("optimal", Method::Optimal, 0.010, Start::Auto, "auto"),
    ];
    println!(
        "{:<8} {:>5} {:<12} {:>11} {:>11} {:>11} {:>11}  result",
        "method", "T ms", "start", "core mean", "core worst", "call mean", "call worst"
    );
    for (name, method, period, start, start_name) in cases {
        let o = options(period, method, start);
        let first = match plan_line(&puma, &line, &o) {
            Ok(t) => t,
            Err(e) => {
                println!("{name:<8} {:>5.0} {start_name:<12} error: {e}", period * 1e3);
                continue;
            }
        };
        let (mut core_sum, mut core_worst, mut call_sum, mut call_worst) = (0.0, 0.0_f64, 0.0, 0.0_f64);
        for _ in 0..repeats {
            let clock = Instant::now();
            let t = plan_line(black_box(&puma), black_box(&line), black_box(&o)).expect("planned once already");
            let call = clock.elapsed().as_secs_f64();
            let core = t.summary.compute_time;
            black_box(&t);
            core_sum += core;
            core_worst = core_worst.max(core);
            call_sum += call;
            call_worst = call_worst.max(call);
        }
        let n = repeats as f64;
        println!(
            "{name:<8} {:>5.0} {start_name:<12} {:>8.2} ms {:>8.2} ms {:>8.2} ms {:>8.2} ms  {}",
            period * 1e3,
            core_sum / n * 1e3,
            core_worst * 1e3,
            call_sum / n * 1e3,
            call_worst * 1e3,
            describe(&first)
        );
    }

    println!();
    println!("Memory against set points (flags 1,1,1): peak = most heap in use during the call above what was in use before it;");
    println!(
        "held = heap still held by the returned Trajectory; arrays = its per-set-point Vecs from their capacities"
    );
    println!(
        "{:<8} {:>5} {:>10} {:>12} {:>12} {:>12} {:>14}",
        "method", "T ms", "set points", "peak bytes", "held bytes", "arrays bytes", "arrays / point"
    );
    for method in [Method::Thesis, Method::Optimal] {
        for period in [0.020, 0.010, 0.005] {
            let o = options(period, method, flags);
            let before = IN_USE.load(Ordering::Relaxed);
            PEAK.store(before, Ordering::Relaxed);
            let result = plan_line(&puma, &line, &o);
            let peak = PEAK.load(Ordering::Relaxed) - before;
            let held = IN_USE.load(Ordering::Relaxed) - before;
            let name = if method == Method::Thesis { "thesis" } else { "optimal" };
            match result {
                Ok(t) => {
                    let arrays = array_bytes(&t);
                    println!(
                        "{name:<8} {:>5.0} {:>10} {:>12} {:>12} {:>12} {:>14.0}",
                        period * 1e3,
                        t.len(),
                        peak,
                        held,
                        arrays,
                        arrays as f64 / t.len() as f64
                    );
                }
                Err(e) => println!("{name:<8} {:>5.0} error: {e}", period * 1e3),
            }
        }
    }
}
