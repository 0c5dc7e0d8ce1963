//! Maps into the plane of surfaces with boundary: `disk_map`, `annulus_map`, `rectangle_map`,
//! `circle_domain_map`, `slit_map`, and the measure of any planar map, `distortion`.

use super::{choice, head, planar_output, run_map, timed, vertex_index, MapOutput};
use crate::arrays;
use crate::errors::{guarded, Failure};
use crate::progress::Progress;
use crate::reports::{to_python, Report};
use koebe_conformal::annulus::{annulus_map as library_annulus_map, AnnulusOptions};
use koebe_conformal::circle_domain::{
    circle_domain_map as library_circle_domain_map, CircleDomainOptions,
};
use koebe_conformal::quadrilateral::quadrilateral_map;
use koebe_conformal::slit::{circular_slit_map, parallel_slit_map, SlitOptions};
use koebe_conformal::torus::recut_to_parallelogram;
use koebe_conformal::{
    disk_map as library_disk_map, planar_distortion, DiskBoundary, DiskMethod, DiskOptions,
};
use koebe_mesh::TriMesh;
use numpy::{PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{json, Value};
use std::f64::consts::TAU;

/// The disk methods by their command-line names.
pub const DISK_METHODS: &[(&str, DiskMethod)] = &[
    ("tutte", DiskMethod::Tutte),
    ("harmonic", DiskMethod::Harmonic),
    ("lscm", DiskMethod::Lscm),
    ("scp", DiskMethod::Scp),
    ("bff", DiskMethod::Bff),
];

/// A disk boundary from the keywords: `free`, `disk`, `polygon` (with `corners` and `points`)
/// or `angles` (with `angles`, rows `vertex degrees`), as `koebe disk --boundary` reads them.
pub fn disk_boundary(
    kind: &str,
    corners: Option<Vec<i64>>,
    points: Option<PyReadonlyArray2<'_, f64>>,
    angles: Option<PyReadonlyArray2<'_, f64>>,
    vertex_count: usize,
) -> Result<DiskBoundary, Failure> {
    match kind {
        "free" => Ok(DiskBoundary::Free),
        "disk" => Ok(DiskBoundary::Disk),
        "polygon" => {
            let (Some(corners), Some(points)) = (corners, points) else {
                return Err(Failure::bad_input(
                    "boundary 'polygon' needs corners (boundary vertices) and points (one (x, y) per corner)",
                ));
            };
            let points: Vec<[f64; 2]> = arrays::rows(&points, "points")?;
            arrays::finite(&points, "points")?;
            let corners = corners
                .iter()
                .map(|&c| vertex_index(c, vertex_count, "polygon corner"))
                .collect::<Result<_, _>>()?;
            Ok(DiskBoundary::Polygon { points, corners })
        }
        "angles" => {
            let Some(angles) = angles else {
                return Err(Failure::bad_input(
                    "boundary 'angles' needs angles: rows (vertex, exterior angle in degrees)",
                ));
            };
            let rows: Vec<[f64; 2]> = arrays::rows(&angles, "angles")?;
            rows.iter()
                .map(|&[v, degrees]| {
                    if v.fract() != 0.0 || !degrees.is_finite() {
                        return Err(Failure::bad_input(format!(
                            "angles: ({v}, {degrees}) is not (vertex, degrees)"
                        )));
                    }
                    Ok((
                        vertex_index(v as i64, vertex_count, "angle vertex")?,
                        degrees.to_radians(),
                    ))
                })
                .collect::<Result<_, _>>()
                .map(DiskBoundary::Angles)
        }
        other => Err(Failure::bad_input(format!(
            "unknown boundary '{other}': expected free, disk, polygon or angles"
        ))),
    }
}

/// `koebe disk`: the disk map by `method` with `boundary`.
#[pyfunction]
#[pyo3(signature = (v, f, method = "bff", boundary = None, corners = None, points = None, angles = None, progress = None))]
#[allow(clippy::too_many_arguments)]
fn disk_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    method: &str,
    boundary: Option<&str>,
    corners: Option<Vec<i64>>,
    points: Option<PyReadonlyArray2<'py, f64>>,
    angles: Option<PyReadonlyArray2<'py, f64>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let method_value = choice("method", method, DISK_METHODS)?;
    let n = v.shape()[0];
    let boundary = boundary
        .map(|b| disk_boundary(b, corners, points, angles, n))
        .transpose()?;
    let name = method.to_string();
    run_map(py, &v, &f, progress, move |mesh, progress| {
        let mut options = DiskOptions::new(method_value);
        if let Some(boundary) = boundary {
            options = options.with_boundary(boundary);
        }
        let (map, seconds) = timed(|| Ok(library_disk_map(mesh, &options)?))?;
        progress.report("measure", 0.9)?;
        let distortion = planar_distortion(mesh, &map.uv)?.report;
        let mut report = head("method", &name, mesh, seconds);
        report.with_distortion(&distortion, true);
        report
            .set("solve", json!(map.solve))
            .set("mollification", json!(map.mollification))
            .set("mollified_faces", json!(map.mollified_faces))
            .set("zero_area_faces", json!(distortion.zero_area_source_faces))
            .set("fold_repair", json!(map.fold_repair))
            .set("fallback_from", json!(map.fallback_from))
            .set("map_method", json!(map.method));
        Ok(MapOutput {
            coordinates: super::Coordinates::Plane(map.uv),
            mesh: None,
            original_vertex: None,
            report: report.value(),
        })
    })
}

