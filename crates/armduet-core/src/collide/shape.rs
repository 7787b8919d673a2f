//! Solid shapes in the world frame for whole-arm collision checking: spheres,
//! capsules (a segment swept by a ball), boxes and half-spaces.
//!
//! Every shape is validated once, at construction: coordinates finite and
//! within [`super::MAX_COORDINATE`], radii and half extents non-negative, a
//! box's rotation orthonormal, a half-space's normal non-zero (it is stored
//! normalised). The distance functions of [`super::separation`] then run
//! without checks, and no NaN can come out of them.

use nalgebra::Vector3;

use super::{check_length, check_point};
use crate::error::{Error, Result};
use crate::pose::{check_rotation, Pose};

type V3 = Vector3<f64>;

/// A ball: centre (m, world) and radius (m, >= 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sphere {
    pub(crate) centre: V3,
    pub(crate) radius: f64,
}

impl Sphere {
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::InvalidParameter`] for a coordinate
    /// that is not finite or too large, or a negative radius.
    pub fn new(centre: V3, radius: f64) -> Result<Self> {
        check_point("centre", &centre)?;
        check_length("radius", radius, false, "m")?;
        Ok(Self { centre, radius })
    }

    /// Centre (m).
    pub fn centre(&self) -> V3 {
        self.centre
    }

    /// Radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The same ball as a capsule of zero length (every distance function
    /// treats a sphere this way).
    pub fn as_capsule(&self) -> Capsule {
        Capsule { a: self.centre, b: self.centre, radius: self.radius }
    }
}

/// The points within `radius` (m, >= 0) of the segment `a`-`b` (m, world).
/// a = b is a sphere.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Capsule {
    pub(crate) a: V3,
    pub(crate) b: V3,
    pub(crate) radius: f64,
}

impl Capsule {
    /// # Errors
    /// As [`Sphere::new`].
    pub fn new(a: V3, b: V3, radius: f64) -> Result<Self> {
        check_point("a", &a)?;
        check_point("b", &b)?;
        check_length("radius", radius, false, "m")?;
        Ok(Self { a, b, radius })
    }

    /// First end of the axis (m).
    pub fn a(&self) -> V3 {
        self.a
    }

    /// Second end of the axis (m).
    pub fn b(&self) -> V3 {
        self.b
    }

    /// Radius (m).
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// Midpoint of the axis (m).
    #[inline]
    pub fn centre(&self) -> V3 {
        (self.a + self.b) * 0.5
    }

    /// Radius of the smallest ball about [`Capsule::centre`] that contains
    /// the capsule: half the axis length plus the radius (m).
    #[inline]
    pub fn bounding_radius(&self) -> f64 {
        0.5 * (self.b - self.a).norm() + self.radius
    }
}

/// A box: its pose (m, world; the box's axes are the rotation's columns)
/// and half extents along those axes (m, >= 0). Named `Cuboid` so that it
/// does not shadow Rust's `Box`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cuboid {
    pub(crate) pose: Pose,
    pub(crate) half_extents: V3,
}

impl Cuboid {
    /// # Errors
    /// [`Error::NotARotation`] for a rotation that is not orthonormal to
    /// 1e-9, [`Error::NonFinite`] or [`Error::InvalidParameter`] for a
    /// coordinate or half extent that is not finite, too large or negative.
    pub fn new(pose: Pose, half_extents: V3) -> Result<Self> {
        check_point("position", &pose.position)?;
        for (i, v) in pose.rotation.iter().enumerate() {
            if !v.is_finite() {
                return Err(Error::NonFinite { name: "rotation", index: i, value: *v });
            }
        }
        check_rotation("rotation", &pose.rotation)?;
        for (i, name) in ["half_extents[0]", "half_extents[1]", "half_extents[2]"].into_iter().enumerate() {
            check_length(name, half_extents[i], false, "m")?;
        }
        Ok(Self { pose, half_extents })
    }

    /// An axis-aligned box from its centre and half extents (m).
    ///
    /// # Errors
    /// As [`Cuboid::new`].
    pub fn axis_aligned(centre: V3, half_extents: V3) -> Result<Self> {
        Self::new(Pose { position: centre, rotation: nalgebra::Matrix3::identity() }, half_extents)
    }

    /// Pose of the box (its centre and axes).
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// Half extents along the box's axes (m).
    pub fn half_extents(&self) -> V3 {
        self.half_extents
    }
}

/// The solid half-space {x : normal . x <= offset}: the floor is
/// normal = (0, 0, 1), offset = floor height. The normal is stored as a unit
/// vector and points out of the solid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HalfSpace {
    pub(crate) normal: V3,
    pub(crate) offset: f64,
}

impl HalfSpace {
    /// The half-space below the plane normal . x = offset (m); `normal` need
    /// not be unit (it is normalised, and `offset` is taken for the given
    /// normal, so (0, 0, 2) with offset 1 is the plane z = 0.5).
    ///
    /// # Errors
    /// [`Error::NonFinite`] or [`Error::InvalidParameter`] for a non-finite
    /// or too large value, or a normal shorter than 1e-9.
    pub fn new(normal: V3, offset: f64) -> Result<Self> {
        check_point("normal", &normal)?;
        if !offset.is_finite() {
            return Err(Error::NonFinite { name: "offset", index: 0, value: offset });
        }
        let n = normal.norm();
        if n < 1e-9 {
            return Err(Error::InvalidParameter {
                name: "normal".into(),
                detail: format!("has length {n:e}; a half-space needs a non-zero normal"),
            });
        }
        let offset = offset / n;
        if offset.abs() > super::MAX_COORDINATE {
            return Err(Error::InvalidParameter {
                name: "offset".into(),
                detail: format!(
                    "the plane lies {offset:e} m from the origin, beyond the supported {:e} m",
                    super::MAX_COORDINATE
                ),
            });
        }
        Ok(Self { normal: normal / n, offset })
    }

    /// Unit outward normal.
    pub fn normal(&self) -> V3 {
        self.normal
    }

    /// Offset of the boundary plane along the normal (m).
    pub fn offset(&self) -> f64 {
        self.offset
    }
}

/// A fixed obstacle of the workcell, in the world frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A ball.
    Sphere(Sphere),
    /// A capsule.
    Capsule(Capsule),
    /// A box.
    Box(Cuboid),
    /// A half-space (the floor, a wall).
    HalfSpace(HalfSpace),
}

impl Shape {
    /// A ball about `centre` (m) that contains the shape, or None for a
    /// half-space (unbounded).
    pub fn bounding_ball(&self) -> Option<(V3, f64)> {
        match self {
            Shape::Sphere(s) => Some((s.centre, s.radius)),
            Shape::Capsule(c) => Some((c.centre(), c.bounding_radius())),
            Shape::Box(b) => Some((b.pose.position, b.half_extents.norm())),
            Shape::HalfSpace(_) => None,
        }
    }

    /// "sphere", "capsule", "box" or "half_space".
    pub fn kind(&self) -> &'static str {
        match self {
            Shape::Sphere(_) => "sphere",
            Shape::Capsule(_) => "capsule",
            Shape::Box(_) => "box",
            Shape::HalfSpace(_) => "half_space",
        }
    }
}
