//! Cells of three to eight robots with tasks of several moves: the built-in
//! layout of three PUMAs around a table, two robots through the cell path
//! against the two-robot resolver, the baselines, typed failures, and
//! seeded random cells of three and four robots.
//!
//! Every solved cell is checked here independently of the coordinator: each
//! final trajectory by the verifier, the moves in order on the servo grid
//! (no move before the previous one and its dwell are over), the start and
//! end poses kept, and every pair by the swept check on sphere tracks
//! rebuilt from the joint vectors by forward kinematics.

mod cells_support;
use cells_support::*;

#[test]
fn three_pumas_around_a_table_are_coordinated() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let placed = table_cell(&puma, &options, 2);
    let robots = cell_robots(&puma, &placed, &options);
    let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::Best(vec![0, 1, 2]), max_orders: 32 };
    let res = coordinate(&robots, &settings).unwrap();
    assert_sound(&puma, &robots, &res, "table");
    let best = res.best().unwrap().makespan.unwrap();
    // The nominal plans collide at the table's centre: someone waits.
    assert!(best > res.lower_bound + 0.05, "makespan {best} s, lower bound {} s", res.lower_bound);
    // Every order was tried (3! = 6) and the kept one is the shortest.
    assert_eq!(res.orders.iter().filter(|o| o.kind == ScheduleKind::Order).count(), 6);
    assert!(res.orders.iter().filter_map(|o| o.makespan).all(|t| t >= best - 1e-9));
    let seq = sequential(&robots, &[res.best().unwrap().order.clone()], CLEARANCE).unwrap();
    // One robot at a time: the sum of the tasks (1e-9 s: rounding of whole periods).
    let tasks: f64 = robots.iter().map(CellRobot::nominal_end).sum();
    assert!((seq.makespan.unwrap() - tasks).abs() < 1e-9);
    assert!(best < seq.makespan.unwrap());
    let lock = interlocks(&robots, &[0, 1, 2], CLEARANCE).unwrap();
    let kinds: Vec<(ScheduleKind, Option<f64>)> = res.orders.iter().map(|o| (o.kind, o.makespan)).collect();
    if std::env::var("ARMDUET_DEBUG").is_ok() {
        for o in res.orders.iter().filter(|o| o.kind == ScheduleKind::Interleaved) {
            eprintln!(
                "failure: {:?}",
                o.failure.as_ref().map(|f| (f.robot, f.move_index, f.blocking, f.kind.to_string()))
            );
            for r in &o.robots {
                let seq: Vec<(usize, bool, f64)> =
                    r.resolutions.iter().map(|m| (m.move_index, m.resolution.chosen.is_some(), m.span.from)).collect();
                eprintln!("robot {}: {seq:?}", r.robot);
            }
        }
    }
    eprintln!(
        "table: makespan {best:.2} s, lower bound {:.2} s, sequential {:.2} s, interlocks {:?} s; {kinds:?}",
        res.lower_bound,
        seq.makespan.unwrap(),
        lock.makespan
    );
}

/// Two robots with one move each: the cell path gives what the two-robot
/// resolver gives (the same choice, arrival and set points).
#[test]
fn two_robots_through_the_cell_match_the_resolver() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let r1 = plan_line(&puma, &line([-0.35, 0.50, 0.25], [0.35, 0.50, 0.25]), &options).unwrap();
    let r2 = plan_line(&puma, &line([0.0, 0.48, 0.55], [0.0, 0.55, 0.25]), &options).unwrap();
    let base2 = Pose { position: Vector3::new(0.0, 1.1, 0.0), rotation: yaw(180.0) };
    let placed = vec![
        Placed {
            name: "robot1".into(),
            base: Pose::identity(),
            moves: vec![r1.clone()],
            dwells: vec![0.0],
            rules: Rules::default(),
        },
        Placed {
            name: "robot2".into(),
            base: base2,
            moves: vec![r2.clone()],
            dwells: vec![0.0],
            rules: Rules::default(),
        },
    ];
    let robots = cell_robots(&puma, &placed, &options);
    let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::FirstSolved(vec![0, 1]), max_orders: 32 };
    let res = coordinate(&robots, &settings).unwrap();
    assert_sound(&puma, &robots, &res, "two robots");
    let order = res.best().unwrap();
    assert_eq!(order.order, vec![0, 1]);
    // The resolver alone, with robot 1's track as the obstacle.
    let centres: Vec<Vector3<f64>> = r1.position.clone();
    let path = Polyline::new(vec![r1.segments[0].p0, r1.segments[0].p1]).unwrap();
    let obstacle = MovingRobot::new(
        Track::new(centres, 0.01, 0.0).unwrap(),
        path,
        0.1,
        deviation_of(&[&r1], 0.01),
        0.1,
        CLEARANCE,
    )
    .unwrap();
    let mover = Mover { arm: &puma, base: base2, original: &r2, options: options.clone(), start_time: 0.0 };
    let alone = resolve(&mover, &obstacle, &Rules::default()).unwrap();
    let chosen = alone.chosen().expect("case 1 resolves");
    let timed = &order.timelines(2)[1].unwrap().moves[0];
    assert_eq!(timed.strategy, alone.candidates[alone.chosen.unwrap()].strategy);
    assert_eq!(timed.start, chosen.start_time);
    assert_eq!(timed.arrival, chosen.arrival);
    assert_eq!(timed.trajectory.q, chosen.trajectory.q);
    assert!(timed.strategy != Strategy::Original, "the lines cross: robot 2 must yield");
}

