//! Posing an arm's capsules in the world straight from its joint angles,
//! and the state-pair distance of two arms on reusable storage.
//!
//! [`ArmGeometry::pose_into`] takes the seven link frames (base frame) and
//! the base pose: two matrix-vector products per capsule end, after a
//! forward kinematics that builds all frames by general 3 x 3 products
//! ([`DhChain::frames`]: two libm `sin_cos` per link). [`ArmPoser`] fuses
//! the two for standard-DH arms whose twists are all 0 or +-90 deg (the
//! PUMA 560, the OPW and UR families):
//!
//! - the chain starts at the base pose, so the frames come out in the world
//!   and each capsule end costs one matrix-vector product;
//! - one `sin_cos` per joint ([`crate::model::trig::sin_cos_6`], no libm);
//! - a link step A_i = Rz(theta) Tz(d) Tx(a) Rx(alpha) acts on the columns
//!   (x, y, z) of the previous rotation: u = c x + s y, v = c y - s x, the
//!   origin moves by a u + d z, and Rx(alpha) for alpha in {0, +90, -90}
//!   deg only renames and negates columns: (u, v, z), (u, z, -v),
//!   (u, -z, v). That is 12 multiplications per link instead of a 27-term
//!   matrix product and a second trigonometric call.
//!
//! Any other arm goes through the general path, with the same results: a
//! DH table with another twist through [`DhChain::frames`], a
//! [`SerialChain`] (URDF arms, chains with tools) through
//! [`SerialChain::link_frames`], then [`ArmGeometry::pose_into`]. The fused
//! path computes the same product in another order and with the
//! Cody-Waite sine (within 1 ulp of libm's), so the two agree to rounding
//! (`tests/arm_pose.rs` checks 1e-12 m on seeded joint vectors).

use nalgebra::Matrix3;

use super::arm::{arm_arm_distance, ArmGeometry, ArmSeparation, PosedArm, FRAME_COUNT, V3};
use super::check_point;
use crate::chain::SerialChain;
use crate::dh::DhChain;
use crate::error::{ensure_finite, Result};
use crate::limits::Joints;
use crate::pose::{check_rotation, Pose};

/// What Rx(alpha) does to the columns (u, v, z) after Rz(theta).
#[derive(Debug, Clone, Copy, PartialEq)]
enum Twist {
    /// alpha = 0: (u, v, z).
    Zero,
    /// alpha = +90 deg: (u, z, -v).
    Plus,
    /// alpha = -90 deg: (u, -z, v).
    Minus,
}

/// One DH link with a right-angle or zero twist.
#[derive(Debug, Clone, Copy, PartialEq)]
struct RightLink {
    a: f64,
    d: f64,
    offset: f64,
    twist: Twist,
}

/// How the link frames are computed.
#[derive(Debug, Clone, PartialEq)]
enum Kinematics {
    /// Standard DH, every twist 0 or +-90 deg: the fused product.
    Fused([RightLink; 6]),
    /// Any other standard-DH table: [`DhChain::frames`].
    Dh(DhChain),
    /// A general serial chain: [`SerialChain::link_frames`].
    Serial(Box<SerialChain>),
}

/// Poses one arm's geometry in the world from its joint angles: the fused
/// path for standard-DH arms with twists 0 and +-90 deg, the general path
/// otherwise (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct ArmPoser {
    geometry: ArmGeometry,
    base: Pose,
    kinematics: Kinematics,
    /// Whether the fused path's output must be range-checked (see
    /// [`ArmPoser::dh`]): false when no finite q can place a part beyond
    /// half of [`super::MAX_COORDINATE`].
    check_fused: bool,
}

fn check_base(base: &Pose) -> Result<()> {
    check_point("base.position", &base.position)?;
    check_rotation("base.rotation", &base.rotation)
}

impl ArmPoser {
    /// A standard-DH arm (`chain`, frames as [`DhChain::frames`] numbers
    /// them) carrying `geometry`, its base at `base` (world). The fused path
    /// is chosen when every twist is exactly 0 or +-pi/2 (as
    /// [`crate::dh::twist_sin_cos`] reads them).
    ///
    /// # Errors
    /// [`crate::error::Error::NonFinite`] or
    /// [`crate::error::Error::InvalidParameter`] for a base position that
    /// is not finite or too large, [`crate::error::Error::NotARotation`]
    /// for a base rotation that is not one.
    pub fn dh(geometry: &ArmGeometry, chain: &DhChain, base: &Pose) -> Result<Self> {
        use std::f64::consts::FRAC_PI_2;
        check_base(base)?;
        let right = |alpha: f64| {
            if alpha == 0.0 {
                Some(Twist::Zero)
            } else if alpha == FRAC_PI_2 {
                Some(Twist::Plus)
            } else if alpha == -FRAC_PI_2 {
                Some(Twist::Minus)
            } else {
                None
            }
        };
        let links: Option<Vec<RightLink>> = chain
            .links
            .iter()
            .map(|l| right(l.alpha).map(|twist| RightLink { a: l.a, d: l.d, offset: l.offset, twist }))
            .collect();
        let kinematics = match links {
            Some(v) => Kinematics::Fused([v[0], v[1], v[2], v[3], v[4], v[5]]),
            None => Kinematics::Dh(*chain),
        };
        // Every coordinate of a fused pose is within |base| + sum(|a_i| +
        // |d_i|) + the parts' reach of the origin: each step moves the origin
        // by a u + d z, whose columns are unit vectors (the base's columns
        // turned by c, s with c^2 + s^2 = 1, each to a few ulp), and a part
        // end is its frame's origin plus a rotated point. A finite q gives
        // finite sines and cosines, so with that bound under half the
        // limit (the rest covers rounding a billion times over) the range
        // check of the output cannot fail and is skipped.
        let reach: f64 = chain.links.iter().map(|l| l.a.abs() + l.d.abs()).sum::<f64>() + geometry.part_reach();
        let check_fused = base.position.norm() + reach > 0.5 * super::MAX_COORDINATE;
        Ok(Self { geometry: geometry.clone(), base: *base, kinematics, check_fused })
    }

