//! `annulus`: the map of a genus-0 surface with two boundary loops onto a round annulus.

use crate::error::JobError;
use crate::job::Run;
use crate::measure::measure_annulus;
use crate::options;
use crate::pictures;
use crate::report::{with_distortion, ReportHead};
use koebe_conformal::annulus::{annulus_map, AnnulusMap, AnnulusOptions};
use koebe_conformal::DistortionReport;
use koebe_viz::conformal_polar_grid;
use serde_json::{json, Value};

/// `annulus`: the map onto `{r < |z| < 1}`.
pub(crate) fn annulus(run: &mut Run<'_>, options: &options::Annulus) -> Result<Value, JobError> {
    let mesh = run.mesh;
    let annulus_options = AnnulusOptions {
        outer_loop: options.outer_loop,
    };
    let (map, head) = run.map("annulus map", |mesh| annulus_map(mesh, &annulus_options))?;
    let measured = measure_annulus(&head, &map)?;
    let grid = conformal_polar_grid(map.inner_radius);
    let circles = [([0.0, 0.0], 1.0), ([0.0, 0.0], map.inner_radius)];
    let title = format!("annulus, modulus {:.4}", map.modulus);
    let png =
        || pictures::layout_with_circles(mesh.triangles(), &map.uv, grid, &circles, vec![], &title);
    run.textured_planar(mesh, &map.uv, grid, png, measured)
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
