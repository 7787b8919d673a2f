//! The built-in arms, by name: `puma560` (the thesis's, closed forms) and
//! one TOML data file per arm in `crates/armduet-core/data/arms/` (compiled
//! in: nothing is read at run time). Adding an arm is adding a file there;
//! the build script lists the folder.
//!
//! A data file gives the chain URDF-style, one `[[joint]]` per revolute
//! joint (origin `xyz` m and `rpy` rad in the previous link's frame, `axis`),
//! or as `[opw]` parameters; per joint its range, velocity, acceleration and
//! jerk bounds (deg, deg/s, ...), peak torque (N m), reflected rotor inertia
//! (`armature`, kg m^2) and the link's mass properties in its frame
//! (`mass`, `com`, `inertia` = [ixx, iyy, izz, ixy, ixz, iyz] or a
//! `cylinder`), optionally a collision `capsule`; and `sources` for every
//! number. Every file is checked by the tests.

use std::sync::Arc;

use nalgebra::{Matrix3, Vector3};
use serde::Deserialize;

use crate::chain::{JointSpec, SerialChain};
use crate::dynamics::{Drive, LinkInertia};
use crate::error::{Error, Result};
use crate::limits::{JointRanges, Joints, SmoothnessBounds, TorqueEnvelope};
use crate::opw::OpwParameters;
use crate::pose::{rotation_from_euler, Pose};
use crate::puma560::Puma560;
use crate::robot::Arm;
use crate::serial::{ArmInfo, Capsule, SerialArm};

include!(concat!(env!("OUT_DIR"), "/arm_data.rs"));

/// Names of the built-in arms, `puma560` first.
pub fn names() -> Vec<&'static str> {
    std::iter::once("puma560").chain(ARM_DATA.iter().map(|(n, _)| *n)).collect()
}

/// The data file text of a built-in arm (None for `puma560`, which is code).
pub fn data_file(name: &str) -> Option<&'static str> {
    ARM_DATA.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// A built-in arm by name.
///
/// # Errors
/// [`Error::Model`] for an unknown name (the message lists the known ones).
pub fn arm(name: &str) -> Result<Arc<dyn Arm>> {
    if name == "puma560" {
        return Ok(Arc::new(Puma560::new()));
    }
    Ok(Arc::new(serial_arm(name)?))
}

/// A built-in arm other than the PUMA, as a [`SerialArm`] (the PUMA as its general chain).
///
/// # Errors
/// As [`arm`].
pub fn serial_arm(name: &str) -> Result<SerialArm> {
    if name == "puma560" {
        return Ok(puma_as_serial());
    }
    match data_file(name) {
        Some(text) => arm_from_toml(text, name),
        None => Err(Error::Model {
            source_name: "registry".into(),
            element: format!("model {name:?}"),
            detail: format!("is not built in; known models: {}", names().join(", ")),
        }),
    }
}