    /// A general serial chain (its [`SerialChain::link_frames`]) carrying
    /// `geometry`, its base at `base` (world): always the general path.
    ///
    /// # Errors
    /// As [`ArmPoser::dh`].
    pub fn serial(geometry: &ArmGeometry, chain: &SerialChain, base: &Pose) -> Result<Self> {
        check_base(base)?;
        Ok(Self {
            geometry: geometry.clone(),
            base: *base,
            kinematics: Kinematics::Serial(Box::new(*chain)),
            check_fused: true,
        })
    }

    /// Whether the fused path is used.
    pub fn is_fused(&self) -> bool {
        matches!(self.kinematics, Kinematics::Fused(_))
    }

    /// The geometry posed.
    pub fn geometry(&self) -> &ArmGeometry {
        &self.geometry
    }

    /// The base pose (world).
    pub fn base(&self) -> &Pose {
        &self.base
    }

    /// The parts in the world at joint angles `q` (rad), into `out`
    /// (its storage reused: no allocation once it has held this geometry).
    ///
    /// # Errors
    /// [`crate::error::Error::NonFinite`] naming `q` and the joint for an
    /// angle that is not finite; as [`ArmGeometry::pose_into`] for a part
    /// placed beyond [`super::MAX_COORDINATE`].
    pub fn pose_into(&self, q: &Joints, out: &mut PosedArm) -> Result<()> {
        self.pose_in_place(q, out, false)
    }

    /// [`ArmPoser::pose_into`]; `prepared` says that `out` already holds
    /// this geometry's parts (as after a call on the same `out`), which
    /// skips comparing its kinds and frames.
    #[inline]
    fn pose_in_place(&self, q: &Joints, out: &mut PosedArm, prepared: bool) -> Result<()> {
        ensure_finite("q", q.as_slice())?;
        match &self.kinematics {
            Kinematics::Fused(links) => {
                let frames = fused_frames(links, &self.base, q);
                if !prepared {
                    self.geometry.prepare_sized(out);
                }
                self.geometry.pose_world_unchecked(&frames, out);
                if self.check_fused {
                    self.geometry.check_posed(out)?;
                }
                Ok(())
            }
            Kinematics::Dh(chain) => self.geometry.pose_into(&self.base, &chain.frames(q), out),
            Kinematics::Serial(chain) => self.geometry.pose_into(&self.base, &chain.link_frames(q), out),
        }
    }

    /// [`ArmPoser::pose_into`] into new storage.
    ///
    /// # Errors
    /// As [`ArmPoser::pose_into`].
    pub fn pose(&self, q: &Joints) -> Result<PosedArm> {
        let mut out = PosedArm::default();
        self.pose_into(q, &mut out)?;
        Ok(out)
    }
}

/// Frames 0..6 in the world (frame 0 = the base pose) by the fused product
/// of the module documentation, as (rotation columns, origin).
#[inline]
fn fused_frames(links: &[RightLink; 6], base: &Pose, q: &Joints) -> [([V3; 3], V3); FRAME_COUNT] {
    let theta: [f64; 6] = std::array::from_fn(|i| q[i] + links[i].offset);
    let (s, c) = crate::model::trig::sin_cos_6(&theta);
    let r = &base.rotation;
    let columns = |m: &Matrix3<f64>| [m.column(0).into_owned(), m.column(1).into_owned(), m.column(2).into_owned()];
    let mut frames = [(columns(r), base.position); FRAME_COUNT];
    for (i, link) in links.iter().enumerate() {
        let ([x, y, z], p) = frames[i];
        let u = x * c[i] + y * s[i];
        let v = y * c[i] - x * s[i];
        let origin = p + u * link.a + z * link.d;
        let axes = match link.twist {
            Twist::Zero => [u, v, z],
            Twist::Plus => [u, z, -v],
            Twist::Minus => [u, -z, v],
        };
        frames[i + 1] = (axes, origin);
    }
    frames
}

/// Two arms and the storage their posed parts reuse: the state-pair
/// distance without allocation.
#[derive(Debug, Clone)]
pub struct ArmPair {
    arms: [ArmPoser; 2],
    posed: [PosedArm; 2],
    /// Whether `posed` holds the arms' parts (after a first pose).
    prepared: bool,
}

impl ArmPair {
    /// The pair (a, b); distances report a's part first.
    pub fn new(a: ArmPoser, b: ArmPoser) -> Self {
        Self { arms: [a, b], posed: [PosedArm::default(), PosedArm::default()], prepared: false }
    }

    /// The two posers.
    pub fn arms(&self) -> &[ArmPoser; 2] {
        &self.arms
    }

    /// Both arms posed at (qa, qb) and their exact whole-arm distance
    /// ([`arm_arm_distance`]).
    ///
    /// # Errors
    /// As [`ArmPoser::pose_into`].
    pub fn distance(&mut self, qa: &Joints, qb: &Joints) -> Result<ArmSeparation> {
        let [pa, pb] = &mut self.posed;
        self.arms[0].pose_in_place(qa, pa, self.prepared)?;
        self.arms[1].pose_in_place(qb, pb, self.prepared)?;
        self.prepared = true;
        Ok(arm_arm_distance(pa, pb))
    }

    /// The arms as last posed by [`ArmPair::distance`].
    pub fn posed(&self) -> &[PosedArm; 2] {
        &self.posed
    }
}
