//! Whole-arm geometry: a capsule per link in its link frame, an
//! optional tool or workpiece at the hand, and the thesis's wrist sphere
//! (Section 2.4) as the special case of one sphere at the hand origin.
//!
//! An arm is posed from its frames at q, `[Pose; 7]` in the arm's base
//! frame (frame 0 = base, frame i = link i, as
//! [`crate::dh::DhChain::frames`] returns them), and its base pose in the
//! world. The distances are exact ([`super::separation`]), with the closest
//! pair of parts reported.

use nalgebra::Vector3;

pub use super::arm_distance::*;
pub use posed::PosedArm;

mod posed;
use super::{check_length, check_point};
use crate::error::{Error, Result};

pub(super) type V3 = Vector3<f64>;

/// Number of frames of a six-joint arm: the base and links 1..6.
pub const FRAME_COUNT: usize = 7;

/// Most parts an arm geometry may have (links, tools, extra capsules).
pub const MAX_PARTS: usize = 32;

/// What a part of an arm's geometry stands for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PartKind {
    /// Link i (0 = the base, fixed; 1..6 move with the joints).
    Link(usize),
    /// The tool or workpiece the hand carries.
    Tool,
    /// The thesis's wrist sphere (Section 2.4).
    WristSphere,
}

impl std::fmt::Display for PartKind {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PartKind::Link(0) => f.write_str("base"),
            PartKind::Link(i) => write!(f, "link {i}"),
            PartKind::Tool => f.write_str("tool"),
            PartKind::WristSphere => f.write_str("wrist sphere"),
        }
    }
}

/// One capsule of an arm, fixed in frame `frame` (0..=6): its axis from `a`
/// to `b` (m, in that frame; a = b for a sphere) and its radius (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Part {
    /// What it stands for (reported with distances).
    pub kind: PartKind,
    /// The frame it is fixed in: 0 = base, i = link i, 6 = the hand.
    pub frame: usize,
    /// First end of the axis (m, in the frame).
    pub a: V3,
    /// Second end of the axis (m, in the frame).
    pub b: V3,
    /// Radius (m, >= 0).
    pub radius: f64,
}

/// A tool or workpiece at the hand, in the hand frame (frame 6).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tool {
    /// A capsule from `a` to `b` (m, hand frame) of `radius` (m).
    Capsule {
        /// First end (m).
        a: V3,
        /// Second end (m).
        b: V3,
        /// Radius (m).
        radius: f64,
    },
    /// A ball about `centre` (m, hand frame) of `radius` (m).
    Sphere {
        /// Centre (m).
        centre: V3,
        /// Radius (m).
        radius: f64,
    },
}

/// The collision geometry of one arm: its parts in their frames.
#[derive(Debug, Clone, PartialEq)]
pub struct ArmGeometry {
    parts: Vec<Part>,
    /// Each part's bounding-ball radius: half its (rigid) axis length plus
    /// its radius, the same in every pose.
    ball_radii: Vec<f64>,
}

