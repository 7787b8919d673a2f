//! Six-revolute arms from URDF (the ROS Unified Robot Description Format),
//! read with the `roxmltree` XML parser.
//!
//! Between `base_link` and `tip_link` there must be exactly six revolute (or
//! continuous) joints; fixed joints are folded into the next joint's origin
//! and their links' inertials into the moving link they hang on (links
//! fixed to the base are part of the base). Visual and collision elements
//! (meshes, `package://` URIs) are not read; xacro must be expanded first.
//! A continuous joint gets the range [-2 pi, 2 pi]. Lengths are m, angles
//! rad, URDF's roll-pitch-yaw is R = Rz(yaw) Ry(pitch) Rx(roll), the
//! thesis's eq. (2.2).

use std::collections::HashMap;

use nalgebra::{Matrix3, Vector3};

use crate::chain::{JointSpec, SerialChain};
use crate::dynamics::{Drive, LinkInertia};
use crate::error::{Error, Result};
use crate::limits::{JointRanges, Joints, TorqueEnvelope};
use crate::pose::{rotation_from_euler, Pose};
use crate::serial::{ArmInfo, SerialArm};

mod export;
pub use export::to_urdf;

/// Torque bound (N m) recorded when a description gives no effort limit: the
/// envelope then never binds, and the arm's notes say so.
pub const NO_EFFORT_LIMIT: f64 = 1e9;

/// One link's mass properties in its own frame, or None when not given.
pub(crate) type Inertial = Option<LinkInertia>;

/// A joint as a description gives it (URDF or a registry file).
#[derive(Debug, Clone)]
pub(crate) struct RawJoint {
    pub(crate) name: String,
    pub(crate) kind: String,
    pub(crate) parent: String,
    pub(crate) child: String,
    pub(crate) origin: Pose,
    pub(crate) axis: Vector3<f64>,
    pub(crate) lower: Option<f64>,
    pub(crate) upper: Option<f64>,
    pub(crate) effort: Option<f64>,
    pub(crate) velocity: Option<f64>,
}

fn model_error(source: &str, element: impl Into<String>, detail: impl Into<String>) -> Error {
    Error::Model { source_name: source.to_string(), element: element.into(), detail: detail.into() }
}

fn numbers(source: &str, element: &str, text: Option<&str>, n: usize, default: &[f64]) -> Result<Vec<f64>> {
    let Some(t) = text else { return Ok(default.to_vec()) };
    let v: std::result::Result<Vec<f64>, _> = t.split_whitespace().map(str::parse::<f64>).collect();
    match v {
        Ok(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(model_error(source, element, format!("expected {n} finite numbers, got {t:?}"))),
    }
}

fn origin_of(source: &str, element: &str, node: Option<roxmltree::Node<'_, '_>>) -> Result<Pose> {
    let Some(o) = node else { return Ok(Pose::identity()) };
    let xyz = numbers(source, &format!("{element} <origin xyz>"), o.attribute("xyz"), 3, &[0.0; 3])?;
    let rpy = numbers(source, &format!("{element} <origin rpy>"), o.attribute("rpy"), 3, &[0.0; 3])?;
    Ok(Pose {
        position: Vector3::new(xyz[0], xyz[1], xyz[2]),
        rotation: rotation_from_euler(Vector3::new(rpy[0], rpy[1], rpy[2])),
    })
}

fn child<'a, 'i>(node: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    node.children().find(|c| c.has_tag_name(name))
}

fn attr_number(source: &str, element: &str, node: Option<roxmltree::Node<'_, '_>>, key: &str) -> Result<Option<f64>> {
    match node.and_then(|n| n.attribute(key)) {
        None => Ok(None),
        Some(t) => match t.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(Some(v)),
            _ => Err(model_error(source, format!("{element} {key}"), format!("is not a finite number: {t:?}"))),
        },
    }
}

/// A parsed URDF: robot name, links' inertials by name, link names in file order, joints.
type Parsed = (String, HashMap<String, Inertial>, Vec<String>, Vec<RawJoint>);

