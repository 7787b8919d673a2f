//! The least wait that makes a planned alternative clear (at the start, or
//! at a rest point on its way), as a judged alternative; and, for the
//! resolver that leaves out what cannot be chosen, the same search bounded
//! by the arrival an alternative must beat ([`super::beat`]).

use super::context::{sampled, with_rest, Context, Sampled};
use super::obstacles::{next_wait, Scan};
use super::occupancy::{Assessment, Motion};
use super::outcome::{Outcome, Rejection};
use super::rules::Wait;
use crate::error::Result;
use crate::plan::Trajectory;
use crate::prelude::Arm;

impl<A: Arm + ?Sized> Context<'_, '_, A> {
    /// The motion with `n` periods of waiting at the start (`rest_at` None)
    /// or after set point `rest_at`: its samples (None: `s` as it is) and start (s).
    fn with_wait(&self, s: &Sampled, rest_at: Option<usize>, n: usize) -> (Option<Sampled>, f64) {
        let start = self.mover.start_time;
        match rest_at {
            None => (None, start + n as f64 * self.period),
            Some(at) => (
                Some(Sampled {
                    centres: with_rest(&s.centres, at, n),
                    lengths: with_rest(&s.lengths, at, n),
                    deviation: s.deviation,
                    q: with_rest(&s.q, at, n),
                    qd: with_rest(&s.qd, at, n),
                    qdd: with_rest(&s.qdd, at, n),
                    jerk: with_rest(&s.jerk, at, n),
                }),
                start,
            ),
        }
    }

    /// The verdict of [`super::Obstacles::assess`] on `motion` when it is
    /// clear of every obstacle, None when it is not: the obstacles checked
    /// from `culprit` on, stopping at the first that it is not clear of (which
    /// becomes the culprit), as [`super::Obstacles::is_clear`] does, and each
    /// obstacle's check made once (the verdict combines them as `assess` does,
    /// in the obstacles' order).
    fn clear_verdict(&self, motion: &Motion<'_>, culprit: &mut usize) -> Result<Option<Assessment>> {
        let parts = self.obstacles.parts();
        let n = parts.len();
        let mut each: Vec<Option<Assessment>> = vec![None; n];
        for j in 0..n {
            let i = (*culprit + j) % n;
            let a = parts[i].assess(motion)?;
            if !a.clear {
                *culprit = i;
                return Ok(None);
            }
            each[i] = Some(a);
        }
        let mut worst: Option<Assessment> = None;
        let mut first_contact: Option<f64> = None;
        for a in each.into_iter().flatten() {
            if let Some(t) = a.first_contact {
                first_contact = Some(first_contact.map_or(t, |f: f64| f.min(t)));
            }
            if worst.as_ref().is_none_or(|w| a.margin < w.margin) {
                worst = Some(a);
            }
        }
        Ok(worst.map(|mut a| {
            a.clear = true;
            a.first_contact = first_contact;
            a
        }))
    }

    /// The smallest number of periods of waiting, up to `most` — at the
    /// start (`rest_at` None) or after set point `rest_at` — that makes the
    /// motion clear, with its verdict; None when none does.
    fn smallest_wait(&self, s: &Sampled, rest_at: Option<usize>, most: usize) -> Result<Option<(usize, Assessment)>> {
        let t = self.period;
        let start = self.mover.start_time;
        let last = s.centres.len().max(1) - 1;
        // Each wait is judged by the obstacles' quick test at the servo
        // instants, on the centres alone, and only the waits it cannot reject
        // get the full check (stopping at the first obstacle that is not
        // clear; each obstacle checked once when it is clear of all).
        let mut scan = Scan::default();
        let mut n = 0;
        while n <= most {
            let (departs, arrives) = match rest_at {
                None => (start + n as f64 * t, start + (last + n) as f64 * t),
                Some(at) => (start + (at + n) as f64 * t, start + (last + n) as f64 * t),
            };
            let centres = rest_at.map(|at| (with_rest(&s.centres, at, n), with_rest(&s.lengths, at, n)));
            let (c, l) = centres.as_ref().map_or((&s.centres[..], &s.lengths[..]), |(c, l)| (&c[..], &l[..]));
            let moved = Motion {
                centres: c,
                lengths: l,
                start: if rest_at.is_some() { start } else { departs },
                period: t,
                deviation: s.deviation,
                from: self.span.from,
                hold: self.span.hold,
                joints: None,
            };
            match self.obstacles.contact_instant(&moved, &mut scan) {
                Some(tc) => match next_wait(tc, n, departs, arrives, t) {
                    Some(next) => n = next,
                    None => break,
                },
                None => {
                    let (shifted, at) = self.with_wait(s, rest_at, n);
                    let m = self.motion(shifted.as_ref().unwrap_or(s), at);
                    if let Some(verdict) = self.clear_verdict(&m, &mut scan.culprit)? {
                        return Ok(Some((n, verdict)));
                    }
                    n += 1;
                }
            }
        }
        Ok(None)
    }

