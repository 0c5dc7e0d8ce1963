//! Maps into the plane of surfaces with boundary: `disk_map`, `annulus_map`, `rectangle_map`,
//! `circle_domain_map`, `slit_map`, and the measure of any planar map, `distortion`.

use super::{choice, measured, planar_on_input, planar_output, run_map, vertex_index};
use crate::arrays;
use crate::errors::{guarded, Failure};
use crate::mesh::MeshArg;
use crate::reports::to_python;
use koebe_conformal::annulus::{annulus_map as library_annulus_map, AnnulusOptions};
use koebe_conformal::circle_domain::{
    circle_domain_map as library_circle_domain_map, CircleDomainOptions,
};
use koebe_conformal::quadrilateral::{equal_arc_corners, quadrilateral_map};
use koebe_conformal::slit::{circular_slit_map, parallel_slit_map, SlitOptions};
use koebe_conformal::{planar_distortion, DiskBoundary, DiskMethod, DiskOptions};
use koebe_job::options::Method;
use koebe_job::reports;
use numpy::PyReadonlyArray2;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{json, Value};

/// The disk methods by their command-line names.
pub const DISK_METHODS: &[(&str, Method)] = &[
    ("tutte", Method::Tutte),
    ("harmonic", Method::Harmonic),
    ("lscm", Method::Lscm),
    ("scp", Method::Scp),
    ("bff", Method::Bff),
];

/// The library's disk method of the command line's `method`.
pub fn disk_method(method: Method) -> DiskMethod {
    match method {
        Method::Tutte => DiskMethod::Tutte,
        Method::Harmonic => DiskMethod::Harmonic,
        Method::Lscm => DiskMethod::Lscm,
        Method::Scp => DiskMethod::Scp,
        // The area-preserving map starts from BFF onto the disk; it is not among DISK_METHODS.
        Method::Bff | Method::AreaPreserving => DiskMethod::Bff,
    }
}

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
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    method: &str,
    boundary: Option<&str>,
    corners: Option<Vec<i64>>,
    points: Option<PyReadonlyArray2<'py, f64>>,
    angles: Option<PyReadonlyArray2<'py, f64>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let method = choice("method", method, DISK_METHODS)?;
    let n = v.vertex_count();
    let boundary = boundary
        .map(|b| disk_boundary(b, corners, points, angles, n))
        .transpose()?;
    run_map(py, &v, f.as_ref(), progress, move |mesh, progress| {
        let mut options = DiskOptions::new(disk_method(method));
        if let Some(boundary) = boundary {
            options = options.with_boundary(boundary);
        }
        // Onto a polygon, on the mesh with the dividing edges of its sides split, as the
        // command line maps it.
        let (sided, report) = measured(
            mesh,
            progress,
            || Ok(reports::disk_map_on_sides(mesh, &options)?),
            |head, m| reports::measure_disk(head, method, m),
        )?;
        Ok(planar_output(sided.map.uv, sided.split, None, report))
    })
}

/// `koebe annulus`: onto `{r < |z| < 1}`.
#[pyfunction]
#[pyo3(signature = (v, f, outer_loop = None, progress = None))]
fn annulus_map<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    outer_loop: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    run_map(py, &v, f.as_ref(), progress, move |mesh, progress| {
        let options = AnnulusOptions { outer_loop };
        planar_on_input(
            mesh,
            progress,
            || Ok(library_annulus_map(mesh, &options)?),
            reports::measure_annulus,
        )
    })
}

