//! What the yielding robot may do (Section 2.5's cases) and the names of the
//! alternatives of Fig. 4.12 and Section 4.4.2.

use crate::error::{Error, Result};

/// The collision situations of Section 2.5, from the yielding robot's rules.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Case {
    /// Arrival may move, path fixed.
    One,
    /// Both may change.
    Two,
    /// Arrival fixed (a deadline), path may change.
    Three,
    /// Neither: this robot cannot yield; the other must.
    Four,
}

impl Case {
    /// 1 to 4.
    pub fn number(&self) -> u8 {
        match self {
            Case::One => 1,
            Case::Two => 2,
            Case::Three => 3,
            Case::Four => 4,
        }
    }
}

/// What the yielding robot may do.
#[derive(Debug, Clone, PartialEq)]
pub struct Rules {
    /// Its arrival time may be later than planned (cases 1 and 2).
    pub may_retime: bool,
    /// Its path may change between its start and end poses (cases 2 and 3).
    pub may_change_path: bool,
    /// Procedure TS and the waits that go with it (OM2-OM5) may be tried;
    /// false leaves the wait at the start (OM1) as the only change of timing.
    pub may_reduce_speed: bool,
    /// Δk_allow: the longest wait at the start (s); None for no limit.
    pub max_start_delay: Option<f64>,
    /// The latest arrival (s, absolute). None means: no limit when
    /// `may_retime`, otherwise the original arrival.
    pub deadline: Option<f64>,
    /// δ4: the most segments Procedure TS splits l_s into (>= 1).
    pub max_segments: usize,
    /// δ5: bisection steps of Procedure PM (>= 1).
    pub bisections: usize,
    /// The allowable deviation (m) of the via points around the other
    /// robot's settled sphere (Section 4.2, Measure (2)).
    pub detour_allowance: f64,
}

impl Default for Rules {
    fn default() -> Self {
        Self {
            may_retime: true,
            may_change_path: false,
            may_reduce_speed: true,
            max_start_delay: None,
            deadline: None,
            max_segments: 3,
            bisections: 6,
            detour_allowance: 0.02,
        }
    }
}

impl Rules {
    /// The case these rules put the robot in.
    pub fn case(&self) -> Case {
        match (self.may_retime, self.may_change_path) {
            (true, false) => Case::One,
            (true, true) => Case::Two,
            (false, true) => Case::Three,
            (false, false) => Case::Four,
        }
    }

    /// # Errors
    /// [`Error::InvalidParameter`] naming the rule, its bound and its value.
    pub fn validate(&self) -> Result<()> {
        for (name, v) in [("max_start_delay", self.max_start_delay), ("deadline", self.deadline)] {
            if let Some(v) = v {
                if !v.is_finite() || (name == "max_start_delay" && v < 0.0) {
                    return Err(Error::InvalidParameter {
                        name: name.into(),
                        detail: format!(
                            "must be finite{} (s), got {v}",
                            if name == "deadline" { "" } else { " and >= 0" }
                        ),
                    });
                }
            }
        }
        if self.max_segments == 0 || self.max_segments > 64 {
            return Err(Error::InvalidParameter {
                name: "max_segments".into(),
                detail: format!("δ4 must be 1 to 64, got {}", self.max_segments),
            });
        }
        if !(self.detour_allowance > 0.0 && self.detour_allowance.is_finite()) {
            return Err(Error::InvalidParameter {
                name: "detour_allowance".into(),
                detail: format!("must be a positive length (m), got {}", self.detour_allowance),
            });
        }
        if self.bisections == 0 || self.bisections > 60 {
            return Err(Error::InvalidParameter {
                name: "bisections".into(),
                detail: format!("δ5 must be 1 to 60, got {}", self.bisections),
            });
        }
        Ok(())
    }
}

/// One alternative of Fig. 4.12 or Section 4.4.2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Strategy {
    /// The plan as it was.
    Original,
    /// OM1: wait at the start.
    DelayAtStart,
    /// Procedure TS: l_s split into `segments` (joined without a stop with
    /// the thesis method, else each from rest to rest), and optionally a wait
    /// at the start (OM2) or at l_s (OM3, segments from rest to rest).
    SpeedReduction {
        /// i of step TS4.
        segments: usize,
        /// Where the wait (if any) is.
        wait: Wait,
    },
    /// Category (2): the path A2 -> C2 -> B2, optionally with a wait at the start.
    Detour {
        /// Mirror image of the construction (used when the paths meet).
        mirrored: bool,
    },
    /// Category (3), Procedure PM: the path through C2(Δd) with a start delay within Δk_allow.
    PathModification {
        /// On the mirrored construction.
        mirrored: bool,
    },
    /// Beyond the thesis: wait until the other robot has settled where it
    /// blocks the path, and pass its sphere by the via points of Section 4.2
    /// (Measure (2)).
    AroundSettled,
}

/// Where a [`Strategy::SpeedReduction`] waits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wait {
    /// Nowhere: pure speed reduction (OM4, OM5).
    None,
    /// At the start (OM2).
    Start,
    /// At l_s (OM3).
    CollisionStart,
}

impl Strategy {
    /// A stable name for files.
    pub fn name(&self) -> String {
        match self {
            Strategy::Original => "original".into(),
            Strategy::DelayAtStart => "delay_at_start".into(),
            Strategy::SpeedReduction { segments, wait } => format!(
                "speed_reduction_{segments}{}",
                match wait {
                    Wait::None => "",
                    Wait::Start => "_delay_at_start",
                    Wait::CollisionStart => "_wait_at_ls",
                }
            ),
            Strategy::Detour { mirrored } => {
                if *mirrored {
                    "detour_c2_mirrored".into()
                } else {
                    "detour_c2".into()
                }
            }
            Strategy::PathModification { mirrored } => {
                if *mirrored {
                    "path_modification_mirrored".into()
                } else {
                    "path_modification".into()
                }
            }
            Strategy::AroundSettled => "around_settled_robot".into(),
        }
    }
}
