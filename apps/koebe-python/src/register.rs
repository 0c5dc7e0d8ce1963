//! `register`: landmark registration of two disk-like surfaces through the unit disk (koebe-job's
//! `register_meshes`, the job `koebe register` runs), and `resample_overlay` through its correspondence.

use crate::arrays;
use crate::errors::{guarded, Failure};
use crate::maps::vertex_index;
use crate::progress::Progress;
use crate::reports::to_python;
use koebe_discrete::locate::PointLocation;
use koebe_job::{register_meshes, JobError, RegisterInput, RegisterOptions, Registered};
use koebe_qc::{QcError, RegistrationPrior, TeichmullerOptions};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::RefCell;

impl From<QcError> for Failure {
    fn from(e: QcError) -> Self {
        let message = e.to_string();
        match e {
            QcError::Conformal(inner) => match Failure::from(inner) {
                Failure::Topology(_) => Failure::Topology(message),
                Failure::BadInput(_) => Failure::BadInput(message),
                _ => Failure::Other(message),
            },
            QcError::Mesh(inner) => match Failure::from(inner) {
                Failure::Topology(_) => Failure::Topology(message),
                _ => Failure::BadInput(message),
            },
            QcError::Linalg(_)
            | QcError::Discrete(_)
            | QcError::NonFiniteSolution { .. }
            | QcError::Cancelled { .. } => Failure::Other(message),
            _ => Failure::BadInput(message),
        }
    }
}

/// The failure of a registration job: the registration's own error as above, anything else (a
/// report that cannot be built) as it says.
fn job_failure(e: JobError) -> Failure {
    match e {
        JobError::Qc(inner) => Failure::from(inner),
        JobError::InvalidOption { .. } => Failure::BadInput(e.to_string()),
        other => Failure::Other(other.to_string()),
    }
}

/// `koebe register`: registers the source `V`, `F` onto the target `target_v`, `target_f` with
/// `landmarks`, rows `(source vertex, target vertex)`. Returns `points` (each source vertex's
/// image on the target), `faces` and `barycentric` (its target face and weights), the disks
/// (`source_disk`, `target_disk` aligned, `disk_map`), `mu` per source face (complex) and the
/// baseline's points, with the report of `koebe register --report`.
#[pyfunction]
#[pyo3(signature = (v, f, target_v, target_f, landmarks, prior = "spline", identity_truth = false, progress = None))]
#[allow(clippy::too_many_arguments)]
fn register<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    target_v: PyReadonlyArray2<'py, f64>,
    target_f: PyReadonlyArray2<'py, i64>,
    landmarks: PyReadonlyArray2<'py, i64>,
    prior: &str,
    identity_truth: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let prior_value = crate::maps::choice(
        "prior",
        prior,
        &[
            ("spline", RegistrationPrior::Spline),
            ("teichmuller", RegistrationPrior::Teichmuller),
        ],
    )?;
    let source = arrays::mesh(&v, &f, true)?;
    let target = arrays::mesh(&target_v, &target_f, true)?;
    let rows: Vec<[i64; 2]> = arrays::rows(&landmarks, "landmarks")?;
    let pairs = rows
        .iter()
        .map(|&[a, b]| {
            Ok((
                vertex_index(a, source.vertex_count(), "source landmark")? as u32,
                vertex_index(b, target.vertex_count(), "target landmark")? as u32,
            ))
        })
        .collect::<Result<Vec<_>, Failure>>()?;
    let options = RegisterOptions {
        prior: prior_value,
        identity_truth,
        ..RegisterOptions::default()
    };
    let input = RegisterInput {
        source: &source,
        target: &target,
        source_name: None,
        target_name: None,
        landmarks: &pairs,
        curves: &[],
        features: None,
    };
    let max_iterations = TeichmullerOptions::default().max_iterations;
    let progress = Progress::new(progress);
    let outcome = py.detach(|| {
        guarded(|| {
            progress.report("map", 0.0)?;
            // A raising callable stops the QC iteration; its exception is what the call raises.
            let raised = RefCell::new(None);
            let result = register_meshes(&input, &options, |step| {
                let fraction = step.iteration as f64 / max_iterations as f64;
                match progress.report("iteration", fraction.min(1.0)) {
                    Ok(()) => true,
                    Err(e) => {
                        *raised.borrow_mut() = Some(e);
                        false
                    }
                }
            });
            if let Some(e) = raised.into_inner() {
                return Err(e);
            }
            let outcome = result.map_err(job_failure)?;
            progress.report("done", 1.0)?;
            Ok(outcome)
        })
    })?;
    let (Registered::Disk(reg), report) = (outcome.registered, outcome.report) else {
        return Err(Failure::Other("the disk domain gave another registration".into()).into());
    };
    let dict = PyDict::new(py);
    dict.set_item("points", arrays::to_numpy(py, reg.points))?;
    let faces: Vec<i64> = reg
        .correspondence
        .iter()
        .map(|c| i64::from(c.face))
        .collect();
    let weights: Vec<[f64; 3]> = reg.correspondence.iter().map(|c| c.barycentric).collect();
    dict.set_item("faces", faces.into_pyarray(py))?;
    dict.set_item("barycentric", arrays::to_numpy(py, weights))?;
    dict.set_item("source_disk", arrays::to_numpy(py, reg.source_disk))?;
    dict.set_item("target_disk", arrays::to_numpy(py, reg.target_disk))?;
    dict.set_item("disk_map", arrays::to_numpy(py, reg.disk_map))?;
    let mu: Vec<[f64; 2]> = reg.mu.iter().map(|z| [z.re, z.im]).collect();
    dict.set_item("mu", arrays::to_numpy(py, mu))?;
    dict.set_item("baseline_points", arrays::to_numpy(py, reg.baseline_points))?;
    dict.set_item("report", to_python(py, &report)?)?;
    Ok(dict)
}

