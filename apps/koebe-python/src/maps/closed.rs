//! Maps of closed surfaces: `sphere_map` (genus 0), `torus_map` (genus 1) and `hyperbolic_map`
//! (genus 2 and more).

use super::{choice, head, planar_output, run_map, timed, vertex_index, Coordinates, MapOutput};
use crate::arrays;
use crate::errors::Failure;
use koebe_conformal::distortion::{spatial_distortion, Outward};
use koebe_conformal::hyperbolic::{hyperbolic_uniformization, DiskMobius, HyperbolicOptions};
use koebe_conformal::planar_distortion;
use koebe_conformal::sphere::{
    spherical_conformal_map, SphereCenter, SphereLandmark, SphereOptions, SphereRefine,
};
use koebe_conformal::torus::torus_map as library_torus_map;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{json, Value};

/// `koebe sphere`: a closed genus-0 surface onto the unit sphere. `landmarks` are rows
/// `(vertex, x, y, z)`.
#[pyfunction]
#[pyo3(signature = (v, f, refine = "conformal", center = "area", landmarks = None, progress = None))]
fn sphere_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    refine: &str,
    center: &str,
    landmarks: Option<PyReadonlyArray2<'py, f64>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let refine_value = choice(
        "refine",
        refine,
        &[
            ("none", SphereRefine::None),
            ("conformal", SphereRefine::Conformal),
            ("angles", SphereRefine::Angles),
        ],
    )?;
    let center_value = choice(
        "center",
        center,
        &[("area", SphereCenter::Area), ("none", SphereCenter::None)],
    )?;
    let n = v.shape()[0];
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
    let method = format!("sphere-{refine}");
    run_map(py, &v, &f, progress, move |mesh, progress| {
        let options = SphereOptions::new()
            .with_refine(refine_value)
            .with_center(center_value)
            .with_landmarks(landmarks);
        let (map, seconds) = timed(|| Ok(spherical_conformal_map(mesh, &options)?))?;
        progress.report("measure", 0.9)?;
        let distortion =
            spatial_distortion(mesh, &map.positions, Outward::FromCenter([0.0; 3]))?.report;
        let mut report = head("method", &method, mesh, seconds);
        report
            .set("iterations", json!(map.iterations))
            .set("converged", json!(map.converged))
            .with_distortion(&distortion, false)
            .set("centroid_norm", json!(map.centroid_norm))
            .set("landmark_rms", json!(map.landmark_rms));
        Ok(MapOutput {
            coordinates: Coordinates::Sphere(map.positions),
            mesh: None,
            original_vertex: None,
            report: report.value(),
        })
    })
}

/// `koebe torus`: a closed genus-1 surface onto its flat torus, on the cut mesh (`domain="cut"`)
/// or re-cut to the parallelogram of 1 and tau (`domain="parallelogram"`).
#[pyfunction]
#[pyo3(signature = (v, f, domain = "cut", progress = None))]
fn torus_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    domain: &str,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let parallelogram = choice("domain", domain, &[("cut", false), ("parallelogram", true)])?;
    let domain = domain.to_string();
    run_map(py, &v, &f, progress, move |mesh, progress| {
        let (map, seconds) = timed(|| Ok(library_torus_map(mesh)?))?;
        progress.report("measure", 0.9)?;
        let distortion = planar_distortion(&map.cut.mesh, &map.uv)?.report;
        let (out_mesh, uv, original) = if parallelogram {
            let recut = map.parallelogram()?;
            (recut.mesh, recut.uv, None)
        } else {
            (
                map.cut.mesh.clone(),
                map.uv.clone(),
                Some(map.cut.original_vertex.clone()),
            )
        };
        let mut report = head("map", "torus", mesh, seconds);
        report
            .set("tau", json!(map.tau))
            .set("tau_unreduced", json!(map.tau_unreduced))
            .set("cycles", json!(map.cycles))
            .set("harmonic_residual", json!(map.harmonic_residual))
            .set("factorizations", json!(map.factorizations))
            .set("domain", json!(domain))
            .set("output_vertices", json!(out_mesh.vertex_count()))
            .set("output_faces", json!(out_mesh.face_count()));
        Ok(planar_output(
            report,
            &distortion,
            uv,
            Some(out_mesh),
            original,
        ))
    })
}

/// `koebe hyperbolic`: a closed surface of genus at least 2 onto its fundamental polygon in the
/// Poincare disk, with its Fuchsian generators in the report.
#[pyfunction]
#[pyo3(signature = (v, f, progress = None))]
fn hyperbolic_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    run_map(py, &v, &f, progress, move |mesh, progress| {
        let (map, seconds) = timed(|| {
            Ok(hyperbolic_uniformization(
                mesh,
                &HyperbolicOptions::default(),
            )?)
        })?;
        progress.report("measure", 0.9)?;
        let distortion = planar_distortion(&map.cut.mesh, &map.positions)?.report;
        let mut report = head("map", "hyperbolic", mesh, seconds);
        report.set("output_vertices", json!(map.cut.mesh.vertex_count()));
        if let Value::Object(measures) = json(&map.report)? {
            for (k, v) in measures {
                report.set(&k, v);
            }
        }
        let matrices = |g: &mut dyn Iterator<Item = &DiskMobius>| -> Vec<Value> {
            g.map(|m| json!(m.matrix())).collect()
        };
        report
            .set(
                "generators",
                json!(matrices(&mut map.generators.iter().map(|g| &g.mobius))),
            )
            .set(
                "generator_words",
                json(&map.generators.iter().map(|g| &g.word).collect::<Vec<_>>())?,
            )
            .set("relation", json(&map.relation)?)
            .set(
                "side_generators",
                json!(matrices(&mut map.side_generators.iter().map(|g| &g.mobius))),
            )
            .set(
                "side_generator_edges",
                json!(map
                    .side_generators
                    .iter()
                    .map(|g| g.edge)
                    .collect::<Vec<_>>()),
            )
            .set("side_relation", json(&map.side_relation)?)
            .set("polygon_sides", json!(map.sides.len()));
        // The layout's own count of flipped faces is kept beside the measured one.
        let layout_flipped = report.take("flipped_faces");
        report.with_distortion(&distortion, true);
        if let Some(flipped) = layout_flipped {
            report.set("layout_flipped_faces", flipped);
        }
        let original = map.cut.original_vertex.clone();
        Ok(MapOutput {
            coordinates: Coordinates::Plane(map.positions),
            mesh: Some(map.cut.mesh),
            original_vertex: Some(original),
            report: report.value(),
        })
    })
}

/// A library value as JSON.
fn json<T: serde::Serialize>(value: &T) -> Result<Value, Failure> {
    serde_json::to_value(value).map_err(|e| Failure::Other(format!("report: {e}")))
}

/// Adds this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sphere_map, m)?)?;
    m.add_function(wrap_pyfunction!(torus_map, m)?)?;
    m.add_function(wrap_pyfunction!(hyperbolic_map, m)?)?;
    Ok(())
}
