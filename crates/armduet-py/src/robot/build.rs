//! Constructors of `Arm`: the PUMA 560, the built-in arms, URDF, DH, OPW.

use super::*;

#[pymethods]
impl PyArm {
    /// The thesis's PUMA 560 (Appendix A geometry; CAH94 inertias; AKB86 /
    /// Corke 1996 torque envelope). motor_inertia: rotor inertia G^2 Jm;
    /// friction: CAH94 viscous and Coulomb friction; gravity (m/s^2) along -z.
    #[staticmethod]
    #[pyo3(signature = (*, motor_inertia = true, friction = false, gravity = 9.81))]
    fn puma560(motor_inertia: bool, friction: bool, gravity: f64) -> PyResult<Self> {
        guard(|| {
            opts_err(gravity)?;
            let p = Puma560::with_options(motor_inertia, friction, gravity);
            p.validate().py()?;
            Ok(Self::new_data(ArmData::Puma(Box::new(p))))
        })
    }

    /// A built-in arm by name (see ``armduet.arm_names()``); ModelError lists the known names.
    #[staticmethod]
    #[pyo3(signature = (name, *, motor_inertia = true, friction = false, gravity = 9.81))]
    fn builtin(name: &str, motor_inertia: bool, friction: bool, gravity: f64) -> PyResult<Self> {
        guard(|| {
            if name == "puma560" {
                return Self::puma560(motor_inertia, friction, gravity);
            }
            Self::serial(armduet_core::registry::serial_arm(name).py()?, motor_inertia, friction, gravity)
        })
    }

