//! Shared by the whole-arm tests (`arm_distances.rs`, `arm_swept.rs`,
//! `arm_map.rs`): seeded random geometry, the two-PUMA cell, and true joint
//! motions with their bounds. Each test file uses a part of it.
#![allow(dead_code, unused_imports)]

pub(crate) use std::f64::consts::PI;

pub(crate) use armduet_core::collide::arm::FRAME_COUNT;
pub(crate) use armduet_core::collide::{
    arm_arm_distance, arm_collision_map, arm_obstacle_distance, capsule_box, capsule_capsule, capsule_half_space,
    capsule_sphere, detect_swept_arms, detect_swept_obstacles, path_obstacle_contacts, sphere_sphere, ArmGeometry,
    ArmPath, ArmSamples, ArmTrack, Capsule, Cuboid, HalfSpace, JointBounds, MapTime, Part, PartKind, Shape, Sphere,
    Tool,
};
pub(crate) use armduet_core::dh::DhChain;
pub(crate) use armduet_core::error::Error;
pub(crate) use armduet_core::pose::Pose;
pub(crate) use armduet_core::puma560::thesis_chain;
pub(crate) use nalgebra::{Matrix3, Rotation3, Vector3, Vector6};
pub(crate) use rand::{Rng, SeedableRng};
pub(crate) use rand_chacha::ChaCha8Rng;

pub(crate) type V3 = Vector3<f64>;
pub(crate) type V6 = Vector6<f64>;

