//! Path modification (Section 4.4.2): the geometric detour of category (2),
//! the point C2 through which robot 2's path A2 -> C2 -> B2 keeps r1 + r2
//! from robot 1's path A1B1 (eqs. 4.36-4.46), and Procedure PM of category
//! (3), the bisection on the points C2(Δd) between C2 and its projection on
//! A2B2 (eq. 4.47) subject to an allowed start delay Δk_allow.

use nalgebra::Vector3;

use super::context::{Context, Sampled, CONSTRUCTION_PAD};
use super::outcome::{round3, Alternative, Outcome, Planned, PmLack, PmStep, Rejection};
use super::rules::{Strategy, Wait};
use super::timing::{waypoints_of, Conflict};
use crate::collide::distance::point_segment;
use crate::collide::Polyline;
use crate::error::{Error, Result};
use crate::prelude::Arm;

/// Closest points of two segments: (parameter on the first, on the second,
/// distance). The lines' closest points of eq. (4.39), clamped to the
/// segments (a closest point beyond a segment's end is replaced by the end).
pub fn segment_closest(a0: &Vector3<f64>, a1: &Vector3<f64>, b0: &Vector3<f64>, b1: &Vector3<f64>) -> (f64, f64, f64) {
    let u = a1 - a0;
    let v = b1 - b0;
    let w = a0 - b0;
    let (a, b, c, d, e) = (u.dot(&u), u.dot(&v), v.dot(&v), u.dot(&w), v.dot(&w));
    let den = a * c - b * b;
    // Eq. (4.39): dDS^2/dλ1 = dDS^2/dλ2 = 0, a 2 x 2 linear system.
    let mut s = if den > 1e-14 * a * c && a > 0.0 { ((b * e - c * d) / den).clamp(0.0, 1.0) } else { 0.0 };
    let mut t = if c > 0.0 { ((b * s + e) / c).clamp(0.0, 1.0) } else { 0.0 };
    if a > 0.0 {
        s = ((b * t - d) / a).clamp(0.0, 1.0);
    }
    if c > 0.0 {
        t = ((b * s + e) / c).clamp(0.0, 1.0);
    }
    let dist = ((a0 + u * s) - (b0 + v * t)).norm();
    (s, t, dist)
}

fn segment_distance(a0: &Vector3<f64>, a1: &Vector3<f64>, b0: &Vector3<f64>, b1: &Vector3<f64>) -> f64 {
    segment_closest(a0, a1, b0, b1).2
}

/// The category (2) construction and what Procedure PM needs of it.
#[derive(Debug, Clone, PartialEq)]
pub struct DetourGeometry {
    /// K1, K2: the closest points of A1B1 and A2B2 (eq. 4.39).
    pub k1: Vector3<f64>,
    /// See `k1`.
    pub k2: Vector3<f64>,
    /// The unit direction from K1 in which the detour bulges (K1 -> K2, or a
    /// normal to both paths when they meet).
    pub direction: Vector3<f64>,
    /// d1, d2 of eqs. (4.43)-(4.44) (m).
    pub d1: f64,
    /// See `d1`.
    pub d2: f64,
    /// C2: where lines l1 (A2 Q1) and l2 (B2 Q2) meet.
    pub c2: Vector3<f64>,
    /// C̄2: C2's projection on A2B2 (eq. 4.45).
    pub c2_bar: Vector3<f64>,
    /// Its parameter on A2B2 in [0, 1].
    pub lambda_bar: f64,
    /// d_act = |C2 - C̄2| (eq. 4.46, m).
    pub d_act: f64,
}

impl DetourGeometry {
    /// C2^Δd = C̄2 + (C2 - C̄2)/|C2 - C̄2| Δd (eq. 4.47).
    pub fn via(&self, delta_d: f64) -> Vector3<f64> {
        self.c2_bar + (self.c2 - self.c2_bar) * (delta_d / self.d_act)
    }
}

/// Solves f(d) = target for d >= 0 with f increasing from f(0) < target, by
/// doubling then bisection to 1e-9 m (eqs. 4.43, 4.44).
fn invert(f: impl Fn(f64) -> f64, target: f64, scale: f64) -> Option<f64> {
    let mut hi = scale.max(1e-3);
    let mut tries = 0;
    while f(hi) < target {
        hi *= 2.0;
        tries += 1;
        if tries > 40 {
            return None;
        }
    }
    let mut lo = 0.0;
    while hi - lo > 1e-9 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(hi)
}