impl ArmGeometry {
    /// A geometry from its parts (at least one, at most [`MAX_PARTS`]).
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] naming the part for a frame beyond 6, a
    /// negative radius, or no parts or too many; [`Error::NonFinite`] for a
    /// coordinate that is not finite.
    pub fn new(parts: Vec<Part>) -> Result<Self> {
        if parts.is_empty() || parts.len() > MAX_PARTS {
            return Err(Error::InvalidParameter {
                name: "parts".into(),
                detail: format!("has {} parts; an arm needs 1 to {MAX_PARTS}", parts.len()),
            });
        }
        for (i, p) in parts.iter().enumerate() {
            let named = |e: Error| match e {
                Error::InvalidParameter { name, detail } => {
                    Error::InvalidParameter { name: format!("parts[{i}] ({}).{name}", p.kind), detail }
                }
                Error::NonFinite { name, index, value } => Error::InvalidParameter {
                    name: format!("parts[{i}] ({}).{name}[{index}]", p.kind),
                    detail: format!("is {value}, which is not a finite number"),
                },
                other => other,
            };
            if p.frame >= FRAME_COUNT {
                return Err(Error::InvalidParameter {
                    name: format!("parts[{i}] ({}).frame", p.kind),
                    detail: format!("is {}; frames are 0 (base) to 6 (hand)", p.frame),
                });
            }
            check_point("a", &p.a).map_err(named)?;
            check_point("b", &p.b).map_err(named)?;
            check_length("radius", p.radius, false, "m").map_err(named)?;
        }
        // Grown by 1e-9 relative and 1e-12 m: a frame's rotation is taken as
        // given, and one that is orthonormal only to 1e-9 (what
        // `check_rotation` accepts) stretches the posed axis by as much.
        let ball_radii = parts.iter().map(|p| (0.5 * (p.b - p.a).norm() + p.radius) * (1.0 + 1e-9) + 1e-12).collect();
        Ok(Self { parts, ball_radii })
    }

    /// The thesis's model (Section 2.4): one sphere of `radius` (m, > 0)
    /// about the hand-frame origin.
    ///
    /// # Errors
    /// [`Error::InvalidParameter`] for a radius that is not positive.
    pub fn wrist_sphere(radius: f64) -> Result<Self> {
        check_length("radius", radius, true, "m")?;
        Self::new(vec![Part { kind: PartKind::WristSphere, frame: 6, a: V3::zeros(), b: V3::zeros(), radius }])
    }

    /// The PUMA 560 of the thesis, one capsule per link 1..6 in the
    /// Appendix A link frames ([`crate::puma560::thesis_chain`]).
    ///
    /// Source of every number: the PUMA 560 link meshes that Robotics
    /// Toolbox for Python ships for its `Puma560` model (package rtb-data
    /// 2.0.0, `meshes/UNIMATE/puma560/link1.stl` .. `link6.stl`, from
    /// A. Gil's ARTE toolbox), each in the toolbox's DH frame of its link.
    /// They were mapped into the thesis's frames by the constant transforms
    /// between the two DH conventions (x and y negated for links 1, 3, 4, 5,
    /// 6; frame 2 shifted by the shoulder offset d2 along z; the hand frame
    /// d6 beyond the toolbox's frame 6; see `PUMA560.md` of the project
    /// notes), and each capsule was fitted to enclose every vertex of its
    /// link: the axis along the link's long direction through the centre of
    /// the mesh's cross-section, the ends and radius chosen for the least
    /// capsule volume, then the radius enlarged by 5 mm and rounded up to
    /// the mm, the ends rounded outwards to the mm. The margin covers the
    /// toolbox's slightly different link lengths (d2 0.15005 against the
    /// thesis's 0.1485 m, a2 and d4 0.4318 against 0.432 m). A mesh is the
    /// convex hull of its faces' vertices locally, so a convex capsule that
    /// holds every vertex holds the mesh. Link 6's mesh carries a
    /// two-finger gripper beyond z6 = 0.03 m; it is left out (a tool is the
    /// scenario's, [`ArmGeometry::with_tool`]). The fit and the enclosure
    /// are checked in `tests/test_collide_bindings.py`
    /// (`test_puma560_capsules_enclose_the_toolbox_meshes`).
    ///
    /// | link | frame axis | ends (m, link frame) | radius (m) | what it holds |
    /// |---|---|---|---|---|
    /// | 1 | z1 | z = -0.017 .. 0.109 | 0.113 | the shoulder housing on the column |
    /// | 2 | x2 | x = -0.584 .. -0.090 at z = 0.0683 | 0.173 | upper arm, shoulder hub and rear housing |
    /// | 3 | z3 | z = -0.095 .. 0.300 | 0.093 | forearm, from behind the elbow to the wrist |
    /// | 4 | y4 | y = 0.006 .. 0.056 | 0.070 | wrist housing |
    /// | 5 | z5 | z = -0.001 .. 0.006 | 0.049 | wrist bend |
    /// | 6 | z6 | z = 0.008 .. 0.017 | 0.032 | tool flange |
    ///
    /// The base column (frame 0) is [`ArmGeometry::puma560_pedestal`], left
    /// out here: it is fixed, so it matters to the other arm only.
    pub fn puma560() -> Self {
        let link = |i: usize, a: [f64; 3], b: [f64; 3], radius: f64| Part {
            kind: PartKind::Link(i),
            frame: i,
            a: V3::from(a),
            b: V3::from(b),
            radius,
        };
        Self::new(vec![
            link(1, [0.0, 0.0, -0.017], [0.0, 0.0, 0.109], 0.113),
            link(2, [-0.584, 0.0, 0.0683], [-0.090, 0.0, 0.0683], 0.173),
            link(3, [0.0, 0.0, -0.095], [0.0, 0.0, 0.300], 0.093),
            link(4, [0.0, 0.006, 0.0], [0.0, 0.056, 0.0], 0.070),
            link(5, [0.0, 0.0, -0.001], [0.0, 0.0, 0.006], 0.049),
            link(6, [0.0, 0.0, 0.008], [0.0, 0.0, 0.017], 0.032),
        ])
        .expect("the PUMA 560 geometry is valid")
    }

    /// The PUMA 560's base column as a part on frame 0 (fixed): fitted like
    /// [`ArmGeometry::puma560`] to the toolbox's `link0.stl`, which reaches
    /// from the mounting surface (0.67183 m below the shoulder, the
    /// toolbox's 26.45 in) up to z0 = -0.076 m. Its lower cap reaches below
    /// the mounting surface; a fixed part is checked against the other arm
    /// only, never against the cell's obstacles.
    pub fn puma560_pedestal() -> Part {
        Part {
            kind: PartKind::Link(0),
            frame: 0,
            a: V3::new(0.0131, 0.0, -0.625),
            b: V3::new(0.0131, 0.0, -0.311),
            radius: 0.261,
        }
    }

    /// This geometry with `tool` added at the hand (frame 6).
    ///
    /// # Errors
    /// As [`ArmGeometry::new`].
    pub fn with_tool(&self, tool: Tool) -> Result<Self> {
        let part = match tool {
            Tool::Capsule { a, b, radius } => Part { kind: PartKind::Tool, frame: 6, a, b, radius },
            Tool::Sphere { centre, radius } => Part { kind: PartKind::Tool, frame: 6, a: centre, b: centre, radius },
        };
        self.with_part(part)
    }

    /// This geometry with one more part.
    ///
    /// # Errors
    /// As [`ArmGeometry::new`].
    pub fn with_part(&self, part: Part) -> Result<Self> {
        let mut parts = self.parts.clone();
        parts.push(part);
        Self::new(parts)
    }

    /// The parts, in order (indices are what distances report).
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }

    /// Number of parts.
    pub fn len(&self) -> usize {
        self.parts.len()
    }

    /// Always false: a geometry has a part at least.
    pub fn is_empty(&self) -> bool {
        false
    }
}
