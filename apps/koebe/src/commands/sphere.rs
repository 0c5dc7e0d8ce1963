//! `koebe sphere MESH -o OUT`: conformal map of a closed genus-0 surface onto the unit sphere.

use crate::commands::pictures;
use crate::output::{ensure_not_input, load, write_json};
use anyhow::{bail, Context, Result};
use koebe_conformal::distortion::{spatial_distortion, Outward};
use koebe_conformal::sphere::{
    spherical_conformal_map, SphereCenter, SphereLandmark, SphereOptions, SphereRefine,
};
use koebe_conformal::DistortionReport;
use koebe_mesh::io::{read_overlay, write_mesh, write_overlay, WriteOptions};
use koebe_mesh::TriMesh;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Refine {
    /// The linear map only.
    None,
    /// Harmonic energy descent on the sphere (minimizes the conformal energy).
    Conformal,
    /// Angle-based refinement (minimizes the corner angle errors of the chordal triangles).
    Angles,
}

#[derive(Clone, Copy, clap::ValueEnum)]
pub enum Center {
    /// Mobius-normalize so that the area-weighted centroid is at the origin.
    Area,
    /// No normalization.
    None,
}

#[derive(clap::Args)]
pub struct Args {
    /// A closed genus-0 surface (for example a cortical surface `lh.pial` or `pial.surf.gii`).
    mesh: PathBuf,
    /// Output sphere: GIfTI (`.surf.gii`, same vertex order as the input), OBJ or PLY.
    #[arg(short, long)]
    output: PathBuf,
    /// Refinement after the linear map.
    #[arg(long, value_enum, default_value = "conformal")]
    refine: Refine,
    /// Mobius normalization.
    #[arg(long, value_enum, default_value = "area")]
    center: Center,
    /// Landmarks: lines `vertex x y z` (target points on the sphere); three or more.
    #[arg(long)]
    landmarks: Option<PathBuf>,
    /// Picture of the sphere from two opposite sides, faces coloured by distortion.
    #[arg(long)]
    png: Option<PathBuf>,
    /// Per-vertex overlay (FreeSurfer curv, GIfTI shape or text) to show on the sphere in a second
    /// picture, written beside `--png` as `<name>.overlay.png`.
    #[arg(long, requires = "png")]
    overlay: Option<PathBuf>,
    /// JSON report of the map and its distortion.
    #[arg(long)]
    report: Option<PathBuf>,
    /// Per-vertex distortion overlays: writes `<stem>.angle_error.<ext>` and
    /// `<stem>.log_area_ratio.<ext>` (GIfTI `.shape.gii`/`.gii` or text `.txt`).
    #[arg(long)]
    overlay_out: Option<PathBuf>,
}

pub fn run(args: &Args) -> Result<()> {
    let inputs: Vec<&Path> = [
        Some(args.mesh.as_path()),
        args.landmarks.as_deref(),
        args.overlay.as_deref(),
    ]
    .into_iter()
    .flatten()
    .collect();
    let outputs = SphereOutputs {
        sphere: args.output.clone(),
        png: args.png.clone(),
        report: args.report.clone(),
        overlay_out: args.overlay_out.clone(),
    };
    for out in outputs.paths() {
        ensure_not_input(&out, &inputs)?;
    }
    let loaded = load(&args.mesh)?;
    let mesh = &loaded.mesh;
    let overlay = match &args.overlay {
        Some(path) => Some(
            read_overlay(path)
                .with_context(|| format!("cannot read overlay {}", path.display()))?,
        ),
        None => None,
    };
    let landmarks = match &args.landmarks {
        Some(path) => read_landmarks(path)?,
        None => Vec::new(),
    };
    let label = args.mesh.display().to_string();
    let outcome = map_sphere(
        mesh,
        &label,
        args.refine,
        args.center,
        landmarks,
        overlay.as_deref(),
        &outputs,
    )?;
    let d = &outcome.distortion;
    println!(
        "sphere map ({}) of {} ({} vertices, {} faces) in {:.3} s, {} iterations",
        refine_name(args.refine),
        label,
        mesh.vertex_count(),
        mesh.face_count(),
        outcome.seconds,
        outcome.iterations
    );
    println!(
        "  flipped faces {}   angle error (deg) mean {:.4} p95 {:.4} max {:.3}",
        d.flipped_faces, d.angle_error_deg.mean, d.angle_error_deg.p95, d.angle_error_deg.max
    );
    println!(
        "  quasiconformal distortion mean {:.4} max {:.3}   centroid norm {:.2e}",
        d.qc_distortion.mean, d.qc_distortion.max, outcome.centroid_norm
    );
    crate::commands::maps::print_certificate(d);
    for out in outputs.paths() {
        if out.exists() {
            println!("  wrote {}", out.display());
        }
    }
    Ok(())
}