    /// An arm from a URDF file, from ``base_link`` (default: the root) to
    /// ``tip_link`` (default: the end of the single chain). Meshes and
    /// ``package://`` URIs are ignored; xacro must be expanded first.
    #[staticmethod]
    #[pyo3(signature = (path, *, base_link = None, tip_link = None, motor_inertia = true, gravity = 9.81))]
    fn from_urdf(
        path: std::path::PathBuf,
        base_link: Option<&str>,
        tip_link: Option<&str>,
        motor_inertia: bool,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let source = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| {
                to_py(Error::Model { source_name: source.clone(), element: "file".into(), detail: e.to_string() }, None)
            })?;
            let mut arm = armduet_core::urdf::arm_from_urdf(&text, &source, base_link, tip_link).py()?;
            arm.info.key = path.file_stem().map_or(source.clone(), |s| s.to_string_lossy().into_owned());
            Self::serial(arm, motor_inertia, false, gravity)
        })
    }

    /// As ``from_urdf``, from URDF text; ``source`` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, *, base_link = None, tip_link = None, source = "urdf", motor_inertia = true, gravity = 9.81))]
    fn from_urdf_string(
        text: &str,
        base_link: Option<&str>,
        tip_link: Option<&str>,
        source: &str,
        motor_inertia: bool,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let arm = armduet_core::urdf::arm_from_urdf(text, source, base_link, tip_link).py()?;
            Self::serial(arm, motor_inertia, false, gravity)
        })
    }

    /// An arm from a data file in the registry's TOML format (the files of crates/armduet-core/data/arms/).
    #[staticmethod]
    #[pyo3(signature = (path, *, motor_inertia = true, gravity = 9.81))]
    fn from_file(path: std::path::PathBuf, motor_inertia: bool, gravity: f64) -> PyResult<Self> {
        guard(|| {
            let source = path.display().to_string();
            let text = std::fs::read_to_string(&path).map_err(|e| {
                to_py(Error::Model { source_name: source.clone(), element: "file".into(), detail: e.to_string() }, None)
            })?;
            Self::serial(armduet_core::registry::arm_from_toml(&text, &source).py()?, motor_inertia, false, gravity)
        })
    }

    /// An arm from a DH table, shape (6, 4): rows (a m, alpha rad, d m,
    /// offset rad); standard DH (A_i = Rz(q + offset) Tz(d) Tx(a) Rx(alpha))
    /// or, with ``modified``, Craig's (row i holds a_{i-1}, alpha_{i-1}, d_i,
    /// offset_i). Link masses (6,), centres of mass (6, 3) and inertias
    /// (6, 3, 3) in the DH link frames are needed for dynamics; ``armature``
    /// (6,) is the reflected rotor inertia (kg m^2).
    #[staticmethod]
    #[pyo3(signature = (table, *, modified = false, joint_ranges = None, masses = None, coms = None, inertias = None,
        armature = None, name = "DH arm", gravity = 9.81))]
    #[allow(clippy::too_many_arguments)]
    fn from_dh(
        table: &Bound<'_, PyAny>,
        modified: bool,
        joint_ranges: Option<&Bound<'_, PyAny>>,
        masses: Option<&Bound<'_, PyAny>>,
        coms: Option<&Bound<'_, PyAny>>,
        inertias: Option<&Bound<'_, PyAny>>,
        armature: Option<&Bound<'_, PyAny>>,
        name: &str,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let t = rows("table", table, 4)?;
            if !t.batch || t.len() != 6 {
                return Err(InvalidInputError::new_err("table must have shape (6, 4): a, alpha, d, offset per joint"));
            }
            let links: [DhLink; 6] = std::array::from_fn(|i| DhLink {
                a: t.data[4 * i],
                alpha: t.data[4 * i + 1],
                d: t.data[4 * i + 2],
                offset: t.data[4 * i + 3],
            });
            let chain = if modified {
                armduet_core::dh::modified_dh_chain(&links, Pose::identity())
            } else {
                armduet_core::dh::DhChain { links }.to_chain()
            };
            Self::assemble(name, chain, masses, coms, inertias, armature, joint_ranges, gravity)
        })
    }

    /// An arm from the seven OPW parameters (m) of ROS-Industrial's
    /// ``opw_kinematics`` (theta_i = sign_i q_i - offset_i; offsets rad).
    #[staticmethod]
    #[pyo3(signature = (a1, a2, b, c1, c2, c3, c4, *, offsets = None, sign_corrections = None, joint_ranges = None,
        masses = None, coms = None, inertias = None, armature = None, name = "OPW arm", gravity = 9.81))]
    #[allow(clippy::too_many_arguments)]
    fn from_opw(
        a1: f64,
        a2: f64,
        b: f64,
        c1: f64,
        c2: f64,
        c3: f64,
        c4: f64,
        offsets: Option<[f64; 6]>,
        sign_corrections: Option<[i8; 6]>,
        joint_ranges: Option<&Bound<'_, PyAny>>,
        masses: Option<&Bound<'_, PyAny>>,
        coms: Option<&Bound<'_, PyAny>>,
        inertias: Option<&Bound<'_, PyAny>>,
        armature: Option<&Bound<'_, PyAny>>,
        name: &str,
        gravity: f64,
    ) -> PyResult<Self> {
        guard(|| {
            let p = OpwParameters {
                a1,
                a2,
                b,
                c1,
                c2,
                c3,
                c4,
                offsets: offsets.unwrap_or([0.0; 6]),
                sign_corrections: sign_corrections.unwrap_or([1; 6]),
            };
            let chain = p.chain().py()?;
            Self::assemble(name, chain, masses, coms, inertias, armature, joint_ranges, gravity)
        })
    }

    /// The same arm with its inverse kinematics by the numerical solver
    /// (damped least squares seeded from the closed form), for cross-checks.
    fn with_numeric_ik(&self) -> PyResult<Self> {
        guard(|| {
            let s = match &self.data {
                ArmData::Puma(_) => armduet_core::registry::puma_as_serial(),
                ArmData::Serial(s) => (**s).clone(),
            };
            Ok(Self::new_data(ArmData::Serial(Box::new(s.with_numeric_ik()))))
        })
    }
}
