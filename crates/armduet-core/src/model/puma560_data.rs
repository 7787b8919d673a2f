//! The PUMA 560's published inertial, drive and torque-envelope data (the
//! geometry is in [`crate::puma560`]).

use nalgebra::{Matrix3, Vector3};

use crate::dynamics::{Drive, LinkInertia};
use crate::limits::{Joints, TorqueEnvelope};

/// Link inertial parameters in this model's link frames.
///
/// Source: P. Corke and B. Armstrong-Helouvry, "A search for consensus among
/// model parameters reported for the PUMA 560 robot", ICRA 1994 (CAH94),
/// which builds on B. Armstrong, O. Khatib and J. Burdick, "The explicit
/// dynamic model and inertial parameters of the PUMA 560 arm", ICRA 1986.
/// CAH94 states them in frames whose DH twists are the negatives of the
/// thesis's; re-expressed here: links 1, 3, 4, 5 have x and y negated, link
/// 2's centre is shifted along z by the shoulder offset, link 6's x and y are
/// negated and its centre moved by d6 (the thesis's hand frame lies d6 beyond
/// CAH94's frame 6). Products of inertia are zero in the source.
///
/// Known flaws of the published set, kept as published: link 1's mass is 0
/// (only its inertia about the joint-1 axis, 0.35 kg m^2, acts), and link 3's
/// inertia violates the triangle inequality (0.066 + 0.0125 < 0.086).
pub fn cah94_links() -> [LinkInertia; 6] {
    let l = |mass: f64, com: [f64; 3], diag: [f64; 3]| LinkInertia {
        mass,
        com: Vector3::from(com),
        inertia: Matrix3::from_diagonal(&Vector3::from(diag)),
    };
    [
        l(0.0, [0.0, 0.0, 0.0], [0.0, 0.35, 0.0]),
        l(17.4, [-0.3638, 0.006, 0.0790], [0.13, 0.524, 0.539]),
        l(4.8, [0.0203, 0.0141, 0.070], [0.066, 0.086, 0.0125]),
        l(0.82, [0.0, -0.019, 0.0], [1.8e-3, 1.3e-3, 1.8e-3]),
        l(0.34, [0.0, 0.0, 0.0], [0.3e-3, 0.4e-3, 0.3e-3]),
        l(0.09, [0.0, 0.0, -0.0265], [0.15e-3, 0.15e-3, 0.04e-3]),
    ]
}

/// Drive parameters.
///
/// Source: CAH94 (as carried by Robotics Toolbox for Python,
/// `models/DH/Puma560.py`): gear ratios G, rotor inertias J_m (motor side,
/// kg m^2), viscous friction B and Coulomb friction Tc (motor side). They are
/// reflected here to the joint side: viscous B G^2, Coulomb Tc |G|.
pub fn cah94_drives() -> [Drive; 6] {
    // (G, Jm, B, Tc+, Tc-) motor side.
    let data = [
        (-62.6111, 200e-6, 1.48e-3, 0.395, 0.435),
        (107.815, 200e-6, 0.817e-3, 0.126, 0.071),
        (-53.7063, 200e-6, 1.38e-3, 0.132, 0.105),
        (76.0364, 33e-6, 71.2e-6, 11.2e-3, 16.9e-3),
        (71.923, 33e-6, 82.6e-6, 9.26e-3, 14.5e-3),
        (76.686, 33e-6, 36.7e-6, 3.96e-3, 10.5e-3),
    ];
    data.map(|(g, jm, b, tcp, tcn): (f64, f64, f64, f64, f64)| Drive {
        motor_inertia: jm,
        gear_ratio: g,
        viscous: b * g * g,
        coulomb_positive: tcp * g.abs(),
        coulomb_negative: tcn * g.abs(),
    })
}

/// The default torque envelope.
///
/// Peak torques tau_I: Armstrong, Khatib and Burdick 1986, Table 7
/// (97.6, 186.4, 89.4, 24.2, 20.1, 21.3 N m). No-load speeds at the joint:
/// P. Corke, *Visual Control of Robots*, 1996, Table 2.21, the speed at
/// which the amplifier voltage saturates (1.92, 1.51, 2.40, 5.34, 5.09,
/// 5.74 rad/s). The stall torque is not published; the default takes
/// tau_0 = tau_I, the least capable drive consistent with both numbers, so
/// that the driving torque falls linearly from tau_I at rest to zero at the
/// no-load speed. With it, joint 2 cannot drive beyond 86.6 deg/s, below the
/// thesis's 95 deg/s velocity bound: torque bounds, when on, are the tighter.
pub fn default_envelope() -> TorqueEnvelope {
    let peak = Joints::from([97.6, 186.4, 89.4, 24.2, 20.1, 21.3]);
    TorqueEnvelope { peak, stall: peak, no_load_speed: Joints::from([1.92, 1.51, 2.40, 5.34, 5.09, 5.74]) }
}