/// `koebe rectangle`: a disk with `corners` `[a, b, c, d]` (or, with `auto_corners`, the four
/// boundary vertices at equal arc length that `--corners auto` picks), or a tube cut along its
/// shortest seam (`tube`), onto a rectangle.
#[pyfunction]
#[pyo3(signature = (v, f, corners = None, tube = false, auto_corners = false, progress = None))]
fn rectangle_map<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    corners: Option<Vec<i64>>,
    tube: bool,
    auto_corners: bool,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = v.vertex_count();
    let corners = match (corners, tube, auto_corners) {
        (Some(_), true, _) | (None, true, true) => {
            return Err(Failure::bad_input("give corners or tube=True, not both").into())
        }
        (Some(_), false, true) => {
            return Err(Failure::bad_input("give corners or corners='auto', not both").into())
        }
        (None, false, false) => {
            return Err(Failure::bad_input(
                "give corners [a, b, c, d] (boundary vertices in loop order), corners='auto' or tube=True",
            )
            .into())
        }
        (None, true, false) => None,
        (None, false, true) => Some(Corners::Auto),
        (Some(list), false, false) => {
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
            Some(Corners::Given(out))
        }
    };
    run_map(
        py,
        &v,
        f.as_ref(),
        progress,
        move |mesh, progress| match corners {
            Some(corners) => {
                let corners = match corners {
                    Corners::Given(c) => c,
                    Corners::Auto => equal_arc_corners(mesh)?,
                };
                // On the input, or on the input with its dividing edges split (its vertices
                // first, the split points after them).
                let (map, report) = measured(
                    mesh,
                    progress,
                    || Ok(quadrilateral_map(mesh, corners)?),
                    reports::measure_quadrilateral,
                )?;
                Ok(planar_output(map.uv, map.split, None, report))
            }
            None => {
                // The tube cut along its shortest seam onto [0, 1] x [0, module], as
                // `koebe rectangle --tube`.
                let (tube, report) = measured(
                    mesh,
                    progress,
                    || Ok(reports::tube_rectangle(mesh)?),
                    reports::measure_tube,
                )?;
                Ok(planar_output(tube.uv, Some(tube.mesh), None, report))
            }
        },
    )
}

/// The corners of a rectangle map: given, or picked as `koebe rectangle --corners auto` picks them.
enum Corners {
    Given([u32; 4]),
    Auto,
}

/// `koebe circle-domain`: onto the unit disk minus round disks, by Koebe's iteration.
#[pyfunction]
#[pyo3(signature = (v, f, outer_loop = None, progress = None))]
fn circle_domain_map<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    outer_loop: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    run_map(py, &v, f.as_ref(), progress, move |mesh, progress| {
        let options = CircleDomainOptions {
            outer_loop,
            ..CircleDomainOptions::default()
        };
        planar_on_input(
            mesh,
            progress,
            || Ok(library_circle_domain_map(mesh, &options)?),
            reports::measure_circle_domain,
        )
    })
}

/// `koebe slit --kind circular|parallel`.
#[pyfunction]
#[pyo3(signature = (v, f, kind, outer_loop = None, inner_loop = None, progress = None))]
fn slit_map<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    kind: &str,
    outer_loop: Option<usize>,
    inner_loop: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let circular = choice("kind", kind, &[("circular", true), ("parallel", false)])?;
    run_map(py, &v, f.as_ref(), progress, move |mesh, progress| {
        let options = SlitOptions {
            outer_loop,
            inner_loop,
        };
        if circular {
            planar_on_input(
                mesh,
                progress,
                || Ok(circular_slit_map(mesh, &options)?),
                reports::measure_circular_slit,
            )
        } else {
            let (map, report) = measured(
                mesh,
                progress,
                || Ok(parallel_slit_map(mesh, &options)?),
                reports::measure_parallel_slit,
            )?;
            let original = map.cut.original_vertex;
            Ok(planar_output(
                map.uv,
                Some(map.cut.mesh),
                Some(original),
                report,
            ))
        }
    })
}

/// The distortion measures of a planar map `uv` (`(n, 2)`) of the mesh `V`, `F`: the summary as
/// the map reports give it, and the per-face values.
#[pyfunction]
fn distortion<'py>(
    py: Python<'py>,
    v: MeshArg<'py>,
    f: Option<PyReadonlyArray2<'py, i64>>,
    uv: PyReadonlyArray2<'py, f64>,
) -> PyResult<Bound<'py, PyDict>> {
    let mesh = v.mesh(f.as_ref())?;
    let uv: Vec<[f64; 2]> = arrays::rows(&uv, "uv")?;
    let measured = py.detach(|| guarded(|| Ok(planar_distortion(&mesh, &uv)?)))?;
    let mut report = reports::distortion_fields(&measured.report);
    report.insert("faces".into(), json!(measured.report.faces));
    let dict = PyDict::new(py);
    dict.set_item("report", to_python(py, &Value::Object(report))?)?;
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