pub(crate) fn scale() -> usize {
    std::env::var("ARMDUET_COLLIDE_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(1).max(1)
}

pub(crate) fn motions() -> usize {
    std::env::var("ARMDUET_SWEPT_MOTIONS").ok().and_then(|s| s.parse().ok()).unwrap_or(100).max(1)
}

pub(crate) fn progress(test: &str, case: usize, total: usize) {
    let every = (total / 10).max(1);
    if case > 0 && case % every == 0 && std::env::var("ARMDUET_QUIET").map_or(true, |v| v.is_empty() || v == "0") {
        eprintln!("{test}: {case}/{total} cases");
    }
}

pub(crate) fn unit(rng: &mut ChaCha8Rng) -> V3 {
    loop {
        let v = V3::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        let n = v.norm();
        if n > 0.1 && n <= 1.0 {
            return v / n;
        }
    }
}

pub(crate) fn cube(rng: &mut ChaCha8Rng, half: f64) -> V3 {
    V3::new(rng.random_range(-half..half), rng.random_range(-half..half), rng.random_range(-half..half))
}

pub(crate) fn rotation(rng: &mut ChaCha8Rng) -> Matrix3<f64> {
    Rotation3::from_scaled_axis(unit(rng) * rng.random_range(0.0..PI)).into_inner()
}

pub(crate) fn random_capsule(rng: &mut ChaCha8Rng) -> Capsule {
    let a = cube(rng, 0.5);
    let b = match rng.random_range(0..10) {
        0 => a,                     // a sphere
        1 => a + unit(rng) * 1e-13, // below POINT_LENGTH
        _ => a + unit(rng) * rng.random_range(0.0..0.6),
    };
    Capsule::new(a, b, rng.random_range(0.0..0.15)).unwrap()
}

// ------------------------------------------------------------ arms

pub(crate) struct Cell {
    pub(crate) chain: DhChain,
    pub(crate) geometry: ArmGeometry,
    pub(crate) bases: [Pose; 2],
}

pub(crate) fn yaw(angle: f64, position: V3) -> Pose {
    Pose { position, rotation: Rotation3::from_axis_angle(&V3::z_axis(), angle).into_inner() }
}

/// Two PUMAs facing each other across `gap` m, with a tool on the first.
pub(crate) fn cell(rng: &mut ChaCha8Rng, gap: f64) -> Cell {
    let geometry = ArmGeometry::puma560();
    let geometry = if rng.random_bool(0.5) {
        geometry
            .with_tool(Tool::Capsule { a: V3::new(0.0, 0.0, 0.0), b: V3::new(0.0, 0.0, 0.12), radius: 0.03 })
            .unwrap()
    } else {
        geometry.with_tool(Tool::Sphere { centre: V3::new(0.0, 0.0, 0.05), radius: 0.05 }).unwrap()
    };
    let wobble = rng.random_range(-0.3..0.3);
    Cell {
        chain: thesis_chain(),
        geometry,
        bases: [
            yaw(wobble, V3::zeros()),
            yaw(PI + rng.random_range(-0.3..0.3), V3::new(gap, rng.random_range(-0.2..0.2), 0.0)),
        ],
    }
}

pub(crate) fn random_q(rng: &mut ChaCha8Rng) -> V6 {
    V6::from_fn(|i, _| match i {
        0 => rng.random_range(-0.8..0.8),
        1 => rng.random_range(-1.6..0.2),
        2 => rng.random_range(-0.5..2.5),
        _ => rng.random_range(-1.5..1.5),
    })
}

pub(crate) fn posed(cell: &Cell, arm: usize, q: &V6) -> armduet_core::collide::PosedArm {
    cell.geometry.pose(&cell.bases[arm], &cell.chain.frames(q)).unwrap()
}

// ------------------------------------------------------------ motions

/// A true joint motion and the bounds that go with it.
#[derive(Clone, Copy)]
pub(crate) enum TrueMotion {
    /// Linear between set points q_l (the linear-joint convention).
    Linear,
    /// q(t) = q0 + v t + amp sin(w t + phase), joint by joint.
    Smooth { q0: V6, v: V6, amp: V6, w: f64, phase: V6 },
}

pub(crate) struct Motion {
    pub(crate) kind: TrueMotion,
    /// Number of set points.
    pub(crate) n: usize,
    pub(crate) q: Vec<V6>,
    pub(crate) period: f64,
    pub(crate) start: f64,
}

impl Motion {
    pub(crate) fn at(&self, t: f64) -> V6 {
        let n = self.n;
        let s = ((t - self.start) / self.period).clamp(0.0, (n - 1) as f64);
        match self.kind {
            TrueMotion::Linear => {
                let i = (s.floor() as usize).min(n.saturating_sub(2));
                if n == 1 {
                    return self.q[0];
                }
                let f = s - i as f64;
                self.q[i] + (self.q[i + 1] - self.q[i]) * f
            }
            TrueMotion::Smooth { q0, v, amp, w, phase } => {
                let tt = s * self.period;
                V6::from_fn(|i, _| q0[i] + v[i] * tt + amp[i] * (w * tt + phase[i]).sin())
            }
        }
    }

    pub(crate) fn bounds(&self) -> Vec<JointBounds> {
        match self.kind {
            TrueMotion::Linear => self.q.windows(2).map(|w| JointBounds::linear(&w[0], &w[1])).collect(),
            TrueMotion::Smooth { v, amp, w, .. } => {
                let speed = v.abs() + amp.abs() * w;
                let acc = amp.abs() * (w * w);
                vec![JointBounds::timed(self.period, &speed, &acc).unwrap(); self.q.len() - 1]
            }
        }
    }
}

/// The thesis's joint speed bounds are 1.66-2.62 rad/s (Table 6.2); a
/// `slow` motion keeps every joint below `SLOW_SPEED`, the others move from
/// one random joint vector to another within the motion's few periods (up
/// to hundreds of rad/s: a stress test of the deviation bound).
pub(crate) const SLOW_SPEED: f64 = 2.0;

pub(crate) fn random_motion(rng: &mut ChaCha8Rng, n: usize, period: f64, start: f64) -> Motion {
    random_motion_at(rng, n, period, start, false)
}

pub(crate) fn random_motion_at(rng: &mut ChaCha8Rng, n: usize, period: f64, start: f64, slow: bool) -> Motion {
    let span = (n - 1) as f64 * period;
    let qa = random_q(rng);
    let qb = if slow {
        let dir = V6::from_fn(|_, _| rng.random_range(-1.0..1.0));
        qa + dir * (0.5 * SLOW_SPEED * span)
    } else {
        random_q(rng)
    };
    let wobble = if slow { 0.02 * span } else { 0.05 };
    if rng.random_bool(0.5) {
        // Set points on a smooth path with a wobble; linear in between.
        let wob = V6::from_fn(|_, _| rng.random_range(-wobble..wobble));
        let q = (0..n)
            .map(|l| {
                let u = l as f64 / (n - 1).max(1) as f64;
                qa + (qb - qa) * (u * u * (3.0 - 2.0 * u)) + wob * (7.0 * u).sin()
            })
            .collect();
        Motion { kind: TrueMotion::Linear, n, q, period, start }
    } else {
        let v = (qb - qa) / span.max(period);
        let (amp_max, w) = if slow { (0.01, rng.random_range(2.0..25.0)) } else { (0.05, rng.random_range(2.0..25.0)) };
        let amp = V6::from_fn(|_, _| rng.random_range(-amp_max..amp_max));
        let phase = V6::from_fn(|_, _| rng.random_range(0.0..2.0 * PI));
        let kind = TrueMotion::Smooth { q0: qa, v, amp, w, phase };
        let mut m = Motion { kind, n, q: Vec::new(), period, start };
        m.q = (0..n).map(|l| m.at(start + l as f64 * period)).collect();
        m
    }
}

pub(crate) fn frames_of(chain: &DhChain, q: &[V6]) -> Vec<[Pose; FRAME_COUNT]> {
    q.iter().map(|q| chain.frames(q)).collect()
}

pub(crate) fn track(c: &Cell, arm: usize, m: &Motion) -> ArmTrack {
    let samples = ArmSamples::new(&c.geometry, &c.bases[arm], &frames_of(&c.chain, &m.q), &m.bounds()).unwrap();
    ArmTrack::new(samples, m.period, m.start).unwrap()
}