/// `koebe annulus`: onto `{r < |z| < 1}`.
#[pyfunction]
#[pyo3(signature = (v, f, outer_loop = None, progress = None))]
fn annulus_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    outer_loop: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    run_map(py, &v, &f, progress, move |mesh, progress| {
        let options = AnnulusOptions { outer_loop };
        let (map, seconds) = timed(|| Ok(library_annulus_map(mesh, &options)?))?;
        progress.report("measure", 0.9)?;
        let distortion = planar_distortion(mesh, &map.uv)?.report;
        let mut report = head("map", "annulus", mesh, seconds);
        report
            .set("modulus", json!(map.modulus))
            .set("inner_radius", json!(map.inner_radius))
            .set("conjugate_period", json!(map.conjugate_period))
            .set("dirichlet_energy", json!(map.dirichlet_energy))
            .set("harmonic_residual", json!(map.harmonic_residual))
            .set("inner_loop_vertices", json!(map.inner_loop.len()))
            .set("outer_loop_vertices", json!(map.outer_loop.len()))
            .set("factorizations", json!(map.factorizations));
        Ok(planar_output(report, &distortion, map.uv, None, None))
    })
}

/// `koebe rectangle`: a disk with `corners` `[a, b, c, d]`, or a tube cut along its shortest
/// seam (`tube`), onto a rectangle.
#[pyfunction]
#[pyo3(signature = (v, f, corners = None, tube = false, progress = None))]
fn rectangle_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    corners: Option<Vec<i64>>,
    tube: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = v.shape()[0];
    let corners = match (corners, tube) {
        (Some(_), true) => {
            return Err(Failure::bad_input("give corners or tube=True, not both").into())
        }
        (None, false) => {
            return Err(Failure::bad_input(
                "give corners [a, b, c, d] (boundary vertices in loop order) or tube=True",
            )
            .into())
        }
        (None, true) => None,
        (Some(list), false) => {
            let [a, b, c, d] = list[..] else {
                return Err(Failure::bad_input(format!(
                    "corners needs four vertex indices a, b, c, d; got {}",
                    list.len()
                ))
                .into());
            };
            let mut out = [0u32; 4];
            for (o, x) in out.iter_mut().zip([a, b, c, d]) {
                *o = vertex_index(x, n, "corner")? as u32;
            }
            Some(out)
        }
    };
    run_map(py, &v, &f, progress, move |mesh, progress| match corners {
        Some(corners) => {
            let (map, seconds) = timed(|| Ok(quadrilateral_map(mesh, corners)?))?;
            progress.report("measure", 0.9)?;
            let distortion = planar_distortion(mesh, &map.uv)?.report;
            let mut report = head("map", "quadrilateral", mesh, seconds);
            report
                .set("module", json!(map.module))
                .set("module_from_first", json!(map.module_from_first))
                .set("module_from_second", json!(map.module_from_second))
                .set("corners", json!(map.corners))
                .set("factorizations", json!(map.factorizations));
            Ok(planar_output(report, &distortion, map.uv, None, None))
        }
        None => tube_rectangle(mesh, progress),
    })
}