    /// A found wait `n` of the given kind as a judged alternative.
    fn waited(
        &self,
        traj: &Trajectory,
        wait: Wait,
        rest_at: Option<usize>,
        via: Option<(nalgebra::Vector3<f64>, f64)>,
        n: usize,
        a: Assessment,
    ) -> Outcome {
        let (start_periods, rest) = match wait {
            Wait::CollisionStart => (0, rest_at.map(|at| (at, n))),
            Wait::Start => (n, None),
            Wait::None => (0, None),
        };
        Outcome::Planned(self.finish(traj.clone(), start_periods, rest, via, a))
    }

    /// The least wait of the given kind (none, at the start, or at the rest
    /// point `rest_at`) that makes `traj` clear, as a judged alternative.
    pub(crate) fn timed(
        &self,
        traj: &Trajectory,
        wait: Wait,
        rest_at: Option<usize>,
        via: Option<(nalgebra::Vector3<f64>, f64)>,
    ) -> Result<Outcome> {
        let s = sampled(&self.mover.base, traj)?;
        let found = match wait {
            Wait::None => {
                let a = self.assess(&s, self.mover.start_time)?;
                if !a.clear {
                    return Ok(Outcome::Rejected(Rejection::StillCollides { margin: a.margin, at: a.first_contact }));
                }
                Some((0, a))
            }
            Wait::Start => self.smallest_wait(&s, None, self.max_delay)?,
            Wait::CollisionStart => match rest_at {
                Some(at) => self.smallest_wait(&s, Some(at), self.max_delay)?,
                None => return Ok(Outcome::Rejected(Rejection::NoRestAtLs)),
            },
        };
        Ok(match found {
            None => {
                // The verdict at the longest wait, for the answer's margin.
                let (shifted, at) =
                    self.with_wait(&s, if wait == Wait::Start { None } else { rest_at }, self.max_delay);
                let a = self.obstacles.assess(&self.motion(shifted.as_ref().unwrap_or(&s), at))?.0;
                Outcome::Rejected(Rejection::NoWait {
                    longest: self.max_delay as f64 * self.period,
                    margin: a.margin,
                    at: a.first_contact,
                })
            }
            Some((n, a)) => self.waited(traj, wait, rest_at, via, n, a),
        })
    }

    /// [`Context::timed`] for an alternative without path deviation, when it
    /// counts only if it arrives before `beat` (s, an arrival on the mover's
    /// servo grid, see [`super::beat`]): None when it surely does not (no
    /// clear wait arriving a period before `beat` or earlier: on the grid
    /// the next arrival is `beat` itself, which would not be chosen), so the
    /// search and the judgement of the waits beyond are left out. Without a
    /// wait (`Wait::None`) the alternative is kept when clear (it ends Procedure
    /// TS's search) and left out when the quick test finds a contact.
    pub(crate) fn timed_to_beat(
        &self,
        traj: &Trajectory,
        wait: Wait,
        rest_at: Option<usize>,
        beat: f64,
    ) -> Result<Option<Outcome>> {
        let t = self.period;
        let start = self.mover.start_time;
        let s = sampled(&self.mover.base, traj)?;
        if wait == Wait::None {
            if self.obstacles.contact_instant(&self.motion(&s, start), &mut Scan::default()).is_some() {
                return Ok(None);
            }
            let a = self.assess(&s, start)?;
            return Ok(Some(if a.clear {
                self.waited(traj, wait, rest_at, None, 0, a)
            } else {
                Outcome::Rejected(Rejection::StillCollides { margin: a.margin, at: a.first_contact })
            }));
        }
        let rest = match wait {
            Wait::Start => None,
            _ => match rest_at {
                Some(at) => Some(at),
                None => return Ok(None),
            },
        };
        // The arrival with n periods of waiting is start + duration + n T,
        // on the same grid as `beat`: the wait that ties it, less one, is the
        // longest that can still be chosen.
        let ties = (beat - start - traj.summary.duration) / t;
        if !ties.is_finite() || (ties - ties.round()).abs() > 1e-6 {
            return self.timed(traj, wait, rest_at, None).map(Some);
        }
        let ties = ties.round();
        if ties < 1.0 {
            return Ok(None);
        }
        let most = ((ties - 1.0) as usize).min(self.max_delay);
        Ok(self.smallest_wait(&s, rest, most)?.map(|(n, a)| self.waited(traj, wait, rest_at, None, n, a)))
    }
}
