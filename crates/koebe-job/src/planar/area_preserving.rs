//! `disk --method area-preserving`: the optimal transport of the conformal disk map.

use crate::error::JobError;
use crate::job::Run;
use crate::measure::measure_area_preserving;
use crate::options::{self, Method};
use crate::pictures;
use crate::report::{with_certificate, ReportHead};
use koebe_conformal::transport::{area_preserving_map, AreaPreservingMap, AreaPreservingOptions};
use koebe_conformal::DistortionReport;
use serde_json::{json, Value};

/// `disk --method area-preserving`: the optimal transport of the conformal disk map
/// ([`area_preserving_map`]).
pub(super) fn area_preserving(
    run: &mut Run<'_>,
    options: &options::Disk,
) -> Result<Value, JobError> {
    if options.boundary.as_deref().is_some_and(|b| b != "disk") {
        return Err(JobError::InvalidOption {
            option: "boundary",
            reason:
                "the area-preserving map is onto the unit disk: --boundary must be disk or absent"
                    .to_string(),
        });
    }
    let mesh = run.mesh;
    let ap_options = AreaPreservingOptions {
        curvature: options.curvature.unwrap_or(0.0),
        ..AreaPreservingOptions::default()
    };
    let (map, head) = run.map("area-preserving map", |mesh| {
        area_preserving_map(mesh, &ap_options)
    })?;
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