/// Parses URDF text; `source` names it in errors.
fn parse(text: &str, source: &str) -> Result<Parsed> {
    let doc = roxmltree::Document::parse(text).map_err(|e| model_error(source, "XML", format!("malformed: {e}")))?;
    let root = doc.root_element();
    if !root.has_tag_name("robot") {
        return Err(model_error(source, format!("<{}>", root.tag_name().name()), "the root element must be <robot>"));
    }
    let name = root.attribute("name").unwrap_or("robot").to_string();
    let mut links = HashMap::new();
    let mut order = Vec::new();
    for l in root.children().filter(|c| c.has_tag_name("link")) {
        let lname = l.attribute("name").ok_or_else(|| model_error(source, "<link>", "has no name"))?.to_string();
        let element = format!("link {lname:?}");
        let inertial = match child(l, "inertial") {
            None => None,
            Some(i) => {
                let frame = origin_of(source, &format!("{element} <inertial>"), child(i, "origin"))?;
                let mass = attr_number(source, &format!("{element} <mass>"), child(i, "mass"), "value")?
                    .ok_or_else(|| model_error(source, format!("{element} <inertial>"), "has no <mass value>"))?;
                let inertia = child(i, "inertia");
                let get = |k: &str| -> Result<f64> {
                    Ok(attr_number(source, &format!("{element} <inertia>"), inertia, k)?.unwrap_or(0.0))
                };
                let (ixx, iyy, izz, ixy, ixz, iyz) =
                    (get("ixx")?, get("iyy")?, get("izz")?, get("ixy")?, get("ixz")?, get("iyz")?);
                let local = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
                let r = frame.rotation;
                let link = LinkInertia { mass, com: frame.position, inertia: r * local * r.transpose() };
                link.validate(&element)?;
                Some(link)
            }
        };
        if links.insert(lname.clone(), inertial).is_some() {
            return Err(model_error(source, element, "is defined twice"));
        }
        order.push(lname);
    }
    let mut joints = Vec::new();
    for j in root.children().filter(|c| c.has_tag_name("joint")) {
        let jname = j.attribute("name").ok_or_else(|| model_error(source, "<joint>", "has no name"))?.to_string();
        let element = format!("joint {jname:?}");
        let kind = j.attribute("type").ok_or_else(|| model_error(source, &element, "has no type"))?.to_string();
        let link_of = |tag: &str| -> Result<String> {
            child(j, tag)
                .and_then(|n| n.attribute("link"))
                .map(str::to_string)
                .ok_or_else(|| model_error(source, &element, format!("has no <{tag} link>")))
        };
        let (parent, childl) = (link_of("parent")?, link_of("child")?);
        for l in [&parent, &childl] {
            if !links.contains_key(l) {
                return Err(model_error(source, &element, format!("names link {l:?}, which is not defined")));
            }
        }
        let axis = numbers(
            source,
            &format!("{element} <axis xyz>"),
            child(j, "axis").and_then(|a| a.attribute("xyz")),
            3,
            &[1.0, 0.0, 0.0],
        )?;
        let limit = child(j, "limit");
        joints.push(RawJoint {
            name: jname,
            kind,
            parent,
            child: childl,
            origin: origin_of(source, &element, child(j, "origin"))?,
            axis: Vector3::new(axis[0], axis[1], axis[2]),
            lower: attr_number(source, &format!("{element} <limit>"), limit, "lower")?,
            upper: attr_number(source, &format!("{element} <limit>"), limit, "upper")?,
            effort: attr_number(source, &format!("{element} <limit>"), limit, "effort")?,
            velocity: attr_number(source, &format!("{element} <limit>"), limit, "velocity")?,
        });
    }
    Ok((name, links, order, joints))
}