/// Where a sphere map's results go.
pub struct SphereOutputs {
    /// The sphere mesh (GIfTI, OBJ or PLY).
    pub sphere: PathBuf,
    /// The two-sided picture coloured by distortion (and `<name>.overlay.png` with an overlay).
    pub png: Option<PathBuf>,
    /// The JSON report.
    pub report: Option<PathBuf>,
    /// Base name of the per-vertex distortion overlays.
    pub overlay_out: Option<PathBuf>,
}

impl SphereOutputs {
    /// Every path that may be written.
    pub fn paths(&self) -> Vec<PathBuf> {
        let mut out = vec![self.sphere.clone()];
        if let Some(png) = &self.png {
            out.push(png.clone());
            out.push(tagged_path(png, "overlay"));
        }
        out.extend(self.report.clone());
        if let Some(base) = &self.overlay_out {
            out.push(tagged_path(base, "angle_error"));
            out.push(tagged_path(base, "log_area_ratio"));
        }
        out
    }
}

/// What a sphere map run measured.
pub struct SphereOutcome {
    /// Wall-clock seconds of the map.
    pub seconds: f64,
    /// Refinement iterations.
    pub iterations: usize,
    /// Norm of the area centroid after normalization.
    pub centroid_norm: f64,
    /// The distortion summary (chordal triangles against the input's).
    pub distortion: DistortionReport,
}

/// Maps a closed genus-0 `mesh` onto the sphere, measures it and writes what `outputs` asks for.
pub fn map_sphere(
    mesh: &TriMesh,
    label: &str,
    refine: Refine,
    center: Center,
    landmarks: Vec<SphereLandmark>,
    overlay: Option<&[f64]>,
    outputs: &SphereOutputs,
) -> Result<SphereOutcome> {
    let options = SphereOptions::new()
        .with_refine(match refine {
            Refine::None => SphereRefine::None,
            Refine::Conformal => SphereRefine::Conformal,
            Refine::Angles => SphereRefine::Angles,
        })
        .with_center(match center {
            Center::Area => SphereCenter::Area,
            Center::None => SphereCenter::None,
        })
        .with_landmarks(landmarks);
    let start = Instant::now();
    let map = spherical_conformal_map(mesh, &options)
        .with_context(|| format!("sphere map of {label}"))?;
    let seconds = start.elapsed().as_secs_f64();
    let distortion = spatial_distortion(mesh, &map.positions, Outward::FromCenter([0.0; 3]))?;
    let sphere = mesh.with_positions(map.positions.clone())?;
    crate::output::create_parent(&outputs.sphere)?;
    write_mesh(&outputs.sphere, &sphere, &WriteOptions::default())
        .with_context(|| format!("cannot write {}", outputs.sphere.display()))?;
    if let Some(base) = &outputs.overlay_out {
        let angle = per_vertex(mesh, &corner_mean(&distortion.per_face.angle_error_deg));
        let area = per_vertex(mesh, &distortion.per_face.log_area_ratio);
        for (tag, values) in [("angle_error", &angle), ("log_area_ratio", &area)] {
            let path = tagged_path(base, tag);
            crate::output::create_parent(&path)?;
            write_overlay(&path, values)
                .with_context(|| format!("cannot write {}", path.display()))?;
        }
    }
    if let Some(png) = &outputs.png {
        pictures::sphere_faces(
            png,
            mesh,
            &map.positions,
            &distortion.per_face.qc_distortion,
        )?;
        if let Some(values) = overlay {
            if values.len() != mesh.vertex_count() {
                bail!(
                    "the overlay has {} values, but {label} has {} vertices",
                    values.len(),
                    mesh.vertex_count()
                );
            }
            pictures::sphere_overlay(&tagged_path(png, "overlay"), mesh, &map.positions, values)?;
        }
    }
    let d = distortion.report;
    if let Some(report) = &outputs.report {
        let mut value = json!({
            "method": format!("sphere-{}", refine_name(refine)),
            "input": label,
            "vertices": mesh.vertex_count(),
            "faces": mesh.face_count(),
            "seconds": seconds,
            "iterations": map.iterations,
            "converged": map.converged,
            "flipped_faces": d.flipped_faces,
            "qc_distortion": d.qc_distortion,
            "angle_error_deg": d.angle_error_deg,
            "log_area_ratio": d.log_area_ratio,
            "centroid_norm": map.centroid_norm,
            "landmark_rms": map.landmark_rms,
        });
        if let Some(fields) = value.as_object_mut() {
            fields.extend(crate::commands::maps::certificate_fields(&d));
        }
        write_json(report, &value)?;
    }
    Ok(SphereOutcome {
        seconds,
        iterations: map.iterations,
        centroid_norm: map.centroid_norm,
        distortion: d,
    })
}

