//! Whole-arm occupancy: the other robot's whole geometry on its
//! timed joint trajectory, and fixed obstacles, as the yielding robot must
//! keep clear of them. Beyond the thesis, which models each robot by its
//! wrist sphere (Section 2.4) and lists whole-arm models as future research
//! (Section 7.2).
//!
//! It plugs into [`super::resolve`] as any [`Occupancy`]: every alternative
//! the resolver builds (delays, Procedure TS, C2, Procedure PM, via points
//! around the settled robot) is judged by [`Occupancy::assess`] on the
//! motion's joint samples ([`Motion::joints`]), the
//! conservative whole-arm swept check between servo instants
//! ([`crate::collide::detect_swept_arms`] and
//! [`crate::collide::detect_swept_obstacles`]) with the required clearance;
//! the collision windows the timing family starts from come from the
//! whole-arm collision map ([`crate::collide::arm_collision_map`], cells).
//! The geometric constructions (C2, via points) still bend the hand's path
//! around the other robot's hand path, with a radius that holds both wrists
//! ([`WholeArmOccupancy::detour_radius`]); whatever they produce is then
//! judged on the whole geometry, so a construction that is not enough is
//! refused, never accepted.

use std::sync::Arc;

use nalgebra::Vector3;

use super::occupancy::{Assessment, Motion, Occupancy, Window};
use crate::collide::arm::FRAME_COUNT;
use crate::collide::{
    arm_collision_map, detect_swept_arms, detect_swept_obstacles, ArmGeometry, ArmPath, ArmSamples, ArmSweptDetection,
    ArmTrack, JointBounds, MapTime, PartKind, Polyline, PosedArm, Shape,
};
use crate::error::{Error, Result};
use crate::limits::Joints;
use crate::pose::Pose;
use crate::robot::Arm;

/// An arm on a sampled joint trajectory (rad; velocities, accelerations and
/// jerks of eqs. (3.5)-(3.7) at the same instants, or none).
#[derive(Debug, Clone, Copy)]
pub struct JointSamples<'a> {
    /// Joint vectors (rad).
    pub q: &'a [Joints],
    /// Velocities (rad/s), one per sample, or empty.
    pub qd: &'a [Joints],
    /// Accelerations (rad/s^2), one per sample, or empty.
    pub qdd: &'a [Joints],
    /// Jerks (rad/s^3), one per sample, or empty.
    pub jerk: &'a [Joints],
}

/// Bounds on the joints' motion over every servo interval of `joints`
/// (period `period` s). With velocities, accelerations and jerks: the bound
/// of [`JointBounds::from_samples`] with the largest finite-difference jerk
/// of the interval and its neighbours as the jerk bound (the same reading of
/// the samples as the wrist sphere's chord deviation,
/// [`crate::collide::chord_deviation_from_samples`]), never below the
/// linear bound |q1 - q0| (the mean value theorem). Without them: the
/// joints move linearly between set points ([`JointBounds::linear`]).
///
/// # Errors
/// [`Error::InvalidParameter`] for derivative arrays of another length than `q`.
pub fn joint_bounds(joints: &JointSamples<'_>, period: f64) -> Result<Vec<JointBounds>> {
    let n = joints.q.len();
    let with_derivatives = !joints.qd.is_empty() || !joints.qdd.is_empty() || !joints.jerk.is_empty();
    if with_derivatives {
        for (name, v) in [("qd", joints.qd), ("qdd", joints.qdd), ("jerk", joints.jerk)] {
            if v.len() != n {
                return Err(Error::InvalidParameter {
                    name: name.into(),
                    detail: format!("has {} samples for {n} joint vectors; give one per sample or none", v.len()),
                });
            }
        }
    }
    let mut out = Vec::with_capacity(n.saturating_sub(1));
    for l in 0..n.saturating_sub(1) {
        let linear = JointBounds::linear(&joints.q[l], &joints.q[l + 1]);
        if !with_derivatives {
            out.push(linear);
            continue;
        }
        let mut jerk = joints.jerk[l].abs().sup(&joints.jerk[l + 1].abs());
        if l + 2 < n {
            jerk = jerk.sup(&joints.jerk[l + 2].abs());
        }
        let b = JointBounds::from_samples(
            period,
            &joints.qd[l],
            &joints.qd[l + 1],
            &joints.qdd[l],
            &joints.qdd[l + 1],
            &jerk,
        )?;
        out.push(b.max(&linear));
    }
    Ok(out)
}

