//! Several obstacles at once: a motion is clear when it is clear of each.
//!
//! The union of their collision windows, the worst of their assessments,
//! the latest time any of them settles. The geometric strategies (the C2
//! detour, via points around a settled robot) are built against one of them,
//! named by index, and judged against all.

use super::occupancy::{Assessment, Motion, Occupancy, Window};
use crate::collide::Polyline;
use crate::error::{Error, Result};

/// What a wait search carries from one wait to the next: the obstacle that
/// was last in the way and, per obstacle, the instant (s) of its last contact.
#[derive(Debug, Clone, Default)]
pub struct Scan {
    /// The obstacle last in the way (index).
    pub culprit: usize,
    hints: Vec<f64>,
}

/// What the yielding robot must keep clear of: one or more [`Occupancy`].
#[derive(Clone, Copy)]
pub struct Obstacles<'a> {
    parts: &'a [&'a dyn Occupancy],
}

impl std::fmt::Debug for Obstacles<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Obstacles({} parts)", self.parts.len())
    }
}

impl<'a> Obstacles<'a> {
    /// # Errors
    /// [`Error::InvalidParameter`] for no obstacle.
    pub fn new(parts: &'a [&'a dyn Occupancy]) -> Result<Self> {
        if parts.is_empty() {
            return Err(Error::InvalidParameter {
                name: "obstacles".into(),
                detail: "is empty; give at least one robot track or set of windows to keep clear of".into(),
            });
        }
        Ok(Self { parts })
    }

    /// The obstacles.
    pub fn parts(&self) -> &'a [&'a dyn Occupancy] {
        self.parts
    }

    /// One obstacle.
    pub fn part(&self, i: usize) -> &'a dyn Occupancy {
        self.parts[i]
    }

    /// Every obstacle's windows on `path`, tagged with the obstacle's index.
    ///
    /// # Errors
    /// Invalid geometry.
    pub fn windows(&self, path: &Polyline, period: f64, pad: f64) -> Result<Vec<(usize, Window)>> {
        let mut out = Vec::new();
        for (i, p) in self.parts.iter().enumerate() {
            out.extend(p.windows(path, period, pad)?.into_iter().map(|w| (i, w)));
        }
        Ok(out)
    }

    /// The verdict against all: clear when clear of each; the smallest
    /// margin, the earliest contact, and the swept check of the obstacle
    /// with the smallest margin. Also that obstacle's index.
    ///
    /// # Errors
    /// Invalid geometry.
    pub fn assess(&self, motion: &Motion<'_>) -> Result<(Assessment, usize)> {
        let mut worst: Option<(Assessment, usize)> = None;
        let mut first_contact: Option<f64> = None;
        let mut clear = true;
        for (i, p) in self.parts.iter().enumerate() {
            let a = p.assess(motion)?;
            clear &= a.clear;
            if let Some(t) = a.first_contact {
                first_contact = Some(first_contact.map_or(t, |f: f64| f.min(t)));
            }
            if worst.as_ref().is_none_or(|(w, _)| a.margin < w.margin) {
                worst = Some((a, i));
            }
        }
        let (mut a, i) = worst.expect("at least one obstacle");
        a.clear = clear;
        a.first_contact = first_contact;
        Ok((a, i))
    }

    /// Whether `motion` is clear of every obstacle; stops at the first that
    /// it is not clear of, trying `first` (a likely culprit) before the rest.
    ///
    /// # Errors
    /// Invalid geometry.
    pub fn is_clear(&self, motion: &Motion<'_>, first: &mut usize) -> Result<bool> {
        let n = self.parts.len();
        for j in 0..n {
            let i = (*first + j) % n;
            if !self.parts[i].assess(motion)?.clear {
                *first = i;
                return Ok(false);
            }
        }
        Ok(true)
    }

    /// A servo instant (s) at which `motion` is surely not clear of some
    /// obstacle ([`Occupancy::contact_instant`]), trying the last culprit and
    /// its last contact first; None when none was found (then only
    /// [`Obstacles::is_clear`] decides).
    pub fn contact_instant(&self, motion: &Motion<'_>, scan: &mut Scan) -> Option<f64> {
        let n = self.parts.len();
        scan.hints.resize(n, f64::NAN);
        for j in 0..n {
            let i = (scan.culprit + j) % n;
            if let Some(t) = self.parts[i].contact_instant(motion, scan.hints[i]) {
                scan.hints[i] = t;
                scan.culprit = i;
                return Some(t);
            }
        }
        None
    }

    /// The earliest departure `earliest + n period` (s), for n from `first`
    /// up to `most` periods, at which `motion` (started there) is clear of
    /// every obstacle; None when none is. Each wait gets the quick test at
    /// the servo instants first ([`Obstacles::contact_instant`], whose
    /// contacts skip the waits [`next_wait`] shows cannot help), and only the
    /// waits it cannot reject get the full check. `span` (s) is the time from
    /// the motion's departure to its arrival. `scan` may carry hints from an
    /// earlier search against the same obstacles.
    ///
    /// # Errors
    /// As [`Obstacles::is_clear`].
    pub(crate) fn earliest_clear_departure(
        &self,
        motion: Motion<'_>,
        earliest: f64,
        span: f64,
        first: usize,
        most: f64,
        scan: &mut Scan,
    ) -> Result<Option<f64>> {
        let period = motion.period;
        let mut n = first;
        while n as f64 <= most {
            let departs = earliest + n as f64 * period;
            let moved = Motion { start: departs, ..motion };
            match self.contact_instant(&moved, scan) {
                Some(t) => match next_wait(t, n, departs, departs + span, period) {
                    Some(next) => n = next,
                    None => break,
                },
                None if self.is_clear(&moved, &mut scan.culprit)? => return Ok(Some(departs)),
                None => n += 1,
            }
        }
        Ok(None)
    }

    /// The latest time any obstacle still moves (s): a delay beyond it cannot help.
    pub fn settles_at(&self) -> f64 {
        self.parts.iter().map(|p| p.settles_at()).fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The next wait (periods) worth trying in a search for the least wait
/// that makes a motion clear, after the quick test
/// ([`Obstacles::contact_instant`]) found a contact at instant `t` (s) with
/// wait `n`; None when no longer wait can be clear. `departs` (s) is when the
/// motion with wait `n` leaves the point where it waits and `arrives` (s)
/// when it arrives: a longer wait stretches the rest before the departure
/// and moves everything after it later, while the judged span starts at the
/// same time and ends no earlier.
///
/// A contact while the robot still rests before leaving stays for every
/// longer wait; one after its arrival, while it rests at its end, stays for
/// every wait that arrives no later than `t`. So a search that follows
/// these answers finds the wait a search of every wait by the full check
/// finds, without checking the waits it skips.
pub fn next_wait(t: f64, n: usize, departs: f64, arrives: f64, period: f64) -> Option<usize> {
    // Instants are on the servo grid: half a period tells them apart.
    if t <= departs + 0.5 * period {
        None
    } else if t >= arrives - 0.5 * period {
        Some(n + ((t - arrives) / period).round().max(0.0) as usize + 1)
    } else {
        Some(n + 1)
    }
}
