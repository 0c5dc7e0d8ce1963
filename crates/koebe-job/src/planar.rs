//! The maps of surfaces with boundary into the plane: disk, rectangle, annulus, circle domain and
//! slit domains.

use crate::error::{Context, JobError};
use crate::job::Run;
use crate::measure::{
    measure_annulus, measure_area_preserving, measure_circle_domain, measure_circular_slit,
    measure_disk, measure_parallel_slit, measure_quadrilateral, measure_tube, quadrilateral_mesh,
};
use crate::options::{self, Method, SlitKind};
use crate::pictures;
use crate::precision::beyond_double_precision;
use crate::report::{with_certificate, with_distortion, ReportHead};
use crate::Stage;
use koebe_conformal::annulus::{annulus_map, AnnulusMap, AnnulusOptions};
use koebe_conformal::circle_domain::{circle_domain_map, CircleDomainMap, CircleDomainOptions};
use koebe_conformal::quadrilateral::{equal_arc_corners, quadrilateral_map, QuadrilateralMap};
use koebe_conformal::sides::{split_circle_ears, split_dividing_edges, split_polygon_sides};
use koebe_conformal::slit::{
    circular_slit_map, parallel_slit_map, CircularSlitMap, ParallelSlitMap, SlitOptions,
};
use koebe_conformal::torus::recut_to_parallelogram;
use koebe_conformal::transport::{area_preserving_map, AreaPreservingMap, AreaPreservingOptions};
use koebe_conformal::{
    disk_map, ConformalError, DiskBoundary, DiskMap, DiskMethod, DiskOptions, DistortionReport,
};
use koebe_mesh::io::read_vertex_rows;
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use koebe_viz::{conformal_polar_grid, Texture};
use serde_json::{json, Value};
use std::f64::consts::{FRAC_PI_2, TAU};
use std::path::Path;
use std::time::Instant;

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
    run.stage(Stage::Mapping)?;
    let start = Instant::now();
    let sided =
        disk_map_on_sides(input, &disk_options).context(|| format!("{method} map of {label}"))?;
    let seconds = start.elapsed().as_secs_f64();
    run.stage(Stage::Measuring)?;
    let head = ReportHead::new(Some(label), input, seconds);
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

/// What maps a mesh that a map with prescribed straight sides cannot hold.
const ADVICE: &str =
    "maps whose boundary follows the mesh's hold it: try `koebe disk --method bff` \
                      (free boundary) or `koebe disk --method tutte` (onto the disk)";

/// `disk --method area-preserving`: the optimal transport of the conformal disk map
/// ([`area_preserving_map`]).
fn area_preserving(run: &mut Run<'_>, options: &options::Disk) -> Result<Value, JobError> {
    if options.boundary.as_deref().is_some_and(|b| b != "disk") {
        return Err(JobError::InvalidOption {
            option: "boundary",
            reason:
                "the area-preserving map is onto the unit disk: --boundary must be disk or absent"
                    .to_string(),
        });
    }
    let (mesh, label) = (run.mesh, run.label);
    let ap_options = AreaPreservingOptions {
        curvature: options.curvature.unwrap_or(0.0),
        ..AreaPreservingOptions::default()
    };
    run.stage(Stage::Mapping)?;
    let start = Instant::now();
    let map = area_preserving_map(mesh, &ap_options)
        .context(|| format!("area-preserving map of {label}"))?;
    let seconds = start.elapsed().as_secs_f64();
    run.stage(Stage::Measuring)?;
    let head = ReportHead::new(Some(label), mesh, seconds);
    let measured = measure_area_preserving(&head, &map, ap_options.curvature)?;
    let area = &measured.distortion.per_face.log_area_ratio;
    run.planar_map(mesh, &map.uv)?;
    run.png(|| pictures::layout_area_distortion(mesh, &map.uv, area))?;
    run.render(|| pictures::surface_checkerboard(mesh, &map.uv))?;
    Ok(run.measured(measured))
}