/// The thesis's PUMA 560 as a general chain with the same data (its IK
/// then comes from the OPW-family solver; used to check the closed forms).
pub fn puma_as_serial() -> SerialArm {
    let p = Puma560::new();
    let mut arm =
        SerialArm::new("PUMA 560", p.model().chain.to_chain(), p.model().links, p.model().drives, p.ranges, p.envelope)
            .expect("the PUMA's data are valid");
    arm.info.key = "puma560".into();
    arm
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Cylinder {
    radius: f64,
    length: f64,
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct CapsuleEntry {
    a: [f64; 3],
    b: [f64; 3],
    radius: f64,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct JointEntry {
    name: String,
    link: String,
    xyz: Option<[f64; 3]>,
    rpy: Option<[f64; 3]>,
    axis: Option<[f64; 3]>,
    range_deg: [f64; 2],
    velocity_deg: f64,
    acceleration_deg: f64,
    jerk_deg: f64,
    torque: f64,
    #[serde(default)]
    armature: f64,
    mass: f64,
    #[serde(default)]
    com: [f64; 3],
    inertia: Option<[f64; 6]>,
    cylinder: Option<Cylinder>,
    capsule: Option<CapsuleEntry>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct OpwEntry {
    a1: f64,
    a2: f64,
    b: f64,
    c1: f64,
    c2: f64,
    c3: f64,
    c4: f64,
    offsets_deg: [f64; 6],
    sign_corrections: [i8; 6],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Origin {
    #[serde(default)]
    xyz: [f64; 3],
    #[serde(default)]
    rpy: [f64; 3],
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct ArmFile {
    name: String,
    title: String,
    sources: Vec<String>,
    #[serde(default)]
    notes: Vec<String>,
    #[serde(default)]
    inertia_estimated: bool,
    base_link: String,
    tip_link: String,
    tip: Option<Origin>,
    opw: Option<OpwEntry>,
    #[serde(default)]
    base_capsules: Vec<CapsuleEntry>,
    joint: Vec<JointEntry>,
}

fn pose(xyz: [f64; 3], rpy: [f64; 3]) -> Pose {
    Pose { position: Vector3::from(xyz), rotation: rotation_from_euler(Vector3::from(rpy)) }
}

/// An arm from the text of a data file (the format of the module
/// documentation); `source` names it in errors.
///
/// # Errors
/// [`Error::Model`] naming the key.
pub fn arm_from_toml(text: &str, source: &str) -> Result<SerialArm> {
    let err = |element: String, detail: String| Error::Model { source_name: source.to_string(), element, detail };
    let f: ArmFile = toml::from_str(text).map_err(|e| err("TOML".into(), e.to_string()))?;
    if f.joint.len() != 6 {
        return Err(err("[[joint]]".into(), format!("{} joints given; exactly six are required", f.joint.len())));
    }
    let chain = match &f.opw {
        Some(o) => {
            if let Some(j) = f.joint.iter().find(|j| j.xyz.is_some() || j.rpy.is_some() || j.axis.is_some()) {
                return Err(err(
                    format!("joint {:?}", j.name),
                    "gives xyz/rpy/axis although [opw] defines the chain".into(),
                ));
            }
            let p = OpwParameters {
                a1: o.a1,
                a2: o.a2,
                b: o.b,
                c1: o.c1,
                c2: o.c2,
                c3: o.c3,
                c4: o.c4,
                offsets: o.offsets_deg.map(f64::to_radians),
                sign_corrections: o.sign_corrections,
            };
            let c = p.chain().map_err(|e| err("[opw]".into(), e.to_string()))?;
            let tip = f.tip.as_ref().map_or(Pose::identity(), |t| pose(t.xyz, t.rpy));
            SerialChain::assemble(*c.joints(), *c.offsets(), *c.link_in_body(), c.tip().compose(&tip))
        }
        None => {
            let mut specs = Vec::with_capacity(6);
            for j in &f.joint {
                let (Some(xyz), Some(axis)) = (j.xyz, j.axis) else {
                    return Err(err(format!("joint {:?}", j.name), "needs xyz and axis (or an [opw] table)".into()));
                };
                specs.push(JointSpec {
                    origin: pose(xyz, j.rpy.unwrap_or([0.0; 3])),
                    axis: Vector3::from(axis),
                    offset: 0.0,
                    link_frame: Pose::identity(),
                });
            }
            let specs: [JointSpec; 6] = specs.try_into().expect("six joints");
            let tip = f.tip.as_ref().map_or(Pose::identity(), |t| pose(t.xyz, t.rpy));
            SerialChain::new(&specs, tip).map_err(|e| err("[[joint]]".into(), e.to_string()))?
        }
    };
    let mut links = [LinkInertia::zero(); 6];
    let mut drives =
        [Drive { motor_inertia: 0.0, gear_ratio: 1.0, viscous: 0.0, coulomb_positive: 0.0, coulomb_negative: 0.0 }; 6];
    let mut capsules = Vec::new();
    for (i, j) in f.joint.iter().enumerate() {
        let inertia = match (&j.inertia, &j.cylinder) {
            (Some(v), None) => Matrix3::new(v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2]),
            (None, Some(c)) => {
                // A solid cylinder along its z axis (the formula of ur_description's
                // `cylinder_inertial` macro), turned by rpy, centred at xyz.
                let t = j.mass * (3.0 * c.radius * c.radius + c.length * c.length) / 12.0;
                let local = Matrix3::from_diagonal(&Vector3::new(t, t, 0.5 * j.mass * c.radius * c.radius));
                let r = rotation_from_euler(Vector3::from(c.rpy));
                if j.com != [0.0; 3] {
                    return Err(err(format!("joint {:?}", j.name), "give com or cylinder.xyz, not both".into()));
                }
                links[i].com = Vector3::from(c.xyz);
                r * local * r.transpose()
            }
            _ => return Err(err(format!("joint {:?}", j.name), "needs exactly one of inertia or cylinder".into())),
        };
        links[i].mass = j.mass;
        if j.cylinder.is_none() {
            links[i].com = Vector3::from(j.com);
        }
        links[i].inertia = inertia;
        links[i]
            .validate(&format!("joint {:?} link", j.name))
            .map_err(|e| err(format!("link {:?}", j.link), e.to_string()))?;
        if !(j.armature >= 0.0 && j.armature.is_finite()) {
            return Err(err(
                format!("joint {:?}.armature", j.name),
                format!("must be >= 0 kg m^2, got {}", j.armature),
            ));
        }
        // The reflected rotor inertia G^2 J_m, with G = 1 standing for the gearbox.
        drives[i].motor_inertia = j.armature;
        if let Some(c) = &j.capsule {
            capsules.push(Capsule { link: i + 1, a: Vector3::from(c.a), b: Vector3::from(c.b), radius: c.radius });
        }
    }
    for c in &f.base_capsules {
        capsules.push(Capsule { link: 0, a: Vector3::from(c.a), b: Vector3::from(c.b), radius: c.radius });
    }
    let deg = |g: &dyn Fn(&JointEntry) -> f64| Joints::from_iterator(f.joint.iter().map(|j| g(j).to_radians()));
    let ranges = JointRanges::from_degrees(
        std::array::from_fn(|i| f.joint[i].range_deg[0]),
        std::array::from_fn(|i| f.joint[i].range_deg[1]),
    )
    .map_err(|e| err("range_deg".into(), e.to_string()))?;
    let velocity = deg(&|j| j.velocity_deg);
    let smooth = SmoothnessBounds { velocity, acceleration: deg(&|j| j.acceleration_deg), jerk: deg(&|j| j.jerk_deg) };
    smooth.validate().map_err(|e| err("velocity/acceleration/jerk".into(), e.to_string()))?;
    let peak = Joints::from_iterator(f.joint.iter().map(|j| j.torque));
    // Flat peak torque up to the rated speed, falling to zero at twice it:
    // stall 2 tau_peak, no-load speed 2 VB (the data give no drive curves).
    let envelope = TorqueEnvelope { peak, stall: peak * 2.0, no_load_speed: velocity * 2.0 };
    let mut arm = SerialArm::new(f.title.clone(), chain, links, drives, ranges, envelope)
        .map_err(|e| err("arm".into(), e.to_string()))?
        .with_smoothness(smooth);
    let mut link_names = vec![f.base_link.clone()];
    link_names.extend(f.joint.iter().map(|j| j.link.clone()));
    arm.info = ArmInfo {
        key: f.name.clone(),
        sources: f.sources.clone(),
        notes: f.notes.clone(),
        joint_names: f.joint.iter().map(|j| j.name.clone()).collect(),
        link_names,
        missing_inertials: Vec::new(),
        capsules,
        inertia_estimated: f.inertia_estimated,
        tip_link: f.tip_link.clone(),
    };
    Ok(arm)
}
