//! `rectangle`: a disk with four corners (the quadrilateral map) or a tube (the annulus map
//! unrolled) onto a rectangle.

use super::ADVICE;
use crate::error::{Context, JobError};
use crate::job::Run;
use crate::measure::{measure_quadrilateral, measure_tube, quadrilateral_mesh};
use crate::options;
use crate::pictures;
use crate::precision::beyond_double_precision;
use crate::report::{with_distortion, ReportHead};
use koebe_conformal::annulus::{annulus_map, AnnulusMap, AnnulusOptions};
use koebe_conformal::quadrilateral::{equal_arc_corners, quadrilateral_map, QuadrilateralMap};
use koebe_conformal::sides::split_dividing_edges;
use koebe_conformal::torus::recut_to_parallelogram;
use koebe_conformal::{ConformalError, DistortionReport};
use koebe_mesh::topology::Topology;
use koebe_mesh::TriMesh;
use koebe_viz::Texture;
use serde_json::{json, Value};
use std::f64::consts::TAU;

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
    let (out_mesh, uv, module, measured) = match corners {
        Some(corners) => {
            let (map, head) =
                run.map("quadrilateral map", |mesh| quadrilateral_map(mesh, corners))?;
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
            let (tube, head) = run.map("rectangle map of the tube", tube_rectangle)?;
            let measured = measure_tube(&head, &tube)?;
            (tube.mesh, tube.uv, tube.module, measured)
        }
    };
    // Squares anchored at the corner 0: 16 across the longer side.
    let squares = Texture::anchored_checkerboard([0.0, 0.0], module.max(1.0) / 16.0);
    let title = format!("rectangle, module {module:.4}");
    let png = || pictures::layout_texture(out_mesh.triangles(), &uv, squares, &title);
    run.textured_planar(&out_mesh, &uv, squares, png, measured)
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
