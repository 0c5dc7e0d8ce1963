//! `koebe register SOURCE TARGET --landmarks SRC.txt:TGT.txt -o CORR.csv`: landmark registration
//! of two disk-like surfaces through the unit disk, or (`--domain sphere`, with `--curves`) of two
//! closed genus-0 surfaces through the sphere.

mod picture;
mod sphere;

use crate::output::{create_parent, ensure_not_input, load, write_json};
use anyhow::{anyhow, bail, Context, Result};
use koebe_discrete::locate::PointLocation;
use koebe_mesh::io::{write_mesh, WriteOptions};
use koebe_mesh::TriMesh;
use koebe_qc::{register_disk, resample_overlay, QcError, RegistrationOptions, RegistrationPrior};
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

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
    /// The canonical domain both surfaces are mapped onto.
    #[arg(long, value_enum, default_value = "disk")]
    domain: Domain,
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

/// The canonical domains registration runs on.
#[derive(Clone, Copy, Debug, clap::ValueEnum)]
pub enum Domain {
    /// The unit disk (both surfaces topological disks, holes allowed).
    Disk,
    /// The unit sphere (both surfaces closed, genus 0: cortices).
    Sphere,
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
    if let Domain::Sphere = args.domain {
        return sphere::run(args);
    }
    if args.curves.is_some() {
        bail!("--curves is taken with --domain sphere only");
    }
    let Some(landmarks) = &args.landmarks else {
        bail!("the disk domain needs --landmarks SOURCE.txt:TARGET.txt");
    };
    let (source_landmarks, target_landmarks) = split_pair(landmarks, "--landmarks")?;
    let resample = args
        .resample
        .as_deref()
        .map(|r| split_pair(r, "--resample"))
        .transpose()?;
    let inputs: Vec<&Path> = [
        &args.source,
        &args.target,
        &source_landmarks,
        &target_landmarks,
    ]
    .into_iter()
    .map(PathBuf::as_path)
    .chain(resample.as_ref().map(|r| r.0.as_path()))
    .collect();
    for out in [&args.output]
        .into_iter()
        .chain(args.report.iter())
        .chain(args.png.iter())
        .chain(resample.as_ref().map(|r| &r.1))
    {
        ensure_not_input(out, &inputs)?;
    }
    let source = load(&args.source)?.mesh;
    let target = load(&args.target)?.mesh;
    let from = read_landmarks(&source_landmarks, source.vertex_count())?;
    let to = read_landmarks(&target_landmarks, target.vertex_count())?;
    let matched = pair_landmarks((&source_landmarks, &from), (&target_landmarks, &to))?;
    let pairs: Vec<(u32, u32)> = matched.iter().map(|(a, b)| (a.vertex, b.vertex)).collect();
    let overlay = resample
        .as_ref()
        .map(|(overlay, _)| read_values(overlay))
        .transpose()?;
    let options = RegistrationOptions {
        prior: match args.prior {
            Prior::Spline => RegistrationPrior::Spline,
            Prior::Teichmuller => RegistrationPrior::Teichmuller,
        },
        identity_truth: args.identity_truth,
        ..RegistrationOptions::default()
    };
    let start = Instant::now();
    let reg = register_disk(&source, &target, &pairs, &options, |_| true).map_err(|err| {
        // A landmark the registration refuses is named by its file and line.
        let named = match &err {
            QcError::InvalidLandmark {
                index,
                mesh,
                reason,
                ..
            } => {
                let (path, l) = if *mesh == "source" {
                    (&source_landmarks, matched[*index].0)
                } else {
                    (&target_landmarks, matched[*index].1)
                };
                Some(anyhow!(
                    "{}:{}: landmark on vertex {} cannot be used: {reason}",
                    path.display(),
                    l.line,
                    l.vertex
                ))
            }
            _ => None,
        };
        named.unwrap_or_else(|| {
            anyhow::Error::new(err).context(format!(
                "cannot register {} onto {}",
                args.source.display(),
                args.target.display()
            ))
        })
    })?;
    let seconds = start.elapsed().as_secs_f64();