pub fn refine_name(r: Refine) -> &'static str {
    match r {
        Refine::None => "none",
        Refine::Conformal => "conformal",
        Refine::Angles => "angles",
    }
}

/// Mean of each face's three corner values.
fn corner_mean(corners: &[[f64; 3]]) -> Vec<f64> {
    corners.iter().map(|c| (c[0] + c[1] + c[2]) / 3.0).collect()
}

/// Per-vertex mean of the values of the faces around each vertex.
fn per_vertex(mesh: &koebe_mesh::TriMesh, face_values: &[f64]) -> Vec<f64> {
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

/// `dir/name.ext...` with `.tag` inserted before the extensions: `lh.sphere.shape.gii` keeps its
/// known double extensions (`.shape.gii`, `.func.gii`, `.surf.gii`, `.gii.gz`).
fn tagged_path(path: &Path, tag: &str) -> PathBuf {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_string())
        .unwrap_or_default();
    let lower = name.to_lowercase();
    let ext_len = [
        ".shape.gii",
        ".func.gii",
        ".surf.gii",
        ".gii.gz",
        ".gii",
        ".txt",
        ".png",
        ".curv",
    ]
    .iter()
    .find(|e| lower.ends_with(*e))
    .map_or_else(
        || name.rfind('.').map_or(0, |i| name.len() - i),
        |e| e.len(),
    );
    let (stem, ext) = name.split_at(name.len() - ext_len);
    path.with_file_name(format!("{stem}.{tag}{ext}"))
}

/// Reads landmark lines `vertex x y z`; errors name the file and line.
fn read_landmarks(path: &Path) -> Result<Vec<SphereLandmark>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out = Vec::new();
    for (n, line) in text.lines().enumerate() {
        let line = line.split('#').next().unwrap_or("").trim();
        if line.is_empty() {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        let parse = |s: &str| -> Result<f64> {
            s.parse::<f64>()
                .with_context(|| format!("{}:{}: '{s}' is not a number", path.display(), n + 1))
        };
        if f.len() != 4 {
            bail!("{}:{}: expected `vertex x y z`", path.display(), n + 1);
        }
        let vertex: u32 = f[0].parse().with_context(|| {
            format!(
                "{}:{}: '{}' is not a vertex index",
                path.display(),
                n + 1,
                f[0]
            )
        })?;
        out.push(SphereLandmark {
            vertex,
            target: [parse(f[1])?, parse(f[2])?, parse(f[3])?],
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::tagged_path;
    use std::path::{Path, PathBuf};

    #[test]
    fn tags_go_before_known_extensions() {
        assert_eq!(
            tagged_path(Path::new("out/lh.sphere.shape.gii"), "angle_error"),
            PathBuf::from("out/lh.sphere.angle_error.shape.gii")
        );
        assert_eq!(
            tagged_path(Path::new("a.txt"), "log_area_ratio"),
            PathBuf::from("a.log_area_ratio.txt")
        );
        assert_eq!(
            tagged_path(Path::new("s.png"), "overlay"),
            PathBuf::from("s.overlay.png")
        );
    }
}
