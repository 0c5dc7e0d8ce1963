//! `koebe register SOURCE TARGET --landmarks SRC.txt:TGT.txt -o CORR.csv`: landmark registration
//! of two disk-like surfaces through the unit disk, or (`--domain sphere`, with `--curves`) of two
//! closed genus-0 surfaces through the sphere.

pub(crate) mod files;
pub(crate) mod picture;

use crate::output::{create_parent, ensure_not_input, load, write_json, write_text};
use anyhow::{bail, Context, Result};
use files::{
    name_refused_landmark, pair_landmarks, read_curves, read_landmarks, read_values, split_pair,
};
use koebe_discrete::locate::PointLocation;
use koebe_job::{
    register_meshes, RegisterDomain, RegisterInput, RegisterOptions, RegisterPair, Registered,
};
use koebe_mesh::io::{write_mesh, WriteOptions};
use koebe_mesh::TriMesh;
use koebe_qc::{resample_overlay, CurvePair, FeaturePair, RegistrationPrior};
use serde_json::Value;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The surface to map: a topological disk, or a disk with holes (eyes, mouth), which are
    /// closed for the map and left out of the output.
    source: PathBuf,
    /// The surface it is mapped onto (the same kind).
    target: PathBuf,
    /// Two landmark files, `SOURCE.txt:TARGET.txt`: one vertex id (0-based) per line, the k-th
    /// landmark of one matched to the k-th of the other; or `NUMBER VERTEX` per line, matched by
    /// number; `#` starts a comment. At least three, inside the surfaces (not on the boundary).
    #[arg(long)]
    landmarks: Option<String>,
    /// Two landmark curve files, `SOURCE.txt:TARGET.txt` (with `--domain sphere`): one polyline
    /// of vertex ids per line, the k-th line of one matched to the k-th of the other by arc
    /// length; `#` starts a comment.
    #[arg(long)]
    curves: Option<String>,
    /// Two per-vertex overlays, `SOURCE:TARGET` (with `--domain sphere`): one number per line
    /// (sulcal depth, curvature, any feature), matched by an intensity term between Beltrami
    /// projections with the landmarks kept exact.
    #[arg(long)]
    feature: Option<String>,
    /// The canonical domain both surfaces are mapped onto.
    #[arg(long, value_enum, default_value = "disk")]
    domain: RegisterDomain,
    /// The map between the domains: `spline` (the thin-plate spline through the landmarks made a
    /// homeomorphism) or `teichmuller` (constant |mu|, the least largest angle distortion).
    #[arg(long, value_enum, default_value = "spline")]
    prior: Prior,
    /// Vertex i of the source is vertex i of the target (a deformed copy): report the mean vertex
    /// error of the result and of the spline baseline.
    #[arg(long)]
    identity_truth: bool,
    /// The correspondence. CSV (`.csv`), one row per source vertex:
    /// `source_vertex,target_face,b0,b1,b2,x,y,z` (b0..b2 the barycentric weights of the target
    /// face's corners in file order, x,y,z the point on the target); or a mesh file (`.obj`,
    /// `.gii`, `.ply`, `.off`): the source mesh with every vertex moved to its image on the target.
    #[arg(short, long)]
    output: PathBuf,
    /// `OVERLAY:OUT`: a per-vertex value of the target (one number per line) resampled onto the
    /// source vertices, written one per line.
    #[arg(long)]
    resample: Option<String>,
    /// JSON report: folds, mu_mean, mu_max, k, teichmuller_distance, landmark_error_max,
    /// landmark_error_mean, baseline_error_mean, iterations, seconds.
    #[arg(long)]
    report: Option<PathBuf>,
    /// PNG picture: |mu| of the map on the source, the target's checkerboard pulled back onto the
    /// source, and the target with its checkerboard, landmarks marked on both.
    #[arg(long)]
    png: Option<PathBuf>,
}

/// The map between the domains.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Prior {
    /// The thin-plate spline made a homeomorphism by the Beltrami solver.
    Spline,
    /// The Teichmuller map.
    Teichmuller,
}

