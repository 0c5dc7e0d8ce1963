//! Maps of closed surfaces: `sphere_map` (genus 0), `torus_map` (genus 1) and `hyperbolic_map`
//! (genus 2 and more).

use super::{choice, measured, planar_output, run_map, vertex_index, Coordinates, MapOutput};
use crate::arrays;
use crate::errors::Failure;
use crate::mesh::MeshArg;
use koebe_conformal::hyperbolic::{hyperbolic_uniformization, HyperbolicOptions};
use koebe_conformal::sphere::{
    spherical_conformal_map, SphereCenter, SphereLandmark, SphereOptions, SphereRefine,
};
use koebe_conformal::torus::torus_map as library_torus_map;
use koebe_job::options::{Refine, TorusDomain};
use koebe_job::reports;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// `koebe sphere`: a closed genus-0 surface onto the unit sphere. `landmarks` are rows
/// `(vertex, x, y, z)`.
#[pyfunction]
#[pyo3(signature = (v, f, refine = "conformal", center = "area", landmarks = None, progress = None))]
fn sphere_map<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    refine: &str,
    center: &str,
    landmarks: Option<PyReadonlyArray2<'py, f64>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (refine, refine_value) = choice(
        "refine",
        refine,
        &[
            ("none", (Refine::None, SphereRefine::None)),
            ("conformal", (Refine::Conformal, SphereRefine::Conformal)),
            ("angles", (Refine::Angles, SphereRefine::Angles)),
        ],
    )?;
    let center_value = choice(
        "center",
        center,
        &[("area", SphereCenter::Area), ("none", SphereCenter::None)],
    )?;
    let n = v.vertex_count();
    let landmarks = match landmarks {
        None => Vec::new(),
        Some(rows) => {
            let rows: Vec<[f64; 4]> = arrays::rows(&rows, "landmarks")?;
            arrays::finite(&rows, "landmarks")?;
            rows.iter()
                .map(|&[vertex, x, y, z]| {
                    if vertex.fract() != 0.0 {
                        return Err(Failure::bad_input(format!(
                            "landmarks: '{vertex}' is not a vertex index"
                        )));
                    }
                    Ok(SphereLandmark {
                        vertex: vertex_index(vertex as i64, n, "landmark vertex")? as u32,
                        target: [x, y, z],
                    })
                })
                .collect::<Result<_, _>>()?
        }
    };
    run_map(py, &v, f.as_ref(), progress, move |mesh, progress| {
        let options = SphereOptions::new()
            .with_refine(refine_value)
            .with_center(center_value)
            .with_landmarks(landmarks);
        let (map, report) = measured(
            mesh,
            progress,
            || Ok(spherical_conformal_map(mesh, &options)?),
            |head, m| reports::measure_sphere(head, refine, m),
        )?;
        Ok(MapOutput {
            coordinates: Coordinates::Sphere(map.positions),
            mesh: None,
            original_vertex: None,
            report,
            warnings: Vec::new(),
        })
    })
}

/// `koebe torus`: a closed genus-1 surface onto its flat torus, on the cut mesh (`domain="cut"`)
/// or re-cut to the parallelogram of 1 and tau (`domain="parallelogram"`).
#[pyfunction]
#[pyo3(signature = (v, f, domain = "cut", progress = None))]
fn torus_map<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    domain: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let domain = choice(
        "domain",
        domain,
        &[
            ("cut", TorusDomain::Cut),
            ("parallelogram", TorusDomain::Parallelogram),
        ],
    )?;
    run_map(py, &v, f.as_ref(), progress, move |mesh, progress| {
        // The mesh the coordinates are written on (the cut mesh, or the parallelogram re-cut
        // from it), which the report counts.
        let mut written = None;
        let (map, report) = measured(
            mesh,
            progress,
            || Ok(library_torus_map(mesh)?),
            |head, map| {
                let (out_mesh, uv) = match domain {
                    TorusDomain::Parallelogram => {
                        let recut = map.parallelogram()?;
                        (recut.mesh, recut.uv)
                    }
                    TorusDomain::Cut => (map.cut.mesh.clone(), map.uv.clone()),
                };
                let output = (out_mesh.vertex_count(), out_mesh.face_count());
                written = Some((out_mesh, uv));
                reports::measure_torus(head, map, domain, output)
            },
        )?;
        let (out_mesh, uv) = written.expect("the torus map was measured");
        let original = matches!(domain, TorusDomain::Cut).then_some(map.cut.original_vertex);
        Ok(planar_output(uv, Some(out_mesh), original, report))
    })
}

/// `koebe hyperbolic`: a closed surface of genus at least 2 onto its fundamental polygon in the
/// Poincare disk, with its Fuchsian generators in the report.
#[pyfunction]
#[pyo3(signature = (v, f, progress = None))]
fn hyperbolic_map<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    run_map(py, &v, f.as_ref(), progress, move |mesh, progress| {
        let (map, report) = measured(
            mesh,
            progress,
            || {
                Ok(hyperbolic_uniformization(
                    mesh,
                    &HyperbolicOptions::default(),
                )?)
            },
            reports::measure_hyperbolic,
        )?;
        let original = map.cut.original_vertex;
        Ok(planar_output(
            map.positions,
            Some(map.cut.mesh),
            Some(original),
            report,
        ))
    })
}

/// Adds this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sphere_map, m)?)?;
    m.add_function(wrap_pyfunction!(torus_map, m)?)?;
    m.add_function(wrap_pyfunction!(hyperbolic_map, m)?)?;
    Ok(())
}
