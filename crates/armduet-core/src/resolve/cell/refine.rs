//! After the order search: the best schedule refined, each robot resolved
//! again against all the others (`Search::refine`), and its waits improved
//! ([`super::super::improve`]).

use std::sync::Arc;

use super::super::improve::improve;
use super::super::task::{period_of, resolve_task};
use super::super::timeline::Timeline;
use super::super::{OrderOutcome, RobotOutcome, ScheduleKind};
use super::{Search, INTERLEAVE_ORDERS};
use crate::error::Result;

impl Search<'_, '_> {
    /// From the best order found: every robot in turn resolved again against
    /// all the others (not only those before it), the others as they are; a
    /// new schedule is kept when the robot arrives earlier and the makespan
    /// does not grow (so the sum of the arrivals falls, and the rounds end). Each kept schedule is clear of every robot,
    /// so the result is as safe as an order's; it is recorded as one more
    /// order outcome (the same order) when it shortens the makespan.
    pub(super) fn refine(&mut self, lower_bound: f64, rounds: usize) -> Result<()> {
        let Some((k, mut best)) = self.orders.iter().enumerate().filter_map(|(i, o)| o.makespan.map(|t| (i, t))).fold(
            None,
            |b: Option<(usize, f64)>, (i, t)| if b.is_some_and(|b| b.1 <= t + 1e-9) { b } else { Some((i, t)) },
        ) else {
            return Ok(());
        };
        let order = self.orders[k].order.clone();
        let start = best;
        let mut outcomes = self.orders[k].robots.clone();
        let end = |o: &RobotOutcome| o.timeline.as_ref().map_or(f64::NEG_INFINITY, Timeline::end);
        for _ in 0..rounds {
            let mut improved = false;
            for pos in 0..outcomes.len() {
                if best <= lower_bound + 1e-9 {
                    break;
                }
                let r = outcomes[pos].robot;
                if self.robots[r].moves.is_empty() {
                    continue;
                }
                let others: Vec<(usize, &Timeline)> = outcomes
                    .iter()
                    .filter(|o| o.robot != r)
                    .map(|o| (o.robot, o.timeline.as_ref().expect("a solved order")))
                    .collect();
                let again = resolve_task(self.robots, r, &others, self.clearance, &self.caches[r])?;
                if again.failure.is_some() {
                    continue;
                }
                let (old, new) = (end(&outcomes[pos]), end(&again));
                let makespan = others.iter().map(|o| o.1.end()).fold(new, f64::max);
                if makespan <= best + 1e-9 && new < old - 1e-9 {
                    best = makespan;
                    outcomes[pos] = Arc::new(again);
                    improved = true;
                }
            }
            if !improved {
                break;
            }
        }
        if best < start - 1e-9 {
            self.orders.push(OrderOutcome {
                order,
                robots: outcomes,
                makespan: Some(best),
                failure: None,
                kind: ScheduleKind::Refined,
            });
        }
        Ok(())
    }

    /// The best schedule found with its waits improved ([`improve()`]),
    /// recorded as one more order outcome (the same order) when the makespan
    /// or, at the same makespan, the sum of the arrivals falls.
    pub(super) fn improve(&mut self, lower_bound: f64) -> Result<()> {
        let n = self.robots.len();
        let Some((k, _)) = self.orders.iter().enumerate().filter_map(|(i, o)| o.makespan.map(|t| (i, t))).fold(
            None,
            |b: Option<(usize, f64)>, (i, t)| if b.is_some_and(|b| b.1 <= t + 1e-9) { b } else { Some((i, t)) },
        ) else {
            return Ok(());
        };
        let best = &self.orders[k];
        let lines: Vec<Timeline> = best
            .timelines(n)
            .into_iter()
            .map(|t| t.cloned().expect("a solved order has every robot's timeline"))
            .collect();
        // The INTERLEAVE_ORDERS shortest robot orders.
        let mut ranked: Vec<(f64, &Vec<usize>)> = self
            .orders
            .iter()
            .filter(|o| o.kind == ScheduleKind::Order)
            .filter_map(|o| o.makespan.map(|t| (t, &o.order)))
            .collect();
        ranked.sort_by(|a, b| a.0.total_cmp(&b.0));
        let shortest: Vec<Vec<usize>> = ranked.iter().take(INTERLEAVE_ORDERS).map(|o| o.1.clone()).collect();
        let period = period_of(self.robots);
        let Some(better) = improve(self.robots, &lines, self.clearance, lower_bound, period, &shortest)? else {
            return Ok(());
        };
        let robots: Vec<Arc<RobotOutcome>> = best
            .robots
            .iter()
            .map(|o| Arc::new(RobotOutcome { timeline: Some(better[o.robot].clone()), ..(**o).clone() }))
            .collect();
        let makespan = (0..n)
            .filter(|&r| !self.robots[r].moves.is_empty())
            .map(|r| better[r].end())
            .fold(f64::NEG_INFINITY, f64::max);
        let order = best.order.clone();
        self.orders.push(OrderOutcome {
            order,
            robots,
            makespan: Some(makespan),
            failure: None,
            kind: ScheduleKind::Refined,
        });
        Ok(())
    }
}
