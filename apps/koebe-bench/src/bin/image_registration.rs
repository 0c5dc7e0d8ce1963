//! `image_registration`: landmark and intensity registration of a synthetic image pair of
//! 256^2 to 2048^2 pixels: a smooth pattern (a few blobs over a product of sines, in the image's
//! relative coordinates) against itself warped by a known smooth diffeomorphism that moves
//! pixels by up to 3% of the side (sides kept on their lines), with four landmarks at known
//! correspondences. Prints one CSV row per size (or JSON with `--json`): pixels, mesh vertices
//! and faces, iterations per level, folds, |mu| mean and max, the largest landmark error, the
//! mean intensity error before and after, the mean distance from the known map, and the seconds
//! in all and per level.

use anyhow::Result;
use clap::Parser;
use koebe_qc::synthetic::warped_image_pair;
use koebe_qc::{register_images, ImageRegistrationOptions};
use std::f64::consts::PI;
use std::time::Instant;

#[derive(Parser)]
#[command(about = "Image registration of a synthetic pair, timed")]
struct Args {
    /// Image sides in pixels.
    #[arg(long, value_delimiter = ',', default_values_t = vec![256usize, 512, 1024, 2048])]
    sizes: Vec<usize>,
    /// Mesh cells along the side at the finest level.
    #[arg(long, default_value_t = ImageRegistrationOptions::default().mesh_cells)]
    mesh_cells: usize,
    /// Print JSON instead of CSV.
    #[arg(long)]
    json: bool,
    /// The demons `alpha` (a step moves at most `1 / (2 alpha)` pixels of its level).
    #[arg(long, default_value_t = ImageRegistrationOptions::default().alpha)]
    alpha: f64,
    /// Rounds of smoothing of the demons step.
    #[arg(long, default_value_t = ImageRegistrationOptions::default().step_smoothing)]
    step_smoothing: usize,
    /// Rounds of smoothing of mu per iteration.
    #[arg(long, default_value_t = ImageRegistrationOptions::default().mu_smoothing)]
    mu_smoothing: usize,
    /// Most iterations per level.
    #[arg(long, default_value_t = ImageRegistrationOptions::default().iterations)]
    iterations: usize,
    /// A level stops when an iteration lowers its intensity error by less than this fraction.
    #[arg(long, default_value_t = ImageRegistrationOptions::default().tolerance)]
    tolerance: f64,
    /// The pyramid's coarsest longer side (pixels).
    #[arg(long, default_value_t = ImageRegistrationOptions::default().coarsest_side)]
    coarsest_side: usize,
    /// Register by intensity alone, without the four landmarks (as the peers do).
    #[arg(long)]
    no_landmarks: bool,
}

/// The pattern at relative coordinates `(s, t)` in `[0, 1]^2`.
fn pattern(s: f64, t: f64) -> f64 {
    let blob = |cx: f64, cy: f64, r: f64| (-((s - cx).powi(2) + (t - cy).powi(2)) / (r * r)).exp();
    0.4 + 0.2 * (2.0 * PI * s * 2.6).sin() * (2.0 * PI * t * 3.3).cos()
        + 0.45 * blob(0.3, 0.4, 0.12)
        - 0.3 * blob(0.7, 0.6, 0.09)
        + 0.25 * blob(0.55, 0.2, 0.06)
}

/// The known map from the fixed image into the moving image (pixels of a `size` square).
fn known_map(p: [f64; 2], size: usize) -> [f64; 2] {
    let side = (size - 1) as f64;
    let (s, t) = (p[0] / side, p[1] / side);
    let bump = (PI * s).sin() * (PI * t).sin();
    let amplitude = 0.03 * side;
    [
        p[0] + amplitude * bump * (0.5 + 0.5 * (PI * t).cos()),
        p[1] - 0.8 * amplitude * bump * (2.0 * PI * s).sin(),
    ]
}

fn main() -> Result<()> {
    let args = Args::parse();
    if !args.json {
        println!(
            "pixels,mesh_vertices,mesh_faces,iterations_per_level,folds,mu_mean,mu_max,\
             landmark_error_max,intensity_error_before,intensity_error_after,\
             displacement_error_mean,known_displacement_mean,seconds,level_seconds"
        );
    }
    for &size in &args.sizes {
        let (moving, fixed, landmarks) = warped_image_pair(
            size,
            pattern,
            |p| known_map(p, size),
            &[[0.21, 0.32], [0.64, 0.46], [0.5, 0.78], [0.78, 0.21]],
        )?;
        let options = ImageRegistrationOptions {
            mesh_cells: args.mesh_cells,
            alpha: args.alpha,
            step_smoothing: args.step_smoothing,
            mu_smoothing: args.mu_smoothing,
            iterations: args.iterations,
            tolerance: args.tolerance,
            coarsest_side: args.coarsest_side,
            ..ImageRegistrationOptions::default()
        };
        let start = Instant::now();
        let landmarks = if args.no_landmarks {
            &[][..]
        } else {
            &landmarks[..]
        };
        let registration = register_images(&moving, &fixed, landmarks, &options)?;
        let seconds = start.elapsed().as_secs_f64();
        let field = registration.displacement_field();
        let (mut error, mut truth) = (0.0, 0.0);
        for (k, d) in field.iter().enumerate() {
            let p = [(k % size) as f64, (k / size) as f64];
            let q = known_map(p, size);
            error += (p[0] + d[0] - q[0]).hypot(p[1] + d[1] - q[1]);
            truth += (q[0] - p[0]).hypot(q[1] - p[1]);
        }
        let n = field.len() as f64;
        let r = &registration.report;
        let per_level = |v: Vec<String>| v.join(" ");
        if args.json {
            let mut value = serde_json::to_value(r)?;
            value["pixels"] = format!("{size}x{size}").into();
            value["displacement_error_mean"] = (error / n).into();
            value["known_displacement_mean"] = (truth / n).into();
            value["seconds"] = seconds.into();
            println!("{value}");
        } else {
            println!(
                "{size}x{size},{},{},{},{},{:.4},{:.4},{:.2e},{:.4e},{:.4e},{:.4},{:.3},{:.2},{}",
                r.mesh_vertices,
                r.mesh_faces,
                per_level(
                    r.iterations_per_level
                        .iter()
                        .map(|i| i.to_string())
                        .collect()
                ),
                r.folds,
                r.mu_mean,
                r.mu_max,
                r.landmark_error_max,
                r.intensity_error_before,
                r.intensity_error_after,
                error / n,
                truth / n,
                seconds,
                per_level(r.level_seconds.iter().map(|s| format!("{s:.2}")).collect())
            );
        }
    }
    Ok(())
}
