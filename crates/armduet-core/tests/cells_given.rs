//! A delays-only cell of the study (`python bench/bench_cells.py study`,
//! seed 20261215, cell 192: three PUMAs, `tests/cellgen.py`) whose optimum
//! over waits has the second robot of a robot order wait before a later move
//! (`resolve/cell/given.rs`). Before that search the best schedule found was
//! 12.82 s, 12.1 % above the optimum.

mod cells_support;
use armduet_core::plan::Start;
use cells_support::*;

/// One robot's task: its first joints (rad), its points (m, base frame) and
/// its dwells (servo periods).
type Task<'a> = ([f64; 6], &'a [[f64; 3]], &'a [usize]);

/// A study cell as `tests/cellgen.py` draws it: robots at equal angles on a
/// circle of `radius` (m), each facing the centre, with connected moves
/// through its points (planned at 20 ms, Table 6.2 bounds), delays only.
fn study_cell(puma: &Puma560, radius: f64, tasks: &[Task<'_>]) -> Vec<Placed> {
    let n = tasks.len();
    tasks
        .iter()
        .enumerate()
        .map(|(k, (q0, points, dwells))| {
            let phi = 360.0 * k as f64 / n as f64 - 90.0;
            let mut options = PlanOptions::thesis(0.02, Method::Optimal);
            // The first move from the joints the scenario's planner chose (its Auto branch).
            options.start = Start::Joints(nalgebra::Vector6::from_column_slice(q0));
            let mut moves: Vec<Trajectory> = Vec::new();
            for w in points.windows(2) {
                if let Some(prev) = moves.last() {
                    // As the scenarios plan a task: each move from the previous one's last joints.
                    options.start = Start::Joints(*prev.q.last().unwrap());
                }
                moves.push(plan_line(puma, &line(w[0], w[1]), &options).unwrap());
            }
            Placed {
                name: format!("r{k}"),
                base: Pose {
                    position: Vector3::new(radius * phi.to_radians().cos(), radius * phi.to_radians().sin(), 0.0),
                    rotation: yaw(phi + 90.0),
                },
                moves,
                dwells: dwells.iter().map(|&d| d as f64 * 0.02).collect(),
                rules: Rules { may_reduce_speed: false, bisections: 3, ..Rules::default() },
            }
        })
        .collect()
}

/// The exact optimum over waits of study cell 192 (s): `milp_optimum` of
/// `tests/cellgen.py` (scipy's HiGHS over the pairs' collision windows,
/// independent of the core).
const CELL_192_OPTIMUM: f64 = 11.44;

/// The study's own target for delays-only cells: within 5 % of the optimum.
const WITHIN: f64 = 1.05;

/// Study cell 192 resolved within 5 % of its optimum over waits (before: 12.82 s,
/// +12.1 %), its schedule checked independently (`assert_sound`).
#[test]
fn a_later_robot_of_an_order_waits_so_that_the_cell_is_near_its_optimum() {
    let puma = Puma560::new();
    let placed = study_cell(
        &puma,
        0.6245128225941783,
        &[
            (
                [
                    -0.9142243027944077,
                    -1.3277252665986994,
                    -0.5011784318848187,
                    1.2509441773899486,
                    0.6984322458438221,
                    1.978996491967756,
                ],
                &[
                    [-0.07070151394606344, 0.39352650656257304, 0.28938530657913225],
                    [-0.10282361291497516, 0.7461838812351893, 0.32600112286294847],
                    [-0.05383336059398486, 0.34900447450608935, 0.23311004927998658],
                    [-0.24319330529739341, 0.6393240377425798, 0.1922024024513253],
                    [0.07784288842061926, 0.2920194001355666, 0.43660035358863325],
                ],
                &[8, 11, 6, 15],
            ),
            (
                [
                    -0.30980922507949943,
                    -1.2863146861725117,
                    -0.08429613642537404,
                    1.6343662184747805,
                    1.267373450724691,
                    1.3608886655159056,
                ],
                &[
                    [-0.24631801609320425, 0.2932738578579918, 0.4806262243604087],
                    [-0.07497579513844388, 0.7123550499558339, 0.15032517821263222],
                    [0.04429154371030397, 0.35685904134612983, 0.25664289994687906],
                ],
                &[4, 2],
            ),
            (
                [
                    -0.5271614366852686,
                    -1.564069179526219,
                    -0.4956707037924224,
                    1.3039057473665285,
                    1.1105868344215064,
                    2.122613085050077,
                ],
                &[
                    [-0.24413764347587624, 0.3724425880019011, 0.21114354040894917],
                    [-0.08575348205969424, 0.6542717518772103, 0.47015783110603604],
                    [0.037021285507410795, 0.2791634887971525, 0.38053912420896685],
                    [-0.02967991935034142, 0.671813878440952, 0.26805602437256937],
                    [-0.11563654412324509, 0.257259975574374, 0.3471386459740301],
                ],
                &[4, 3, 5, 4],
            ),
        ],
    );
    let options = PlanOptions::thesis(0.02, Method::Optimal);
    let robots = cell_robots(&puma, &placed, &options);
    // The same plans as the study's (durations in s, as `plan_all` gives
    // them; 1e-9 s: whole servo periods).
    let durations: [&[f64]; 3] = [&[2.28, 2.44, 2.28, 2.82], &[2.7, 2.42], &[2.26, 2.5, 2.6, 2.7]];
    for (r, want) in robots.iter().zip(durations) {
        let got: Vec<f64> = r.moves.iter().map(|m| m.trajectory.summary.duration).collect();
        assert!(got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-9), "{}: durations {got:?}", r.name);
    }
    let settings =
        CellSettings { clearance: CLEARANCE, search: OrderSearch::Best((0..robots.len()).collect()), max_orders: 32 };
    let res = coordinate(&robots, &settings).unwrap();
    assert_sound(&puma, &robots, &res, "cell 192");
    let makespan = res.best().unwrap().makespan.unwrap();
    assert!(makespan <= WITHIN * CELL_192_OPTIMUM, "makespan {makespan} s, optimum {CELL_192_OPTIMUM} s");
}
