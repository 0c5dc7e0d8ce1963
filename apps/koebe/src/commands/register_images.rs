//! `koebe register-images MOVING FIXED [--landmarks M.txt:F.txt] -o WARPED [--field FIELD]`:
//! landmark and intensity quasiconformal registration of two grey images (PNG or TIFF) on a
//! triangulated image grid, coarse to fine.

pub(crate) mod files;
pub(crate) mod picture;

use crate::commands::register::files::{check_same_size, name_refused_landmark, split_pair};
use crate::output::{ensure_not_input, write_json};
use anyhow::{bail, Result};
use files::{check_output_names, read_image, read_points, write_field, write_image};
use koebe_job::{register_image_pair, RegisterImagesInput, RegisterImagesOptions, RegisterPair};
use koebe_qc::ImageLandmark;
use std::path::{Path, PathBuf};

#[derive(clap::Args)]
pub struct Args {
    /// The image that is warped (PNG or TIFF; 8 or 16 bit grey, RGB taken as its luminance).
    moving: PathBuf,
    /// The image it is warped onto (the same size).
    fixed: PathBuf,
    /// Two landmark files, `MOVING.txt:FIXED.txt`: one point `x y` per line (pixels, column then
    /// row, pixel centres at whole numbers), the k-th of one matched exactly to the k-th of the
    /// other; `#` starts a comment.
    #[arg(long)]
    landmarks: Option<String>,
    /// The warped image (PNG or TIFF by the name; the moving image's bit depth, 8 or 16).
    #[arg(short, long)]
    output: PathBuf,
    /// The displacement field per pixel of the fixed image (pixel x of the warped image is the
    /// moving image at x + field(x)): CSV `x,y,dx,dy` (`.csv`) or a two-channel 32-bit float
    /// TIFF (`.tif`, `.tiff`).
    #[arg(long)]
    field: Option<PathBuf>,
    /// JSON report: folds, mu_mean, mu_max, landmark_error_max, landmark_error_mean,
    /// intensity_error_before, intensity_error_after, iterations, seconds.
    #[arg(long)]
    report: Option<PathBuf>,
    /// PNG picture: moving, fixed and warped images side by side, and |mu| on the fixed image
    /// with the moving image's grid pulled back over it.
    #[arg(long)]
    png: Option<PathBuf>,
    #[command(flatten)]
    options: RegisterImagesOptions,
}

pub fn run(args: &Args) -> Result<()> {
    let landmark_files = args
        .landmarks
        .as_deref()
        .map(|v| split_pair(v, "--landmarks"))
        .transpose()?;
    let mut inputs: Vec<&Path> = vec![&args.moving, &args.fixed];
    if let Some((a, b)) = &landmark_files {
        inputs.extend([a.as_path(), b.as_path()]);
    }
    let outputs: Vec<&PathBuf> = [&args.output]
        .into_iter()
        .chain(args.field.iter())
        .chain(args.png.iter())
        .chain(args.report.iter())
        .collect();
    for out in &outputs {
        ensure_not_input(out, &inputs)?;
    }
    check_output_names(&args.output, args.field.as_deref())?;
    let moving = read_image(&args.moving)?;
    let fixed = read_image(&args.fixed)?;
    let (w, h) = (fixed.image.width(), fixed.image.height());
    if (moving.image.width(), moving.image.height()) != (w, h) {
        bail!(
            "{} has {} by {} pixels but {} has {w} by {h}: the images must have one size",
            args.moving.display(),
            moving.image.width(),
            moving.image.height(),
            args.fixed.display()
        );
    }
    let mut lines = Vec::new();
    let landmarks: Vec<ImageLandmark> = match &landmark_files {
        Some((m, f)) => {
            let from = read_points(m, w, h)?;
            let to = read_points(f, w, h)?;
            check_same_size((m, from.len()), (f, to.len()))?;
            lines = from.iter().zip(&to).map(|(a, b)| (a.1, b.1)).collect();
            from.iter()
                .zip(&to)
                .map(|(a, b)| ImageLandmark {
                    moving: a.0,
                    fixed: b.0,
                })
                .collect()
        }
        None => Vec::new(),
    };
    let names = (args.moving.display(), args.fixed.display());
    let (moving_name, fixed_name) = (names.0.to_string(), names.1.to_string());
    let input = RegisterImagesInput {
        images: RegisterPair::new(&moving.image, &fixed.image).named(&moving_name, &fixed_name),
        landmarks: &landmarks,
    };
    let outcome = register_image_pair(&input, &args.options).map_err(|err| {
        name_refused_landmark(
            err,
            &landmark_files,
            &lines,
            |path, line, reason| {
                format!(
                    "{}:{line}: the landmark cannot be used: {reason}",
                    path.display()
                )
            },
            format!("cannot register {} onto {}", names.0, names.1),
        )
    })?;
    let (registration, warped) = (&outcome.registration, &outcome.warped);
    write_image(&args.output, warped, moving.bits)?;
    if let Some(path) = &args.field {
        write_field(path, w, &registration.displacement_field())?;
    }
    if let Some(path) = &args.png {
        picture::draw(path, &input, &outcome)?;
    }
    let r = &registration.report;
    let seconds = outcome.seconds;
    if let Some(path) = &args.report {
        write_json(path, &outcome.report)?;
    }
    println!(
        "registered {} onto {} ({w} by {h} pixels, {} landmarks) in {seconds:.3} s",
        names.0,
        names.1,
        landmarks.len()
    );
    println!(
        "  folds {}, |mu| mean {:.4} max {:.4}, landmark error max {:.3e}, intensity error {:.4e} -> {:.4e}, {} iterations",
        r.folds,
        r.mu_mean,
        r.mu_max,
        r.landmark_error_max,
        r.intensity_error_before,
        r.intensity_error_after,
        r.iterations
    );
    for path in outputs {
        println!("  wrote {}", path.display());
    }
    Ok(())
}