/// An arm from URDF text between `base_link` (default: the root link) and
/// `tip_link` (default: the end of the single chain below the base).
///
/// # Errors
/// [`Error::Model`] naming the element: malformed XML, unknown links, a
/// branching chain without `tip_link`, not exactly six revolute joints on
/// the path, a prismatic or floating joint on it, a revolute joint without
/// limits, a zero axis.
pub fn arm_from_urdf(text: &str, source: &str, base_link: Option<&str>, tip_link: Option<&str>) -> Result<SerialArm> {
    let (name, links, order, joints) = parse(text, source)?;
    let by_child: HashMap<&str, &RawJoint> = joints.iter().map(|j| (j.child.as_str(), j)).collect();
    let base = match base_link {
        Some(b) => {
            if !links.contains_key(b) {
                return Err(model_error(
                    source,
                    format!("base_link {b:?}"),
                    format!("no such link; links are {order:?}"),
                ));
            }
            b.to_string()
        }
        None => order
            .iter()
            .find(|l| !by_child.contains_key(l.as_str()))
            .cloned()
            .ok_or_else(|| model_error(source, "<robot>", "every link is some joint's child: no root link"))?,
    };
    let tip = match tip_link {
        Some(t) => {
            if !links.contains_key(t) {
                return Err(model_error(
                    source,
                    format!("tip_link {t:?}"),
                    format!("no such link; links are {order:?}"),
                ));
            }
            t.to_string()
        }
        None => {
            let mut at = base.clone();
            loop {
                let below: Vec<&RawJoint> = joints.iter().filter(|j| j.parent == at).collect();
                match below.len() {
                    0 => break at,
                    1 => at = below[0].child.clone(),
                    _ => {
                        return Err(model_error(
                            source,
                            format!("link {at:?}"),
                            format!(
                                "has several child joints ({}): give tip_link",
                                below.iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(", ")
                            ),
                        ))
                    }
                }
            }
        }
    };
    // The path from tip up to base.
    let mut path: Vec<&RawJoint> = Vec::new();
    let mut at = tip.as_str();
    while at != base {
        let j = by_child.get(at).ok_or_else(|| {
            model_error(source, format!("tip_link {tip:?}"), format!("is not below base_link {base:?}"))
        })?;
        path.push(j);
        at = j.parent.as_str();
    }
    path.reverse();
    for j in &path {
        if !matches!(j.kind.as_str(), "revolute" | "continuous" | "fixed") {
            return Err(model_error(
                source,
                format!("joint {:?}", j.name),
                format!("is {}; only revolute, continuous and fixed joints are supported between base and tip", j.kind),
            ));
        }
    }
    let moving: Vec<&&RawJoint> = path.iter().filter(|j| j.kind != "fixed").collect();
    if moving.len() != 6 {
        return Err(model_error(
            source,
            format!("chain {base:?} -> {tip:?}"),
            format!(
                "has {} revolute joints ({}); exactly six are required",
                moving.len(),
                moving.iter().map(|j| j.name.as_str()).collect::<Vec<_>>().join(", ")
            ),
        ));
    }
    build(source, &name, &links, &joints, &path, &base, &tip)
}

