//! `koebe beltrami MESH MAP -o MU.csv`: the Beltrami coefficient of a planar map of a mesh, per
//! face.

use crate::output::{create_parent, ensure_not_input, load};
use anyhow::{bail, Context, Result};
use koebe_conformal::distortion::beltrami_coefficients;
use koebe_qc::{dilatation, Complex64};
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The mesh the map is of (a surface or a planar mesh).
    mesh: PathBuf,
    /// The map: CSV `vertex,u,v` (as `koebe disk -o map.csv` writes), or a mesh with the same
    /// vertices whose x and y are the images (z must be 0).
    map: PathBuf,
    /// Output CSV `face,mu_re,mu_im,mu_abs,dilatation`, one row per face (mu in each face's
    /// tangent frame: for a mesh in the xy plane, the plane's own).
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: &Args) -> Result<()> {
    ensure_not_input(&args.output, &[&args.mesh, &args.map])?;
    let mesh = load(&args.mesh)?.mesh;
    let uv = read_planar_map(&args.map, mesh.vertex_count())?;
    let mu = beltrami_coefficients(&mesh, &uv)
        .with_context(|| format!("cannot measure the map {}", args.map.display()))?;
    write_beltrami(&args.output, &mu)?;
    // A face is folded when |mu| >= 1 (or mu is not a number).
    let folds = mu
        .iter()
        .filter(|m| m.norm() >= 1.0 || m.norm().is_nan())
        .count();
    let max = mu.iter().map(|m| m.norm()).fold(0.0, f64::max);
    println!(
        "Beltrami coefficient of {} on {} ({} faces): |mu| max {max:.4}, {folds} faces with |mu| >= 1",
        args.map.display(),
        args.mesh.display(),
        mu.len()
    );
    println!("  wrote {}", args.output.display());
    Ok(())
}

/// Writes `face,mu_re,mu_im,mu_abs,dilatation`, one row per face.
pub fn write_beltrami(path: &Path, mu: &[Complex64]) -> Result<()> {
    let mut text = String::from("face,mu_re,mu_im,mu_abs,dilatation\n");
    for (f, m) in mu.iter().enumerate() {
        text.push_str(&format!(
            "{f},{:.17e},{:.17e},{:.17e},{:.17e}\n",
            m.re,
            m.im,
            m.norm(),
            dilatation(*m)
        ));
    }
    create_parent(path)?;
    std::fs::write(path, text).with_context(|| format!("cannot write {}", path.display()))
}

/// Reads per-face Beltrami coefficients from a CSV whose rows start `face,mu_re,mu_im` (the
/// output of `koebe beltrami`; more columns are ignored), faces `0..face_count` in order.
pub fn read_beltrami(path: &Path, face_count: usize) -> Result<Vec<Complex64>> {
    let rows = read_rows(path, 3)?;
    let mut mu = Vec::with_capacity(rows.len());
    for (line, row) in rows {
        if row[0] != mu.len() as f64 {
            bail!(
                "{}:{line}: expected face {} (faces in order), found {}",
                path.display(),
                mu.len(),
                row[0]
            );
        }
        mu.push(Complex64::new(row[1], row[2]));
    }
    if mu.len() != face_count {
        bail!(
            "{} gives {} Beltrami coefficients for a mesh of {face_count} faces",
            path.display(),
            mu.len()
        );
    }
    Ok(mu)
}

/// The planar map of a mesh with `vertex_count` vertices: CSV `vertex,u,v` (vertices in order)
/// or a mesh file whose x, y are the images and whose z is 0.
pub fn read_planar_map(path: &Path, vertex_count: usize) -> Result<Vec<[f64; 2]>> {
    let uv: Vec<[f64; 2]> = if path.to_string_lossy().to_lowercase().ends_with(".csv") {
        let rows = read_rows(path, 3)?;
        let mut uv = Vec::with_capacity(rows.len());
        for (line, row) in rows {
            if row[0] != uv.len() as f64 {
                bail!(
                    "{}:{line}: expected vertex {} (vertices in order), found {}",
                    path.display(),
                    uv.len(),
                    row[0]
                );
            }
            uv.push([row[1], row[2]]);
        }
        uv
    } else {
        let map = load(path)?.mesh;
        if let Some(v) = map.positions().iter().position(|p| p[2] != 0.0) {
            bail!(
                "{}: vertex {v} has z = {}; a map given as a mesh must lie in the xy plane",
                path.display(),
                map.position(v)[2]
            );
        }
        map.positions().iter().map(|p| [p[0], p[1]]).collect()
    };
    if uv.len() != vertex_count {
        bail!(
            "{} maps {} vertices but the mesh has {vertex_count}",
            path.display(),
            uv.len()
        );
    }
    Ok(uv)
}

/// The numeric rows of a CSV with a header line, each with its line number and at least
/// `columns` fields (the first `columns` kept).
fn read_rows(path: &Path, columns: usize) -> Result<Vec<(usize, Vec<f64>)>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("cannot read {}", path.display()))?;
    let mut rows = Vec::new();
    for (k, raw) in text.lines().enumerate().skip(1) {
        let line = k + 1;
        if raw.trim().is_empty() {
            continue;
        }
        let fields: Vec<&str> = raw.split(',').map(str::trim).collect();
        if fields.len() < columns {
            bail!(
                "{}:{line}: expected at least {columns} comma-separated fields, found {}",
                path.display(),
                fields.len()
            );
        }
        let mut row = Vec::with_capacity(columns);
        for f in &fields[..columns] {
            row.push(f.parse::<f64>().map_err(|_| {
                anyhow::anyhow!("{}:{line}: {f:?} is not a number", path.display())
            })?);
        }
        rows.push((line, row));
    }
    Ok(rows)
}