/// The construction of eqs. (4.36)-(4.46) for robot 1's segment A1B1 and
/// robot 2's A2B2 (m, world) and clearance `radius` (r1 + r2 plus any pad).
/// `side` = -1 mirrors the bulge (used when the paths meet, where both sides
/// are equally valid).
///
/// # Errors
/// [`Error::Conflict`] when the construction has no C2: the lines l1 and l2
/// do not meet on the far side of A2B2 (they are parallel or diverge), or
/// an end of robot 2's path lies within `radius` of robot 1's path.
pub fn detour_geometry(
    a1: &Vector3<f64>,
    b1: &Vector3<f64>,
    a2: &Vector3<f64>,
    b2: &Vector3<f64>,
    radius: f64,
    side: f64,
) -> Result<DetourGeometry> {
    let (l1, l2, dist) = segment_closest(a1, b1, a2, b2);
    let k1 = a1 + (b1 - a1) * l1;
    let k2 = a2 + (b2 - a2) * l2;
    let dir2 = b2 - a2;
    let direction = if dist > 1e-9 {
        (k2 - k1) / dist
    } else {
        // The paths meet at K1 = K2: bulge normal to both (or, for parallel
        // paths, normal to robot 2's path in the vertical plane).
        let n = (b1 - a1).cross(&dir2);
        let n = if n.norm() > 1e-9 * (b1 - a1).norm() * dir2.norm() { n } else { dir2.cross(&Vector3::z()) };
        let n = if n.norm() > 0.0 { n } else { dir2.cross(&Vector3::x()) };
        n.normalize()
    };
    let direction = direction * side.signum();
    for (name, end) in [("start", a2), ("end", b2)] {
        let (d, _) = point_segment(end, a1, b1);
        if d < radius {
            return Err(Error::Conflict {
                detail: format!(
                    "robot 2's path {name} lies {:.4} m from robot 1's path, within r1 + r2 = {radius:.4} m; no detour A2 -> C2 -> B2 keeps clear of it",
                    d
                ),
            });
        }
    }
    let scale = (b2 - a2).norm();
    // Eq. (4.41)-(4.43): DS2 = dist(A1K1, A2Q1(d)) = r1 + r2. A half that is a
    // single point (K1 at an end of A1B1, or a robot at rest) is a point
    // obstacle; `segment_closest` treats it as one.
    let q_at = |d: f64| k1 + direction * d;
    let d1 = invert(|d| segment_distance(a1, &k1, a2, &q_at(d)), radius, scale).ok_or_else(|| no_c2("d1"))?;
    let d2 = invert(|d| segment_distance(b1, &k1, b2, &q_at(d)), radius, scale).ok_or_else(|| no_c2("d2"))?;
    let q1 = q_at(d1);
    let q2 = q_at(d2);
    // l1: A2 + s (Q1 - A2); l2: B2 + t (Q2 - B2); both in the plane of A2B2 and
    // K1K2, so they meet unless parallel. Least squares on the 3 x 2 system.
    let u = q1 - a2;
    let v = q2 - b2;
    let w = b2 - a2;
    let (uu, uv, vv, uw, vw) = (u.dot(&u), u.dot(&v), v.dot(&v), u.dot(&w), v.dot(&w));
    let den = uu * vv - uv * uv;
    if den <= 1e-12 * uu * vv {
        return Err(no_c2("l1 and l2 are parallel"));
    }
    let s = (uw * vv - vw * uv) / den;
    let t = (uw * uv - vw * uu) / den;
    if !(s > 0.0 && t > 0.0) {
        return Err(no_c2("l1 and l2 meet behind A2 or B2"));
    }
    let mut c2 = a2 + u * s;
    let lambda_bar = ((c2 - a2).dot(&w) / w.dot(&w)).clamp(0.0, 1.0);
    let c2_bar = a2 + w * lambda_bar;
    let off = (c2 - c2_bar).norm();
    if off.is_nan() || off <= 0.0 {
        return Err(no_c2("C2 lies on A2B2"));
    }
    // The tangent construction is exact for lines in one plane; for skew
    // lines the corner can cut into the cylinder a little. Push C2 out along
    // C2 - C̄2 until both legs keep `radius` from A1B1 (5 % steps).
    let clear = |c: &Vector3<f64>| segment_distance(a1, b1, a2, c).min(segment_distance(a1, b1, c, b2)) >= radius;
    let mut grown = 0;
    while !clear(&c2) {
        grown += 1;
        if grown > 200 {
            return Err(no_c2("no corner point keeps both legs r1 + r2 from robot 1's path"));
        }
        c2 = c2_bar + (c2 - c2_bar) * 1.05;
    }
    let d_act = (c2 - c2_bar).norm();
    if !(d_act.is_finite() && (c2 - a2).norm() < 100.0 * scale.max(radius)) {
        return Err(no_c2("C2 is not a finite point beside A2B2"));
    }
    Ok(DetourGeometry { k1, k2, direction, d1, d2, c2, c2_bar, lambda_bar, d_act })
}

