//! In cells of three robots or more the resolver leaves out the speed
//! reductions that cannot be chosen (a wait found that arrives no earlier
//! than the alternative already held). This must never change a choice.
//!
//! The check needs the same resolution with and without that pruning, and
//! the switch is the robot count: two robots of the built-in table layout
//! are resolved alone (two robots: every alternative listed) and again with
//! a third robot 20 m away, going last (three robots: pruned). The third
//! robot is never within reach, so in the order (west, north, far) north's
//! resolutions face the same obstacle as in the order (west, north), and
//! every choice must be the same: the strategy, the start, the arrival and
//! the set points, bit for bit.

mod cells_support;
use armduet_core::resolve::cell::{MoveResolution, OrderOutcome};
use cells_support::*;

/// The chosen alternative of a move resolution: (strategy, start, arrival, set points).
fn chosen(m: &MoveResolution) -> Option<(String, f64, f64, Vec<[f64; 6]>)> {
    let res = &m.resolution;
    let alt = &res.candidates[res.chosen?];
    let p = alt.planned()?;
    let q = p.trajectory.q.iter().map(|q| std::array::from_fn(|i| q[i])).collect();
    Some((format!("{:?}", alt.strategy), p.start_time, p.arrival, q))
}

/// (strategy, arrival) of every planned candidate: the pruned list must be a part of the full one.
fn listed(m: &MoveResolution) -> Vec<(String, u64)> {
    let res = &m.resolution;
    res.candidates
        .iter()
        .filter_map(|a| a.planned().map(|p| (format!("{:?}", a.strategy), p.arrival.to_bits())))
        .collect()
}

fn order_of<'r>(res: &'r CellResolution, order: &[usize]) -> &'r OrderOutcome {
    res.orders.iter().find(|o| o.kind == ScheduleKind::Order && o.order == order).expect("the order was tried")
}

#[test]
fn pruning_in_cells_never_changes_a_choice() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let mut placed = table_cell(&puma, &options, 2);
    placed[2].name = "far".into();
    placed[2].base.position.x += 20.0;
    let settings =
        |n: usize| CellSettings { clearance: CLEARANCE, search: OrderSearch::Best((0..n).collect()), max_orders: 32 };
    let alone = cell_robots(&puma, &placed[..2], &options);
    let with_far = cell_robots(&puma, &placed, &options);
    let two = coordinate(&alone, &settings(2)).unwrap();
    let three = coordinate(&with_far, &settings(3)).unwrap();
    assert_sound(&puma, &with_far, &three, "table with a far robot");

    let full = order_of(&two, &[0, 1]);
    let pruned = order_of(&three, &[0, 1, 2]);
    let north = |o: &OrderOutcome| o.robots.iter().find(|r| r.robot == 1).cloned().expect("north resolved");
    let (a, b) = (north(full), north(pruned));
    assert_eq!(a.resolutions.len(), b.resolutions.len());
    let mut left_out = 0;
    for (ma, mb) in a.resolutions.iter().zip(&b.resolutions) {
        assert_eq!(ma.move_index, mb.move_index);
        // Bit for bit: the same plan, chosen from the same candidates.
        assert_eq!(chosen(ma), chosen(mb), "move {}: a different choice with pruning", ma.move_index);
        let (la, lb) = (listed(ma), listed(mb));
        assert!(lb.iter().all(|x| la.contains(x)), "move {}: a candidate not in the full list", ma.move_index);
        left_out += la.len() - lb.len();
    }
    // The comparison means something only if pruning left something out.
    assert!(left_out > 0, "no candidate was left out: the test does not exercise the pruning");
    assert_eq!(a.timeline.as_ref().map(|t| t.end()), b.timeline.as_ref().map(|t| t.end()));
    eprintln!("north: {} candidates left out over {} move resolutions", left_out, a.resolutions.len());
}
