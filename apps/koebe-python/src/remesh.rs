//! Remeshing and mesh quality (koebe-remesh): `remesh` (`koebe remesh`) and `quality`
//! (`koebe quality --json`), with the command's report keys.

use crate::arrays;
use crate::errors::{guarded, Failure};
use crate::maps::choice;
use crate::progress::Progress;
use crate::reports::to_python;
use koebe_mesh::TriMesh;
use koebe_remesh::{
    mesh_quality, remesh_surface, AdaptiveSampling, BoundaryMode, RemeshError, RemeshOptions,
    TargetSize,
};
use numpy::{IntoPyArray, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{json, Value};
use std::time::Instant;

impl From<RemeshError> for Failure {
    fn from(e: RemeshError) -> Self {
        let message = e.to_string();
        match e {
            RemeshError::Conformal(inner) => Failure::from(inner).retold(message),
            RemeshError::Mesh(inner) => Failure::from(inner).retold(message),
            RemeshError::Topology(_) => Failure::Topology(message),
            RemeshError::InvalidOption(_) | RemeshError::Empty(_) => Failure::BadInput(message),
            _ => Failure::Other(message),
        }
    }
}

/// A library value as JSON.
fn json_of<T: serde::Serialize>(value: &T) -> Result<Value, Failure> {
    serde_json::to_value(value).map_err(|e| Failure::Other(format!("report: {e}")))
}

/// The values of `koebe remesh --sampling`.
const SAMPLINGS: &[(&str, AdaptiveSampling)] = &[
    ("sizing", AdaptiveSampling::Sizing),
    ("transport", AdaptiveSampling::Transport),
];

/// `koebe remesh`: the surface remeshed on its conformal parameter domain, about
/// `target_vertices` vertices or edges of about `edge_length`, its size graded by `adaptive` as
/// `sampling` says (`sizing` or `transport`), with the input edges sharper than `features`
/// degrees kept; the report is the quality of the result measured against the input, `seconds`
/// and the run's `remesh` fields.
#[pyfunction]
#[pyo3(signature = (v, f, target_vertices = None, edge_length = None, adaptive = 0.0, sampling = "sizing", min_angle = 30.0, max_deviation = None, features = None, keep_boundary = false, progress = None))]
#[allow(clippy::too_many_arguments)]
fn remesh<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    target_vertices: Option<usize>,
    edge_length: Option<f64>,
    adaptive: f64,
    sampling: &str,
    min_angle: f64,
    max_deviation: Option<f64>,
    features: Option<f64>,
    keep_boundary: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let size = match (target_vertices, edge_length) {
        (Some(n), None) => TargetSize::Vertices(n),
        (None, Some(h)) => TargetSize::EdgeLength(h),
        _ => {
            return Err(
                Failure::bad_input("give target_vertices or edge_length (one of them)").into(),
            )
        }
    };
    let mut options = RemeshOptions {
        adaptive,
        sampling: choice("sampling", sampling, SAMPLINGS)?,
        ..RemeshOptions::new(size)
    }
    .with_min_angle(min_angle)
    .with_boundary(if keep_boundary {
        BoundaryMode::Keep
    } else {
        BoundaryMode::Resample
    });
    if let Some(degrees) = features {
        options = options.with_features(degrees);
    }
    if let Some(percent) = max_deviation {
        options = options.with_max_deviation(percent / 100.0);
    }
    let mesh = arrays::mesh(&v, &f, true)?;
    let progress = Progress::new(progress);
    let (remeshed, report) = py.detach(|| {
        progress.run("remesh", || {
            let start = Instant::now();
            let remeshed = remesh_surface(&mesh, &options)?;
            let seconds = start.elapsed().as_secs_f64();
            progress.report("measure", 0.0)?;
            let quality = mesh_quality(&remeshed.mesh, Some(&mesh))?;
            let mut report = json_of(&quality)?;
            report["seconds"] = json!(seconds);
            report["remesh"] = json_of(&remeshed.report)?;
            Ok((remeshed, report))
        })
    })?;
    let dict = PyDict::new(py);
    let (v, f) = arrays::mesh_to_numpy(py, &remeshed.mesh);
    dict.set_item("V", v)?;
    dict.set_item("F", f)?;
    dict.set_item("uv", arrays::to_numpy(py, remeshed.uv))?;
    let faces: Vec<i64> = remeshed.locations.iter().map(|l| l.face as i64).collect();
    let weights: Vec<[f64; 3]> = remeshed.locations.iter().map(|l| l.barycentric).collect();
    dict.set_item("faces", faces.into_pyarray(py))?;
    dict.set_item("barycentric", arrays::to_numpy(py, weights))?;
    dict.set_item("report", to_python(py, &report)?)?;
    Ok(dict)
}

/// `koebe quality --json`: angles, shape quality and valences of the mesh, and with a reference
/// mesh of the same surface the Hausdorff distance, normal deviation and flipped faces.
#[pyfunction]
#[pyo3(signature = (v, f, reference_v = None, reference_f = None))]
fn quality<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    reference_v: Option<PyReadonlyArray2<'py, f64>>,
    reference_f: Option<PyReadonlyArray2<'py, i64>>,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = arrays::mesh(&v, &f, true)?;
    let reference: Option<TriMesh> = match (reference_v, reference_f) {
        (Some(rv), Some(rf)) => Some(arrays::mesh(&rv, &rf, true)?),
        (None, None) => None,
        _ => {
            return Err(
                Failure::bad_input("give both reference_V and reference_F, or neither").into(),
            )
        }
    };
    let report = py.detach(|| {
        guarded(|| {
            let quality = mesh_quality(&mesh, reference.as_ref())?;
            json_of(&quality)
        })
    })?;
    to_python(py, &report)
}

/// Adds this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(remesh, m)?)?;
    m.add_function(wrap_pyfunction!(quality, m)?)?;
    Ok(())
}
