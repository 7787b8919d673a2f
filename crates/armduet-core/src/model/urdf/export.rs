//! The other direction: an arm written out as URDF text, in the canonical
//! form [`super::arm_from_urdf`] reads back as the same arm.

use nalgebra::Vector3;

use crate::pose::Pose;

fn fmt3(v: &Vector3<f64>) -> String {
    format!("{:.17e} {:.17e} {:.17e}", v.x, v.y, v.z)
}

/// The arm as URDF text: its chain in canonical form (every joint about the
/// z axis of its frame, link frames = body frames), the links' mass
/// properties in those frames, the hand as a fixed `tool0`. Rotor inertia
/// is not part of URDF (a reader adds it as armature). Read back with
/// [`super::arm_from_urdf`] or by another library, it is the same arm.
pub fn to_urdf(arm: &dyn crate::robot::Arm, robot_name: &str) -> String {
    let m = arm.chain_model();
    let c = m.chain();
    let r = arm.joint_ranges();
    let env = arm.torque_envelope();
    let rpy = |p: &Pose| fmt3(&crate::pose::euler_from_rotation(&p.rotation));
    let mut out = format!("<?xml version=\"1.0\"?>\n<robot name=\"{robot_name}\">\n  <link name=\"base_link\"/>\n");
    for i in 0..6 {
        let l = m.link_in_body_frame(i);
        let t = &l.inertia;
        out += &format!(
            "  <link name=\"link_{n}\">\n    <inertial>\n      <origin xyz=\"{com}\" rpy=\"0 0 0\"/>\n      <mass value=\"{mass:.17e}\"/>\n      <inertia ixx=\"{:.17e}\" ixy=\"{:.17e}\" ixz=\"{:.17e}\" iyy=\"{:.17e}\" iyz=\"{:.17e}\" izz=\"{:.17e}\"/>\n    </inertial>\n  </link>\n",
            t[(0, 0)], t[(0, 1)], t[(0, 2)], t[(1, 1)], t[(1, 2)], t[(2, 2)],
            n = i + 1, com = fmt3(&l.com), mass = l.mass
        );
        let parent = if i == 0 { "base_link".to_string() } else { format!("link_{i}") };
        let x = &c.joints()[i];
        // A nonzero offset becomes a fixed turn about z before the joint.
        let (s, co) = c.offsets()[i].sin_cos();
        let mut origin = *x;
        crate::chain::turn_z(&mut origin.rotation, s, co);
        out += &format!(
            "  <joint name=\"joint_{n}\" type=\"revolute\">\n    <parent link=\"{parent}\"/>\n    <child link=\"link_{n}\"/>\n    <origin xyz=\"{xyz}\" rpy=\"{rpy}\"/>\n    <axis xyz=\"0 0 1\"/>\n    <limit lower=\"{lo:.17e}\" upper=\"{hi:.17e}\" effort=\"{eff:.17e}\" velocity=\"{vel:.17e}\"/>\n  </joint>\n",
            n = i + 1, xyz = fmt3(&origin.position), rpy = rpy(&origin), lo = r.min[i], hi = r.max[i], eff = env.peak[i],
            vel = env.no_load_speed[i]
        );
    }
    out += &format!(
        "  <link name=\"tool0\"/>\n  <joint name=\"tool0_fixed\" type=\"fixed\">\n    <parent link=\"link_6\"/>\n    <child link=\"tool0\"/>\n    <origin xyz=\"{}\" rpy=\"{}\"/>\n  </joint>\n</robot>\n",
        fmt3(&c.tip().position),
        rpy(c.tip())
    );
    out
}