    write_correspondence(&args.output, &source, &reg.correspondence, &reg.points)?;
    if let (Some((overlay_path, out)), Some(values)) = (&resample, &overlay) {
        let on_source = resample_overlay(&target, values, &reg.correspondence)
            .with_context(|| format!("cannot resample {}", overlay_path.display()))?;
        let text: String = on_source.iter().map(|x| format!("{x:.17e}\n")).collect();
        write_text(out, &text)?;
    }
    if let Some(path) = &args.png {
        picture::registration_picture(path, &source, &target, &pairs, &reg)?;
    }
    let r = &reg.report;
    if let Some(path) = &args.report {
        write_json(
            path,
            &json!({
                "command": "register",
                "source": args.source.display().to_string(),
                "target": args.target.display().to_string(),
                "domain": "disk",
                "prior": options.prior,
                "landmarks": pairs.len(),
                "source_vertices": source.vertex_count(),
                "source_faces": source.face_count(),
                "target_vertices": target.vertex_count(),
                "target_faces": target.face_count(),
                "folds": r.folds,
                "homeomorphism": r.homeomorphism,
                "mu_mean": r.mu_mean,
                "mu_max": r.mu_max,
                "mu_std": r.mu_std,
                "k": r.k,
                "teichmuller_distance": r.teichmuller_distance,
                "landmark_error_max": r.landmark_error_max,
                "landmark_error_mean": r.landmark_error_mean,
                "vertex_error_mean": r.vertex_error_mean,
                "baseline_error_mean": r.baseline_error_mean,
                "baseline_folds": r.baseline_folds,
                "iterations": r.iterations,
                "folds_per_iteration": r.folds_per_iteration,
                "converged": r.converged,
                "alignment_residual": r.alignment_residual,
                "holes_filled": r.holes_filled,
                "seconds": seconds,
            }),
        )?;
    }
    println!(
        "registered {} ({} vertices) onto {} ({} vertices) with {} landmarks in {seconds:.3} s",
        args.source.display(),
        source.vertex_count(),
        args.target.display(),
        target.vertex_count(),
        pairs.len()
    );
    println!(
        "  folds {}, k {:.4}, |mu| max {:.4}, landmark error max {:.3e}",
        r.folds, r.k, r.mu_max, r.landmark_error_max
    );
    if let (Some(e), Some(b)) = (r.vertex_error_mean, r.baseline_error_mean) {
        println!("  mean vertex error {e:.4e} (thin-plate spline baseline {b:.4e})");
    }
    for path in [&args.output]
        .into_iter()
        .chain(resample.as_ref().map(|r| &r.1))
        .chain(args.png.iter())
        .chain(args.report.iter())
    {
        println!("  wrote {}", path.display());
    }
    Ok(())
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

/// `A:B` split at its last colon into two paths.
fn split_pair(text: &str, flag: &str) -> Result<(PathBuf, PathBuf)> {
    match text.rsplit_once(':') {
        Some((a, b)) if !a.is_empty() && !b.is_empty() => Ok((a.into(), b.into())),
        _ => bail!("{flag} takes two paths as A:B, got {text:?}"),
    }
}

/// One landmark of a file: its number if the line gives one (`NUMBER VERTEX`), its vertex and
/// the 1-based line it is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Landmark {
    /// The landmark's number (the first of two columns), if the file numbers its landmarks.
    pub label: Option<u64>,
    /// The 0-based vertex id.
    pub vertex: u32,
    /// The line of the file.
    pub line: usize,
}

/// The landmarks of a file: one vertex id per line, or `NUMBER VERTEX` (as the bundled ICT face
/// landmarks are written), `#` starting a comment. Refuses a line that is neither, a mix of the
/// two forms, an id `>= vertex_count`, a vertex or a number listed twice, and an empty file.
pub fn read_landmarks(path: &Path, vertex_count: usize) -> Result<Vec<Landmark>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out: Vec<Landmark> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let at = || format!("{}:{line}", path.display());
        let fields: Vec<&str> = content.split_whitespace().collect();
        let integer = |f: &str| f.parse::<u64>().ok();
        let (label, id) = match fields[..] {
            [v] => (None, integer(v)),
            [n, v] => match integer(n) {
                Some(n) => (Some(n), integer(v)),
                None => (None, None),
            },
            _ => (None, None),
        };
        let Some(id) = id else {
            bail!(
                "{}: {content:?} is not a landmark (one vertex id, or a landmark number and a \
                 vertex id, per line)",
                at()
            );
        };
        if let Some(first) = out.first() {
            if first.label.is_some() != label.is_some() {
                bail!(
                    "{}: {content:?} mixes the forms of the file (line {} has {} columns)",
                    at(),
                    first.line,
                    if first.label.is_some() { 2 } else { 1 }
                );
            }
        }
        if id >= vertex_count as u64 {
            bail!(
                "{}: vertex {id} is out of range (the mesh has {vertex_count} vertices)",
                at()
            );
        }
        let vertex = id as u32;
        if let Some(other) = out.iter().find(|l| l.vertex == vertex) {
            bail!(
                "{}: vertex {id} is already a landmark (line {}); two landmarks cannot share a vertex",
                at(),
                other.line
            );
        }
        if let Some(other) = out.iter().find(|l| label.is_some() && l.label == label) {
            bail!(
                "{}: landmark number {} is already given (line {})",
                at(),
                label.unwrap_or_default(),
                other.line
            );
        }
        out.push(Landmark {
            label,
            vertex,
            line,
        });
    }
    if out.is_empty() {
        bail!("{} lists no landmark", path.display());
    }
    Ok(out)
}

/// The landmark pairs of two files: matched by number when both files number their landmarks,
/// else line by line. Refuses sets of different sizes and a number one file lacks.
pub fn pair_landmarks(
    (source_path, source): (&Path, &[Landmark]),
    (target_path, target): (&Path, &[Landmark]),
) -> Result<Vec<(Landmark, Landmark)>> {
    if source.len() != target.len() {
        bail!(
            "{} lists {} landmarks but {} lists {}: the sets must have the same size",
            source_path.display(),
            source.len(),
            target_path.display(),
            target.len()
        );
    }
    if source[0].label.is_none() || target[0].label.is_none() {
        return Ok(source.iter().copied().zip(target.iter().copied()).collect());
    }
    source
        .iter()
        .map(|s| match target.iter().find(|t| t.label == s.label) {
            Some(t) => Ok((*s, *t)),
            None => bail!(
                "{}:{}: landmark number {} has no match in {}",
                source_path.display(),
                s.line,
                s.label.unwrap_or_default(),
                target_path.display()
            ),
        })
        .collect()
}

/// One number per line (`#` comments), naming the file and line of a bad entry.
fn read_values(path: &Path) -> Result<Vec<f64>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut out = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let content = raw.split('#').next().unwrap_or("").trim();
        if content.is_empty() {
            continue;
        }
        let x: f64 = content.parse().map_err(|_| {
            anyhow::anyhow!("{}:{}: {content:?} is not a number", path.display(), k + 1)
        })?;
        out.push(x);
    }
    Ok(out)
}

fn write_text(path: &Path, text: &str) -> Result<()> {
    create_parent(path)?;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}