fn no_c2(why: &str) -> Error {
    Error::Conflict { detail: format!("the detour of Section 4.4.2 has no point C2: {why}") }
}

/// Categories (2) and (3), when the rules let the path change: against the
/// path of the obstacle of the first window (else the one the original
/// motion comes closest to); also the category (2) construction kept.
pub(crate) fn family<A: Arm + Sync + ?Sized>(
    ctx: &Context<'_, '_, A>,
    conflict: &Conflict,
    base: &Sampled,
) -> Result<(Vec<Alternative>, Option<DetourGeometry>)> {
    let mut out = Vec::new();
    if !ctx.rules.may_change_path {
        return Ok((out, None));
    }
    let part = conflict.window.map_or(conflict.blocking, |(i, _)| i);
    let obstacle = ctx.obstacles.part(part);
    let geometry = match obstacle.path() {
        None => {
            let outcome = Outcome::Rejected(Rejection::NoObstaclePath);
            out.push(Alternative { strategy: Strategy::Detour { mirrored: false }, outcome });
            None
        }
        Some(other) => modify_path(ctx, other, obstacle.detour_radius(), conflict, base, &mut out)?,
    };
    Ok((out, geometry))
}

/// Section 4.4.2 categories (2) and (3) on the mover's segment that meets the
/// window (its first segment when there is none), against the obstacle's
/// segment nearest to it.
fn modify_path<A: Arm + Sync + ?Sized>(
    ctx: &Context<'_, '_, A>,
    other: &Polyline,
    detour_radius: f64,
    conflict: &Conflict,
    base: &Sampled,
    alternatives: &mut Vec<Alternative>,
) -> Result<Option<DetourGeometry>> {
    let mover = ctx.mover;
    let lines = &mover.original.segments;
    let world = &conflict.world;
    // Which of the mover's segments to bend.
    let seg = conflict
        .window
        .and_then(|(_, w)| {
            let mut acc = 0.0;
            lines.iter().position(|l| {
                acc += l.length();
                w.length_start < acc
            })
        })
        .unwrap_or(0);
    let a2 = world[seg];
    let b2 = world[seg + 1];
    let verts = other.vertices();
    let (oi, _) = (0..verts.len().saturating_sub(1).max(1))
        .map(|i| {
            let (p0, p1) = if verts.len() == 1 { (verts[0], verts[0]) } else { (verts[i], verts[i + 1]) };
            (i, segment_closest(&p0, &p1, &a2, &b2).2)
        })
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .unwrap_or((0, 0.0));
    let (a1, b1) = if verts.len() == 1 { (verts[0], verts[0]) } else { (verts[oi], verts[oi + 1]) };
    // Eqs. (4.42)-(4.44) with r1 + r2 enlarged by both chord deviations and
    // the clearance, so that a path that keeps this distance passes the swept check.
    let radius = detour_radius + base.deviation + CONSTRUCTION_PAD;
    let meets = segment_closest(&a1, &b1, &a2, &b2).2 < 1e-9;
    let sides: &[f64] = if meets { &[1.0, -1.0] } else { &[1.0] };
    let inv = mover.base.rotation.transpose();
    let to_base = |p: &Vector3<f64>| inv * (p - mover.base.position);
    let line = &lines[seg];
    let through = |via: &Vector3<f64>, lambda_bar: f64| {
        let mut wps = waypoints_of(lines);
        wps.insert(seg + 1, (to_base(via), line.euler_at(lambda_bar)));
        wps
    };
    // Each side of the construction is independent: one thread each.
    let one_side = |side: f64| -> Result<(Vec<Alternative>, Option<DetourGeometry>)> {
        let strategy = Strategy::Detour { mirrored: side < 0.0 };
        let g = match detour_geometry(&a1, &b1, &a2, &b2, radius, side) {
            Ok(g) => g,
            Err(e) => {
                return Ok((vec![Alternative { strategy, outcome: Outcome::Rejected(Rejection::NoC2(e)) }], None))
            }
        };
        let plan = ctx.replan(&through(&g.c2, g.lambda_bar));
        let wait = if ctx.rules.may_retime || ctx.deadline.is_some() { Wait::Start } else { Wait::None };
        let outcome = match &plan {
            Err(e) => Outcome::Rejected(Rejection::NoPlanThroughC2 { c2: round3(&g.c2), error: e.clone() }),
            Ok(traj) => ctx.timed(traj, wait, None, Some((g.c2, g.d_act)))?,
        };
        let mut out = vec![Alternative { strategy, outcome }];
        // Procedure PM (category 3): the smallest Δd in (0, d_act] whose
        // required start delay is within Δk_allow (and the deadline).
        out.push(Alternative {
            strategy: Strategy::PathModification { mirrored: side < 0.0 },
            outcome: procedure_pm(ctx, &g, &through)?,
        });
        Ok((out, Some(g)))
    };
    let results: Vec<Result<(Vec<Alternative>, Option<DetourGeometry>)>> = std::thread::scope(|scope| {
        let handles: Vec<_> = sides.iter().map(|&side| scope.spawn(move || one_side(side))).collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|p| std::panic::resume_unwind(p))).collect()
    });
    let mut best_geometry: Option<DetourGeometry> = None;
    for r in results {
        let (found, g) = r?;
        alternatives.extend(found);
        if best_geometry.is_none() {
            best_geometry = g;
        }
    }
    Ok(best_geometry)
}