/// `geometry` of `arm` (base `base` in the world) posed at every sample of
/// `joints`, with the deviation bounds of [`joint_bounds`].
///
/// # Errors
/// As [`joint_bounds`] and [`ArmSamples::new`]; [`Error::InvalidParameter`]
/// for no samples.
pub fn arm_samples(
    arm: &dyn Arm,
    geometry: &ArmGeometry,
    base: &Pose,
    joints: &JointSamples<'_>,
    period: f64,
) -> Result<ArmSamples> {
    if joints.q.is_empty() {
        return Err(Error::InvalidParameter { name: "q".into(), detail: "is empty; give at least one sample".into() });
    }
    crate::error::ensure_finite("q", joints.q.iter().flat_map(|v| v.iter().copied()).collect::<Vec<_>>().as_slice())?;
    let frames: Vec<[Pose; FRAME_COUNT]> = joints.q.iter().map(|q| arm.link_frames(q)).collect();
    let bounds = joint_bounds(joints, period)?;
    ArmSamples::new(geometry, base, &frames, &bounds)
}

/// The largest distance (m) of any wrist part (frames 4..6, the tool, the
/// wrist sphere) from the hand origin, plus its radius, at joint vector `q`:
/// the radius of a ball about the hand that holds the wrist and the tool.
fn wrist_reach(arm: &dyn Arm, geometry: &ArmGeometry, q: &Joints) -> Result<f64> {
    let frames = arm.link_frames(q);
    let mut posed = PosedArm::default();
    geometry.pose_into(&Pose::identity(), &frames, &mut posed)?;
    let hand = frames[FRAME_COUNT - 1].position;
    let mut reach: f64 = 0.0;
    for (i, c) in posed.capsules().iter().enumerate() {
        let wrist = match posed.kinds()[i] {
            PartKind::Link(k) => k >= 4,
            PartKind::Tool | PartKind::WristSphere => true,
        };
        if wrist {
            reach = reach.max((c.a() - hand).norm().max((c.b() - hand).norm()) + c.radius());
        }
    }
    Ok(reach)
}

/// One arm of the cell: its model, geometry and base pose (world).
#[derive(Debug, Clone)]
pub struct CellArm {
    /// The kinematic model ([`Arm::link_frames`] poses the geometry).
    pub arm: Arc<dyn Arm>,
    /// Its capsules (and tool).
    pub geometry: ArmGeometry,
    /// Base pose in the world.
    pub base: Pose,
}

/// The other robot's whole arm on its timed trajectory and the cell's fixed
/// obstacles, for the yielding robot's whole arm (see the module documentation).
#[derive(Debug, Clone)]
pub struct WholeArmOccupancy {
    mover: CellArm,
    other: ArmTrack,
    obstacles: Vec<Shape>,
    clearance: f64,
    /// The yielding robot's original motion along its path (the map's rows).
    original: ArmPath,
    hand_path: Polyline,
    settled_hand: Vector3<f64>,
    detour_radius: f64,
}

