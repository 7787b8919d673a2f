//! The description of `Arm`: its geometry, inertials, drives and options, as read-only properties.

use super::*;

/// One collision capsule of the arm's data (link, a, b in the link frame, m).
#[derive(IntoPyObject)]
pub(crate) struct CapsuleOut {
    link: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    radius: f64,
}

/// What `Arm.describe` returns.
#[derive(IntoPyObject)]
pub(crate) struct ArmDescription {
    name: String,
    key: String,
    family: &'static str,
    sources: Vec<String>,
    notes: Vec<String>,
    joint_names: Vec<String>,
    link_names: Vec<String>,
    tip_link: String,
    missing_inertials: Vec<String>,
    inertia_estimated: bool,
    capsules: Vec<CapsuleOut>,
}

#[pymethods]
impl PyArm {
    /// Standard DH table of the chain, shape (6, 4): columns a (m), alpha
    /// (rad), d (m), offset (rad), with theta_i = dh_signs_i q_i + offset_i.
    /// The PUMA 560's is Appendix A's; other arms' is found from the axes
    /// (DH frame 0 is ``dh_base`` in the base frame). ParameterError when
    /// two consecutive axes coincide.
    #[getter]
    fn dh<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        let links = match &self.data {
            ArmData::Puma(p) => p.model().chain.links,
            ArmData::Serial(s) => match s.dh_form() {
                Some(f) => f.links,
                None => armduet_core::dh::DhForm::of_chain(s.chain_model().chain()).py()?.links,
            },
        };
        Ok(output(py, false, 1, &[6, 4], links.iter().flat_map(|l| [l.a, l.alpha, l.d, l.offset]).collect()))
    }

    /// Joint ranges (rad), shape (6, 2): [min, max] per joint.
    #[getter]
    fn joint_limits<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let r = self.arm().joint_ranges();
        output(py, false, 1, &[6, 2], (0..6).flat_map(|i| [r.min[i], r.max[i]]).collect())
    }

    /// Joint frames X_i (before the joint's rotation, z along its axis) in
    /// the previous body frame, shape (6, 4, 4); body frame i is X_i
    /// turned by (q_i + joint_offsets_i) about z. The MuJoCo plant is built on these.
    #[getter]
    fn joint_origins<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let c = self.arm().chain_model().chain();
        poses_out(py, c.joints(), false, 1, &[6, 4, 4])
    }

    /// Constant joint offsets of the chain (rad), shape (6,): body angle = q + offset.
    #[getter]
    fn joint_offsets<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().chain().offsets().to_vec().into_pyarray(py)
    }

    /// The hand frame in body frame 6, shape (4, 4).
    #[getter]
    fn tip_frame<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        poses_out(py, &[*self.arm().chain_model().chain().tip()], false, 1, &[4, 4])
    }

    /// Link frame i in body frame i, shape (6, 4, 4).
    #[getter]
    fn link_in_body<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        poses_out(py, self.arm().chain_model().chain().link_in_body(), false, 1, &[6, 4, 4])
    }

    /// Link masses (kg), shape (6,).
    #[getter]
    fn link_masses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().links().iter().map(|l| l.mass).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Link centres of mass in their link frames (m), shape (6, 3).
    #[getter]
    fn link_coms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let l = self.arm().chain_model().links();
        output(py, false, 1, &[6, 3], l.iter().flat_map(|l| [l.com.x, l.com.y, l.com.z]).collect())
    }

    /// Link inertias about their centres of mass, link-frame axes (kg m^2), shape (6, 3, 3).
    #[getter]
    fn link_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let l = self.arm().chain_model().links();
        output(
            py,
            false,
            1,
            &[6, 3, 3],
            l.iter().flat_map(|l| (0..9).map(move |k| l.inertia[(k / 3, k % 3)])).collect(),
        )
    }

    /// Link centres of mass in their body frames (m), shape (6, 3).
    #[getter]
    fn body_coms<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let m = self.arm().chain_model();
        output(py, false, 1, &[6, 3], (0..6).flat_map(|i| m.link_in_body_frame(i).com.as_slice().to_vec()).collect())
    }

    /// Link inertias about their centres of mass, body-frame axes (kg m^2), shape (6, 3, 3).
    #[getter]
    fn body_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let m = self.arm().chain_model();
        let data = (0..6)
            .flat_map(|i| {
                let t = m.link_in_body_frame(i).inertia;
                (0..9).map(move |k| t[(k / 3, k % 3)])
            })
            .collect();
        output(py, false, 1, &[6, 3, 3], data)
    }

    /// Rotor inertias, motor side (kg m^2), shape (6,).
    #[getter]
    fn motor_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().drives.iter().map(|d| d.motor_inertia).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Gear ratios G (motor angle / joint angle), shape (6,).
    #[getter]
    fn gear_ratios<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.arm().chain_model().drives.iter().map(|d| d.gear_ratio).collect::<Vec<_>>().into_pyarray(py)
    }

    /// Rotor inertia reflected to the joints, G^2 Jm (kg m^2), shape (6,); zero entries if motor_inertia is off.
    #[getter]
    fn reflected_inertias<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let on = self.motor_inertia();
        self.arm()
            .chain_model()
            .drives
            .iter()
            .map(|d| if on { d.reflected_inertia() } else { 0.0 })
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }

    /// Joint-side friction per joint, shape (6, 3): viscous (N m s/rad), Coulomb + and - (N m).
    #[getter]
    fn friction_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArrayDyn<f64>> {
        let data = self
            .arm()
            .chain_model()
            .drives
            .iter()
            .flat_map(|d| [d.viscous, d.coulomb_positive, d.coulomb_negative])
            .collect();
        output(py, false, 1, &[6, 3], data)
    }

    /// Whether rotor inertia is included.
    #[getter]
    fn motor_inertia(&self) -> bool {
        match &self.data {
            ArmData::Puma(p) => p.model().motor_inertia,
            ArmData::Serial(s) => s.chain_model().motor_inertia,
        }
    }

    /// Whether friction is included.
    #[getter]
    fn friction(&self) -> bool {
        match &self.data {
            ArmData::Puma(p) => p.model().friction,
            ArmData::Serial(s) => s.chain_model().friction,
        }
    }

    /// Gravity vector in the base frame (m/s^2), shape (3,).
    #[getter]
    fn gravity_vector<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        let g = match &self.data {
            ArmData::Puma(p) => p.model().gravity,
            ArmData::Serial(s) => s.chain_model().gravity,
        };
        g.as_slice().to_vec().into_pyarray(py)
    }

    /// The arm's name, e.g. "PUMA 560", "Universal Robots UR5e".
    #[getter]
    fn name(&self) -> String {
        self.arm().name().to_string()
    }

    /// The registry name or file stem, e.g. "puma560", "ur5e".
    #[getter]
    fn key(&self) -> String {
        self.info().map_or("puma560".to_string(), |i| i.key.clone())
    }

    /// The inverse-kinematics solver: "puma560" (the thesis's closed form), "opw", "ur" or "numeric".
    #[getter]
    fn family(&self) -> &'static str {
        match &self.data {
            ArmData::Puma(_) => "puma560",
            ArmData::Serial(s) => s.family(),
        }
    }

    /// What the data say about themselves: sources, notes (estimates),
    /// joint and link names, links without inertial, whether the inertias
    /// are estimates, and collision capsules (link, a, b in the link frame
    /// (m), radius (m)).
    fn describe(&self) -> ArmDescription {
        let puma = ArmInfo {
            key: "puma560".into(),
            sources: vec![
                "B. H. Lee 1985, Appendix A (geometry, joint ranges)".into(),
                "Corke and Armstrong-Helouvry 1994 (CAH94): link inertias, drives".into(),
                "Armstrong, Khatib and Burdick 1986, Table 7: peak torques; Corke 1996, Table 2.21: no-load speeds"
                    .into(),
            ],
            notes: vec![
                "Link 1's mass is 0 and link 3's inertia violates the triangle inequality, as published (CAH94)".into(),
                "Smoothness bounds are the thesis's Table 6.2 (limits = \"table_6_2\")".into(),
            ],
            joint_names: (1..=6).map(|i| format!("joint {i}")).collect(),
            link_names: (0..=6).map(|i| format!("link {i}")).collect(),
            tip_link: "hand".into(),
            ..ArmInfo::default()
        };
        let info = self.info().unwrap_or(&puma);
        ArmDescription {
            name: self.name(),
            key: self.key(),
            family: self.family(),
            sources: info.sources.clone(),
            notes: info.notes.clone(),
            joint_names: info.joint_names.clone(),
            link_names: info.link_names.clone(),
            tip_link: info.tip_link.clone(),
            missing_inertials: info.missing_inertials.clone(),
            inertia_estimated: info.inertia_estimated,
            capsules: info
                .capsules
                .iter()
                .map(|c| CapsuleOut {
                    link: c.link,
                    a: c.a.as_slice().to_vec(),
                    b: c.b.as_slice().to_vec(),
                    radius: c.radius,
                })
                .collect(),
        }
    }

    /// The arm as URDF text (canonical frames, body-frame inertials, rotor inertia left out).
    #[pyo3(signature = (name = None))]
    fn to_urdf(&self, name: Option<&str>) -> String {
        armduet_core::urdf::to_urdf(self.arm(), name.unwrap_or(&self.key()))
    }

    fn __repr__(&self) -> String {
        format!(
            "Arm({:?}, family={}, motor_inertia={}, friction={})",
            self.key(),
            self.family(),
            self.motor_inertia(),
            self.friction()
        )
    }
}
