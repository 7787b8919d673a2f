//! The robot model: poses, joint limits, serial chains (general, standard
//! and modified DH), rigid-body dynamics, the [`robot::Arm`] abstraction,
//! the arm families with closed-form inverse kinematics (the thesis's PUMA
//! 560, the OPW family, the UR family), the numerical fallback, the URDF
//! loader and the registry of built-in arms.
//!
//! A new family writes only its kinematics: every dynamic quantity comes
//! from [`dynamics::ChainModel`] through the default methods of [`robot::Arm`].

pub mod chain;
pub mod chain_model;
pub mod conditioning;
pub mod dh;
pub mod dh_dynamics;
pub mod dynamics;
pub(crate) mod fixed_rotation;
pub mod limits;
pub mod numeric;
pub mod opw;
pub mod pose;
pub mod puma560;
pub mod puma560_data;
pub mod registry;
pub mod robot;
pub mod serial;
pub mod trig;
pub mod ur;
pub mod urdf;