/// The interlock baseline, when it completes, never lets two robots into one
/// zone: its executed tracks keep the clearance.
#[test]
fn interlocks_keep_robots_apart() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    // Two of the table's robots: one zone at the centre, two robots.
    let placed: Vec<Placed> = table_cell(&puma, &options, 1).into_iter().take(2).collect();
    let robots = cell_robots(&puma, &placed, &options);
    let b = interlocks(&robots, &[0, 1], CLEARANCE).unwrap();
    let makespan = b.makespan.unwrap_or_else(|| panic!("{:?}", b.failure));
    assert!(b.failure.is_none());
    // Both want the centre; one waits for the other to leave it.
    assert!(b.waits.iter().sum::<f64>() > 0.0, "nobody waits: {:?}", b.waits);
    let devs: Vec<f64> = placed.iter().map(|p| deviation_of(&p.moves.iter().collect::<Vec<_>>(), 0.01)).collect();
    let s = detect_swept(&b.tracks[0], &b.tracks[1], 0.1, 0.1, devs[0], devs[1]).unwrap();
    assert!(s.min_margin >= CLEARANCE - 1e-12, "margin {} m", s.min_margin);
    assert!(makespan > robots[0].nominal_end());
}

/// A robot that stands in another's path, with nothing it may do: a typed
/// failure naming the pair, in every order.
#[test]
fn a_robot_standing_in_the_way_is_a_typed_failure() {
    let puma = Puma560::new();
    let options = PlanOptions::thesis(0.01, Method::Optimal);
    let r1 = plan_line(&puma, &line([-0.35, 0.50, 0.25], [0.35, 0.50, 0.25]), &options).unwrap();
    let placed = vec![Placed {
        name: "mover".into(),
        base: Pose::identity(),
        moves: vec![r1],
        dwells: vec![0.0],
        rules: Rules { may_change_path: false, ..Rules::default() },
    }];
    let mut robots = cell_robots(&puma, &placed, &options);
    robots.push(CellRobot {
        name: "column".into(),
        arm: &puma,
        base: Pose { position: Vector3::new(0.0, 1.1, 0.0), rotation: yaw(180.0) },
        radius: 0.1,
        start_time: 0.0,
        moves: Vec::new(),
        stands_at: Some(Vector3::new(0.0, 0.5, 0.25)),
        rules: Rules::default(),
    });
    let settings = CellSettings { clearance: CLEARANCE, search: OrderSearch::Best(vec![0, 1]), max_orders: 32 };
    let res = coordinate(&robots, &settings).unwrap();
    assert!(res.kept.is_none());
    // The column stands still: it comes first in every order, so there is one robot order, and the
    // interleaved schedule fails the same way.
    assert_eq!(res.orders.iter().filter(|o| o.kind == ScheduleKind::Order).count(), 1);
    for o in &res.orders {
        let f = o.failure.as_ref().unwrap();
        assert_eq!((f.robot, f.blocking, f.move_index), (0, Some(1), Some(0)));
        assert!(f.settled, "{f:?}");
        assert!(
            matches!(&f.kind, FailureKind::Unresolved(why) if why.starts_with("no solution under these constraints"))
        );
    }
    assert!(res.deadlock());
}
