//! One function per map, with the command line's options as keywords and its report as the
//! result's `report`. Each runs the library exactly as the command does (same options, same
//! calls), so the coordinates are the same to the bit, and measures and reports the map with the
//! command's own measuring step (`koebe_job::reports::measure_*`), so the report has the same
//! keys and values (but `input`, which is `None` for arrays, and `seconds`).
//!
//! Registration, remeshing and routing functions join here as their crates land: a module beside
//! `planar` and `closed` whose functions build a [`MapOutput`] and are listed in [`register`].

mod closed;
mod flow;
pub mod planar;

use crate::arrays;
use crate::errors::Failure;
use crate::mesh::MeshArg;
use crate::progress::Progress;
use crate::reports::to_python;
use koebe_job::reports::{Expansion, Measured, ReportHead};
use koebe_job::JobError;
use koebe_mesh::TriMesh;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::time::Instant;

/// Where a map puts the vertices.
pub enum Coordinates {
    /// The plane or the Poincare disk: `uv`, one row per vertex of the output mesh.
    Plane(Vec<[f64; 2]>),
    /// The unit sphere: `points`, one row per vertex of the output mesh.
    Sphere(Vec<[f64; 3]>),
}

/// What a map call returns: coordinates, the mesh they are on where it is not the input (a cut
/// or re-cut mesh), and the report.
pub struct MapOutput {
    /// The coordinates.
    pub coordinates: Coordinates,
    /// The output mesh when the map cuts the surface open; `None`: the input mesh.
    pub mesh: Option<TriMesh>,
    /// For each vertex of `mesh`, the input vertex it copies (where the library says so).
    pub original_vertex: Option<Vec<u32>>,
    /// The command line's report.
    pub report: serde_json::Value,
    /// What the command line prints as warnings (a call that went through, with a caveat).
    pub warnings: Vec<String>,
}

/// Takes the mesh of `v` (a built `koebe.Mesh`, or the arrays `V`, `F`), runs `work` on it with
/// the GIL released and panics caught, and returns the output as a dictionary with `uv` or
/// `points`, `V` and `F` of a cut mesh, `original_vertex` and `report`.
///
/// Vertices no face uses are carried as the command line's jobs carry them: the map is of the
/// mesh without them, and its output comes back in the input's numbering ([`expanded`]).
pub fn run_map<'py>(
    py: Python<'py>,
    v: &MeshArg<'_>,
    f: Option<&PyReadonlyArray2<'_, i64>>,
    progress: Option<Py<PyAny>>,
    work: impl FnOnce(&TriMesh, &Progress) -> Result<MapOutput, Failure> + Send,
) -> PyResult<Bound<'py, PyDict>> {
    let mesh = v.mesh(f)?;
    let progress = Progress::new(progress);
    let output = py.detach(|| {
        progress.run("map", || match Expansion::of(&mesh) {
            None => work(&mesh, &progress),
            Some((compact, expansion)) => Ok(expanded(work(&compact, &progress)?, &expansion)),
        })
    })?;
    output_to_python(py, output)
}

/// The output of a map of the mesh without its unused vertices in the input's numbering, as the
/// command line writes it: coordinates on the input get a NaN row for each unused vertex;
/// coordinates on a mesh of the map's own (cut or split) keep that mesh's numbering, and its
/// `original_vertex` names input vertices; the report counts the input's vertices (`vertices`)
/// and the unused ones (`unreferenced_vertices`), with the command line's warning.
fn expanded(mut output: MapOutput, expansion: &Expansion) -> MapOutput {
    if output.mesh.is_none() {
        match &mut output.coordinates {
            Coordinates::Plane(uv) => *uv = expansion.rows(uv, [f64::NAN; 2]),
            Coordinates::Sphere(points) => *points = expansion.rows(points, [f64::NAN; 3]),
        }
    }
    if let Some(original) = &mut output.original_vertex {
        for v in original.iter_mut() {
            *v = expansion.input_id(*v);
        }
    }
    let warning = expansion.annotate(&mut output.report);
    output.warnings.push(warning);
    output
}

