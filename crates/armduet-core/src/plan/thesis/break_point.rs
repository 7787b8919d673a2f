//! Procedure BR (Section 3.4.1): the break point between the acceleration
//! and the deceleration portions, from the forward and backward passes
//! (BR1) and the deceleration passes of Algorithm MFW (BR2-BR4).

use super::pass::decelerate;
use super::{Candidate, Pass, PassEnd, SearchPoint, Tuning};
use crate::plan::search::{push, History, Oracle};
use crate::robot::Arm;

/// BR1: the forward set point s (and backward r) minimising the position
/// mismatch plus k_d times the velocity mismatch. The backward pass runs the
/// other way, so its velocity is negated before the comparison.
pub(super) fn br1<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    tuning: &Tuning,
    fw: &[SearchPoint],
    bw: &[SearchPoint],
) -> usize {
    let t = o.period;
    let pos = |lambda: f64| o.line.p0 + (o.line.p1 - o.line.p0) * lambda;
    let mut best = (f64::INFINITY, 1);
    for s in 1..fw.len().saturating_sub(1) {
        let ps = pos(fw[s].lambda);
        let vf = (pos(fw[s + 1].lambda) - ps) / t;
        for r in 1..bw.len() {
            let pb = pos(1.0 - bw[r].lambda);
            let pb_prev = pos(1.0 - bw[r - 1].lambda);
            let vb = (pb - pb_prev) / t;
            let cost = (ps - pb).norm() + tuning.kd * (vf + vb).norm();
            if cost < best.0 {
                best = (cost, s);
            }
        }
    }
    best.1
}

/// BR2-BR4 from s0 on a pass whose set points before `all[1]` are `prior`
/// (newest first); returns the best break point and its MFW pass, and every
/// candidate tried.
pub(super) fn br_from<A: Arm + ?Sized>(
    o: &Oracle<'_, A>,
    tuning: &Tuning,
    all: &[SearchPoint],
    s0: usize,
    base: usize,
    prior: &History,
) -> (Option<(usize, Pass)>, Vec<Candidate>) {
    let history_at = |s: usize| {
        let mut h = *prior;
        for p in &all[1..=s] {
            h = push(&h, p.q);
        }
        h
    };
    let mut cache: std::collections::BTreeMap<usize, (Pass, History)> = Default::default();
    let mut run = |s: usize| -> bool {
        let (pass, _) = cache.entry(s).or_insert_with(|| {
            let h = history_at(s);
            (decelerate(o, tuning, all[s].lambda, h), h)
        });
        pass.end == PassEnd::Completed
    };
    let last = all.len() - 1;
    let mut s = s0.clamp(1, last.max(1));
    if last == 0 {
        return (None, Vec::new());
    }
    let mut c = 0;
    let mut best = None;
    // BR2-BR4, bounded by the number of points (each s is tried at most twice).
    for _ in 0..(4 * all.len() + 8) {
        c += 1;
        if run(s) {
            // BR3: stopped by delta1, so try an earlier break point.
            if s == 1 {
                best = Some(1);
                break;
            }
            s -= 1;
        } else if c >= 2 {
            // BR4: the previous (later) point was the earliest that reaches.
            best = Some(s + 1);
            break;
        } else {
            c = 0;
            if s >= last {
                break;
            }
            s += 1;
        }
    }
    // Candidates: Table 6.3 covers the best break point and a few after it.
    if let Some(b) = best {
        for s in b..(b + 5).min(last + 1) {
            run(s);
        }
        if b > 1 {
            run(b - 1);
        }
    }
    let candidates = cache
        .iter()
        .map(|(&s, (pass, h))| {
            let mut hist = *h;
            for p in &pass.points {
                hist = push(&hist, p.q);
            }
            Candidate {
                break_point: base + s,
                reachable: pass.end == PassEnd::Completed,
                final_k: base + s + pass.points.len(),
                final_lambda: pass.points.last().map_or(all[s].lambda, |p| p.lambda),
                history: hist,
            }
        })
        .collect();
    let chosen = best.and_then(|b| cache.remove(&b).map(|(p, _)| (b, p)));
    (chosen, candidates)
}
