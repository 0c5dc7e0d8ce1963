//! `disk`: the maps of a topological disk onto the disk, a free boundary or a polygon (and, by
//! `--method area-preserving`, [`super::area_preserving`]).

use super::area_preserving::area_preserving;
use super::ADVICE;
use crate::error::{Context, JobError};
use crate::job::Run;
use crate::measure::measure_disk;
use crate::options::{self, Method};
use crate::pictures;
use crate::precision::beyond_double_precision;
use crate::report::{with_certificate, ReportHead};
use koebe_conformal::quadrilateral::equal_arc_corners;
use koebe_conformal::sides::{split_circle_ears, split_polygon_sides};
use koebe_conformal::{
    disk_map, ConformalError, DiskBoundary, DiskMap, DiskMethod, DiskOptions, DistortionReport,
};
use koebe_mesh::io::read_vertex_rows;
use koebe_mesh::TriMesh;
use serde_json::{json, Value};
use std::f64::consts::FRAC_PI_2;
use std::path::Path;

/// `disk`: the map of a topological disk by `options.method`.
pub(crate) fn disk(run: &mut Run<'_>, options: &options::Disk) -> Result<Value, JobError> {
    if options.method == Method::AreaPreserving {
        return area_preserving(run, options);
    }
    if options.curvature.is_some() {
        return Err(JobError::InvalidOption {
            option: "curvature",
            reason: format!(
                "--curvature belongs to --method area-preserving, not {}",
                options.method
            ),
        });
    }
    let boundary = options
        .boundary
        .as_deref()
        .map(|spec| parse_boundary(spec, run.mesh, run.label))
        .transpose()?;
    let method = options.method;
    let mut disk_options = DiskOptions::new(match method {
        Method::Tutte => DiskMethod::Tutte,
        Method::Harmonic => DiskMethod::Harmonic,
        Method::Lscm => DiskMethod::Lscm,
        Method::Scp => DiskMethod::Scp,
        Method::Bff | Method::AreaPreserving => DiskMethod::Bff,
    });
    if let Some(boundary) = boundary {
        disk_options = disk_options.with_boundary(boundary);
    }
    let (input, label) = (run.mesh, run.label);
    let what = format!("{method} map");
    let (sided, head) = run.map(&what, |mesh| disk_map_on_sides(mesh, &disk_options))?;
    let measured = measure_disk(&head, method, &sided)?;
    if sided.polygon {
        let what = format!("{method} map onto a polygon");
        if let Some(e) = beyond_double_precision(&what, label, &measured.distortion, ADVICE) {
            return Err(e);
        }
    }
    let (mesh, uv) = (sided.mesh(input), &sided.map.uv);
    let qc = &measured.distortion.per_face.qc_distortion;
    run.planar_map(mesh, uv)?;
    run.png(|| pictures::layout_distortion(mesh, uv, qc))?;
    run.render(|| pictures::surface_checkerboard(mesh, uv))?;
    Ok(run.measured(measured))
}

/// A disk map with the mesh it is on (`koebe disk`).
#[derive(Clone, Debug)]
pub struct SidedDiskMap {
    /// The map.
    pub map: DiskMap,
    /// The input with the dividing edges of its polygon's sides split (the same surface, the
    /// input's vertices first), where the boundary is a polygon with such edges; `None`: the map
    /// is on the input.
    pub split: Option<TriMesh>,
    /// Whether the boundary's sides were looked at for dividing edges: a polygon
    /// (`--boundary polygon:`, `angles:` or `rectangle`), or the circle of BFF onto the disk.
    pub polygon: bool,
}

impl SidedDiskMap {
    /// The mesh the map is on: `split`, or the `input`.
    pub fn mesh<'a>(&'a self, input: &'a TriMesh) -> &'a TriMesh {
        self.split.as_ref().unwrap_or(input)
    }
}

/// `koebe disk`'s map of `input` with `options`: onto a polygon, on the input with the dividing
/// edges of the polygon's sides split first ([`split_polygon_sides`]), since a straight side
/// cannot hold the faces such an edge cuts off; BFF onto the disk with the ears of the boundary
/// split first ([`split_circle_ears`]).
pub fn disk_map_on_sides(
    input: &TriMesh,
    options: &DiskOptions,
) -> Result<SidedDiskMap, ConformalError> {
    // BFF onto the circle opens convex corners to straight angles: their ears need room too.
    let conformal_disk =
        options.method == DiskMethod::Bff && options.boundary == Some(DiskBoundary::Disk);
    let split = match &options.boundary {
        Some(_) if conformal_disk => split_circle_ears(input)?,
        Some(b) => split_polygon_sides(input, b)?,
        None => None,
    };
    let mesh = split.as_ref().unwrap_or(input);
    let map = disk_map(mesh, options)?;
    let polygon = conformal_disk
        || matches!(
            options.boundary,
            Some(DiskBoundary::Angles(_) | DiskBoundary::Polygon { .. })
        );
    Ok(SidedDiskMap {
        map,
        split,
        polygon,
    })
}

/// The report of `koebe disk`: the disk map `map` of the mesh of `head` by `method`, with its
/// distortion `d` (DESIGN section 5).
pub fn disk_report(
    head: &ReportHead<'_>,
    method: Method,
    map: &DiskMap,
    d: &DistortionReport,
) -> Value {
    with_certificate(
        head.with(
            "method",
            method.name(),
            json!({
                "flipped_faces": d.flipped_faces,
                "qc_distortion": d.qc_distortion,
                "beltrami_abs": d.beltrami_abs,
                "angle_error_deg": d.angle_error_deg,
                "log_area_ratio": d.log_area_ratio,
                "solve": map.solve,
                "mollification": map.mollification,
                "mollified_faces": map.mollified_faces,
                "zero_area_faces": d.zero_area_source_faces,
                "fold_repair": map.fold_repair,
                "fallback_from": map.fallback_from,
                "map_method": map.method,
            }),
        ),
        d,
    )
}

/// Parses `free`, `disk`, `polygon:FILE`, `angles:FILE` (reading the file) or `rectangle` (the
/// corners of `mesh`, named `label` in errors, at equal arc length).
fn parse_boundary(spec: &str, mesh: &TriMesh, label: &str) -> Result<DiskBoundary, JobError> {
    match spec.split_once(':') {
        None if spec == "free" => Ok(DiskBoundary::Free),
        None if spec == "disk" => Ok(DiskBoundary::Disk),
        None if spec == "rectangle" => {
            let corners = equal_arc_corners(mesh).context(|| format!("corners of {label}"))?;
            Ok(DiskBoundary::Angles(
                corners.iter().map(|&v| (v as usize, FRAC_PI_2)).collect(),
            ))
        }
        Some(("polygon", file)) => {
            let rows = read_vertex_rows(Path::new(file), 3)?;
            let corners = rows.iter().map(|r| r[0] as usize).collect();
            let points = rows.iter().map(|r| [r[1], r[2]]).collect();
            Ok(DiskBoundary::Polygon { points, corners })
        }
        Some(("angles", file)) => {
            let rows = read_vertex_rows(Path::new(file), 2)?;
            Ok(DiskBoundary::Angles(
                rows.iter()
                    .map(|r| (r[0] as usize, r[1].to_radians()))
                    .collect(),
            ))
        }
        _ => Err(JobError::InvalidOption {
            option: "boundary",
            reason: format!(
                "unknown boundary '{spec}': expected free, disk, polygon:FILE, angles:FILE or rectangle"
            ),
        }),
    }
}
