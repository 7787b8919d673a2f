//! Beyond the thesis: when another robot comes to rest where it blocks the
//! path, wait for it and pass its settled sphere by the via points of
//! Section 4.2 (Measure (2)).

use nalgebra::Vector3;

use super::context::{Context, Sampled, CONSTRUCTION_PAD};
use super::outcome::{round3, Alternative, Outcome, Rejection};
use super::rules::{Strategy, Wait};
use super::timing::{waypoints_of, Conflict};
use crate::collide::distance::point_segment;
use crate::collide::{Measure, StationaryProblem};
use crate::error::Result;
use crate::path::{via_orientations, ViaOrientation};
use crate::prelude::Arm;

/// The detour around the settled robot nearest to the path, when the rules
/// let the path change and the obstacles are robots.
pub(crate) fn family<A: Arm + ?Sized>(
    ctx: &Context<'_, '_, A>,
    conflict: &Conflict,
    base: &Sampled,
) -> Result<Vec<Alternative>> {
    let robots: Vec<usize> =
        (0..ctx.obstacles.parts().len()).filter(|&i| ctx.obstacles.part(i).path().is_some()).collect();
    if !ctx.rules.may_change_path || robots.is_empty() {
        return Ok(Vec::new());
    }
    Ok(vec![Alternative {
        strategy: Strategy::AroundSettled,
        outcome: around_settled(ctx, &conflict.world, base, &robots)?,
    }])
}

/// The distance (m) from `centre` to the polyline through `world`, and the
/// index of its nearest segment.
fn nearest_segment(world: &[Vector3<f64>], centre: &Vector3<f64>) -> (f64, usize) {
    (0..world.len() - 1)
        .map(|i| (point_segment(centre, &world[i], &world[i + 1]).0, i))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .unwrap_or((f64::INFINITY, 0))
}

/// Via points of Section 4.2 around the settled sphere of the robot nearest
/// to the mover's path, on the mover's segment nearest to it, then the least
/// start delay (judged against every obstacle).
fn around_settled<A: Arm + ?Sized>(
    ctx: &Context<'_, '_, A>,
    world: &[Vector3<f64>],
    base: &Sampled,
    robots: &[usize],
) -> Result<Outcome> {
    let settled: Vec<(usize, Vector3<f64>)> =
        robots.iter().filter_map(|&i| ctx.obstacles.part(i).settled_centre().map(|c| (i, c))).collect();
    let Some(&(part, centre)) =
        settled.iter().min_by(|a, b| nearest_segment(world, &a.1).0.total_cmp(&nearest_segment(world, &b.1).0))
    else {
        return Ok(Outcome::Rejected(Rejection::NoSettledPosition));
    };
    let lines = &ctx.mover.original.segments;
    let seg = nearest_segment(world, &centre).1;
    let problem = StationaryProblem {
        start: world[seg],
        end: world[seg + 1],
        centre,
        radius_sum: ctx.obstacles.part(part).detour_radius() + base.deviation + CONSTRUCTION_PAD,
        side: None,
    };
    let detour = match problem.detour(Measure::PathDeviation, ctx.rules.detour_allowance) {
        Ok(d) => d,
        Err(error) => return Ok(Outcome::Rejected(Rejection::NoSettledDetour { centre: round3(&centre), error })),
    };
    if detour.crossing.is_none() {
        return Ok(Outcome::Rejected(Rejection::NotCrossingSettled));
    }
    let inv = ctx.mover.base.rotation.transpose();
    let line = &lines[seg];
    let mut wps = waypoints_of(lines);
    let inner = &detour.points[1..detour.points.len() - 1];
    // Orientation as on the original line at each point's projection.
    let eulers = via_orientations(line, &world[seg], &world[seg + 1], inner, ViaOrientation::ByProjection);
    for (i, (p, euler)) in inner.iter().zip(eulers).enumerate() {
        wps.insert(seg + 1 + i, (inv * (p - ctx.mover.base.position), euler));
    }
    let deviation = inner.iter().map(|p| point_segment(p, &world[seg], &world[seg + 1]).0).fold(0.0, f64::max);
    match ctx.replan(&wps) {
        Err(e) => Ok(Outcome::Rejected(Rejection::NoPlanAroundSettled(e))),
        Ok(traj) => {
            let wait = if ctx.rules.may_retime || ctx.deadline.is_some() { Wait::Start } else { Wait::None };
            ctx.timed(&traj, wait, None, Some((inner[inner.len() / 2], deviation)))
        }
    }
}
