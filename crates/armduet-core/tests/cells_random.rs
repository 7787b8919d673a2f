//! Seeded random cells of three and four robots: every one ends in a sound
//! plan (checked independently of the coordinator, as in `cells.rs`) or in
//! typed failures.

mod cells_support;
use cells_support::*;

fn cases() -> usize {
    std::env::var("ARMDUET_CELL_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(6)
}

/// A random cell: `n` robots at equal angles on a circle of radius 0.62 to
/// 0.72 m about the table's centre, each facing it, with 2 to 4 connected
/// moves between random points over the table (base frame x in [-0.3, 0.3] m,
/// y in [0.35, 0.62] m, z in [0.15, 0.5] m), dwells of 0 to 0.3 s. Rules:
/// delays only for every third cell, else speed reduction allowed and, for
/// one robot in three, path changes too. None when a move has no plan or
/// two robots' spheres overlap at their start or final poses.
fn random_cell(
    rng: &mut ChaCha8Rng,
    puma: &Puma560,
    options: &PlanOptions,
    n: usize,
    delays_only: bool,
) -> Option<Vec<Placed>> {
    let radius = rng.random_range(0.62..0.72);
    let mut placed = Vec::new();
    for k in 0..n {
        let phi = 360.0 * k as f64 / n as f64 - 90.0;
        let base = Pose {
            position: Vector3::new(radius * phi.to_radians().cos(), radius * phi.to_radians().sin(), 0.0),
            rotation: yaw(phi + 90.0),
        };
        let count = rng.random_range(2..=4);
        let point = |rng: &mut ChaCha8Rng| {
            [rng.random_range(-0.3..0.3), rng.random_range(0.35..0.62), rng.random_range(0.15..0.5)]
        };
        let mut at = point(rng);
        let mut moves = Vec::new();
        for _ in 0..count {
            let next = point(rng);
            moves.push(plan_line(puma, &line(at, next), options).ok()?);
            at = next;
        }
        let dwells = (0..count).map(|_| (rng.random_range(0..=15) as f64) * options.period).collect();
        let rules = if delays_only {
            Rules { may_reduce_speed: false, ..Rules::default() }
        } else {
            Rules { may_change_path: rng.random_range(0..3) == 0, bisections: 3, ..Rules::default() }
        };
        placed.push(Placed { name: format!("r{k}"), base, moves, dwells, rules });
    }
    // Start and final poses apart by the radius sum and the clearance.
    let ends = |p: &Placed, last: bool| {
        let t = if last { p.moves.last().unwrap() } else { &p.moves[0] };
        let x = if last { *t.position.last().unwrap() } else { t.position[0] };
        p.base.rotation * x + p.base.position
    };
    for a in 0..n {
        for b in a + 1..n {
            for last in [false, true] {
                if (ends(&placed[a], last) - ends(&placed[b], last)).norm() < 0.2 + 0.01 {
                    return None;
                }
            }
        }
    }
    Some(placed)
}

/// Seeded random cells of three and four robots (`ARMDUET_CELL_CASES`, 6 by
/// default): each ends in a sound plan (checked as the module doc says) or in
/// a typed failure per order; never an error. Prints the solved fraction and
/// the makespans against the lower bound and the baselines.
#[test]
fn random_cells_end_in_a_sound_plan_or_typed_failures() {
    let puma = Puma560::new();
    // 20 ms: the same procedures as at 10 ms on half the set points.
    let mut options = PlanOptions::thesis(0.02, Method::Optimal);
    options.max_periods = 2_000;
    let total = cases();
    let mut rng = ChaCha8Rng::seed_from_u64(20261215);
    let (mut solved, mut n, mut tries) = (0, 0, 0);
    let (mut ratio_seq, mut ratio_lock, mut locks) = (0.0, 0.0, 0);
    while n < total {
        tries += 1;
        assert!(tries < 20 * total.max(1), "too few plannable cells ({n} in {tries})");
        let robots_n = 3 + n % 2;
        let Some(placed) = random_cell(&mut rng, &puma, &options, robots_n, n % 3 == 0) else { continue };
        n += 1;
        let robots = cell_robots(&puma, &placed, &options);
        let order: Vec<usize> = (0..robots_n).collect();
        let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::Best(order.clone()), max_orders: 32 };
        let res = coordinate(&robots, &settings).unwrap_or_else(|e| panic!("cell {n}: {e}"));
        match res.best() {
            None => {
                for o in &res.orders {
                    let f = o.failure.as_ref().expect("an unsolved order says why");
                    assert!(f.robot < robots_n && f.blocking.is_none_or(|b| b < robots_n && b != f.robot));
                    assert!(!f.kind.to_string().is_empty());
                }
            }
            Some(best) => {
                solved += 1;
                assert_sound(&puma, &robots, &res, &format!("cell {n}"));
                let t = best.makespan.unwrap();
                assert!(t >= res.lower_bound - 1e-9);
                let seq = sequential(&robots, std::slice::from_ref(&best.order), CLEARANCE).unwrap();
                ratio_seq += t / seq.makespan.unwrap();
                let lock = interlocks(&robots, &order, CLEARANCE).unwrap();
                if let Some(m) = lock.makespan {
                    locks += 1;
                    ratio_lock += t / m;
                }
            }
        }
    }
    eprintln!(
        "random cells: {solved} of {total} solved ({tries} drawn); mean makespan / sequential {:.3}, / interlocks {:.3} ({locks} cells where interlocks complete)",
        ratio_seq / solved.max(1) as f64,
        ratio_lock / locks.max(1) as f64
    );
    assert!(solved * 2 >= total, "only {solved} of {total} solved");
}
