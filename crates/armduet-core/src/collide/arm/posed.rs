//! An arm's geometry posed in the world: the parts' capsules at one
//! instant, with the segment-kernel form and bounding balls the distance
//! queries prune with.

use super::{ArmGeometry, PartKind, FRAME_COUNT, V3};
use crate::collide::separation::Seg;
use crate::collide::shape::Capsule;
use crate::error::{Error, Result};
use crate::pose::Pose;

impl ArmGeometry {
    /// The parts in the world at the frames `frames` (base frame) of an arm
    /// whose base is at `base` (world).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::InvalidParameter`] for a frame or
    /// base with a coordinate that is not finite or too large (rotations are
    /// taken as given).
    pub fn pose(&self, base: &Pose, frames: &[Pose; FRAME_COUNT]) -> Result<PosedArm> {
        let mut out = PosedArm::default();
        self.pose_into(base, frames, &mut out)?;
        Ok(out)
    }

    /// [`ArmGeometry::pose`] into `out`, reusing its storage.
    ///
    /// # Errors
    /// As [`ArmGeometry::pose`]: a NaN or infinity in a frame or the base
    /// reaches the posed parts, which are checked (and named).
    pub fn pose_into(&self, base: &Pose, frames: &[Pose; FRAME_COUNT], out: &mut PosedArm) -> Result<()> {
        self.pose_unchecked(base, frames, out);
        self.check_posed(out)
    }

    /// Every posed coordinate finite and within [`crate::collide::MAX_COORDINATE`],
    /// or an error naming the first part beyond and its frame.
    pub(crate) fn check_posed(&self, out: &PosedArm) -> Result<()> {
        // Branch-free test of all six coordinates (NaN fails every comparison).
        let within = |p: &V3| {
            const M: f64 = crate::collide::MAX_COORDINATE;
            (p.x.abs() <= M) & (p.y.abs() <= M) & (p.z.abs() <= M)
        };
        let all_ok = out.capsules.iter().fold(true, |ok, c| ok & within(&c.a) & within(&c.b));
        if all_ok {
            return Ok(());
        }
        for (i, c) in out.capsules.iter().enumerate() {
            if !(within(&c.a) && within(&c.b)) {
                let p = &self.parts[i];
                return Err(Error::InvalidParameter {
                    name: format!("frames[{}]", p.frame),
                    detail: format!(
                        "places part {i} ({}) at {:?} .. {:?}: not finite or beyond {:e} m (check the frame and the base)",
                        p.kind,
                        c.a.as_slice(),
                        c.b.as_slice(),
                        crate::collide::MAX_COORDINATE
                    ),
                });
            }
        }
        Ok(())
    }

    /// The kinds and frames of `out` set to this geometry's (kept when
    /// they are already), its capsules, segments and balls emptied.
    #[inline]
    fn prepare(&self, out: &mut PosedArm) {
        // What the parts are depends on the geometry only.
        if out.kinds.len() != self.parts.len()
            || out.kinds.iter().zip(&out.frames).zip(&self.parts).any(|((k, f), p)| *k != p.kind || *f != p.frame)
        {
            out.kinds.clear();
            out.kinds.extend(self.parts.iter().map(|p| p.kind));
            out.frames.clear();
            out.frames.extend(self.parts.iter().map(|p| p.frame));
        }
        out.capsules.clear();
        out.segs.clear();
        out.balls.clear();
    }

    /// `out` made to hold this geometry: [`ArmGeometry::prepare`], then
    /// its capsules, segments and balls sized to the parts (their values
    /// are overwritten by [`ArmGeometry::pose_world_unchecked`]).
    pub(crate) fn prepare_sized(&self, out: &mut PosedArm) {
        self.prepare(out);
        let n = self.parts.len();
        let zero = V3::zeros();
        out.capsules.resize(n, Capsule { a: zero, b: zero, radius: 0.0 });
        out.segs.resize(n, Seg::new(&zero, &zero, 0.0));
        out.balls.resize(n, (zero, 0.0));
    }

    /// Posing from frames already in the world, each as its rotation's
    /// columns and its origin (no checks), into `out` prepared by
    /// [`ArmGeometry::prepare_sized`] for this geometry: one
    /// matrix-vector product per part end, written in place.
    /// [`super::arm_pose`]'s fused path ends here.
    #[inline]
    pub(crate) fn pose_world_unchecked(&self, frames: &[([V3; 3], V3); FRAME_COUNT], out: &mut PosedArm) {
        debug_assert!(out.capsules.len() == self.parts.len() && out.kinds.len() == self.parts.len());
        let slots = out.capsules.iter_mut().zip(out.segs.iter_mut()).zip(out.balls.iter_mut());
        for ((p, &reach), ((capsule, seg), ball)) in self.parts.iter().zip(&self.ball_radii).zip(slots) {
            let ([x, y, z], o) = &frames[p.frame];
            let a = o + x * p.a.x + y * p.a.y + z * p.a.z;
            let b = o + x * p.b.x + y * p.b.y + z * p.b.z;
            *capsule = Capsule { a, b, radius: p.radius };
            *seg = Seg::new(&a, &b, p.radius);
            *ball = ((a + b) * 0.5, reach);
        }
    }

    /// The largest distance (m) of a part's end from the origin of its
    /// frame, over all parts.
    pub(crate) fn part_reach(&self) -> f64 {
        self.parts.iter().map(|p| p.a.norm().max(p.b.norm())).fold(0.0, f64::max)
    }

    /// Posing without the checks (inputs validated by the caller).
    #[inline]
    pub(crate) fn pose_unchecked(&self, base: &Pose, frames: &[Pose; FRAME_COUNT], out: &mut PosedArm) {
        self.prepare(out);
        // Part ends go through their frame and then the base: two
        // matrix-vector products each, cheaper than composing the frames
        // with the base, and one when the base is the world frame.
        let identity = base.position == V3::zeros() && base.rotation == nalgebra::Matrix3::identity();
        for (p, &reach) in self.parts.iter().zip(&self.ball_radii) {
            let f = &frames[p.frame];
            let (mut a, mut b) = (f.rotation * p.a + f.position, f.rotation * p.b + f.position);
            if !identity {
                a = base.rotation * a + base.position;
                b = base.rotation * b + base.position;
            }
            out.capsules.push(Capsule { a, b, radius: p.radius });
            out.segs.push(Seg::new(&a, &b, p.radius));
            out.balls.push(((a + b) * 0.5, reach));
        }
    }
}

/// An arm's parts in the world at one instant.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PosedArm {
    pub(crate) capsules: Vec<Capsule>,
    /// The same prepared for the segment kernel.
    pub(crate) segs: Vec<Seg>,
    /// Each capsule's bounding ball (centre, radius), for pruning.
    pub(crate) balls: Vec<(V3, f64)>,

    pub(crate) kinds: Vec<PartKind>,
    pub(crate) frames: Vec<usize>,
}

impl PosedArm {
    /// The parts' capsules (m, world), in the geometry's order.
    pub fn capsules(&self) -> &[Capsule] {
        &self.capsules
    }

    /// What each part stands for.
    pub fn kinds(&self) -> &[PartKind] {
        &self.kinds
    }

    /// The frame each part is fixed in (0 = base: fixed).
    pub fn frames(&self) -> &[usize] {
        &self.frames
    }
}