/// Builds the arm from a path of joints (base to tip), each link's inertial
/// in its own frame; links fixed to a moving link are merged into it.
pub(crate) fn build(
    source: &str,
    name: &str,
    links: &HashMap<String, Inertial>,
    all_joints: &[RawJoint],
    path: &[&RawJoint],
    base: &str,
    tip: &str,
) -> Result<SerialArm> {
    let mut specs = Vec::with_capacity(6);
    let mut pending = Pose::identity();
    let mut body_links: Vec<Vec<(String, Pose)>> = Vec::new();
    let mut names = Vec::new();
    let mut link_names = vec![base.to_string()];
    let mut ranges = ([0.0; 6], [0.0; 6]);
    let mut effort = [NO_EFFORT_LIMIT; 6];
    let mut velocity = Vec::new();
    let mut notes = Vec::new();
    for j in path {
        if j.kind == "fixed" {
            pending = pending.compose(&j.origin);
            if let Some(last) = body_links.last_mut() {
                last.push((j.child.clone(), pending));
            }
            continue;
        }
        let i = specs.len();
        let element = format!("joint {:?}", j.name);
        let (lo, hi) = if j.kind == "continuous" {
            notes.push(format!("{} is continuous: range taken as [-360, 360] deg", j.name));
            (-std::f64::consts::TAU, std::f64::consts::TAU)
        } else {
            match (j.lower, j.upper) {
                (Some(l), Some(h)) if l < h => (l, h),
                (Some(l), Some(h)) => {
                    return Err(model_error(source, element, format!("<limit> lower {l} is not below upper {h}")))
                }
                _ => return Err(model_error(source, element, "is revolute without <limit lower upper>")),
            }
        };
        ranges.0[i] = lo;
        ranges.1[i] = hi;
        velocity.push(j.velocity.map_or("none".to_string(), |v| format!("{:.1}", v.to_degrees())));
        match j.effort {
            Some(e) if e > 0.0 => effort[i] = e,
            _ => notes.push(format!("{} gives no effort limit: torque bounds are not enforced for it", j.name)),
        }
        specs.push(JointSpec {
            origin: pending.compose(&j.origin),
            axis: j.axis,
            offset: 0.0,
            link_frame: Pose::identity(),
        });
        if j.axis.norm() < 1e-12 {
            return Err(model_error(source, element, "has a zero <axis>"));
        }
        pending = Pose::identity();
        body_links.push(vec![(j.child.clone(), Pose::identity())]);
        names.push(j.name.clone());
        link_names.push(j.child.clone());
    }
    // Links hung on a moving link but off the path (flanges, sensors, a
    // gripper's fingers): rigidly part of it, joints off the chain held at 0.
    let on_path = |l: &str| path.iter().any(|p| p.child == l);
    for group in body_links.iter_mut() {
        let mut frontier: Vec<(String, Pose)> = group.clone();
        while let Some((l, frame)) = frontier.pop() {
            for j in all_joints.iter().filter(|j| j.parent == l) {
                if group.iter().any(|(g, _)| *g == j.child) || on_path(&j.child) {
                    continue;
                }
                if j.kind != "fixed" {
                    notes.push(format!(
                        "{} ({}) is off the chain: held at 0, link {} counted with link {l}",
                        j.name, j.kind, j.child
                    ));
                }
                let f = frame.compose(&j.origin);
                group.push((j.child.clone(), f));
                frontier.push((j.child.clone(), f));
            }
        }
    }
    let mut inertias = [LinkInertia::zero(); 6];
    let mut missing = Vec::new();
    for (i, group) in body_links.iter().enumerate() {
        let mut total = LinkInertia::zero();
        let mut any = false;
        for (l, frame) in group {
            if let Some(Some(li)) = links.get(l) {
                any = true;
                let r = frame.rotation;
                let moved = LinkInertia {
                    mass: li.mass,
                    com: frame.position + r * li.com,
                    inertia: r * li.inertia * r.transpose(),
                };
                total = total.combined(&moved);
            }
        }
        if !any {
            missing.push(link_names[i + 1].clone());
        }
        inertias[i] = total;
    }
    let specs: [JointSpec; 6] =
        specs.try_into().map_err(|_| model_error(source, "chain", "needs six revolute joints"))?;
    let chain = SerialChain::new(&specs, pending).map_err(|e| model_error(source, "chain", e.to_string()))?;
    let ranges = JointRanges { min: Joints::from(ranges.0), max: Joints::from(ranges.1) };
    let peak = Joints::from(effort);
    // No speed dependence is described in URDF: the envelope is flat (see the notes).
    let envelope = TorqueEnvelope { peak, stall: peak * 2.0, no_load_speed: Joints::repeat(1e6) };
    let drives =
        [Drive { motor_inertia: 0.0, gear_ratio: 1.0, viscous: 0.0, coulomb_positive: 0.0, coulomb_negative: 0.0 }; 6];
    let mut arm = SerialArm::new(name, chain, inertias, drives, ranges, envelope)
        .map_err(|e| model_error(source, "arm", e.to_string()))?;
    notes.push("URDF gives no rotor inertia or gear ratio: armature 0".into());
    notes.push(format!(
        "URDF velocity limits (deg/s): {}; URDF has no acceleration or jerk limits: give them to plan",
        velocity.join(", ")
    ));
    arm.info = ArmInfo {
        tip_link: tip.to_string(),
        key: name.to_string(),
        sources: vec![source.to_string()],
        notes,
        joint_names: names,
        link_names,
        missing_inertials: missing,
        capsules: Vec::new(),
        inertia_estimated: false,
    };
    Ok(arm)
}
