//! `koebe qc MESH --mu FILE -o OUT`: the map of a planar mesh with a prescribed Beltrami
//! coefficient (the Linear Beltrami Solver), boundary fixed.

use crate::commands::beltrami::read_beltrami;
use crate::output::{ensure_not_input, load_planar, write_planar_map};
use anyhow::{Context, Result};
use koebe_qc::lbs::disk_boundary;
use koebe_qc::teichmuller::count_folds;
use koebe_qc::{beltrami_coefficient, linear_beltrami_solve, MapConstraints};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args)]
pub struct Args {
    /// A planar mesh (z = 0), a topological disk: the domain of the map.
    mesh: PathBuf,
    /// The Beltrami coefficient per face: CSV `face,mu_re,mu_im,...` (as `koebe beltrami`
    /// writes), |mu| < 1.
    #[arg(long)]
    mu: PathBuf,
    /// Output: OBJ (with `vt`), PLY (with `u`, `v`) or CSV (`vertex,u,v`); the boundary keeps its
    /// place.
    #[arg(short, long)]
    output: PathBuf,
}

pub fn run(args: &Args) -> Result<()> {
    ensure_not_input(&args.output, &[&args.mesh, &args.mu])?;
    let why =
        "koebe qc needs a planar mesh (map a surface to the plane first, e.g. with koebe disk)";
    let (mesh, points) = load_planar(&args.mesh, why)?;
    let mu = read_beltrami(&args.mu, mesh.face_count())?;
    let start = Instant::now();
    let label = || format!("cannot solve for the map of {}", args.mesh.display());
    let boundary = disk_boundary(&points, mesh.triangles()).with_context(label)?;
    let images: Vec<[f64; 2]> = boundary.iter().map(|&v| points[v as usize]).collect();
    let constraints = MapConstraints::dirichlet(&boundary, &images)?;
    let uv =
        linear_beltrami_solve(&points, mesh.triangles(), &mu, &constraints).with_context(label)?;
    let seconds = start.elapsed().as_secs_f64();
    write_planar_map(&args.output, &mesh, &uv)?;
    let measured = beltrami_coefficient(&points, mesh.triangles(), &uv)?;
    let deviation = measured
        .iter()
        .zip(&mu)
        .map(|(a, b)| (a - b).norm())
        .fold(0.0, f64::max);
    println!(
        "map of {} ({} vertices, {} faces) with the given mu in {seconds:.3} s",
        args.mesh.display(),
        mesh.vertex_count(),
        mesh.face_count()
    );
    println!(
        "  folds {}, largest |mu measured - mu given| {deviation:.3e}",
        count_folds(&uv, mesh.triangles())
    );
    println!("  wrote {}", args.output.display());
    Ok(())
}
