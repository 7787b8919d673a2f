//! A robot's timed task: its moves with their start times, joined into one
//! track of sphere centres on the servo grid (at rest between moves), its
//! whole path, and the chord-deviation bound of all its moves.

use nalgebra::Vector3;

use super::CellRobot;
use crate::collide::{chord_deviation_from_samples, Polyline, Track};
use crate::error::Result;
use crate::plan::Trajectory;
use crate::resolve::{MovingRobot, Planned, Strategy};

/// One move as it will run.
#[derive(Debug, Clone)]
pub struct TimedMove {
    /// The trajectory (base frame; a wait inside the move is rest set points).
    pub trajectory: Trajectory,
    /// When it starts (s).
    pub start: f64,
    /// When it could have started (s): the robot's start, or the previous
    /// move's arrival plus its dwell.
    pub earliest: f64,
    /// Arrival (s).
    pub arrival: f64,
    /// The alternative it runs ([`Strategy::Original`] when unchanged).
    pub strategy: Strategy,
    /// Its path's deviation from the planned one (m).
    pub deviation: f64,
    /// A wait inside the move: its length (s) and the traveled length there (m).
    pub wait_inside: Option<(f64, f64)>,
}

impl TimedMove {
    /// The move a resolution chose: `strategy`'s plan `p`, which could have
    /// started at `earliest` (s).
    pub(crate) fn chosen(strategy: Strategy, p: Planned, earliest: f64) -> Self {
        Self {
            deviation: p.deviation(),
            wait_inside: p.wait,
            trajectory: p.trajectory,
            start: p.start_time,
            earliest,
            arrival: p.arrival,
            strategy,
        }
    }

    /// The same move started at `start` instead (s), which could have
    /// started at `earliest`: a move that runs unchanged is [`Strategy::Original`]
    /// when it leaves within half a servo period of `earliest`, else
    /// [`Strategy::DelayAtStart`]; any other strategy is kept.
    pub(crate) fn moved_to(&self, start: f64, earliest: f64, period: f64) -> Self {
        let strategy = match self.strategy {
            Strategy::Original | Strategy::DelayAtStart if start > earliest + 0.5 * period => Strategy::DelayAtStart,
            Strategy::Original | Strategy::DelayAtStart => Strategy::Original,
            other => other,
        };
        Self { start, earliest, arrival: start + (self.arrival - self.start), strategy, ..self.clone() }
    }

    /// The wait before the move beyond its dwell (s).
    pub fn wait(&self) -> f64 {
        self.start - self.earliest
    }
}

/// A robot's timed task.
#[derive(Debug, Clone)]
pub struct Timeline {
    /// Its moves (none for a robot that stands still).
    pub moves: Vec<TimedMove>,
    /// Sphere centres (m, world) from its first start, on the servo grid.
    pub track: Track,
    /// Its corners (m, world): the path of every move in turn.
    pub path: Polyline,
    /// Bound on the hand's distance from the chord between samples (m), over every move.
    pub deviation: f64,
}

impl Timeline {
    /// The timeline of `moves` of `robot` (which must connect); or, with no
    /// moves, the robot standing at its position from its start time.
    ///
    /// # Errors
    /// Non-finite or oversized values.
    pub fn new(robot: &CellRobot<'_>, moves: Vec<TimedMove>, period: f64) -> Result<Self> {
        let base = &robot.base;
        let world = |p: &Vector3<f64>| base.rotation * p + base.position;
        if moves.is_empty() {
            let at = robot.stands_at.unwrap_or(base.position);
            return Ok(Self {
                moves,
                track: Track::new(vec![at], period, robot.start_time)?,
                path: Polyline::new(vec![at])?,
                deviation: 0.0,
            });
        }
        // As `TimedPlan` joins moves: a move's first sample is the previous
        // move's last, and the robot rests there until the move starts.
        let mut centres: Vec<Vector3<f64>> = Vec::new();
        let mut t = moves[0].start;
        for m in &moves {
            let gap = ((m.start - t) / period).round() as usize;
            if let Some(&last) = centres.last() {
                centres.extend(std::iter::repeat_n(last, gap));
                centres.extend(m.trajectory.position[1..].iter().map(world));
            } else {
                centres.extend(m.trajectory.position.iter().map(world));
            }
            t = m.start + m.trajectory.summary.duration;
        }
        let mut corners: Vec<Vector3<f64>> = Vec::new();
        for m in &moves {
            let segs = &m.trajectory.segments;
            for p in std::iter::once(&segs[0].p0).chain(segs.iter().map(|l| &l.p1)) {
                let w = world(p);
                if corners.last().is_none_or(|c| (w - c).norm() > 0.0) {
                    corners.push(w);
                }
            }
        }
        // The chord bound over the accelerations of all moves in turn.
        let acc: Vec<Vector3<f64>> = moves.iter().flat_map(|m| m.trajectory.acceleration.iter().copied()).collect();
        let jerk = acc.windows(2).map(|w| (w[1] - w[0]).norm() / period).fold(0.0, f64::max);
        let deviation = chord_deviation_from_samples(period, &acc, jerk)?;
        Ok(Self {
            track: Track::new(centres, period, moves[0].start)?,
            path: Polyline::new(corners)?,
            deviation,
            moves,
        })
    }

    /// When the robot is done (s): its last arrival.
    pub fn end(&self) -> f64 {
        self.track.end()
    }

    /// This robot as an obstacle to a robot of sphere radius `mover_radius`.
    ///
    /// # Errors
    /// As [`MovingRobot::new`].
    pub fn obstacle(&self, radius: f64, mover_radius: f64, clearance: f64) -> Result<MovingRobot> {
        MovingRobot::new(self.track.clone(), self.path.clone(), radius, self.deviation, mover_radius, clearance)
    }

    /// The waits before each move beyond its dwell (s).
    pub fn waits(&self) -> Vec<f64> {
        self.moves.iter().map(TimedMove::wait).collect()
    }
}
