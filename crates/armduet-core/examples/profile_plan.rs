//! Times the planner's stages on the thesis line (development aid).
use armduet_core::plan::{plan_line, Method, Orientation, PlanOptions, Start, StraightLine};
use armduet_core::prelude::*;
use nalgebra::Vector3;
use std::time::Instant;
fn main() {
    let d = |a: f64, b: f64, c: f64| Vector3::new(a.to_radians(), b.to_radians(), c.to_radians());
    let line = StraightLine::new(Vector3::new(-0.14, 0.56, 0.39), d(0.0, 90.0, 90.0), Vector3::new(0.0, 0.44, 0.48), d(30.0, 60.0, 60.0), Orientation::Euler).unwrap();
    let puma = Puma560::new();
    for method in [Method::Thesis, Method::Optimal] {
        for start in [Start::Auto, Start::Flags(Configuration::new(1, 1, 1))] {
            let mut o = PlanOptions::thesis(0.01, method);
            o.start = start;
            let t0 = Instant::now();
            let tr = plan_line(&puma, &line, &o).unwrap();
            println!("{method:?} {start:?}: total {:.1} ms (compute {:.1} ms), {} points", t0.elapsed().as_secs_f64() * 1e3, tr.summary.compute_time * 1e3, tr.len());
        }
    }
    let q = puma.ik(&line.pose_at(0.0), &IkQuery::default()).unwrap()[0].q;
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..10000 { acc += puma.jacobian(&q).singular_values().min(); }
    println!("svd {:.2} us {acc}", t0.elapsed().as_secs_f64() * 1e2);
    let t0 = Instant::now();
    for _ in 0..10000 { acc += puma.ik_branches(&line.pose_at(0.3), None).unwrap()[0].q[0]; }
    println!("ik {:.2} us {acc}", t0.elapsed().as_secs_f64() * 1e2);
}