/// Waypoints of the path through a via point (world) with the Euler angles of the original line at lambda_bar.
type Through<'a> = dyn Fn(&Vector3<f64>, f64) -> Vec<(Vector3<f64>, Vector3<f64>)> + 'a;

/// Procedure PM, steps PM1-PM7: bisection on Δd between C̄2 (Δd = 0) and C2
/// (Δd = d_act). A deviation is acceptable when its least start delay is within
/// Δk_allow and its arrival within the deadline; the best acceptable one found
/// in δ5 steps is kept (C2 itself needs no delay by construction, so the
/// search always has a fallback, which the verifier then confirms or not).
fn procedure_pm<A: Arm + ?Sized>(
    ctx: &Context<'_, '_, A>,
    g: &DetourGeometry,
    through: &Through<'_>,
) -> Result<Outcome> {
    // Without Δk_allow any delay is allowed that keeps the deadline (case 3).
    let allow = ctx.rules.max_start_delay.unwrap_or(f64::INFINITY);
    let mut best: Option<Planned> = None;
    let mut last: Option<Box<PmStep>> = None;
    // PM2: Δd(1) = d_act / 2.
    let mut delta_d = g.d_act / 2.0;
    for i in 1..=ctx.rules.bisections {
        let via = g.via(delta_d);
        let step = |lack| Some(Box::new(PmStep { delta_d, lack }));
        // `None`: no plan at this deviation (out of reach, or off a joint
        // range); a larger one is no likelier to have one, so PM6 decreases it.
        let acceptable = match ctx.replan(&through(&via, g.lambda_bar)) {
            Err(e) => {
                last = step(PmLack::NoPlan(e));
                None
            }
            Ok(traj) => match ctx.timed(&traj, Wait::Start, None, Some((via, delta_d)))? {
                Outcome::Rejected(r) => {
                    last = step(PmLack::Rejected(r));
                    Some(false)
                }
                // PM4-PM5: the required delay against Δk_allow.
                Outcome::Planned(p) => {
                    let ok = p.start_delay <= allow + 1e-9 && p.admissible();
                    if ok && best.as_ref().is_none_or(|b| delta_d < b.via.map_or(f64::INFINITY, |v| v.1)) {
                        best = Some(p);
                    } else if !ok {
                        last = step(if p.limits.is_empty() {
                            PmLack::NeedsDelay(p.start_delay)
                        } else {
                            PmLack::Inadmissible(p.limits)
                        });
                    }
                    Some(ok)
                }
            },
        };
        // PM5 (increase the deviation) or PM6 (decrease it).
        let half = g.d_act / 2f64.powi(i as i32 + 1);
        delta_d = if acceptable.unwrap_or(true) { delta_d - half } else { delta_d + half };
    }
    Ok(match best {
        Some(p) => Outcome::Planned(p),
        None => Outcome::Rejected(Rejection::NoDeviation { bisections: ctx.rules.bisections, last }),
    })
}
