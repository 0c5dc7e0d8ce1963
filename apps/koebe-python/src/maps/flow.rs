//! The curvature flows: `flatten` (cone flattening, `koebe flatten`) and `ricci_flow`
//! (`koebe ricci`), computed and reported by the same functions as the command's job.

use super::{choice, run_map, vertex_index, Coordinates, MapOutput};
use crate::arrays;
use crate::errors::Failure;
use crate::mesh::MeshArg;
use koebe_job::options::{Flow, Scheme};
use koebe_job::reports::{self, Cones, Domain, FlowRun, Target};
use koebe_job::JobError;
use koebe_mesh::TriMesh;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// How the mesh is named in the messages of errors and warnings.
const LABEL: &str = "the mesh";

/// `koebe flatten --cones SPEC [--quarter-turns]`: `cones` is the command line's `none`,
/// `auto:N` or a cone file; `cone_rows` (rows `vertex, curvature`) give the cones directly.
#[pyfunction]
#[pyo3(signature = (v, f, cones = None, cone_rows = None, quarter_turns = false, progress = None))]
fn flatten<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    cones: Option<&str>,
    cone_rows: Option<PyReadonlyArray2<'py, f64>>,
    quarter_turns: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = v.vertex_count();
    let given = match cone_rows {
        Some(rows) => {
            let rows: Vec<[f64; 2]> = arrays::rows(&rows, "cones")?;
            let cones = rows
                .iter()
                .map(|&[vertex, curvature]| {
                    if vertex.fract() != 0.0 || !curvature.is_finite() {
                        return Err(Failure::bad_input(format!(
                            "cones: ({vertex}, {curvature}) is not (vertex, curvature in radians)"
                        )));
                    }
                    Ok((vertex_index(vertex as i64, n, "cone vertex")?, curvature))
                })
                .collect::<Result<_, _>>()?;
            Some(Cones::Given(cones))
        }
        None => None,
    };
    let spec = cones.map(str::to_string);
    run_map(py, &v, f.as_ref(), progress, move |mesh, _| {
        let n = mesh.vertex_count();
        let cones = given_or_parsed(given, spec, Some("none"), "the cones", |s| {
            Cones::parse(s, n)
        })?;
        let flow = reports::flatten_surface(mesh, LABEL, cones, quarter_turns)?;
        flow_output(mesh, flow)
    })
}

/// `koebe ricci --target SPEC --flow FLOW --scheme SCHEME`: `target` is `flat`, `sphere`,
/// `hyperbolic` or a curvature file; `curvatures` (one per vertex) give the target directly.
#[pyfunction]
#[pyo3(signature = (v, f, target = None, curvatures = None, flow = "yamabe", scheme = "tangency", progress = None))]
#[allow(clippy::too_many_arguments)]
fn ricci_flow<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    target: Option<&str>,
    curvatures: Option<PyReadonlyArray1<'py, f64>>,
    flow: &str,
    scheme: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let flow = choice(
        "flow",
        flow,
        &[("yamabe", Flow::Yamabe), ("packing", Flow::Packing)],
    )?;
    let scheme = choice(
        "scheme",
        scheme,
        &[
            ("tangency", Scheme::Tangency),
            ("thurston", Scheme::Thurston),
            ("inversive", Scheme::Inversive),
        ],
    )?;
    let n = v.vertex_count();
    let given = match curvatures {
        Some(k) => {
            let k = arrays::values(&k, "curvatures")?.to_vec();
            if k.len() != n {
                return Err(Failure::bad_input(format!(
                    "curvatures has {} values, but the mesh has {n} vertices",
                    k.len()
                ))
                .into());
            }
            if let Some(i) = k.iter().position(|x| !x.is_finite()) {
                return Err(Failure::bad_input(format!("curvatures[{i}] is not finite")).into());
            }
            Some(Target::Curvatures(k))
        }
        None => None,
    };
    let spec = target.map(str::to_string);
    run_map(py, &v, f.as_ref(), progress, move |mesh, _| {
        let n = mesh.vertex_count();
        let target = given_or_parsed(given, spec, None, "the target", |s| Target::parse(s, n))?;
        let flow = reports::ricci_flow(mesh, LABEL, &target, flow, scheme)?;
        flow_output(mesh, flow)
    })
}

/// The value given as an array, or parsed by `parse` from the command line's specification
/// `spec` (`default` when neither is given); `what` names it in errors.
fn given_or_parsed<T>(
    given: Option<T>,
    spec: Option<String>,
    default: Option<&str>,
    what: &str,
    parse: impl FnOnce(&str) -> Result<T, JobError>,
) -> Result<T, Failure> {
    match (given, spec) {
        (Some(_), Some(_)) => Err(Failure::bad_input(format!(
            "give {what} as a specification or as an array, not both"
        ))),
        (Some(given), None) => Ok(given),
        (None, Some(spec)) => Ok(parse(&spec)?),
        (None, None) => match default {
            Some(spec) => Ok(parse(spec)?),
            None => Err(Failure::bad_input(format!("give {what}"))),
        },
    }
}

/// A flow's layout, measured and reported as the command's job does.
fn flow_output(mesh: &TriMesh, flow: FlowRun) -> Result<MapOutput, Failure> {
    let report = reports::measure_flow(None, mesh, LABEL, &flow)?.report;
    let layout = flow.layout;
    let coordinates = match flow.domain {
        Domain::Sphere(points) => Coordinates::Sphere(points),
        Domain::Plane | Domain::Poincare => Coordinates::Plane(layout.uv),
    };
    Ok(MapOutput {
        coordinates,
        mesh: Some(layout.mesh),
        original_vertex: Some(layout.original_vertex),
        report,
        warnings: flow.warnings,
    })
}

/// Adds this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(flatten, m)?)?;
    m.add_function(wrap_pyfunction!(ricci_flow, m)?)?;
    Ok(())
}
