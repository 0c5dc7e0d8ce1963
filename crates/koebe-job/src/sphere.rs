//! `sphere`: the conformal map of a closed genus-0 surface onto the unit sphere.

use crate::error::{Context, JobError};
use crate::job::Run;
use crate::measure::measure_sphere;
use crate::options::{self, Center, Refine};
use crate::output::tagged_path;
use crate::pictures;
use crate::report::{with_certificate, ReportHead};
use crate::Stage;
use koebe_conformal::sphere::{
    spherical_conformal_map, SphereCenter, SphereLandmark, SphereMap, SphereOptions, SphereRefine,
};
use koebe_conformal::DistortionReport;
use koebe_mesh::io::{read_landmark_file, read_overlay, WriteOptions};
use koebe_mesh::TriMesh;
use serde_json::{json, Value};

/// Maps the closed genus-0 surface onto the sphere with `options`, measures it, writes the
/// sphere (`map`), the two-sided picture (`png`, with `<png>.overlay.png` for an overlay), the
/// per-vertex distortion overlays (`overlay_out`) and returns the report.
pub(crate) fn sphere(run: &mut Run<'_>, options: &options::Sphere) -> Result<Value, JobError> {
    if run.outputs.render.is_some() {
        return Err(JobError::UnsupportedOutput {
            command: "sphere",
            output: "render",
            reason:
                "a map onto the sphere has no planar texture to pull back (--png draws the sphere)",
        });
    }
    let (mesh, label) = (run.mesh, run.label);
    run.stage(Stage::Reading)?;
    let overlay = match &options.overlay {
        Some(path) => {
            let values =
                read_overlay(path).context(|| format!("cannot read overlay {}", path.display()))?;
            if values.len() != mesh.vertex_count() {
                return Err(JobError::InvalidOption {
                    option: "overlay",
                    reason: format!(
                        "the overlay has {} values, but {label} has {} vertices",
                        values.len(),
                        mesh.vertex_count()
                    ),
                });
            }
            Some(values)
        }
        None => None,
    };
    let landmarks = match &options.landmarks {
        Some(path) => read_landmark_file(path)?
            .into_iter()
            .map(|(vertex, target)| SphereLandmark { vertex, target })
            .collect(),
        None => Vec::new(),
    };
    let sphere_options = SphereOptions::new()
        .with_refine(match options.refine {
            Refine::None => SphereRefine::None,
            Refine::Conformal => SphereRefine::Conformal,
            Refine::Angles => SphereRefine::Angles,
        })
        .with_center(match options.center {
            Center::Area => SphereCenter::Area,
            Center::None => SphereCenter::None,
        })
        .with_landmarks(landmarks);
    let (map, head) = run.map("sphere map", |mesh| {
        spherical_conformal_map(mesh, &sphere_options)
    })?;
    let measured = measure_sphere(&head, options.refine, &map)?;
    let distortion = &measured.distortion;
    if let Some(path) = run.outputs.map.as_deref() {
        let sphere = mesh.with_positions(map.positions.clone())?;
        run.files.mesh(path, &sphere, &WriteOptions::default())?;
    }
    if let Some(base) = run.outputs.overlay_out.as_deref() {
        let angle = per_vertex(mesh, &corner_mean(&distortion.per_face.angle_error_deg));
        let area = per_vertex(mesh, &distortion.per_face.log_area_ratio);
        for (tag, values) in [("angle_error", &angle), ("log_area_ratio", &area)] {
            run.files.overlay(&tagged_path(base, tag), values)?;
        }
    }
    run.png(|| pictures::sphere_faces(mesh, &map.positions, &distortion.per_face.qc_distortion))?;
    if let (Some(png), Some(values)) = (run.outputs.png.as_deref(), &overlay) {
        let picture = pictures::sphere_overlay(mesh, &map.positions, values)?;
        run.files.picture(&tagged_path(png, "overlay"), &picture)?;
    }
    Ok(run.measured(measured))
}

/// The report of `koebe sphere`: the map `map` of the mesh of `head` onto the sphere with the
/// refinement `refine`, found in `seconds`, with its distortion `d` (spatial, so no Beltrami
/// coefficient).
pub fn sphere_report(
    head: &ReportHead<'_>,
    refine: Refine,
    map: &SphereMap,
    d: &DistortionReport,
) -> Value {
    with_certificate(
        head.with(
            "method",
            format!("sphere-{}", refine.name()),
            json!({
                "iterations": map.iterations,
                "converged": map.converged,
                "flipped_faces": d.flipped_faces,
                "qc_distortion": d.qc_distortion,
                "angle_error_deg": d.angle_error_deg,
                "log_area_ratio": d.log_area_ratio,
                "centroid_norm": map.centroid_norm,
                "landmark_rms": map.landmark_rms,
                "fold_repair": map.fold_repair,
            }),
        ),
        d,
    )
}

/// Mean of each face's three corner values.
fn corner_mean(corners: &[[f64; 3]]) -> Vec<f64> {
    corners.iter().map(|c| (c[0] + c[1] + c[2]) / 3.0).collect()
}

/// Per-vertex mean of the values of the faces around each vertex (NaN at a vertex in no face).
fn per_vertex(mesh: &TriMesh, face_values: &[f64]) -> Vec<f64> {
    let mut sum = vec![0.0; mesh.vertex_count()];
    let mut count = vec![0usize; mesh.vertex_count()];
    for (t, &v) in mesh.triangles().iter().zip(face_values) {
        for &i in t {
            sum[i as usize] += v;
            count[i as usize] += 1;
        }
    }
    sum.iter()
        .zip(&count)
        .map(|(&s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect()
}
