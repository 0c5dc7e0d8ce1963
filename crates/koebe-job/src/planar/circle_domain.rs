//! `circle-domain`: the map of a genus-0 surface with boundary onto the unit disk minus round
//! disks.

use crate::error::JobError;
use crate::job::Run;
use crate::measure::measure_circle_domain;
use crate::options;
use crate::pictures;
use crate::report::{with_distortion, ReportHead};
use koebe_conformal::circle_domain::{circle_domain_map, CircleDomainMap, CircleDomainOptions};
use koebe_conformal::DistortionReport;
use koebe_viz::conformal_polar_grid;
use serde_json::{json, Value};

/// `circle-domain`: the map onto the unit disk minus round disks (Koebe's iteration).
pub(crate) fn circle_domain(
    run: &mut Run<'_>,
    options: &options::CircleDomain,
) -> Result<Value, JobError> {
    let mesh = run.mesh;
    let domain_options = CircleDomainOptions {
        outer_loop: options.outer_loop,
        ..CircleDomainOptions::default()
    };
    let (map, head) = run.map("circle domain map", |mesh| {
        circle_domain_map(mesh, &domain_options)
    })?;
    let measured = measure_circle_domain(&head, &map)?;
    let circles: Vec<([f64; 2], f64)> = map.circles.iter().map(|c| (c.center, c.radius)).collect();
    let smallest = circles.iter().map(|c| c.1).fold(1.0, f64::min);
    let grid = conformal_polar_grid(smallest);
    let title = format!("circle domain, {} holes", circles.len().saturating_sub(1));
    let png =
        || pictures::layout_with_circles(mesh.triangles(), &map.uv, grid, &circles, vec![], &title);
    run.textured_planar(mesh, &map.uv, grid, png, measured)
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