/// The tube cut along its shortest seam onto `[0, 1] x [0, module]`: the annulus map's
/// log-polar coordinates, re-cut along a straight line so the image is exactly the rectangle
/// (as `koebe rectangle --tube`).
fn tube_rectangle(mesh: &TriMesh, progress: &Progress) -> Result<MapOutput, Failure> {
    let ((map, recut, width), seconds) = timed(|| {
        let map = library_annulus_map(mesh, &AnnulusOptions::default())?;
        let width = -map.inner_radius.ln();
        let corner = map
            .outer_loop
            .first()
            .and_then(|&v| map.log_polar.get(v as usize))
            .map_or(0.0, |p| p[1]);
        let recut = recut_to_parallelogram(
            &map.cut.mesh,
            &map.log_polar,
            [-width, corner],
            [[width, 0.0], [0.0, TAU]],
        )?;
        Ok((map, recut, width))
    })?;
    progress.report("measure", 0.9)?;
    let distortion = planar_distortion(&map.cut.mesh, &map.log_polar)?.report;
    let uv: Vec<[f64; 2]> = recut
        .uv
        .iter()
        .map(|p| [p[0] / width, p[1] / width])
        .collect();
    let mut report = head("map", "tube", mesh, seconds);
    report
        .set("module", json!(TAU / width))
        .set("annulus_modulus", json!(map.modulus))
        .set(
            "seam_vertices",
            json!(map.cut.mesh.vertex_count() - mesh.vertex_count()),
        )
        .set("output_vertices", json!(recut.mesh.vertex_count()))
        .set("output_faces", json!(recut.mesh.face_count()))
        .set("factorizations", json!(map.factorizations));
    Ok(planar_output(
        report,
        &distortion,
        uv,
        Some(recut.mesh),
        None,
    ))
}

/// `koebe circle-domain`: onto the unit disk minus round disks, by Koebe's iteration.
#[pyfunction]
#[pyo3(signature = (v, f, outer_loop = None, progress = None))]
fn circle_domain_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    outer_loop: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    run_map(py, &v, &f, progress, move |mesh, progress| {
        let options = CircleDomainOptions {
            outer_loop,
            ..CircleDomainOptions::default()
        };
        let (map, seconds) = timed(|| Ok(library_circle_domain_map(mesh, &options)?))?;
        progress.report("measure", 0.9)?;
        let distortion = planar_distortion(mesh, &map.uv)?.report;
        let circles: Vec<Value> = map
            .circles
            .iter()
            .map(|c| json!({ "center": c.center, "radius": c.radius }))
            .collect();
        let mut report = head("map", "circle_domain", mesh, seconds);
        report
            .set("circles", Value::Array(circles))
            .set("circle_loops", json!(map.circle_loops))
            .set("iterations", json!(map.iterations))
            .set("converged", json!(map.converged))
            .set("max_circularity_error", json!(map.max_circularity_error))
            .set(
                "circularity_error_per_step",
                json!(map.circularity_error_per_step),
            )
            .set("numeric_factorizations", json!(map.numeric_factorizations))
            .set(
                "symbolic_factorizations",
                json!(map.symbolic_factorizations),
            )
            .set("fill_vertices", json!(map.fill_vertices));
        Ok(planar_output(report, &distortion, map.uv, None, None))
    })
}

