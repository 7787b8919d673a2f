//! A cell of three robots with pick-and-place tasks, as
//! `examples/06_robot_cell.py` does for the built-in `three_pumas_table`
//! (one cycle): every order of the robots tried and the moves interleaved,
//! the smallest makespan kept, beside one robot at a time and interference
//! zones with interlocks; each robot's waits.
//!
//! `cargo run --release -p armduet-core --example 06_robot_cell`

use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, StraightLine, Trajectory};
use armduet_core::prelude::*;
use armduet_core::resolve::cell::{coordinate, interlocks, sequential, CellRobot, CellSettings, OrderSearch, TaskMove};
use armduet_core::resolve::Rules;
use nalgebra::{Matrix3, Vector3};

/// Swept margin required beyond touching (m), the scenarios' default.
const CLEARANCE: f64 = 1e-3;

fn line(a: [f64; 3], b: [f64; 3]) -> StraightLine {
    let hand_down = Vector3::new(0.0, 90f64.to_radians(), 90f64.to_radians());
    StraightLine::new(Vector3::from(a), hand_down, Vector3::from(b), hand_down, Orientation::Euler).expect("finite")
}

pub(crate) fn main() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    // One cycle in each robot's base frame: approach and pick, retreat to
    // above the place, place, return (the scenario's poses).
    let (above_pick, pick, above_place, place) =
        ([-0.30, 0.40, 0.40], [-0.30, 0.40, 0.25], [0.0, 0.52, 0.40], [0.0, 0.52, 0.25]);
    let cycle = [line(above_pick, pick), line(pick, above_place), line(above_place, place), line(place, above_pick)];
    let planned: Vec<Trajectory> =
        cycle.iter().map(|l| plan_line(&puma, l, &options).expect("each move is planned")).collect();
    let names = ["west", "north", "east"];
    let robots: Vec<CellRobot<'_>> = (0..3)
        .map(|k| {
            // Three bases 0.6 m from the table's centre, 120 deg apart, facing it.
            let phi = (-90.0 + 120.0 * k as f64).to_radians();
            let (s, c) = (phi + std::f64::consts::FRAC_PI_2).sin_cos();
            CellRobot {
                name: names[k].into(),
                arm: &puma,
                base: Pose {
                    position: Vector3::new(0.6 * phi.cos(), 0.6 * phi.sin(), 0.0),
                    rotation: Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0),
                },
                radius: 0.1,
                start_time: 0.0,
                moves: planned
                    .iter()
                    .enumerate()
                    .map(|(i, trajectory)| TaskMove {
                        trajectory,
                        options: options.clone(),
                        // 0.3 s at the pick and at the place; north releases more slowly.
                        dwell: [0.3, 0.0, if k == 1 { 0.5 } else { 0.3 }, 0.0][i],
                        earliest_start: None,
                        plan: i,
                    })
                    .collect(),
                stands_at: None,
                rules: Rules::default(),
            }
        })
        .collect();
    let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::Best(vec![0, 1, 2]), max_orders: 32 };
    let res = coordinate(&robots, &settings).expect("valid cell");
    println!("three_pumas_table, one cycle: {} robots, {} moves each", robots.len(), planned.len());
    for o in &res.orders {
        let order: Vec<&str> = o.order.iter().map(|&i| names[i]).collect();
        match o.makespan {
            Some(t) => println!("   {:?} {:32} makespan {t:.2} s", o.kind, order.join(" > ")),
            None => println!("   {:?} {:32} fails", o.kind, order.join(" > ")),
        }
    }
    let best = res.best().expect("a solved order");
    let makespan = best.makespan.expect("solved");
    println!("   kept makespan {makespan:.2} s (no schedule can finish before {:.2} s)", res.lower_bound);
    for (i, line) in best.timelines(robots.len()).iter().enumerate() {
        if let Some(line) = line {
            let mut free = robots[i].start_time;
            let waits: Vec<String> = line
                .moves
                .iter()
                .zip(&robots[i].moves)
                .map(|(m, planned)| {
                    let wait = m.start - free;
                    free = m.arrival + planned.dwell;
                    format!("{wait:.2}")
                })
                .collect();
            println!("   {:6} waits before its moves (s): {}", names[i], waits.join(", "));
        }
    }
    let one_at_a_time = sequential(&robots, std::slice::from_ref(&best.order), CLEARANCE).expect("valid cell");
    let zones = interlocks(&robots, &[0, 1, 2], CLEARANCE).expect("valid cell");
    println!("   baseline one robot at a time: makespan {:.2} s", one_at_a_time.makespan.unwrap_or(f64::NAN));
    println!("   baseline interlocks:          makespan {:.2} s", zones.makespan.unwrap_or(f64::NAN));
    assert!(makespan < one_at_a_time.makespan.unwrap_or(f64::INFINITY));
}