/// The dictionary of a [`MapOutput`].
pub fn output_to_python(py: Python<'_>, output: MapOutput) -> PyResult<Bound<'_, PyDict>> {
    let dict = PyDict::new(py);
    match output.coordinates {
        Coordinates::Plane(uv) => dict.set_item("uv", arrays::to_numpy(py, uv))?,
        Coordinates::Sphere(points) => dict.set_item("points", arrays::to_numpy(py, points))?,
    }
    if let Some(mesh) = &output.mesh {
        let (v, f) = arrays::mesh_to_numpy(py, mesh);
        dict.set_item("V", v)?;
        dict.set_item("F", f)?;
    }
    if let Some(original) = output.original_vertex {
        let original: Vec<i64> = original.into_iter().map(i64::from).collect();
        dict.set_item(
            "original_vertex",
            numpy::IntoPyArray::into_pyarray(original, py),
        )?;
    }
    dict.set_item("report", to_python(py, &output.report)?)?;
    dict.set_item("warnings", output.warnings)?;
    Ok(dict)
}

/// Times `map`, in seconds, as the command line does (the map alone, not the measures).
pub fn timed<T>(map: impl FnOnce() -> Result<T, Failure>) -> Result<(T, f64), Failure> {
    let start = Instant::now();
    let value = map()?;
    Ok((value, start.elapsed().as_secs_f64()))
}

/// Runs `map` on `mesh`, timed as the command line times it (the map alone), then `measure`, the
/// command's measuring step (one of `koebe_job::reports::measure_*`), with a head naming no input
/// file; returns the map and its report.
pub fn measured<M>(
    mesh: &TriMesh,
    progress: &Progress,
    map: impl FnOnce() -> Result<M, Failure>,
    measure: impl FnOnce(&ReportHead<'_>, &M) -> Result<Measured, JobError>,
) -> Result<(M, serde_json::Value), Failure> {
    let (value, seconds) = timed(map)?;
    progress.report("measure", 0.0)?;
    let measured = measure(&ReportHead::new(None, mesh, seconds), &value)?;
    Ok((value, measured.report))
}

/// A library map whose coordinates `uv` are on the input mesh.
pub trait OnInput {
    /// The coordinates, one per input vertex, taken out of the map.
    fn into_uv(self) -> Vec<[f64; 2]>;
}

macro_rules! on_input {
    ($($map:ty),*) => {$(
        impl OnInput for $map {
            fn into_uv(self) -> Vec<[f64; 2]> {
                self.uv
            }
        }
    )*};
}

on_input!(
    koebe_conformal::annulus::AnnulusMap,
    koebe_conformal::circle_domain::CircleDomainMap,
    koebe_conformal::slit::CircularSlitMap
);

/// A planar map of the input mesh, [`measured`] by `measure`, as its output.
pub fn planar_on_input<M: OnInput>(
    mesh: &TriMesh,
    progress: &Progress,
    map: impl FnOnce() -> Result<M, Failure>,
    measure: impl FnOnce(&ReportHead<'_>, &M) -> Result<Measured, JobError>,
) -> Result<MapOutput, Failure> {
    let (map, report) = measured(mesh, progress, map, measure)?;
    Ok(planar_output(map.into_uv(), None, None, report))
}

/// A planar map's output: `uv` on `mesh` (`None`: the input), with its report.
pub fn planar_output(
    uv: Vec<[f64; 2]>,
    mesh: Option<TriMesh>,
    original_vertex: Option<Vec<u32>>,
    report: serde_json::Value,
) -> MapOutput {
    MapOutput {
        coordinates: Coordinates::Plane(uv),
        mesh,
        original_vertex,
        report,
        warnings: Vec::new(),
    }
}

/// Parses one of `choices` (`name` in the message), or fails listing them.
pub fn choice<T: Copy>(name: &str, value: &str, choices: &[(&str, T)]) -> Result<T, Failure> {
    choices
        .iter()
        .find(|(n, _)| *n == value)
        .map(|&(_, t)| t)
        .ok_or_else(|| {
            let names: Vec<&str> = choices.iter().map(|(n, _)| *n).collect();
            Failure::bad_input(format!(
                "unknown {name} '{value}': expected one of {}",
                names.join(", ")
            ))
        })
}

/// A vertex index given by the caller, checked against `vertex_count`.
pub fn vertex_index(value: i64, vertex_count: usize, role: &str) -> Result<usize, Failure> {
    if value < 0 || value as u64 >= vertex_count as u64 {
        return Err(Failure::bad_input(format!(
            "{role} {value} is out of range (the mesh has {vertex_count} vertices)"
        )));
    }
    Ok(value as usize)
}

/// Adds every map function to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    planar::register(m)?;
    closed::register(m)?;
    flow::register(m)
}
