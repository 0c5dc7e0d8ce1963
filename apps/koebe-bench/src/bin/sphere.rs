//! `sphere`: timings of the sphere maps against one Cholesky factorization of the same mesh.
//!
//! For every mesh it reports the median of repeated runs of: one sparse Cholesky factorization
//! (symbolic + numeric, AMD) of the cotan Laplacian with one vertex removed, the linear map, the
//! conformal refinement and the angles refinement (each the whole `spherical_conformal_map` call,
//! so the angles column includes the conformal stage), as seconds and as a ratio to the
//! factorization, with the refinement's iterations and the angle error of its result.
//!
//! Meshes: bumpy subdivided icospheres (`--levels`, level 5 has 10k vertices, level 8 has 655k),
//! bumpy cube spheres (`--cube-segments`, 409 segments give 1.0M vertices) and any closed genus-0
//! mesh files (`--mesh`, e.g. a brain surface).

use anyhow::{Context, Result};
use clap::Parser;
use koebe_conformal::distortion::{spatial_distortion, Outward};
use koebe_conformal::sphere::{spherical_conformal_map, SphereOptions, SphereRefine};
use koebe_linalg::{submatrix, Cholesky};
use koebe_mesh::TriMesh;
use std::path::PathBuf;
use std::time::Instant;

#[derive(Parser)]
#[command(about = "Sphere map timings as ratios to one Cholesky factorization")]
struct Args {
    /// Icosphere subdivision levels (with a bump r = 1 + 0.5 x y z).
    #[arg(long, value_delimiter = ',')]
    levels: Vec<u32>,
    /// Cube sphere segments per cube edge (with the same bump).
    #[arg(long, value_delimiter = ',')]
    cube_segments: Vec<usize>,
    /// Closed genus-0 mesh files.
    #[arg(long)]
    mesh: Vec<PathBuf>,
    /// Repetitions per measurement (the median is reported).
    #[arg(long, default_value_t = 1)]
    repeat: usize,
    /// Largest vertex count on which the angles refinement is timed.
    #[arg(long, default_value_t = usize::MAX)]
    angles_up_to: usize,
}

fn main() -> Result<()> {
    let args = Args::parse();
    let mut meshes: Vec<(String, TriMesh)> = Vec::new();
    for &level in &args.levels {
        let (p, t) = koebe_testdata::icosphere(level);
        meshes.push((format!("icosphere {level}"), bumpy(p, t)?));
    }
    for &segments in &args.cube_segments {
        let (p, t) = koebe_testdata::cube_sphere(segments);
        meshes.push((format!("cube sphere {segments}"), bumpy(p, t)?));
    }
    for path in &args.mesh {
        let mesh = koebe_mesh::io::read_mesh(path)
            .with_context(|| format!("cannot read {}", path.display()))?
            .mesh;
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        meshes.push((name, mesh));
    }
    println!(
        "| mesh | vertices | faces | Cholesky | linear | conformal | angles | angle error (mean / p95 / max, deg) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|---|");
    for (name, mesh) in &meshes {
        let n = mesh.vertex_count();
        let l = koebe_discrete::cotan_laplacian(mesh);
        let keep: Vec<usize> = (1..n).collect();
        let block = submatrix(&l, &keep, &keep);
        let cholesky = median(args.repeat, || {
            Cholesky::new(&block)?;
            Ok(())
        })?;
        let mut cells = Vec::new();
        let mut errors = String::from("-");
        for refine in [
            SphereRefine::None,
            SphereRefine::Conformal,
            SphereRefine::Angles,
        ] {
            if refine == SphereRefine::Angles && n > args.angles_up_to {
                cells.push("-".to_string());
                continue;
            }
            let options = SphereOptions::new().with_refine(refine);
            let mut map = None;
            let t = median(args.repeat, || {
                map = Some(spherical_conformal_map(mesh, &options)?);
                Ok(())
            })?;
            let map = map.context("no run")?;
            let d = spatial_distortion(mesh, &map.positions, Outward::FromCenter([0.0; 3]))?;
            let mean = d.per_face.corner_mean_angle_error_deg();
            let a = d.report.angle_error_deg;
            errors = format!(
                "{mean:.3} / {:.3} / {:.2} ({}, {} flipped)",
                a.p95,
                a.max,
                match refine {
                    SphereRefine::None => "linear",
                    SphereRefine::Conformal => "conformal",
                    SphereRefine::Angles => "angles",
                },
                d.report.flipped_faces
            );
            let stop = if map.converged { "" } else { ", cap" };
            cells.push(if refine == SphereRefine::None {
                format!("{:.3} s ({:.1}x)", t, t / cholesky)
            } else {
                format!(
                    "{:.3} s ({:.1}x, {} it.{stop})",
                    t,
                    t / cholesky,
                    map.iterations
                )
            });
            eprintln!(
                "{name}: {refine:?} {t:.3} s, {} iterations, converged {}, energy {:.6e} -> {:.6e}, \
                 angle error {errors}",
                map.iterations, map.converged, map.initial_energy, map.final_energy
            );
        }
        println!(
            "| {name} | {n} | {} | {:.3} s | {} | {errors} |",
            mesh.face_count(),
            cholesky,
            cells.join(" | ")
        );
    }
    Ok(())
}

/// `p` pushed out by the smooth bump `r = 1 + 0.5 x y z` (the sphere table's test surface).
fn bumpy(mut positions: Vec<[f64; 3]>, triangles: Vec<[u32; 3]>) -> Result<TriMesh> {
    for p in &mut positions {
        let bump = 1.0 + 0.5 * p[0] * p[1] * p[2];
        *p = p.map(|c| c * bump);
    }
    Ok(TriMesh::new(positions, triangles)?)
}

fn median(repeat: usize, mut f: impl FnMut() -> Result<()>) -> Result<f64> {
    let mut times = Vec::with_capacity(repeat.max(1));
    for _ in 0..repeat.max(1) {
        let start = Instant::now();
        f()?;
        times.push(start.elapsed().as_secs_f64());
    }
    times.sort_by(f64::total_cmp);
    Ok(times[times.len() / 2])
}