pub fn run(args: &Args) -> Result<()> {
    let sphere = matches!(args.domain, RegisterDomain::Sphere);
    if args.curves.is_some() && !sphere {
        bail!("--curves is taken with --domain sphere only");
    }
    if args.feature.is_some() && !sphere {
        bail!("--feature is taken with --domain sphere only");
    }
    if args.png.is_some() && sphere {
        bail!("--png draws the disk domain's pictures; leave it out with --domain sphere");
    }
    if args.landmarks.is_none() && (!sphere || args.curves.is_none()) {
        bail!(if sphere {
            "--domain sphere needs --landmarks or --curves (or both)"
        } else {
            "the disk domain needs --landmarks SOURCE.txt:TARGET.txt"
        });
    }
    let pair =
        |value: &Option<String>, flag| value.as_deref().map(|v| split_pair(v, flag)).transpose();
    let landmark_files = pair(&args.landmarks, "--landmarks")?;
    let curve_files = pair(&args.curves, "--curves")?;
    let resample = pair(&args.resample, "--resample")?;
    let feature_files = pair(&args.feature, "--feature")?;
    let mut inputs: Vec<&Path> = vec![&args.source, &args.target];
    for (a, b) in landmark_files
        .iter()
        .chain(&curve_files)
        .chain(&feature_files)
    {
        inputs.extend([a.as_path(), b.as_path()]);
    }
    inputs.extend(resample.as_ref().map(|r| r.0.as_path()));
    let outputs: Vec<&PathBuf> = [&args.output]
        .into_iter()
        .chain(resample.as_ref().map(|r| &r.1))
        .chain(args.png.iter())
        .chain(args.report.iter())
        .collect();
    for out in &outputs {
        ensure_not_input(out, &inputs)?;
    }
    let source = load(&args.source)?.mesh;
    let target = load(&args.target)?.mesh;
    let matched = match &landmark_files {
        Some((s, t)) => {
            let from = read_landmarks(s, source.vertex_count())?;
            let to = read_landmarks(t, target.vertex_count())?;
            pair_landmarks((s, &from), (t, &to))?
        }
        None => Vec::new(),
    };
    let pairs: Vec<(u32, u32)> = matched.iter().map(|(a, b)| (a.vertex, b.vertex)).collect();
    let curves = match &curve_files {
        Some((s, t)) => curve_pairs(s, t, &source, &target)?,
        None => Vec::new(),
    };
    let features = feature_files
        .as_ref()
        .map(|(s, t)| -> Result<FeaturePair> {
            Ok(FeaturePair {
                source: read_overlay(s, source.vertex_count())?,
                target: read_overlay(t, target.vertex_count())?,
            })
        })
        .transpose()?;
    let overlay = resample
        .as_ref()
        .map(|(overlay, _)| read_values(overlay))
        .transpose()?;
    let (source_name, target_name) = (
        args.source.display().to_string(),
        args.target.display().to_string(),
    );
    let input = RegisterInput {
        surfaces: RegisterPair::new(&source, &target).named(&source_name, &target_name),
        landmarks: &pairs,
        curves: &curves,
        features: features.as_ref(),
    };
    let options = RegisterOptions {
        domain: args.domain,
        prior: match args.prior {
            Prior::Spline => RegistrationPrior::Spline,
            Prior::Teichmuller => RegistrationPrior::Teichmuller,
        },
        identity_truth: args.identity_truth,
    };
    let outcome = register_meshes(&input, &options, |_| true).map_err(|err| {
        name_refused_landmark(
            err,
            &landmark_files,
            &matched,
            |path, l, reason| {
                format!(
                    "{}:{}: landmark on vertex {} cannot be used: {reason}",
                    path.display(),
                    l.line,
                    l.vertex
                )
            },
            format!("cannot register {source_name} onto {target_name}"),
        )
    })?;
    let reg = &outcome.registered;
    write_correspondence(&args.output, &source, reg.correspondence(), reg.points())?;
    if let (Some((overlay_path, out)), Some(values)) = (&resample, &overlay) {
        let on_source = resample_overlay(&target, values, reg.correspondence())
            .with_context(|| format!("cannot resample {}", overlay_path.display()))?;
        let text: String = on_source.iter().map(|x| format!("{x:.17e}\n")).collect();
        write_text(out, &text)?;
    }
    if let (Some(path), Registered::Disk(disk)) = (&args.png, reg) {
        picture::draw(path, &input, disk)?;
    }
    if let Some(path) = &args.report {
        write_json(path, &outcome.report)?;
    }
    print_summary(&outcome.report, &outputs);
    Ok(())
}