impl WholeArmOccupancy {
    /// The yielding robot `mover` whose original plan is `original` (joint
    /// samples at its servo instants with its traveled lengths `lengths`,
    /// m), the other robot `other` on `other_joints` from `other_start` (s)
    /// at `period` (s), the other's hand path `hand_path` (world polyline of
    /// its corners, for the geometric detours), the fixed `obstacles`
    /// (world), and the `clearance` (m, >= 0) every part must keep.
    ///
    /// # Errors
    /// As [`arm_samples`], [`ArmTrack::new`] and [`ArmPath::new`];
    /// [`Error::InvalidParameter`] for a negative or non-finite clearance.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        mover: CellArm,
        original: &JointSamples<'_>,
        lengths: &[f64],
        other: &CellArm,
        other_joints: &JointSamples<'_>,
        other_start: f64,
        period: f64,
        hand_path: Polyline,
        obstacles: Vec<Shape>,
        clearance: f64,
    ) -> Result<Self> {
        if !clearance.is_finite() || clearance < 0.0 {
            return Err(Error::InvalidParameter {
                name: "clearance".into(),
                detail: format!("must be finite and >= 0 (m), got {clearance}"),
            });
        }
        let path_samples = arm_samples(mover.arm.as_ref(), &mover.geometry, &mover.base, original, period)?;
        let original_path = ArmPath::new(path_samples, lengths.to_vec())?;
        let other_samples = arm_samples(other.arm.as_ref(), &other.geometry, &other.base, other_joints, period)?;
        let other_track = ArmTrack::new(other_samples, period, other_start)?;
        let last = other_joints.q[other_joints.q.len() - 1];
        let settled_hand = other.base.rotation * other.arm.fk(&last).position + other.base.position;
        // The hand-path constructions keep this far from the other's hand
        // path: both wrists' balls and the clearance.
        let detour_radius = wrist_reach(mover.arm.as_ref(), &mover.geometry, &original.q[0])?
            + wrist_reach(other.arm.as_ref(), &other.geometry, &last)?
            + clearance;
        Ok(Self {
            mover,
            other: other_track,
            obstacles,
            clearance,
            original: original_path,
            hand_path,
            settled_hand,
            detour_radius,
        })
    }

    /// The whole-arm checks of one motion of the yielding robot: against
    /// the other robot, and against the fixed obstacles (None without any).
    ///
    /// # Errors
    /// As [`arm_samples`].
    pub fn detect(
        &self,
        joints: &JointSamples<'_>,
        start: f64,
        period: f64,
    ) -> Result<(ArmSweptDetection, Option<ArmSweptDetection>)> {
        let samples = arm_samples(self.mover.arm.as_ref(), &self.mover.geometry, &self.mover.base, joints, period)?;
        let track = ArmTrack::new(samples, period, start)?;
        let pair = detect_swept_arms(&self.other, &track, self.clearance)?;
        let fixed = if self.obstacles.is_empty() {
            None
        } else {
            Some(detect_swept_obstacles(&track, &self.obstacles, self.clearance)?)
        };
        Ok((pair, fixed))
    }
}

impl Occupancy for WholeArmOccupancy {
    fn windows(&self, _path: &Polyline, _period: f64, _pad: f64) -> Result<Vec<Window>> {
        // The whole-arm map of the other robot's instants (cells: no
        // colliding (t, s) missed) against the original motion's samples.
        let map = arm_collision_map(&self.other, &self.original, self.clearance, MapTime::Cells)?;
        let (t0, t) = (self.other.start(), self.other.period());
        Ok(map
            .regions()
            .iter()
            .map(|r| Window {
                t_start: t0 + r.k_start as f64 * t,
                t_end: t0 + r.k_end as f64 * t,
                length_start: r.length_start,
                length_end: r.length_end,
            })
            .collect())
    }

    fn assess(&self, motion: &Motion<'_>) -> Result<Assessment> {
        let Some(joints) = motion.joints else {
            return Err(Error::InvalidParameter {
                name: "motion.joints".into(),
                detail: "is None; the whole-arm occupancy needs the yielding robot's joint vectors".into(),
            });
        };
        // A motion judged on a bounded span (a move in the middle of a
        // task, Motion::span) is judged here over all time, the robot
        // resting at its first sample before and at its last after: a
        // superset of the span's instants, so no contact in the span is
        // missed (conservative; only the cell scheduler bounds spans, and it
        // judges sphere centres).
        let samples = JointSamples { q: joints.q, qd: joints.qd, qdd: joints.qdd, jerk: joints.jerk };
        let (pair, fixed) = self.detect(&samples, motion.start, motion.period)?;
        let mut min_distance = pair.min_distance;
        let mut first_contact = pair.contacts.first().map(|c| c.interval.start);
        let mut clear = !pair.collides();
        if let Some(f) = &fixed {
            min_distance = min_distance.min(f.min_distance);
            clear &= !f.collides();
            if let Some(c) = f.contacts.first() {
                first_contact = Some(first_contact.map_or(c.interval.start, |t: f64| t.min(c.interval.start)));
            }
        }
        let margin = min_distance - self.clearance;
        if first_contact.is_none() && margin < 0.0 {
            first_contact = Some(pair.min_distance_time);
        }
        Ok(Assessment { clear, margin, first_contact, swept: None })
    }

    fn path(&self) -> Option<&Polyline> {
        Some(&self.hand_path)
    }

    fn settles_at(&self) -> f64 {
        self.other.end()
    }

    fn detour_radius(&self) -> f64 {
        self.detour_radius
    }

    fn settled_centre(&self) -> Option<Vector3<f64>> {
        Some(self.settled_hand)
    }
}