/// The report of `koebe disk --method area-preserving`: the map `map` of the mesh of `head`
/// with curvature weight `curvature`, its distortion `d` (DESIGN section 5) and the transport
/// solve (Newton steps, step halvings, the largest cell-area error, the sites).
pub fn area_preserving_report(
    head: &ReportHead<'_>,
    map: &AreaPreservingMap,
    curvature: f64,
    d: &DistortionReport,
) -> Value {
    let t = &map.transport;
    with_certificate(
        head.with(
            "method",
            Method::AreaPreserving.name(),
            json!({
                "curvature": curvature,
                "flipped_faces": d.flipped_faces,
                "qc_distortion": d.qc_distortion,
                "angle_error_deg": d.angle_error_deg,
                "log_area_ratio": d.log_area_ratio,
                "zero_area_faces": d.zero_area_source_faces,
                "transport": {
                    "sites": map.sites,
                    "site_count": t.targets.len(),
                    "iterations": t.iterations,
                    "halvings": t.halvings,
                    "residual": t.residual,
                    "converged": t.converged,
                },
                "fold_repair": map.fold_repair,
            }),
        ),
        d,
    )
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

/// `annulus`: the map onto `{r < |z| < 1}`.
pub(crate) fn annulus(run: &mut Run<'_>, options: &options::Annulus) -> Result<Value, JobError> {
    let (mesh, label) = (run.mesh, run.label);
    let annulus_options = AnnulusOptions {
        outer_loop: options.outer_loop,
    };
    run.stage(Stage::Mapping)?;
    let start = Instant::now();
    let map = annulus_map(mesh, &annulus_options).context(|| format!("annulus map of {label}"))?;
    let seconds = start.elapsed().as_secs_f64();
    run.stage(Stage::Measuring)?;
    let measured = measure_annulus(&ReportHead::new(Some(label), mesh, seconds), &map)?;
    run.planar_map(mesh, &map.uv)?;
    let grid = conformal_polar_grid(map.inner_radius);
    run.png(|| {
        pictures::layout_with_circles(
            mesh.triangles(),
            &map.uv,
            grid,
            &[([0.0, 0.0], 1.0), ([0.0, 0.0], map.inner_radius)],
            Vec::new(),
            &format!("annulus, modulus {:.4}", map.modulus),
        )
    })?;
    run.render(|| pictures::surface_texture(mesh, &map.uv, grid))?;
    Ok(run.measured(measured))
}

/// The report of `koebe annulus`: the map `map` of the mesh of `head`, with its distortion `d`.
pub fn annulus_report(head: &ReportHead<'_>, map: &AnnulusMap, d: &DistortionReport) -> Value {
    with_distortion(
        head.with(
            "map",
            "annulus",
            json!({
                "modulus": map.modulus,
                "inner_radius": map.inner_radius,
                "conjugate_period": map.conjugate_period,
                "dirichlet_energy": map.dirichlet_energy,
                "harmonic_residual": map.harmonic_residual,
                "inner_loop_vertices": map.inner_loop.len(),
                "outer_loop_vertices": map.outer_loop.len(),
                "mollification": map.mollification,
                "mollified_faces": map.mollified_faces,
                "factorizations": map.factorizations,
            }),
        ),
        d,
    )
}

/// `rectangle`: a disk with four corners, or a tube cut along its shortest seam, onto a
/// rectangle.
pub(crate) fn rectangle(
    run: &mut Run<'_>,
    options: &options::Rectangle,
) -> Result<Value, JobError> {
    let (mesh, label) = (run.mesh, run.label);
    let corners = match options.corners.as_deref() {
        _ if options.tube => None,
        Some("auto") => Some(equal_arc_corners(mesh).context(|| format!("corners of {label}"))?),
        Some(list) => Some(parse_corners(list)?),
        None => {
            return Err(JobError::InvalidOption {
                option: "corners",
                reason: "give --corners a,b,c,d, --corners auto or --tube".to_string(),
            })
        }
    };
    run.stage(Stage::Mapping)?;
    let start = Instant::now();
    let (out_mesh, uv, module, measured) = match corners {
        Some(corners) => {
            let map = quadrilateral_map(mesh, corners)
                .context(|| format!("quadrilateral map of {label}"))?;
            let head = ReportHead::new(Some(label), mesh, start.elapsed().as_secs_f64());
            let measured = measure_quadrilateral(&head, &map)?;
            let precision =
                beyond_double_precision("rectangle map", label, &measured.distortion, ADVICE);
            if let Some(e) = precision {
                return Err(e);
            }
            let on = quadrilateral_mesh(&head, &map).clone();
            (on, map.uv, map.module, measured)
        }
        None => {
            let tube =
                tube_rectangle(mesh).context(|| format!("rectangle map of the tube {label}"))?;
            let head = ReportHead::new(Some(label), mesh, start.elapsed().as_secs_f64());
            let measured = measure_tube(&head, &tube)?;
            (tube.mesh, tube.uv, tube.module, measured)
        }
    };
    run.stage(Stage::Measuring)?;
    run.planar_map(&out_mesh, &uv)?;
    // Squares anchored at the corner 0: 16 across the longer side.
    let squares = Texture::anchored_checkerboard([0.0, 0.0], module.max(1.0) / 16.0);
    run.png(|| {
        pictures::layout_texture(
            out_mesh.triangles(),
            &uv,
            squares,
            &format!("rectangle, module {module:.4}"),
        )
    })?;
    run.render(|| pictures::surface_texture(&out_mesh, &uv, squares))?;
    Ok(run.measured(measured))
}

/// The report of `koebe rectangle --corners`: the map `map` of the disk of `head` onto a rectangle,
/// found in `seconds`, with its distortion `d`.
pub fn quadrilateral_report(
    head: &ReportHead<'_>,
    map: &QuadrilateralMap,
    d: &DistortionReport,
) -> Value {
    with_distortion(
        head.with(
            "map",
            "quadrilateral",
            json!({
                "module": map.module,
                "module_from_first": map.module_from_first,
                "module_from_second": map.module_from_second,
                "corners": map.corners,
                "split_edges": map.split.as_ref().map_or(0, |m| m.vertex_count() - head.mesh.vertex_count()),
                "boundary": map.boundary,
                "factorizations": map.factorizations,
                "fold_repair": map.fold_repair,
            }),
        ),
        d,
    )
}

/// A tube mapped onto the rectangle `[0, 1] x [0, module]` (`koebe rectangle --tube`).
#[derive(Clone, Debug)]
pub struct TubeRectangle {
    /// The annulus map of the tube (with its dividing edges split, see `split_edges`); its
    /// log-polar coordinates on the tube cut along its seam are the map before scaling.
    pub annulus: AnnulusMap,
    /// Interior edges joining two vertices of one loop, split at their midpoints before the map
    /// ([`split_dividing_edges`]): each loop goes onto a straight side, which would flatten the
    /// faces such an edge cuts off. The new vertices follow the input's.
    pub split_edges: usize,
    /// The tube re-cut along a straight line of the map (faces split there).
    pub mesh: TriMesh,
    /// Position of every vertex of `mesh`: its image is exactly the rectangle.
    pub uv: Vec<[f64; 2]>,
    /// The rectangle's height over its width, `2 pi / log(1/r)` for the annulus `r < |z| < 1`.
    pub module: f64,
}

/// The conformal map of a tube (a genus-0 surface with two boundary loops) onto a rectangle: the
/// annulus map's logarithm `(log |z|, arg z)` in `[log r, 0] x [0, 2 pi]`, re-cut along the
/// straight line through the first outer loop vertex so the image is exactly the rectangle, and
/// scaled to width 1.
pub fn tube_rectangle(mesh: &TriMesh) -> Result<TubeRectangle, ConformalError> {
    // Both loops go onto straight lines: edges joining two vertices of one loop are split first
    // (the tube is checked by the annulus map; for anything else there is nothing to split).
    let loops = Topology::new(mesh)?.boundary_loops;
    let split = match loops.len() {
        2 => split_dividing_edges(mesh, &loops)?,
        _ => None,
    };
    let split_edges = split
        .as_ref()
        .map_or(0, |m| m.vertex_count() - mesh.vertex_count());
    let annulus = annulus_map(split.as_ref().unwrap_or(mesh), &AnnulusOptions::default())?;
    // log |z| in [log r, 0] across, the angle (2 pi around the tube) up.
    let width = -annulus.inner_radius.ln();
    let corner = annulus
        .outer_loop
        .first()
        .and_then(|&v| annulus.log_polar.get(v as usize))
        .map_or(0.0, |p| p[1]);
    let recut = recut_to_parallelogram(
        &annulus.cut.mesh,
        &annulus.log_polar,
        [-width, corner],
        [[width, 0.0], [0.0, TAU]],
    )?;
    let uv = recut
        .uv
        .iter()
        .map(|p| [p[0] / width, p[1] / width])
        .collect();
    Ok(TubeRectangle {
        annulus,
        split_edges,
        mesh: recut.mesh,
        uv,
        module: TAU / width,
    })
}

/// The report of `koebe rectangle --tube`: the map `tube` of the mesh of `head`, with the
/// distortion `d` of its log-polar map on the tube cut along the seam.
pub fn tube_report(head: &ReportHead<'_>, tube: &TubeRectangle, d: &DistortionReport) -> Value {
    with_distortion(
        head.with(
            "map",
            "tube",
            json!({
                "module": tube.module,
                "annulus_modulus": tube.annulus.modulus,
                "split_edges": tube.split_edges,
                "seam_vertices": tube.annulus.cut.mesh.vertex_count() - tube.annulus.uv.len(),
                "output_vertices": tube.mesh.vertex_count(),
                "output_faces": tube.mesh.face_count(),
                "mollification": tube.annulus.mollification,
                "mollified_faces": tube.annulus.mollified_faces,
                "factorizations": tube.annulus.factorizations,
            }),
        ),
        d,
    )
}

/// Parses `a,b,c,d` (four vertex indices).
fn parse_corners(list: &str) -> Result<[u32; 4], JobError> {
    let invalid = |reason: String| JobError::InvalidOption {
        option: "corners",
        reason,
    };
    let parts: Vec<&str> = list.split(',').map(str::trim).collect();
    if parts.len() != 4 {
        return Err(invalid(format!(
            "--corners needs four vertex indices a,b,c,d (or auto), got {} in '{list}'",
            parts.len()
        )));
    }
    let mut corners = [0u32; 4];
    for (c, p) in corners.iter_mut().zip(&parts) {
        *c = p
            .parse()
            .map_err(|_| invalid(format!("'{p}' is not a vertex index")))?;
    }
    Ok(corners)
}

/// `circle-domain`: the map onto the unit disk minus round disks (Koebe's iteration).
pub(crate) fn circle_domain(
    run: &mut Run<'_>,
    options: &options::CircleDomain,
) -> Result<Value, JobError> {
    let (mesh, label) = (run.mesh, run.label);
    let domain_options = CircleDomainOptions {
        outer_loop: options.outer_loop,
        ..CircleDomainOptions::default()
    };
    run.stage(Stage::Mapping)?;
    let start = Instant::now();
    let map = circle_domain_map(mesh, &domain_options)
        .context(|| format!("circle domain map of {label}"))?;
    let seconds = start.elapsed().as_secs_f64();
    run.stage(Stage::Measuring)?;
    let measured = measure_circle_domain(&ReportHead::new(Some(label), mesh, seconds), &map)?;
    run.planar_map(mesh, &map.uv)?;
    let circles: Vec<([f64; 2], f64)> = map.circles.iter().map(|c| (c.center, c.radius)).collect();
    let smallest = circles.iter().map(|c| c.1).fold(1.0, f64::min);
    let grid = conformal_polar_grid(smallest);
    run.png(|| {
        pictures::layout_with_circles(
            mesh.triangles(),
            &map.uv,
            grid,
            &circles,
            Vec::new(),
            &format!("circle domain, {} holes", circles.len().saturating_sub(1)),
        )
    })?;
    run.render(|| pictures::surface_texture(mesh, &map.uv, grid))?;
    Ok(run.measured(measured))
}

/// The report of `koebe circle-domain`: the map `map` of the mesh of `head`, with its distortion
/// `d`.
pub fn circle_domain_report(
    head: &ReportHead<'_>,
    map: &CircleDomainMap,
    d: &DistortionReport,
) -> Value {
    let circles: Vec<Value> = map
        .circles
        .iter()
        .map(|c| json!({ "center": c.center, "radius": c.radius }))
        .collect();
    with_distortion(
        head.with(
            "map",
            "circle_domain",
            json!({
                "circles": circles,
                "circle_loops": map.circle_loops,
                "iterations": map.iterations,
                "converged": map.converged,
                "max_circularity_error": map.max_circularity_error,
                "circularity_error_per_step": map.circularity_error_per_step,
                "numeric_factorizations": map.numeric_factorizations,
                "symbolic_factorizations": map.symbolic_factorizations,
                "fill_vertices": map.fill_vertices,
                "fold_repair": map.fold_repair,
            }),
        ),
        d,
    )
}

/// `slit`: the map onto a circular slit domain, or its logarithm on the surface cut along a seam
/// (a parallel slit domain).
pub(crate) fn slit(run: &mut Run<'_>, options: &options::Slit) -> Result<Value, JobError> {
    let (mesh, label) = (run.mesh, run.label);
    let slit_options = SlitOptions {
        outer_loop: options.outer_loop,
        inner_loop: options.inner_loop,
    };
    run.stage(Stage::Mapping)?;
    let start = Instant::now();
    let (measured, out_mesh, uv, curves, texture, circles, title) = match options.kind {
        SlitKind::Circular => {
            let map = circular_slit_map(mesh, &slit_options)
                .context(|| format!("circular slit map of {label}"))?;
            let seconds = start.elapsed().as_secs_f64();
            run.stage(Stage::Measuring)?;
            let measured =
                measure_circular_slit(&ReportHead::new(Some(label), mesh, seconds), &map)?;
            let arcs = map
                .slits
                .iter()
                .map(|s| circular_arc(s.radius, s.angle_start, s.angle_end))
                .collect();
            let r = map.inner_radius;
            let circles = vec![([0.0, 0.0], 1.0), ([0.0, 0.0], r)];
            let grid = conformal_polar_grid(r);
            let title = "circular slit map";
            (measured, None, map.uv, arcs, grid, circles, title)
        }
        SlitKind::Parallel => {
            let map = parallel_slit_map(mesh, &slit_options)
                .context(|| format!("parallel slit map of {label}"))?;
            let seconds = start.elapsed().as_secs_f64();
            run.stage(Stage::Measuring)?;
            let measured =
                measure_parallel_slit(&ReportHead::new(Some(label), mesh, seconds), &map)?;
            let segments = map
                .slits
                .iter()
                .map(|s| vec![[s.abscissa, s.bottom], [s.abscissa, s.top]])
                .collect();
            // Squares of side 2 pi / 32, the cells of the circular map's polar grid.
            let squares = Texture::anchored_checkerboard([0.0, 0.0], TAU / 32.0);
            let cut = Some(map.cut.mesh);
            let title = "parallel slit map";
            (measured, cut, map.uv, segments, squares, Vec::new(), title)
        }
    };
    let out_mesh: &TriMesh = out_mesh.as_ref().unwrap_or(mesh);
    run.planar_map(out_mesh, &uv)?;
    run.png(|| {
        pictures::layout_with_circles(out_mesh.triangles(), &uv, texture, &circles, curves, title)
    })?;
    run.render(|| pictures::surface_texture(out_mesh, &uv, texture))?;
    Ok(run.measured(measured))
}

/// The report of `koebe slit --kind circular`: the map `map` of the mesh of `head`, with its
/// distortion `d`.
pub fn circular_slit_report(
    head: &ReportHead<'_>,
    map: &CircularSlitMap,
    d: &DistortionReport,
) -> Value {
    with_distortion(
        head.with(
            "map",
            "circular_slit",
            json!({
                "outer_loop": map.outer_loop,
                "inner_loop": map.inner_loop,
                "inner_radius": map.inner_radius,
                "slits": map.slits,
                "conjugate_periods": map.conjugate_periods,
                "loop_values": map.loop_values,
                "harmonic_residual": map.harmonic_residual,
                "factorizations": map.factorizations,
                "fold_repair": map.fold_repair,
            }),
        ),
        d,
    )
}

/// The report of `koebe slit --kind parallel`: the map `map` of the mesh of `head`, with the
/// distortion `d` of the map on the cut mesh.
pub fn parallel_slit_report(
    head: &ReportHead<'_>,
    map: &ParallelSlitMap,
    d: &DistortionReport,
) -> Value {
    with_distortion(
        head.with(
            "map",
            "parallel_slit",
            json!({
                "outer_loop": map.outer_loop,
                "inner_loop": map.inner_loop,
                "width": map.width,
                "height": map.height,
                "slits": map.slits,
                "conjugate_periods": map.conjugate_periods,
                "harmonic_residual": map.harmonic_residual,
                "split_edges": map.split.as_ref().map_or(0, |m| m.vertex_count() - head.mesh.vertex_count()),
                "factorizations": map.factorizations,
                "fold_repair": map.fold_repair,
            }),
        ),
        d,
    )
}

/// The arc of the circle of `radius` about 0 from angle `start` counterclockwise to `end`
/// (radians, `end >= start`), as a polyline fine enough to look round.
fn circular_arc(radius: f64, start: f64, end: f64) -> Vec<[f64; 2]> {
    let sweep = (end - start).max(0.0);
    let steps = ((sweep / TAU * 256.0).ceil() as usize).max(2);
    (0..=steps)
        .map(|k| {
            let t = start + sweep * k as f64 / steps as f64;
            [radius * t.cos(), radius * t.sin()]
        })
        .collect()
}