/// A per-vertex overlay file: one number per line, as many as `vertex_count`.
fn read_overlay(path: &Path, vertex_count: usize) -> Result<Vec<f64>> {
    let values = read_values(path)?;
    if values.len() != vertex_count {
        bail!(
            "{} has {} values but its mesh has {vertex_count} vertices (one value per vertex)",
            path.display(),
            values.len()
        );
    }
    Ok(values)
}

/// The landmark curves of two curve files, the k-th line of one matched to the k-th of the other.
fn curve_pairs(s: &Path, t: &Path, source: &TriMesh, target: &TriMesh) -> Result<Vec<CurvePair>> {
    let from = read_curves(s, source.vertex_count())?;
    let to = read_curves(t, target.vertex_count())?;
    if from.len() != to.len() {
        bail!(
            "{} lists {} curves but {} lists {}: the sets must have the same size",
            s.display(),
            from.len(),
            t.display(),
            to.len()
        );
    }
    Ok(from
        .into_iter()
        .zip(to)
        .map(|(source, target)| CurvePair { source, target })
        .collect())
}

/// The lines printed after a registration, from its report.
fn print_summary(r: &Value, written: &[&PathBuf]) {
    let text = |key: &str| r[key].as_str().unwrap_or("").to_string();
    let number = |key: &str| r[key].as_f64();
    println!(
        "registered {} ({} vertices) onto {} ({} vertices) through the {} with {} landmarks{} in {:.3} s",
        text("source"),
        r["source_vertices"],
        text("target"),
        r["target_vertices"],
        text("domain"),
        r["landmarks"],
        match r["curves"].as_u64() {
            Some(c) if c > 0 => format!(" and {c} curves"),
            _ => String::new(),
        },
        number("seconds").unwrap_or(0.0)
    );
    println!(
        "  folds {}, k {:.4}, |mu| max {:.4}, landmark error max {:.3e}",
        r["folds"],
        number("k").unwrap_or(f64::NAN),
        number("mu_max").unwrap_or(f64::NAN),
        number("landmark_error_max").unwrap_or(f64::NAN)
    );
    if let (Some(e), Some(b)) = (number("vertex_error_mean"), number("baseline_error_mean")) {
        println!("  mean vertex error {e:.4e} (thin-plate spline baseline {b:.4e})");
    }
    if let (Some(e), Some(b)) = (
        number("sphere_error_mean_degrees"),
        number("baseline_sphere_error_degrees"),
    ) {
        println!("  mean error on the sphere {e:.3} degrees (thin-plate spline baseline {b:.3})");
    }
    for path in written {
        println!("  wrote {}", path.display());
    }
}

/// Writes the correspondence: CSV `source_vertex,target_face,b0,b1,b2,x,y,z` when the name ends
/// in `.csv`, else the source mesh with every vertex moved to its image on the target, in the
/// mesh format the name says (OBJ, GIfTI, PLY, OFF).
fn write_correspondence(
    path: &Path,
    source: &TriMesh,
    correspondence: &[PointLocation],
    points: &[[f64; 3]],
) -> Result<()> {
    if path.to_string_lossy().to_lowercase().ends_with(".csv") {
        let mut csv = String::from("source_vertex,target_face,b0,b1,b2,x,y,z\n");
        for (v, (at, p)) in correspondence.iter().zip(points).enumerate() {
            let b = at.barycentric;
            csv.push_str(&format!(
                "{v},{},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e}\n",
                at.face, b[0], b[1], b[2], p[0], p[1], p[2]
            ));
        }
        return write_text(path, &csv);
    }
    let moved = source
        .with_positions(points.to_vec())
        .context("the mapped positions do not make a mesh")?;
    create_parent(path)?;
    write_mesh(path, &moved, &WriteOptions::default())
        .with_context(|| format!("cannot write {}", path.display()))
}
