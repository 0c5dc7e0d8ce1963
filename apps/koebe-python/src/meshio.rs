//! Files and meshes: `read_mesh`, `read_overlay`, `write_mesh`, `info` and `repair`.

use crate::arrays;
use crate::errors::{guarded, Failure};
use crate::reports::to_python;
use koebe_mesh::io::{read_mesh as library_read_mesh, read_overlay as library_read_overlay};
use koebe_mesh::io::{write_mesh as library_write_mesh, WriteOptions};
use koebe_mesh::repair::{repair as library_repair, RepairOptions, Weld};
use koebe_mesh::validate::topology_and_problems;
use numpy::{IntoPyArray, PyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::json;
use std::path::PathBuf;

/// Reads a mesh in any format Koebe reads (OBJ, OFF, PLY, STL, GIfTI, FreeSurfer; `.gz` allowed;
/// polygons fan-triangulated, coincident vertices of STL welded): a dictionary with `V`, `F`,
/// `uv` (OBJ texture coordinates, one per vertex, or `None`), `format`, `source_faces`,
/// `polygons_triangulated` and `welded_vertices`.
#[pyfunction]
fn read_mesh(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyDict>> {
    let loaded = py.detach(|| guarded(|| Ok(library_read_mesh(&path)?)))?;
    let dict = PyDict::new(py);
    let (v, f) = arrays::mesh_to_numpy(py, &loaded.mesh);
    dict.set_item("V", v)?;
    dict.set_item("F", f)?;
    dict.set_item("uv", loaded.uv.map(|uv| arrays::to_numpy(py, uv)))?;
    dict.set_item("format", format!("{:?}", loaded.format).to_lowercase())?;
    dict.set_item("source_faces", loaded.source_faces)?;
    dict.set_item("polygons_triangulated", loaded.polygons_triangulated)?;
    dict.set_item("welded_vertices", loaded.welded_vertices)?;
    Ok(dict)
}

/// Reads a per-vertex overlay (FreeSurfer curv, GIfTI shape/func or text, one value a line).
#[pyfunction]
fn read_overlay(py: Python<'_>, path: PathBuf) -> PyResult<Bound<'_, PyArray1<f64>>> {
    let values = py.detach(|| guarded(|| Ok(library_read_overlay(&path)?)))?;
    Ok(values.into_pyarray(py))
}

/// Writes `V`, `F` (and `uv`, `(n, 2)`, as OBJ `vt` or PLY `u`, `v`) in the format the name says.
#[pyfunction]
#[pyo3(signature = (path, v, f, uv = None))]
fn write_mesh(
    py: Python<'_>,
    path: PathBuf,
    v: PyReadonlyArray2<'_, f64>,
    f: PyReadonlyArray2<'_, i64>,
    uv: Option<PyReadonlyArray2<'_, f64>>,
) -> PyResult<()> {
    let mesh = arrays::mesh(&v, &f, false)?;
    let uv: Option<Vec<[f64; 2]>> = uv.map(|a| arrays::rows(&a, "uv")).transpose()?;
    py.detach(|| {
        guarded(|| {
            let options = WriteOptions {
                uv: uv.as_deref(),
                ..WriteOptions::default()
            };
            Ok(library_write_mesh(&path, &mesh, &options)?)
        })
    })?;
    Ok(())
}

/// Topology and validation findings of `V`, `F`, with the keys of `koebe info --json`.
#[pyfunction]
fn info<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
) -> PyResult<Bound<'py, PyAny>> {
    let mesh = arrays::mesh(&v, &f, false)?;
    let value = py.detach(|| {
        guarded(|| {
            let (topology, problems) = topology_and_problems(&mesh, None)?;
            Ok(json!({
                "vertices": topology.vertices,
                "faces": mesh.face_count(),
                "edges": topology.edges,
                "boundary_loops": topology.boundary_loop_count(),
                "components": topology.components,
                "euler_characteristic": topology.euler_characteristic,
                "genus": topology.genus,
                "orientable": topology.orientable,
                "manifold": topology.manifold,
                "problems": problems
                    .iter()
                    .map(|p| json!({"kind": p.kind.as_str(), "message": p.message}))
                    .collect::<Vec<_>>(),
            }))
        })
    })?;
    to_python(py, &value)
}

/// `koebe repair`: welds (exactly by default, within `weld_tolerance` of the bounding-box
/// diagonal, or not at all with `weld=False`), drops degenerate and duplicate faces, orients,
/// optionally keeps the largest component. Returns `V`, `F`, `vertex_map` and `face_map` (the
/// new index of each input vertex and face, -1 if removed) and `report`.
#[pyfunction]
#[pyo3(signature = (v, f, weld = true, weld_tolerance = None, largest_component = false))]
fn repair<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    weld: bool,
    weld_tolerance: Option<f64>,
    largest_component: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let weld = match (weld, weld_tolerance) {
        (false, Some(_)) => {
            return Err(Failure::bad_input("weld_tolerance needs weld=True").into());
        }
        (false, None) => Weld::Off,
        (true, Some(t)) if !(t.is_finite() && t >= 0.0) => {
            return Err(Failure::bad_input(format!(
                "weld_tolerance must be a finite fraction >= 0; got {t}"
            ))
            .into());
        }
        (true, Some(t)) => Weld::Relative(t),
        (true, None) => Weld::Exact,
    };
    let mesh = arrays::mesh(&v, &f, false)?;
    let options = RepairOptions::default()
        .with_weld(weld)
        .with_keep_largest_component(largest_component);
    let repaired = py.detach(|| guarded(|| Ok(library_repair(&mesh, &options)?)))?;
    let index =
        |m: &[Option<u32>]| -> Vec<i64> { m.iter().map(|x| x.map_or(-1, i64::from)).collect() };
    let r = &repaired.report;
    let report = json!({
        "welded_vertices": r.welded_vertices,
        "dropped_repeated_vertex_faces": r.dropped_repeated_vertex_faces,
        "dropped_degenerate_faces": r.dropped_degenerate_faces,
        "dropped_duplicate_faces": r.dropped_duplicate_faces,
        "dropped_components": r.dropped_components,
        "dropped_component_faces": r.dropped_component_faces,
        "flipped_faces": r.flipped_faces,
        "non_orientable_components": r.non_orientable_components,
        "removed_unreferenced_vertices": r.removed_unreferenced_vertices,
        "lines": r.lines,
    });
    let dict = PyDict::new(py);
    let (rv, rf) = arrays::mesh_to_numpy(py, &repaired.mesh);
    dict.set_item("V", rv)?;
    dict.set_item("F", rf)?;
    dict.set_item("vertex_map", index(&repaired.vertex_map).into_pyarray(py))?;
    dict.set_item("face_map", index(&repaired.face_map).into_pyarray(py))?;
    dict.set_item("report", to_python(py, &report)?)?;
    Ok(dict)
}

/// Adds this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(read_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(read_overlay, m)?)?;
    m.add_function(wrap_pyfunction!(write_mesh, m)?)?;
    m.add_function(wrap_pyfunction!(info, m)?)?;
    m.add_function(wrap_pyfunction!(repair, m)?)?;
    Ok(())
}