/// A per-vertex overlay of the target resampled onto the source through a registration's
/// correspondence (`faces`, `barycentric`), as `koebe register --resample`.
#[pyfunction]
fn resample_overlay<'py>(
    py: Python<'py>,
    target_v: PyReadonlyArray2<'py, f64>,
    target_f: PyReadonlyArray2<'py, i64>,
    overlay: PyReadonlyArray1<'py, f64>,
    faces: PyReadonlyArray1<'py, i64>,
    barycentric: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let target = arrays::mesh(&target_v, &target_f, false)?;
    let overlay = overlay
        .as_slice()
        .map_err(|_| Failure::bad_input("overlay must be contiguous"))?
        .to_vec();
    let weights: Vec<[f64; 3]> = arrays::rows(&barycentric, "barycentric")?;
    let faces = faces
        .as_slice()
        .map_err(|_| Failure::bad_input("faces must be contiguous"))?;
    if faces.len() != weights.len() {
        return Err(Failure::bad_input(format!(
            "faces has {} entries but barycentric has {} rows",
            faces.len(),
            barycentric.shape()[0]
        ))
        .into());
    }
    let correspondence = faces
        .iter()
        .zip(&weights)
        .enumerate()
        .map(|(k, (&face, &barycentric))| {
            if face < 0 || face as u64 >= target.face_count() as u64 {
                return Err(Failure::bad_input(format!(
                    "faces[{k}] is {face}, but the target has {} faces",
                    target.face_count()
                )));
            }
            Ok(PointLocation {
                face: face as u32,
                barycentric,
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let values = py.detach(|| {
        guarded(|| {
            Ok(koebe_qc::resample_overlay(
                &target,
                &overlay,
                &correspondence,
            )?)
        })
    })?;
    Ok(values.into_pyarray(py))
}

/// Adds this module's functions.
pub fn register_functions(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(register, m)?)?;
    m.add_function(wrap_pyfunction!(resample_overlay, m)?)?;
    Ok(())
}
