//! `slit`: the circular and parallel slit maps of a genus-0 surface with boundary.

use crate::error::JobError;
use crate::job::Run;
use crate::measure::{measure_circular_slit, measure_parallel_slit};
use crate::options::{self, SlitKind};
use crate::pictures;
use crate::report::{with_distortion, ReportHead};
use koebe_conformal::slit::{
    circular_slit_map, parallel_slit_map, CircularSlitMap, ParallelSlitMap, SlitOptions,
};
use koebe_conformal::DistortionReport;
use koebe_mesh::TriMesh;
use koebe_viz::{conformal_polar_grid, Texture};
use serde_json::{json, Value};
use std::f64::consts::TAU;

/// `slit`: the map onto a circular slit domain, or its logarithm on the surface cut along a seam
/// (a parallel slit domain).
pub(crate) fn slit(run: &mut Run<'_>, options: &options::Slit) -> Result<Value, JobError> {
    let mesh = run.mesh;
    let slit_options = SlitOptions {
        outer_loop: options.outer_loop,
        inner_loop: options.inner_loop,
    };
    let (measured, out_mesh, uv, curves, texture, circles, title) = match options.kind {
        SlitKind::Circular => {
            let (map, head) = run.map("circular slit map", |mesh| {
                circular_slit_map(mesh, &slit_options)
            })?;
            let measured = measure_circular_slit(&head, &map)?;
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
            let (map, head) = run.map("parallel slit map", |mesh| {
                parallel_slit_map(mesh, &slit_options)
            })?;
            let measured = measure_parallel_slit(&head, &map)?;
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
    let png = || {
        pictures::layout_with_circles(out_mesh.triangles(), &uv, texture, &circles, curves, title)
    };
    run.textured_planar(out_mesh, &uv, texture, png, measured)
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
