//! `koebe beltrami MESH MAP -o MU.csv`: the Beltrami coefficient of a planar map of a mesh, per
//! face.

use crate::output::{ensure_not_input, load, load_planar, write_text};
use anyhow::{bail, Context, Result};
use koebe_conformal::distortion::beltrami_coefficients;
use koebe_mesh::io::read_indexed_pairs;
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
    write_text(path, &text)
}

/// Reads per-face Beltrami coefficients from a CSV whose rows start `face,mu_re,mu_im` (the
/// output of `koebe beltrami`; more columns are ignored), faces `0..face_count` in order.
pub fn read_beltrami(path: &Path, face_count: usize) -> Result<Vec<Complex64>> {
    let mu = read_indexed_pairs(path, "face", "faces")?;
    if mu.len() != face_count {
        bail!(
            "{} gives {} Beltrami coefficients for a mesh of {face_count} faces",
            path.display(),
            mu.len()
        );
    }
    Ok(mu.iter().map(|&[re, im]| Complex64::new(re, im)).collect())
}

/// The planar map of a mesh with `vertex_count` vertices: CSV `vertex,u,v` (vertices in order)
/// or a mesh file whose x, y are the images and whose z is 0.
pub fn read_planar_map(path: &Path, vertex_count: usize) -> Result<Vec<[f64; 2]>> {
    let uv = if path.to_string_lossy().to_lowercase().ends_with(".csv") {
        read_indexed_pairs(path, "vertex", "vertices")?
    } else {
        load_planar(path, "a map given as a mesh must lie in the xy plane")?.1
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
