//! `register`: landmark registration of two surfaces through the unit disk or the unit sphere
//! (koebe-job's `register_meshes`, the job `koebe register` runs), and `resample_overlay` through
//! its correspondence; `register_images`: landmark and intensity registration of two grey images
//! (koebe-job's `register_image_pair`, the job `koebe register-images` runs).

use crate::arrays;
use crate::errors::{guarded, Failure};
use crate::maps::vertex_index;
use crate::mesh::MeshArg;
use crate::progress::Progress;
use crate::reports::to_python;
use koebe_discrete::locate::PointLocation;
use koebe_job::{
    register_image_pair, register_meshes, JobError, RegisterDomain, RegisterImagesInput,
    RegisterImagesOptions, RegisterInput, RegisterOptions, RegisterPair, Registered,
};
use koebe_mesh::TriMesh;
use koebe_qc::{
    CurvePair, FeaturePair, GreyImage, ImageLandmark, QcError, Registration, RegistrationPrior,
    TeichmullerOptions,
};
use numpy::ndarray::{Array2, Array3};
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::cell::RefCell;

impl From<QcError> for Failure {
    fn from(e: QcError) -> Self {
        let message = e.to_string();
        match e {
            QcError::Conformal(inner) => Failure::from(inner).retold(message),
            QcError::Mesh(inner) => Failure::from(inner).retold(message),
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

/// The domains of `koebe register --domain`.
const DOMAINS: &[(&str, RegisterDomain)] = &[
    ("disk", RegisterDomain::Disk),
    ("sphere", RegisterDomain::Sphere),
];

/// The priors of `koebe register --prior`.
const PRIORS: &[(&str, RegistrationPrior)] = &[
    ("spline", RegistrationPrior::Spline),
    ("teichmuller", RegistrationPrior::Teichmuller),
];

/// `koebe register`: registers the source `V`, `F` onto the target `target_v`, `target_f` (each
/// surface a built `koebe.Mesh` instead, with no faces) with `landmarks`, rows `(source vertex,
/// target vertex)`, through `domain` (`disk` or `sphere`; the sphere also takes landmark
/// `curves`, pairs of polylines, and `features`, one value per vertex of each surface). Returns `points` (each source vertex's image on the target), `faces` and
/// `barycentric` (its target face and weights), the disks (`source_disk`, `target_disk` aligned,
/// `disk_map`) or spheres (`source_sphere`, `target_sphere`, `sphere_map`), `mu` per source face
/// (complex, as two columns) and the baseline's points, with the report of `koebe register
/// --report`.
#[pyfunction]
#[pyo3(signature = (v, f, target_v, target_f, landmarks, prior = "spline", identity_truth = false, domain = "disk", curves = None, features = None, progress = None))]
#[allow(clippy::too_many_arguments)]
fn register<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    target_v: MeshArg<'py>,
    target_f: Option<PyReadonlyArray2<'py, i64>>,
    landmarks: PyReadonlyArray2<'py, i64>,
    prior: &str,
    identity_truth: bool,
    domain: &str,
    curves: Option<Vec<(Vec<i64>, Vec<i64>)>>,
    features: Option<(PyReadonlyArray1<'py, f64>, PyReadonlyArray1<'py, f64>)>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let domain = crate::maps::choice("domain", domain, DOMAINS)?;
    let prior_value = crate::maps::choice("prior", prior, PRIORS)?;
    let source = v.mesh(f.as_ref())?;
    let target = target_v.mesh(target_f.as_ref())?;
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
    let (source, target): (&TriMesh, &TriMesh) = (&source, &target);
    let curves = curve_pairs(curves.unwrap_or_default(), source, target)?;
    let features = features
        .map(|(s, t)| -> Result<FeaturePair, Failure> {
            Ok(FeaturePair {
                source: overlay_values(&s, source.vertex_count(), "source feature")?,
                target: overlay_values(&t, target.vertex_count(), "target feature")?,
            })
        })
        .transpose()?;
    let options = RegisterOptions {
        domain,
        prior: prior_value,
        identity_truth,
    };
    let input = RegisterInput {
        surfaces: RegisterPair::new(source, target),
        landmarks: &pairs,
        curves: &curves,
        features: features.as_ref(),
    };
    let max_iterations = TeichmullerOptions::default().max_iterations;
    let progress = Progress::new(progress);
    let outcome = py.detach(|| {
        progress.run("map", || {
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
            result.map_err(job_failure)
        })
    })?;
    let dict = match outcome.registered {
        Registered::Disk(reg) => registration_dict(py, reg, "disk")?,
        Registered::Sphere(reg) => registration_dict(py, reg, "sphere")?,
    };
    dict.set_item("report", to_python(py, &outcome.report)?)?;
    Ok(dict)
}

/// The arrays of a registration through the domain `name` (`disk` or `sphere`): `source_NAME`,
/// `target_NAME`, `NAME_map`, `points`, `faces`, `barycentric`, `mu` and `baseline_points`.
fn registration_dict<'py, const K: usize, R>(
    py: Python<'py>,
    reg: Registration<[f64; K], R>,
    name: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let dict = PyDict::new(py);
    dict.set_item(
        format!("source_{name}"),
        arrays::to_numpy(py, reg.source_domain),
    )?;
    dict.set_item(
        format!("target_{name}"),
        arrays::to_numpy(py, reg.target_domain),
    )?;
    dict.set_item(format!("{name}_map"), arrays::to_numpy(py, reg.domain_map))?;
    dict.set_item("points", arrays::to_numpy(py, reg.points))?;
    let faces: Vec<i64> = reg
        .correspondence
        .iter()
        .map(|c| i64::from(c.face))
        .collect();
    let weights: Vec<[f64; 3]> = reg.correspondence.iter().map(|c| c.barycentric).collect();
    dict.set_item("faces", faces.into_pyarray(py))?;
    dict.set_item("barycentric", arrays::to_numpy(py, weights))?;
    let mu: Vec<[f64; 2]> = reg.mu.iter().map(|z| [z.re, z.im]).collect();
    dict.set_item("mu", arrays::to_numpy(py, mu))?;
    dict.set_item("baseline_points", arrays::to_numpy(py, reg.baseline_points))?;
    Ok(dict)
}

/// Landmark curves as pairs of polylines (source vertices, target vertices), each of at least
/// two vertices in range of its mesh, as `koebe register --curves` reads them.
fn curve_pairs(
    curves: Vec<(Vec<i64>, Vec<i64>)>,
    source: &TriMesh,
    target: &TriMesh,
) -> Result<Vec<CurvePair>, Failure> {
    let polyline = |line: Vec<i64>, mesh: &TriMesh, role: &str, k: usize| {
        if line.len() < 2 {
            return Err(Failure::bad_input(format!(
                "curves[{k}]: a curve needs at least two vertices; the {role} curve has {}",
                line.len()
            )));
        }
        line.into_iter()
            .map(|v| {
                vertex_index(
                    v,
                    mesh.vertex_count(),
                    &format!("curves[{k}] {role} vertex"),
                )
                .map(|v| v as u32)
            })
            .collect::<Result<Vec<_>, _>>()
    };
    curves
        .into_iter()
        .enumerate()
        .map(|(k, (s, t))| {
            Ok(CurvePair {
                source: polyline(s, source, "source", k)?,
                target: polyline(t, target, "target", k)?,
            })
        })
        .collect()
}

/// A per-vertex overlay of `vertex_count` finite values.
fn overlay_values(
    values: &PyReadonlyArray1<'_, f64>,
    vertex_count: usize,
    what: &str,
) -> Result<Vec<f64>, Failure> {
    let values = arrays::values(values, what)?;
    if values.len() != vertex_count {
        return Err(Failure::bad_input(format!(
            "{what} has {} values but its mesh has {vertex_count} vertices (one value per vertex)",
            values.len()
        )));
    }
    if let Some(k) = values.iter().position(|x| !x.is_finite()) {
        return Err(Failure::bad_input(format!("{what}[{k}] is not finite")));
    }
    Ok(values.to_vec())
}

/// A per-vertex overlay of the target (`target_v`, `target_f`, or a built `koebe.Mesh` with no
/// faces) resampled onto the source through a registration's correspondence (`faces`,
/// `barycentric`), as `koebe register --resample`.
#[pyfunction]
fn resample_overlay<'py>(
    py: Python<'py>,
    target_v: MeshArg<'py>,
    target_f: Option<PyReadonlyArray2<'py, i64>>,
    overlay: PyReadonlyArray1<'py, f64>,
    faces: PyReadonlyArray1<'py, i64>,
    barycentric: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
    let target = target_v.mesh_of(target_f.as_ref(), false)?;
    let overlay = arrays::values(&overlay, "overlay")?.to_vec();
    let weights: Vec<[f64; 3]> = arrays::rows(&barycentric, "barycentric")?;
    let faces = arrays::values(&faces, "faces")?;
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

/// A 2-D float64 array `(height, width)` as a grey image, or a bad-input failure naming `what`.
fn grey_image(array: &PyReadonlyArray2<'_, f64>, what: &str) -> Result<GreyImage, Failure> {
    let shape = array.shape();
    let pixels = array
        .as_slice()
        .map_err(|_| Failure::bad_input(format!("{what} must be C-contiguous")))?;
    GreyImage::new(shape[1], shape[0], pixels.to_vec())
        .map_err(|e| Failure::bad_input(format!("{what}: {e}")))
}

/// `koebe register-images`: registers the grey image `moving` onto `fixed` (two `(height,
/// width)` float64 arrays of one shape) with the landmark pairs `moving_points`, `fixed_points`
/// (`(k, 2)` arrays of `x y` pixel points, column then row) matched exactly (koebe-job's
/// `register_image_pair`, the job `koebe register-images` runs). Returns `warped` (`(height,
/// width)`), `field` (`(height, width, 2)`: pixel `x` of `warped` is `moving` at `x +
/// field[x]`), `mu_modulus` (`|mu|` per pixel of the fixed image), the finest grid (`points`,
/// `triangles`, `map`: each grid vertex's image in the moving image), `mu` per grid face (two
/// columns) and the report of `koebe register-images --report`.
#[pyfunction]
#[pyo3(signature = (moving, fixed, moving_points, fixed_points, mesh_cells, levels, iterations, max_modulus))]
#[allow(clippy::too_many_arguments)]
fn register_images<'py>(
    py: Python<'py>,
    moving: PyReadonlyArray2<'py, f64>,
    fixed: PyReadonlyArray2<'py, f64>,
    moving_points: PyReadonlyArray2<'py, f64>,
    fixed_points: PyReadonlyArray2<'py, f64>,
    mesh_cells: usize,
    levels: usize,
    iterations: usize,
    max_modulus: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let moving = grey_image(&moving, "moving")?;
    let fixed = grey_image(&fixed, "fixed")?;
    let from: Vec<[f64; 2]> = arrays::rows(&moving_points, "moving landmarks")?;
    let to: Vec<[f64; 2]> = arrays::rows(&fixed_points, "fixed landmarks")?;
    if from.len() != to.len() {
        return Err(Failure::bad_input(format!(
            "{} moving landmarks but {} fixed landmarks: the sets must have the same size",
            from.len(),
            to.len()
        ))
        .into());
    }
    let landmarks: Vec<ImageLandmark> = from
        .iter()
        .zip(&to)
        .map(|(&moving, &fixed)| ImageLandmark { moving, fixed })
        .collect();
    let options = RegisterImagesOptions {
        mesh_cells,
        levels,
        iterations,
        max_modulus,
    };
    let input = RegisterImagesInput {
        images: RegisterPair::new(&moving, &fixed),
        landmarks: &landmarks,
    };
    let (outcome, field, modulus) = py.detach(|| {
        guarded(|| {
            let outcome = register_image_pair(&input, &options).map_err(job_failure)?;
            let field = outcome.registration.displacement_field();
            let modulus = outcome.registration.mu_modulus_per_pixel();
            Ok((outcome, field, modulus))
        })
    })?;
    let (w, h) = (fixed.width(), fixed.height());
    let image = |values: Vec<f64>| {
        Array2::from_shape_vec((h, w), values)
            .expect("width times height values")
            .into_pyarray(py)
    };
    let dict = PyDict::new(py);
    dict.set_item("warped", image(outcome.warped.pixels().to_vec()))?;
    let field = Array3::from_shape_vec((h, w, 2), field.into_flattened())
        .expect("two values per pixel")
        .into_pyarray(py);
    dict.set_item("field", field)?;
    dict.set_item("mu_modulus", image(modulus))?;
    let reg = &outcome.registration;
    dict.set_item("points", arrays::to_numpy(py, reg.points().to_vec()))?;
    dict.set_item("triangles", arrays::triangles_to_numpy(py, reg.triangles()))?;
    dict.set_item("map", arrays::to_numpy(py, reg.map().to_vec()))?;
    let mu: Vec<[f64; 2]> = reg.mu().iter().map(|z| [z.re, z.im]).collect();
    dict.set_item("mu", arrays::to_numpy(py, mu))?;
    dict.set_item("report", to_python(py, &outcome.report)?)?;
    Ok(dict)
}

/// Adds this module's functions.
pub fn register_functions(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(register, m)?)?;
    m.add_function(wrap_pyfunction!(resample_overlay, m)?)?;
    m.add_function(wrap_pyfunction!(register_images, m)?)?;
    Ok(())
}
