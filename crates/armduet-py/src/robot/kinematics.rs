//! Kinematics of `Arm`: forward kinematics, link frames, inverse kinematics and its branches, Jacobians.

use super::*;

#[pymethods]
impl PyArm {
    /// Hand pose(s) in the base frame: (4, 4) or (N, 4, 4).
    #[pyo3(signature = (q, *, check_range = true))]
    fn fk<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| self.map_joints::<16>(py, "fk", q, check_range, &[4, 4], |q| pose16(&self.arm().fk(q))))
    }

    /// Frame 0 (base) and link frames 1..6 in the base frame: (7, 4, 4) or (N, 7, 4, 4).
    /// For the PUMA 560 these are the DH frames of Appendix A.
    #[pyo3(signature = (q, *, check_range = true))]
    fn link_frames<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.map_joints::<112>(py, "link_frames", q, check_range, &[7, 4, 4], |q| {
                let f = self.arm().link_frames(q);
                std::array::from_fn(|k| pose16(&f[k / 16])[k % 16])
            })
        })
    }

    /// Points that draw the arm, base frame (m): (14, 3) or (N, 14, 3):
    /// the base origin, then per joint its axis point and the foot of the
    /// next point on its axis, then the hand origin (for the PUMA 560: the
    /// DH frames' origins and the points d_i along z_{i-1}).
    #[pyo3(signature = (q, *, check_range = false))]
    fn skeleton<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.map_joints::<42>(py, "skeleton", q, check_range, &[14, 3], |q| {
                let p = self.arm().skeleton(q);
                std::array::from_fn(|k| p[k / 3][k % 3])
            })
        })
    }

    /// Inverse kinematics of one (4, 4) hand pose.
    ///
    /// Returns every in-range solution (list of IkSolution), filtered by the
    /// flags given (arm (= shoulder), elbow, wrist: +1 or -1), sorted
    /// nearest-first to `nearest` (rad) when given. Raises UnreachableError
    /// with the distance outside the workspace, or NoSolutionError when flags
    /// or ranges exclude all.
    #[pyo3(signature = (pose, *, arm = None, elbow = None, wrist = None, nearest = None, ignore_ranges = false))]
    fn ik(
        &self,
        pose: &Bound<'_, PyAny>,
        arm: Option<i8>,
        elbow: Option<i8>,
        wrist: Option<i8>,
        nearest: Option<&Bound<'_, PyAny>>,
        ignore_ranges: bool,
    ) -> PyResult<Vec<PyIkSolution>> {
        guard(|| {
            let (targets, batch) = poses("pose", pose)?;
            if batch {
                return Err(InvalidInputError::new_err("ik takes one (4, 4) pose; use ik_branches for a batch"));
            }
            for (name, flag) in [("arm", arm), ("elbow", elbow), ("wrist", wrist)] {
                if let Some(f) = flag {
                    if f != 1 && f != -1 {
                        return Err(InvalidInputError::new_err(format!("{name} must be +1 or -1, got {f}")));
                    }
                }
            }
            let nearest = match nearest {
                Some(n) => {
                    let r = rows("nearest", n, 6)?;
                    if r.batch {
                        return Err(InvalidInputError::new_err("nearest must have shape (6,)"));
                    }
                    Some(r.joints(0))
                }
                None => None,
            };
            let sols = self.arm().ik(&targets[0], &IkQuery { config: None, nearest, ignore_ranges }).py()?;
            let keep = |s: &IkSolution| {
                arm.is_none_or(|a| a == s.config.arm)
                    && elbow.is_none_or(|e| e == s.config.elbow)
                    && wrist.is_none_or(|w| w == s.config.wrist)
            };
            let out: Vec<PyIkSolution> = sols.into_iter().filter(keep).map(|inner| PyIkSolution { inner }).collect();
            if out.is_empty() {
                let show = |f: Option<i8>| f.map_or("any".to_string(), |v| format!("{v:+}"));
                return Err(to_py(
                    Error::NoSolution {
                        detail: format!(
                            "no in-range solution has arm={}, elbow={}, wrist={}",
                            show(arm),
                            show(elbow),
                            show(wrist)
                        ),
                    },
                    None,
                ));
            }
            Ok(out)
        })
    }

    /// Every inverse-kinematics branch of (4, 4) or (N, 4, 4) poses,
    /// unfiltered, angles in (-pi, pi]: returns (q, flags, found) with q of
    /// shape (8, 6) or (N, 8, 6), flags (8, 3) in the fixed branch order, and
    /// found (8,) or (N, 8) bool: False where that branch does not reach
    /// (possible for arms with shoulder or wrist offsets; q is then zeros).
    fn ik_branches<'py>(&self, py: Python<'py>, pose: &Bound<'py, PyAny>) -> PyResult<Branches<'py>> {
        guard(|| {
            let (targets, batch) = poses("pose", pose)?;
            let mut data = Vec::with_capacity(targets.len() * 48);
            let mut found = Vec::with_capacity(targets.len() * 8);
            let mut failure: Option<(usize, Error)> = None;
            let order = Configuration::all();
            py.detach(|| {
                for (i, t) in targets.iter().enumerate() {
                    match self.arm().ik_branches(t, None) {
                        Ok(b) => {
                            for c in &order {
                                match b.iter().find(|s| s.config == *c) {
                                    Some(s) => {
                                        data.extend_from_slice(s.q.as_slice());
                                        found.push(true);
                                    }
                                    None => {
                                        data.extend_from_slice(&[0.0; 6]);
                                        found.push(false);
                                    }
                                }
                            }
                        }
                        Err(e) => {
                            failure = Some((i, e));
                            return;
                        }
                    }
                }
            });
            if let Some((i, e)) = failure {
                return Err(to_py(e, batch.then(|| format!("row {i}"))));
            }
            let flags: Vec<Vec<i8>> = order.iter().map(|c| vec![c.arm, c.elbow, c.wrist]).collect();
            let np = py.import("numpy")?;
            let mut shape = if batch { vec![targets.len()] } else { vec![] };
            shape.push(8);
            let found = np.call_method1("array", (found,))?.call_method1("reshape", (shape,))?;
            Ok((output(py, batch, targets.len(), &[8, 6], data), PyArray2::from_vec2(py, &flags)?, found))
        })
    }

    /// Branch flags (arm (= shoulder), elbow, wrist) of a joint vector.
    fn configuration(&self, q: &Bound<'_, PyAny>) -> PyResult<(i8, i8, i8)> {
        guard(|| {
            let r = rows("q", q, 6)?;
            if r.batch {
                return Err(InvalidInputError::new_err("configuration takes q of shape (6,)"));
            }
            let c = self.arm().configuration(&r.joints(0));
            Ok((c.arm, c.elbow, c.wrist))
        })
    }

    /// Geometric Jacobian (v; Omega) at the hand origin, base frame, eq. (2.6): (6, 6) or (N, 6, 6).
    #[pyo3(signature = (q, *, check_range = true))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            self.map_joints::<36>(py, "jacobian", q, check_range, &[6, 6], |q| row_major6(&self.arm().jacobian(q)))
        })
    }

    /// Jdot(q, qd) qd (m/s^2 and rad/s^2), eq. (2.7): (6,) or (N, 6).
    #[pyo3(signature = (q, qd, *, check_range = true))]
    fn jdot_qdot<'py>(
        &self,
        py: Python<'py>,
        q: &Bound<'py, PyAny>,
        qd: &Bound<'py, PyAny>,
        check_range: bool,
    ) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
        guard(|| {
            let q = rows("q", q, 6)?;
            let qd = rows("qd", qd, 6)?;
            same_layout(&["q", "qd"], &[&q, &qd])?;
            self.check_rows("q", &q, check_range)?;
            let data = py.detach(|| {
                (0..q.len()).flat_map(|i| arr6(&self.arm().jdot_qdot(&q.joints(i), &qd.joints(i)))).collect()
            });
            finite_output(py, "jdot_qdot", q.batch, q.len(), &[6], data)
        })
    }
}
