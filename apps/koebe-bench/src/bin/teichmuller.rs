//! `teichmuller`: the landmark Teichmuller map of a planar square grid (about 10k faces by
//! default) with its boundary fixed and interior landmarks moved by a smooth displacement, timed
//! as a whole and per QC iteration, with one symbolic factorization reused by every solve.
//!
//! The landmarks sit on a jittered lattice inside `[0.15, 0.85]^2` and move by
//! `0.04 (sin(2 pi y), cos(2 pi x))`, a displacement small enough that the Teichmuller map does
//! not fold. Prints one CSV row per size (or JSON with `--json`): faces, landmarks, QC
//! iterations, whether it converged, folds, k, the spread of `|mu|`, the largest landmark error,
//! the factorizations done, and the seconds of the whole map and of one iteration.

use anyhow::Result;
use clap::Parser;
use koebe_qc::{BeltramiSolver, MapConstraints, TeichmullerOptions};
use std::time::Instant;

#[derive(Parser)]
#[command(about = "Landmark Teichmuller map of a square grid, timed")]
struct Args {
    /// Grid sizes (cells a side); `2 n^2` faces each.
    #[arg(long, value_delimiter = ',', default_values_t = vec![71usize])]
    sizes: Vec<usize>,
    /// Landmarks (a square number is spread most evenly).
    #[arg(long, default_value_t = 20)]
    landmarks: usize,
    /// Runs per size (the fastest is reported).
    #[arg(long, default_value_t = 3)]
    runs: usize,
    /// Stop when k and the spread of |mu| change by less than this in an iteration.
    #[arg(long, default_value_t = TeichmullerOptions::default().tolerance)]
    tolerance: f64,
    /// Most QC iterations.
    #[arg(long, default_value_t = TeichmullerOptions::default().max_iterations)]
    max_iterations: usize,
    /// Print JSON instead of CSV.
    #[arg(long)]
    json: bool,
    /// Iterations after which to print k, the spread of |mu|, the largest change of mu and the
    /// folds of the last run (to standard error), to show how k settles.
    #[arg(long, value_delimiter = ',')]
    checkpoints: Vec<usize>,
}

fn main() -> Result<()> {
    let args = Args::parse();
    if !args.json {
        println!(
            "faces,landmarks,iterations,converged,folds,k,mu_std,landmark_error_max,\
             factorizations,seconds,seconds_per_iteration"
        );
    }
    for &n in &args.sizes {
        let (points, triangles) = koebe_testdata::unit_square_grid(n);
        let side = n + 1;
        let boundary = koebe_testdata::unit_square_grid_boundary(n);
        let images: Vec<[f64; 2]> = boundary.iter().map(|&v| points[v as usize]).collect();
        let per_row = (args.landmarks as f64).sqrt().ceil() as usize;
        let mut pins: Vec<(u32, [f64; 2])> = Vec::new();
        for k in 0..args.landmarks {
            let (a, b) = (k % per_row, k / per_row);
            let x =
                0.15 + 0.7 * (a as f64 + 0.5 + 0.2 * ((k * 7) % 5) as f64 / 5.0) / per_row as f64;
            let y = 0.15 + 0.7 * (b as f64 + 0.5) / per_row as f64;
            let v =
                ((y * n as f64).round() as usize * side + (x * n as f64).round() as usize) as u32;
            let p = points[v as usize];
            let moved = [
                p[0] + 0.04 * (2.0 * std::f64::consts::PI * p[1]).sin(),
                p[1] + 0.04 * (2.0 * std::f64::consts::PI * p[0]).cos(),
            ];
            pins.push((v, moved));
        }
        let constraints = MapConstraints::dirichlet(&boundary, &images)?.with_landmarks(&pins)?;
        let options = TeichmullerOptions {
            tolerance: args.tolerance,
            max_iterations: args.max_iterations,
            ..TeichmullerOptions::default()
        };
        let mut best: Option<(f64, koebe_qc::TeichmullerMap)> = None;
        for _ in 0..args.runs.max(1) {
            let start = Instant::now();
            let mut solver = BeltramiSolver::new(&points, &triangles, &constraints)?;
            let mut trace = Vec::new();
            let map = koebe_qc::teichmuller_iterate(&mut solver, None, &options, |p| {
                if args.checkpoints.contains(&p.iteration) {
                    trace.push(*p);
                }
                true
            })?;
            let seconds = start.elapsed().as_secs_f64();
            for p in &trace {
                eprintln!(
                    "iteration {}: k {:.6}, std |mu| {:.3e}, largest change of mu {:.2e} (rms {:.2e}), folds {}",
                    p.iteration, p.k, p.mu_std, p.mu_change, p.mu_change_mean, p.folds
                );
            }
            if best.as_ref().is_none_or(|(s, _)| seconds < *s) {
                best = Some((seconds, map));
            }
        }
        let Some((seconds, map)) = best else {
            continue;
        };
        // Where an iteration's time goes: the solve (assembly, numeric factorization and
        // triangular solves) and the assembly alone, on the result's mu, against the whole.
        let mu: Vec<_> = map
            .mu
            .iter()
            .map(|m| {
                let r = m.norm();
                if r > options.max_modulus {
                    m * (options.max_modulus / r)
                } else {
                    *m
                }
            })
            .collect();
        let mut solver = BeltramiSolver::new(&points, &triangles, &constraints)?;
        solver.solve(&mu)?;
        let repeats = 20;
        let start = Instant::now();
        for _ in 0..repeats {
            solver.solve(&mu)?;
        }
        let solve = start.elapsed().as_secs_f64() / repeats as f64;
        let start = Instant::now();
        for _ in 0..repeats {
            solver.matrix(&mu)?;
        }
        let assembly = start.elapsed().as_secs_f64() / repeats as f64;
        eprintln!(
            "{} faces: {solve:.2e} s a solve, of which {assembly:.2e} s assembly; {:.2e} s an \
             iteration in all",
            triangles.len(),
            seconds / (map.report.iterations + 1) as f64
        );
        let landmark_error = pins
            .iter()
            .map(|&(v, p)| {
                let q = map.uv[v as usize];
                (q[0] - p[0]).hypot(q[1] - p[1])
            })
            .fold(0.0, f64::max);
        let r = &map.report;
        let per_iteration = seconds / (r.iterations + 1) as f64;
        if args.json {
            println!(
                "{}",
                serde_json::json!({
                    "faces": triangles.len(), "landmarks": pins.len(),
                    "iterations": r.iterations, "converged": r.converged, "folds": r.folds,
                    "k": r.k, "mu_std": r.mu_std, "landmark_error_max": landmark_error,
                    "factorizations": r.factorizations, "seconds": seconds,
                    "seconds_per_iteration": per_iteration,
                })
            );
        } else {
            println!(
                "{},{},{},{},{},{:.5},{:.2e},{:.2e},{},{:.3},{:.2e}",
                triangles.len(),
                pins.len(),
                r.iterations,
                r.converged,
                r.folds,
                r.k,
                r.mu_std,
                landmark_error,
                r.factorizations,
                seconds,
                per_iteration
            );
        }
    }
    Ok(())
}