/// `koebe slit --kind circular|parallel`.
#[pyfunction]
#[pyo3(signature = (v, f, kind, outer_loop = None, inner_loop = None, progress = None))]
fn slit_map<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    kind: &str,
    outer_loop: Option<usize>,
    inner_loop: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let circular = choice("kind", kind, &[("circular", true), ("parallel", false)])?;
    run_map(py, &v, &f, progress, move |mesh, progress| {
        let options = SlitOptions {
            outer_loop,
            inner_loop,
        };
        if circular {
            let (map, seconds) = timed(|| Ok(circular_slit_map(mesh, &options)?))?;
            progress.report("measure", 0.9)?;
            let distortion = planar_distortion(mesh, &map.uv)?.report;
            let mut report = head("map", "circular_slit", mesh, seconds);
            report
                .set("outer_loop", json!(map.outer_loop))
                .set("inner_loop", json!(map.inner_loop))
                .set("inner_radius", json!(map.inner_radius))
                .set("slits", json!(map.slits))
                .set("conjugate_periods", json!(map.conjugate_periods))
                .set("loop_values", json!(map.loop_values))
                .set("harmonic_residual", json!(map.harmonic_residual))
                .set("factorizations", json!(map.factorizations));
            Ok(planar_output(report, &distortion, map.uv, None, None))
        } else {
            let (map, seconds) = timed(|| Ok(parallel_slit_map(mesh, &options)?))?;
            progress.report("measure", 0.9)?;
            let distortion = planar_distortion(&map.cut.mesh, &map.uv)?.report;
            let mut report = head("map", "parallel_slit", mesh, seconds);
            report
                .set("outer_loop", json!(map.outer_loop))
                .set("inner_loop", json!(map.inner_loop))
                .set("width", json!(map.width))
                .set("height", json!(map.height))
                .set("slits", json!(map.slits))
                .set("conjugate_periods", json!(map.conjugate_periods))
                .set("harmonic_residual", json!(map.harmonic_residual))
                .set("factorizations", json!(map.factorizations));
            let original = map.cut.original_vertex.clone();
            Ok(planar_output(
                report,
                &distortion,
                map.uv,
                Some(map.cut.mesh),
                Some(original),
            ))
        }
    })
}

/// The distortion measures of a planar map `uv` (`(n, 2)`) of the mesh `V`, `F`: the summary as
/// the map reports give it, and the per-face values.
#[pyfunction]
fn distortion<'py>(
    py: Python<'py>,
    v: PyReadonlyArray2<'py, f64>,
    f: PyReadonlyArray2<'py, i64>,
    uv: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mesh = arrays::mesh(&v, &f, true)?;
    let uv: Vec<[f64; 2]> = arrays::rows(&uv, "uv")?;
    let measured = py.detach(|| guarded(|| Ok(planar_distortion(&mesh, &uv)?)))?;
    let mut report = Report::new(json!({}));
    report
        .set("faces", json!(measured.report.faces))
        .with_distortion(&measured.report, true);
    let dict = PyDict::new(py);
    dict.set_item("report", to_python(py, &report.value())?)?;
    let per_face = &measured.per_face;
    let column = |values: &[f64]| numpy::IntoPyArray::into_pyarray(values.to_vec(), py);
    dict.set_item("qc_distortion", column(&per_face.qc_distortion))?;
    dict.set_item("beltrami_abs", column(&per_face.beltrami_abs))?;
    dict.set_item("log_area_ratio", column(&per_face.log_area_ratio))?;
    dict.set_item(
        "angle_error_deg",
        arrays::to_numpy(py, per_face.angle_error_deg.clone()),
    )?;
    dict.set_item(
        "flipped",
        numpy::IntoPyArray::into_pyarray(per_face.flipped.clone(), py),
    )?;
    Ok(dict)
}

/// Adds this module's functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(disk_map, m)?)?;
    m.add_function(wrap_pyfunction!(annulus_map, m)?)?;
    m.add_function(wrap_pyfunction!(rectangle_map, m)?)?;
    m.add_function(wrap_pyfunction!(circle_domain_map, m)?)?;
    m.add_function(wrap_pyfunction!(slit_map, m)?)?;
    m.add_function(wrap_pyfunction!(distortion, m)?)?;
    Ok(())
}
